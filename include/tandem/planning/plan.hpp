#pragma once
/// @file
/// Planning: integrate a generator from the scene's start until the stop criterion (eq. 78),
/// sample the trajectory at a fixed rate, and measure every constraint along it.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <tandem/collision/collision_world.hpp>
#include <tandem/model/system_model.hpp>
#include <tandem/planning/plan_status.hpp>
#include <tandem/planning/reference.hpp>

namespace tandem {

namespace timing {
struct TimingReport;
}
struct RouteResult;  // tandem/route/route.hpp

/// One output sample (stacked over robots: q = [q_1; q_2; ...], u = [u_1; u_2; ...]).
struct TrajectorySample {
  double t = 0.0;
  Eigen::VectorXd q, qd, qdd;
  Eigen::VectorXd u;                  ///< wheels first, then joints, per robot (eq. 14)
  Eigen::VectorXd w;                  ///< manipulability w_i per robot (eq. 22)
  double w_total = 0.0;               ///< cooperative manipulability (eq. 55)
  Eigen::Vector3d object_pose = Eigen::Vector3d::Zero();  ///< f_1(q_1)
  /// p_d of the route's reference the sample tracked (at the generator's time of the sample's
  /// point on the path: the same as t unless `timing: optimal` re-timed it); zero without a route.
  Eigen::Vector3d reference_pose = Eigen::Vector3d::Zero();
};

/// Constraint measures over the samples.
struct PlanMetrics {
  std::vector<Eigen::VectorXd> max_abs_torque;  ///< per robot, per actuator, N m
  std::vector<Eigen::VectorXd> torque_ratio;    ///< per robot, per actuator: max |u| / u_max (NaN: no limit)
  double max_torque_ratio = 0.0;                ///< over all limited actuators (0 if none)
  double closed_chain_residual_max_m = 0.0;     ///< max ||p_1 - p_i|| (position)
  double closed_chain_orientation_residual_max_rad = 0.0;
  double initial_closed_chain_residual_m = 0.0; ///< before the projection of the followers
  double nonholonomic_residual_max = 0.0;       ///< max |A_i qd_i|
  double joint_limit_use_max = 0.0;             ///< max |q| / q_max over the joints (signed limits)
  double cond_E_max = 0.0;
  double cond_JR_max = 0.0;
  /// Largest lift of the reduced Hessian by generator.hessian_floor at the samples (0: the
  /// posture tracked a stationary point of the index throughout).
  double hessian_floor_lift_max = 0.0;
  double min_distance_m = std::numeric_limits<double>::infinity();  ///< over pairs the generator saw
};

struct PlanResult {
  PlanStatus status = PlanStatus::kIntegratorFailure;
  std::string message;                 ///< human explanation of the status
  bool converged = false;
  double final_time_s = 0.0;
  double lambda_L = 0.0;               ///< the leader's / system's lambda_L actually used
  std::vector<TrajectorySample> samples;
  PlanMetrics metrics;
  long steps = 0;
  long rhs_evaluations = 0;
  double compute_time_s = 0.0;
  std::vector<std::pair<double, double>> gain_search;  ///< (lambda_L, max torque ratio) per trial run
  bool limits_satisfied = false;       ///< every torque within its limit (true when none given)
  /// Whether the exact clearance report found every checked pair at least delta apart at every
  /// sample (apply_clearance_verdict, tandem/planning/checked_plan.hpp); empty: not checked.
  std::optional<bool> clearance_ok;
  /// Set by `timing: optimal` (tandem/timing/plan_timing.hpp): the re-timing's grid profile.
  std::shared_ptr<const timing::TimingReport> timing;
  /// Set when task.route.mode is not straight: the route the reference followed, or (status
  /// kNoRoute) why there is none. Its `reference` and `footprint` are there in the planning
  /// process only (the service's worker reports carry the rest).
  std::shared_ptr<const RouteResult> route;
};

struct PlanOptions {
  CollisionWorld* world = nullptr;     ///< collision penalties; null: none
  /// The object's reference motion the task rows track; null: the scene's goal at rest (the
  /// paper's point-to-point task). Must end at the scene's goal.
  const ObjectReference* reference = nullptr;
  /// Called now and then with (motion time t, ||f_1 - p_f||); return false to cancel.
  std::function<bool(double, double)> progress;
  bool sample_output = true;           ///< false: no samples (benchmarks of the bare integration)
  /// true: the outcome only (plan()'s screens of route attempts): no output samples, and none of
  /// the metrics, term history or fixed-rate evaluations that samples carry; the integration and
  /// every stop and failure test of the steps are those of a full plan.
  bool screen = false;
};

/// Runs one plan with the scene's gains as given.
/// @throws Error for invalid input (start outside limits, inconsistent start, singular start).
PlanResult plan_once(const SceneModel& scene, const PlanOptions& options = {});

/// Runs the plan the scene asks for: the route of task.route (a mode other than straight: the
/// route is planned once, its timed reference tracked by every run; no route ends kNoRoute before
/// any integration), then constant gains, or (GainMode::kAutoScale) the largest lambda_L <= the
/// scene's for which every torque stays within its limit (search over full runs), then the
/// timing stage. A reference given in `options` replaces the route.
PlanResult plan(const SceneModel& scene, const PlanOptions& options = {});

/// The scene's start configuration (stacked), with robots 2.. projected onto the closed chain
/// when the scene asks for it; `residual_before` receives the initial ||p_1 - p_i|| max.
Eigen::VectorXd consistent_start(const SceneModel& scene, double* residual_before = nullptr);

}  // namespace tandem
