// The unit of work of a sweep: one task (overrides of a scene) in, one row out.

#include <tandem/sweep/sweep.hpp>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <utility>

#include "kinematics/planar_kinematics.hpp"
#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::sweep {
namespace {

/// CPU time of the calling thread (s).
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The row's measures from a plan (the numbers summary.json and clearance.json hold).
void fill_row(const SceneModel& scene, const CheckedPlan& plan, SweepRow& row) {
  const PlanResult& r = plan.result;
  const bool clearance_cut = plan.clearance && plan.clearance->status != ClearanceStatus::kComplete;
  row.status = status_name(r.status);
  row.exit_code = plan_succeeded(r) && !clearance_cut ? 0 : 1;  // as tandem plan
  row.clearance_ok = r.clearance_ok;
  row.converged = r.converged;
  row.limits_satisfied = r.limits_satisfied;
  row.timing = timing_mode_name(scene.timing.mode);
  row.final_time_s = r.timing ? r.timing->path_time_s : r.final_time_s;
  if (r.timing) row.timed_final_time_s = r.final_time_s;
  row.compute_time_s = r.compute_time_s;
  row.steps = r.steps;
  row.rhs_evaluations = r.rhs_evaluations;
  row.lambda_L = r.lambda_L;
  row.max_torque_ratio = r.metrics.max_torque_ratio;
  row.joint_limit_use_max = r.metrics.joint_limit_use_max;
  row.cond_E_max = r.metrics.cond_E_max;
  row.closed_chain_residual_max_m = r.metrics.closed_chain_residual_max_m;
  row.message = r.message;
  if (!plan.clearance) return;
  if (clearance_cut) {
    row.message += " (clearance report stopped by generator.stop.wall_time_limit_s: no clearance)";
    return;
  }
  row.clearance_violations = plan.clearance->violations();
  const PairClearance* worst = nullptr;
  for (const PairClearance& p : plan.clearance->pairs)
    if (!worst || p.min_distance_m < worst->min_distance_m) worst = &p;
  if (!worst || !std::isfinite(worst->min_distance_m)) return;
  row.min_clearance_m = worst->min_distance_m;
  row.closest_pair = body_name(scene, worst->a) + " - " + body_name(scene, worst->b);
  row.closest_time_s = worst->t_min_s;
}

}  // namespace

Eigen::Vector3d start_object_pose(const SceneModel& scene) {
  throw_unless(!scene.robots.empty(), scene.source_file + ": robots: the scene has no robot");
  return kin::object_pose(scene.robots[0], scene.robots[0].initial_q.data());
}

SceneModel place_formation(const SceneModel& scene, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p0_W = start_object_pose(scene);
  const double turn_rad = p_W[2] - p0_W[2];
  const Eigen::Rotation2Dd R(turn_rad);
  SceneModel out = scene;
  for (RobotModel& robot : out.robots) {
    Eigen::VectorXd& q = robot.initial_q;
    const Eigen::Vector2d p_WP = R * (Eigen::Vector2d(q[kin::kX], q[kin::kY]) - p0_W.head<2>()) + p_W.head<2>();
    q[kin::kX] = p_WP.x();
    q[kin::kY] = p_WP.y();
    q[kin::kTheta] += turn_rad;
  }
  if (out.task.expected_start) out.task.expected_start = p_W;
  return out;
}

SceneModel apply_overrides(const SceneModel& scene, const TaskOverrides& o) {
  SceneModel out = o.start_W ? place_formation(scene, *o.start_W) : scene;
  if (o.goal_W) out.task.goal = *o.goal_W;
  if (o.method) out.generator.method = *o.method;
  if (o.penalties) out.collision.enabled = *o.penalties;
  if (o.gains) out.generator.gain_mode = *o.gains;
  if (o.reading) out.generator.reading = *o.reading;
  if (o.timing) out.timing.mode = *o.timing;
  return out;
}

TaskOutcome run_task(const SceneModel& scene, const SweepTask& task) {
  const auto started = std::chrono::steady_clock::now();
  TaskOutcome out;
  SweepRow& row = out.row;
  row.task = task.index;
  row.seed = task.seed;
  row.attempts = task.attempts;
  row.method = method_name(task.overrides.method.value_or(scene.generator.method));
  row.timing = timing_mode_name(task.overrides.timing.value_or(scene.timing.mode));
  row.goal_W = task.overrides.goal_W.value_or(scene.task.goal);
  try {
    row.start_W = task.overrides.start_W ? *task.overrides.start_W : start_object_pose(scene);
    out.scene = apply_overrides(scene, task.overrides);
    // As `tandem plan`: the scene's wall_time_limit_s bounds the plan and the clearance report.
    CheckedPlanOptions options;
    options.clearance_limits.deadline =
        started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(out.scene->generator.wall_time_limit_s));
    const double cpu0 = thread_cpu_s();
    out.plan = plan_checked(*out.scene, options);
    row.cpu_time_s = thread_cpu_s() - cpu0;
    fill_row(*out.scene, *out.plan, row);
  } catch (const Error& e) {
    row.status = "invalid_input";
    row.exit_code = 2;
    row.message = e.what();
  } catch (const std::exception& e) {
    row.status = "internal_error";
    row.exit_code = 3;
    row.message = e.what();
  }
  return out;
}

}  // namespace tandem::sweep
