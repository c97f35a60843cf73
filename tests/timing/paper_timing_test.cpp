// Issue 13's acceptance on the paper's case 2 (time-scaling reading, both methods): the
// re-timed trajectory is within u_max at every output sample and at 1 kHz, takes at most 1.1
// times the TOPP bound measured in the issue, keeps the generator's residuals and follows the
// case-1 path.

#include <gtest/gtest.h>

#include <cmath>

#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem {
namespace {

SceneModel scene_file(const std::string& name, Method method) {
  SceneModel s = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + name);
  s.generator.method = method;
  s.generator.reading = GainReading::kTimeScaling;
  return s;
}

/// Peak |u| / u_max over samples.
double peak_ratio(const SceneModel& scene, const std::vector<TrajectorySample>& samples) {
  double peak = 0.0;
  for (const TrajectorySample& s : samples) {
    int offset = 0;
    for (const RobotModel& r : scene.robots) {
      for (int k = 0; k < r.control_count(); ++k) peak = std::max(peak, std::abs(s.u[offset + k]) / r.torque_limits[k]);
      offset += r.control_count();
    }
  }
  return peak;
}

/// Arm-joint ranges (min, max) of robots 1 and 2 (coordinates 5..7 and 13..15).
std::pair<Eigen::VectorXd, Eigen::VectorXd> ranges(const std::vector<TrajectorySample>& samples) {
  const auto joints = [](const Eigen::VectorXd& q) { return Eigen::VectorXd((Eigen::VectorXd(6) << q.segment(5, 3), q.segment(13, 3)).finished()); };
  Eigen::VectorXd lo = joints(samples.front().q), hi = lo;
  for (const auto& s : samples) lo = lo.cwiseMin(joints(s.q)), hi = hi.cwiseMax(joints(s.q));
  return {lo, hi};
}

class PaperCase2Optimal : public testing::TestWithParam<Method> {};

TEST_P(PaperCase2Optimal, FastWithinLimitsOnTheSamePath) {
  const Method method = GetParam();
  SceneModel scene = scene_file("paper-case2.yaml", method);
  const PlanResult generated = plan(scene);  // timing: paper, the generator's own
  ASSERT_TRUE(generated.converged);
  scene.timing.mode = TimingMode::kOptimal;
  const PlanResult r = timing::retime_plan(scene, generated);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_TRUE(r.timing);
  // The bounds: 1.1 x the TOPP times 4.52 s (leader-follower) and 4.36 s (centralized).
  EXPECT_LE(r.final_time_s, method == Method::kLeaderFollower ? 4.97 : 4.80);
  EXPECT_TRUE(r.limits_satisfied);
  EXPECT_LE(r.metrics.max_torque_ratio, 1.0);
  // At 1 kHz: every torque within its limit between the output samples too.
  const std::vector<TrajectorySample> fine = timing::resample_retimed(scene, generated, *r.timing, 1000.0);
  EXPECT_GT(fine.size(), 10 * r.samples.size() - 20);
  EXPECT_LE(peak_ratio(scene, fine), 1.0);
  // Re-timing moves along the same q(s): the closed chain holds as well as at the generator's
  // samples (the quintic Hermite path between them is O(h^6) off: measured below 1e-11 m, and
  // the re-timed samples' residual below the generator's), and A(q) qdot = 0 holds to rounding
  // (the stage projects q' onto the admissible velocities: measured 3e-15, against the
  // generator's 5e-10; without the projection s_dot up to ~30 scaled it to 5e-8).
  EXPECT_LE(r.metrics.closed_chain_residual_max_m, generated.metrics.closed_chain_residual_max_m + 1e-11);
  EXPECT_LE(r.metrics.closed_chain_orientation_residual_max_rad,
            generated.metrics.closed_chain_orientation_residual_max_rad + 1e-11);
  EXPECT_LE(r.metrics.nonholonomic_residual_max, generated.metrics.nonholonomic_residual_max);
  EXPECT_LT(r.metrics.nonholonomic_residual_max, 1e-12);
  // The path of case 1: the same joint ranges (the time-scaling reading does not change it; its
  // stop criterion ends the path a little earlier in the tail, where the joints barely move).
  const PlanResult case1 = plan(scene_file("paper-case1.yaml", method));
  const auto [lo1, hi1] = ranges(case1.samples);
  const auto [lo2, hi2] = ranges(r.samples);
  // 100 Hz samples of the two timings land on different path points: 2e-3 rad covers the
  // sampling of the extremes (the docs compare to three decimals).
  EXPECT_LT((lo1 - lo2).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((hi1 - hi2).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_EQ(r.timing->s.size(), r.timing->binding.size());
  EXPECT_NEAR(r.timing->s.back(), generated.final_time_s, 1e-12);
}

// Issue 13, item 5: a route's plan is re-timed like any other path. Case 2 with route auto
// (the open field's route is the straight motion, tracked as a timed reference): the re-timed
// samples stay within u_max, keep the reference the generator tracked at their path point, and
// the object still ends where the reference does.
TEST(RetimedRoute, ARoutePlanIsRetimedWithItsReference) {
  SceneModel scene = scene_file("paper-case2.yaml", Method::kLeaderFollower);
  set_route_mode(scene, RouteSettings::Mode::kAuto);
  scene.timing.mode = TimingMode::kOptimal;
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_TRUE(r.timing);
  ASSERT_TRUE(r.route);
  EXPECT_TRUE(r.limits_satisfied);
  EXPECT_LE(r.metrics.max_torque_ratio, 1.0);
  EXPECT_LE(r.final_time_s, 4.97);  // the straight path's bound above: the route is that path
  // The reference rides along the path parameter: it starts at the object's start and ends at
  // the goal, where the object is (eq. 78's position tolerance e_p = 0.01 m bounds the gap).
  const TrajectorySample &first = r.samples.front(), &last = r.samples.back();
  EXPECT_LT((first.reference_pose - first.object_pose).head<2>().norm(), 1e-9);
  EXPECT_LT((last.reference_pose - last.object_pose).head<2>().norm(), 1e-2);
  EXPECT_GT(r.timing->path_time_s, 2.0 * r.final_time_s);  // re-timed: several times faster
}

INSTANTIATE_TEST_SUITE_P(Methods, PaperCase2Optimal, testing::Values(Method::kLeaderFollower, Method::kCentralized),
                         [](const auto& info) { return info.param == Method::kLeaderFollower ? "LeaderFollower" : "Centralized"; });

}  // namespace
}  // namespace tandem
