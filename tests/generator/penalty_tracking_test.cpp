// A map task that the penalties used to fold (docs/design.md, "Why penalties folded the
// generator"): task 0 of the geb079 sweep of docs/robustness.md (`--goals 12 --seed 1
// --free-space ...`), the corridor scene's robots and penalty settings, the object carried 2.6 m
// west along the corridor's south wall. With the penalties' whole second derivative in the
// transversality Jacobian (tracking: exact) the follower's reduced Hessian starts indefinite
// (smallest eigenvalue -5.1 at t = 0, measured on main at 2a43998) and the plan ends `diverged`
// (t = 0.64 s on main, 0.31 s with the core points). With the default Gauss-Newton tracking the
// plan converges (T = 12.18 s) and keeps clearance >= delta (0.098 m measured at 100 Hz). These
// figures are without the reduced Hessian's floor (generator.hessian_floor), which the exact
// tracking's part below turns off; with the default floor the task converges either way.
// Cost: ~2 s of CPU in release.
//
// Tolerances: none beyond the statuses and the clearance itself, checked on every 10th output
// sample (10 Hz, at most 2.4 cm of travel between checks at the plan's top speed of 0.24 m/s;
// the measured margin above delta is 5.8 cm) to keep the test at ~2 s in release.

#include <gtest/gtest.h>

#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/sweep/sweep.hpp>

namespace tandem {
namespace {

PlanResult plan_task(SceneModel scene, CollisionSettings::Tracking tracking, CollisionWorld& world) {
  scene.collision.tracking = tracking;
  PlanOptions options;
  options.world = &world;
  return plan(scene, options);
}

TEST(PenaltyTracking, AMapTaskThatFoldedTheGeneratorConvergesClear) {
  const SceneModel corridor = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/geb079-corridor.yaml");
  sweep::TaskOverrides task;
  task.start_W = Eigen::Vector3d(21.20982572357721, -0.8903899145570559, -0.1554581731827427);
  task.goal_W = Eigen::Vector3d(18.622833129581856, -0.9560658749939999, 0.163845071988848);
  SceneModel scene = sweep::apply_overrides(corridor, task);
  scene.generator.wall_time_limit_s = 900.0;  // sanitizer builds run ~10x slower
  std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  ASSERT_TRUE(world);

  const PlanResult tracked = plan_task(scene, CollisionSettings::Tracking::kGaussNewton, *world);
  ASSERT_TRUE(tracked.converged) << tracked.message;
  std::vector<TrajectorySample> every_tenth;
  for (std::size_t i = 0; i < tracked.samples.size(); i += 10) every_tenth.push_back(tracked.samples[i]);
  every_tenth.push_back(tracked.samples.back());
  const ClearanceReport clearance = compute_clearance(scene, *world, every_tenth);
  EXPECT_GE(clearance.min_clearance_m, scene.collision.delta_m);

  // With the penalties at full strength from t = 0 (the task starts with a pair in the band),
  // exact tracking folds at once without the reduced Hessian's floor; the floor alone (its
  // absolute 0.05 lifts the follower's indefinite Hr) also lets it converge.
  SceneModel unfloored = scene;
  unfloored.generator.hessian_floor = HessianFloor{0.0, 0.0, 0.0};
  unfloored.collision.fade_in_s = 0.0;
  const PlanResult exact = plan_task(unfloored, CollisionSettings::Tracking::kExact, *world);
  EXPECT_EQ(exact.status, PlanStatus::kDiverged) << exact.message;
  EXPECT_LT(exact.final_time_s, 1.0);
  SceneModel floored = scene;
  floored.collision.fade_in_s = 0.0;
  const PlanResult exact_floored = plan_task(floored, CollisionSettings::Tracking::kExact, *world);
  EXPECT_TRUE(exact_floored.converged) << exact_floored.message;
  // The scene's fade-in (collision.fade_in_s: 2) takes the start's kick away: exact tracking
  // without the floor converges too (measured: T = 12.18 s).
  ASSERT_GT(scene.collision.fade_in_s, 0.0);
  unfloored.collision.fade_in_s = scene.collision.fade_in_s;
  const PlanResult exact_faded = plan_task(unfloored, CollisionSettings::Tracking::kExact, *world);
  EXPECT_TRUE(exact_faded.converged) << exact_faded.message;
}

}  // namespace
}  // namespace tandem
