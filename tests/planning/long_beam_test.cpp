// The 8 m beam of scenes/long-beam.yaml (issue 10, item 4): two paper robots at its ends carry it
// 2.5 m. The centralized generator's reduced Hessian folds at t ~ 6.8 s (its smallest eigenvalue
// falls to 5e-5 while the largest stays ~8, measured); without the floor the plan diverges there
// (a wheel rate past 1000 rad/s, cond(EE) 1.8e6). With the default floor (absolute 0.05) it
// converges at T = 12.10 s with a peak torque of 2.91 N m, as leader-follower does (12.14 s,
// 2.9 N m). Tolerances: the statuses; the torque bound 5 N m leaves room for integrator-level
// changes and is 40x below the 200 N m transient that a floor 20x lower (0.0025) lets through.
// Cost: ~1 s of CPU in release.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

SceneModel long_beam() {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/long-beam.yaml");
  scene.generator.wall_time_limit_s = 900.0;  // sanitizer builds run ~10x slower
  return scene;
}

double peak_torque(const PlanResult& r) {
  double peak = 0.0;
  for (const Eigen::VectorXd& u : r.metrics.max_abs_torque) peak = std::max(peak, u.maxCoeff());
  return peak;
}

TEST(LongBeam, CentralizedConvergesWithTheReducedHessianFloor) {
  const PlanResult r = plan_once(long_beam(), {});
  ASSERT_TRUE(r.converged) << status_name(r.status) << ": " << r.message;
  EXPECT_LT(peak_torque(r), 5.0);
  EXPECT_GT(r.metrics.hessian_floor_lift_max, 0.0);  // summary.json says that the floor acted
}

TEST(LongBeam, CentralizedDivergesWithoutTheFloor) {
  SceneModel scene = long_beam();
  scene.generator.hessian_floor = HessianFloor{0.0, 0.0, 0.0};
  const PlanResult r = plan_once(scene, {});
  EXPECT_EQ(r.status, PlanStatus::kDiverged) << r.message;
  EXPECT_EQ(r.metrics.hessian_floor_lift_max, 0.0);
}

TEST(LongBeam, LeaderFollowerConverges) {
  SceneModel scene = long_beam();
  scene.generator.method = Method::kLeaderFollower;
  const PlanResult r = plan_once(scene, {});
  ASSERT_TRUE(r.converged) << status_name(r.status) << ": " << r.message;
  EXPECT_LT(peak_torque(r), 5.0);
}

}  // namespace
}  // namespace tandem
