#pragma once
/// @file
/// Sweeps: families of tasks derived from one scene, planned one by one (docs/cli.md,
/// `tandem sweep`). The unit of work is explicit and pure: one SweepTask (overrides of the
/// scene: start and goal pose of the object, method, penalties) in, one SweepRow out, by
/// run_task(). A task's row equals what `tandem plan` gives for the scene with the same
/// overrides (both call plan_checked()), whoever runs it: this process, a thread of it, or later a
/// batch engine on another machine. Drawing the tasks (tandem/sweep/draw.hpp) is separate.
///
/// Poses are object poses (x, y, phi) in the world frame W: m, m, rad.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/checked_plan.hpp>

namespace tandem::sweep {

/// What a task changes in its scene; unset fields stay as in the scene.
struct TaskOverrides {
  /// Start pose p_0 of the object (W). The robots keep the scene's start formation: same grasps,
  /// same joint and wheel angles, their platforms moved and turned rigidly with the object.
  std::optional<Eigen::Vector3d> start_W;
  std::optional<Eigen::Vector3d> goal_W;     ///< p_f, task.goal
  std::optional<Method> method;              ///< generator.method
  std::optional<bool> penalties;             ///< collision.enabled
  std::optional<GainMode> gains;             ///< generator.gains.mode
  std::optional<GainReading> reading;        ///< generator.gains.reading
  std::optional<TimingMode> timing;          ///< timing.mode
};

/// One unit of work: the task's place in its sweep and its overrides.
struct SweepTask {
  int index = 0;                   ///< rows of a sweep come in (index, method) order
  std::uint64_t seed = 0;          ///< the seed its poses were drawn from (draw_task)
  int attempts = 1;                ///< draws rejection sampling needed to find the task
  TaskOverrides overrides;
};

/// The scene moved so that the leader's start puts the object at `p_W` (see TaskOverrides);
/// task.start, when the scene states one, becomes `p_W`.
SceneModel place_formation(const SceneModel& scene, const Eigen::Vector3d& p_W);

/// A copy of `scene` with the overrides applied.
SceneModel apply_overrides(const SceneModel& scene, const TaskOverrides& overrides);

/// The object pose at the scene's start, f_1(q_1(0)) (W).
Eigen::Vector3d start_object_pose(const SceneModel& scene);

/// One row of sweep.csv: the task, the plan's status and its measures (`tandem plan`'s
/// summary.json and clearance.json under the same names).
struct SweepRow {
  int task = 0;
  std::string method;                   ///< "leader-follower" | "centralized"
  std::string timing;                   ///< "paper" | "optimal" (timing.mode of the task's scene)
  std::uint64_t seed = 0;
  int attempts = 1;
  /// The task's object start and goal as given (exact: a task is rebuilt from its row), or as
  /// the scene has them (the start as f_1(q_1(0))).
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  /// status_name() of the plan, or "invalid_input" (the task's scene was rejected: exit code
  /// 2) or "internal_error" (exit code 3).
  std::string status;
  int exit_code = 3;                    ///< as `tandem plan`: 0 succeeded (plan_succeeded), 1 failed, 2, 3
  bool converged = false;
  bool limits_satisfied = false;
  /// T of the generator's trajectory (with `timing: optimal`: of the path the stage re-timed,
  /// timing.json's path_time_s).
  double final_time_s = NAN;
  /// T after the timing stage (`timing: optimal`, summary.json's final_time_s); NaN with paper
  /// timing or when the stage was not applied (the generator did not converge).
  double timed_final_time_s = NAN;
  double compute_time_s = NAN;          ///< wall clock of the plan (varies between runs)
  /// CPU time of the task's thread over the plan and its exact clearance report (varies too;
  /// unlike compute_time_s, it does not count time the thread waited for a core).
  double cpu_time_s = NAN;
  long steps = 0;
  long rhs_evaluations = 0;
  double lambda_L = NAN;
  double min_clearance_m = NAN;         ///< exact, over all checked pairs (NaN: nothing checked)
  long clearance_violations = 0;        ///< samples below delta, summed over pairs
  /// Every checked pair at least delta apart at every sample (the complete clearance report);
  /// unset: not checked (no collision geometry, or the report was cut by the wall-time limit).
  std::optional<bool> clearance_ok;
  std::string closest_pair;             ///< "a - b" of min_clearance_m
  double closest_time_s = NAN;
  double max_torque_ratio = NAN;
  double joint_limit_use_max = NAN;
  double cond_E_max = NAN;
  double closed_chain_residual_max_m = NAN;
  std::string message;
};

/// What one unit gives: the row, and for kept runs the task's scene and its plan.
struct TaskOutcome {
  SweepRow row;
  std::optional<SceneModel> scene;      ///< unset when the task's scene was rejected
  std::optional<CheckedPlan> plan;      ///< unset when planning threw
};

/// The unit of work: applies the task's overrides to `scene` and plans it with plan_checked(),
/// the clearance report bounded by the scene's wall_time_limit_s from the call (as `tandem plan`).
/// Never throws for the task's own problems: an invalid task is a row with exit code 2, an
/// internal error one with exit code 3. Thread-safe (each call builds its own collision world).
TaskOutcome run_task(const SceneModel& scene, const SweepTask& task);

/// tasks.csv: the units of a sweep, one row each: `task, method, timing, penalties, gains,
/// reading, seed, attempts, start_x, start_y, start_phi, goal_x, goal_y, goal_phi` (a field
/// left empty: as in the scene; numbers as in sweep.csv, so the tasks are rebuilt exactly).
std::string tasks_csv(const std::vector<SweepTask>& units);

/// The units of a tasks.csv text (as tasks_csv() writes it: read_tasks_csv(tasks_csv(u)) == u).
/// @throws Error naming `file`, the line, the column and the value of a malformed field.
std::vector<SweepTask> read_tasks_csv(const std::string& text, const std::string& file);

/// The columns of sweep.csv, in order.
std::vector<std::string> row_columns();

/// sweep.csv: a header row, then one row per SweepRow (RFC 4180 quoting; numbers in the
/// shortest form that reads back exactly; empty for NaN).
std::string sweep_csv(const std::vector<SweepRow>& rows);

/// Percentile `p` in [0, 100] of `values` (linear between order statistics, as numpy's
/// default); NaN for none.
double percentile(std::vector<double> values, double p);

/// summary.json of a sweep: `options` (echoed as given), and for all rows, per method and per
/// timing: runs, counts per status and per exit code, success rate (exit code 0), clearance
/// counts (ok, violated, unchecked), and percentiles (p5, p50, p95, max) of final_time_s and
/// timed_final_time_s over the successful runs and of compute_time_s and cpu_time_s over all runs that
/// planned.
std::string sweep_summary_json(const std::vector<SweepRow>& rows, const std::string& options_json);

}  // namespace tandem::sweep
