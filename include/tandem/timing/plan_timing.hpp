#pragma once
/// @file
/// The timing stage of a plan (`timing: optimal`, docs/design.md "Timing"): the generator's
/// trajectory is read as a path q(s) with s = the generator's time (quintic Hermite through its
/// samples' q, qd, qdd), re-timed by TOPP-RA (tandem/timing/topp.hpp) under the scene's torque
/// and velocity limits with the reduced dynamics of eq. (14), and sampled again at the output
/// rate with the same output contract. The stage reads the generator's result only: it works
/// on whatever path the generator produced.

#include <memory>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem::timing {

/// What the stage found (written as timing.json).
struct TimingReport {
  std::string torque_split;       ///< "minimum-norm" | "optimized"
  double path_time_s = 0.0;       ///< the generator's T: s runs over [0, path_time_s]
  double duration_s = 0.0;        ///< T of the re-timed trajectory
  double compute_time_s = 0.0;    ///< the stage alone
  int refinements = 0;            ///< rounds of grid refinement after interior checks
  double max_interior_load = 0.0; ///< largest load at the interior checks of the final grid
  double max_velocity_ratio = 0.0;  ///< max |rate| / v_max over the output samples (0: no velocity limits)
  // Per grid point:
  std::vector<double> s, t_s, s_dot, s_ddot;  ///< s_ddot of the interval that starts there (last: the one that ends)
  std::vector<std::string> binding;           ///< most loaded actuator, "<robot>/u<k>" (k as in trajectory.csv)
  std::vector<std::string> binding_limit;     ///< "torque" | "velocity"
  std::vector<double> load;                   ///< its |u| / u_max or |rate| / v_max
};

/// Checks that `scene` can be re-timed: some torque or velocity limit, and no viscous friction
/// (its torques are linear in s_dot, which the LPs of TOPP-RA cannot hold; refused rather than
/// approximated). Does nothing for `timing: paper`.
/// @throws Error naming the scene file, the key path and the value.
void check_timing_input(const SceneModel& scene);

/// Re-times a converged generator result along its path (scene.timing.mode must be kOptimal).
/// A result that did not converge, or one without samples, is returned unchanged with a note
/// in its message. The re-timed result has the new samples, final_time_s, the torque,
/// closed-chain, nonholonomic and joint-limit measures of the new samples, limits_satisfied
/// over torques and velocities at the samples and at the interior checks of the final grid,
/// compute_time_s including the stage, and `timing` set.
/// @throws Error as check_timing_input.
PlanResult retime_plan(const SceneModel& scene, const PlanResult& generated);

/// The re-timed trajectory of `report` (from retime_plan(scene, generated)) sampled at rate_hz
/// from t = 0, plus the final instant: for checks at other rates than the output's.
std::vector<TrajectorySample> resample_retimed(const SceneModel& scene, const PlanResult& generated,
                                               const TimingReport& report, double rate_hz);

/// timing.json: the report as JSON text (docs/cli.md).
std::string timing_json(const SceneModel& scene, const TimingReport& report);
/// @throws Error when the file cannot be written.
void write_timing_json(const SceneModel& scene, const TimingReport& report, const std::string& file);
/// timing.json read back (tandem report DIR). @throws Error naming the file and the key path
/// when it is missing or malformed, or the grid's lists differ in length.
TimingReport read_timing_json(const std::string& file);

}  // namespace tandem::timing
