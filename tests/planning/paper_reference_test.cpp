// Reference runs: the paper's Sec. 7 example from the bundled scenes, both methods, both cases,
// and for case 2 both readings of the gains (docs/design.md, "Choices where the paper is silent or wrong"). Checks the invariants the
// core guarantees along every trajectory and pins the final times we measured (regression
// tolerance 1%: the integrator's tolerance moves T by far less; docs/paper-reproduction.md sets
// them beside the paper's 11.31 / 11.62 / 23.22 / 23.91 s and explains the gap).

#include <gtest/gtest.h>

#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

struct Case {
  const char* scene;
  Method method;
  GainReading reading;
  double lambda_L;    // the paper's constant gains: 1 (case 1), 0.18 (case 2 LF), 0.19 (case 2 C)
  double expected_T;  // measured with this code (see docs/paper-reproduction.md)
  double paper_T;
};

class PaperReference : public ::testing::TestWithParam<Case> {};

TEST_P(PaperReference, ConvergesWithinEveryConstraint) {
  const Case c = GetParam();
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + c.scene);
  scene.generator.method = c.method;
  scene.generator.reading = c.reading;
  scene.generator.lambda_L = c.lambda_L;
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.limits_satisfied) << "peak |u|/u_max " << r.metrics.max_torque_ratio;
  EXPECT_LE(r.metrics.max_torque_ratio, 1.0);
  EXPECT_LT(r.metrics.closed_chain_residual_max_m, 1e-5);
  EXPECT_LT(r.metrics.closed_chain_orientation_residual_max_rad, 1e-5);
  EXPECT_LT(r.metrics.nonholonomic_residual_max, 1e-6);
  EXPECT_LT(r.metrics.joint_limit_use_max, 1.0);
  EXPECT_GT(r.metrics.initial_closed_chain_residual_m, 2.5e-3);  // the paper's start is 2.9 mm apart
  // The stop criterion (eq. 78) holds at the last sample, and at no earlier one.
  const TrajectorySample& last = r.samples.back();
  EXPECT_NEAR(last.t, r.final_time_s, 1e-9);
  EXPECT_LT((last.object_pose - scene.task.goal).norm(), scene.generator.e_p);
  EXPECT_LT(last.qd.head(8).norm(), scene.generator.e_v);
  EXPECT_LT(last.qd.tail(8).norm(), scene.generator.e_v);
  const TrajectorySample& before = r.samples[r.samples.size() - 2];
  EXPECT_FALSE((before.object_pose - scene.task.goal).norm() < scene.generator.e_p &&
               before.qd.head(8).norm() < scene.generator.e_v && before.qd.tail(8).norm() < scene.generator.e_v);
  EXPECT_NEAR(r.final_time_s, c.expected_T, 0.01 * c.expected_T);
  std::printf("%s %s: T = %.3f s (paper %.2f s), peak torque ratio %.3f\n", c.scene,
              method_name(c.method), r.final_time_s, c.paper_T,
              r.metrics.max_torque_ratio);
}

INSTANTIATE_TEST_SUITE_P(
    Section7, PaperReference,
    ::testing::Values(Case{"paper-case1.yaml", Method::kLeaderFollower, GainReading::kLiteral, 1.0, 13.781, 11.31},
                      Case{"paper-case1.yaml", Method::kCentralized, GainReading::kLiteral, 1.0, 13.773, 11.62},
                      Case{"paper-case2.yaml", Method::kLeaderFollower, GainReading::kLiteral, 0.18, 32.90, 23.22},
                      Case{"paper-case2.yaml", Method::kCentralized, GainReading::kLiteral, 0.19, 32.21, 23.91},
                      Case{"paper-case2.yaml", Method::kLeaderFollower, GainReading::kTimeScaling, 0.18, 29.71, 23.22},
                      Case{"paper-case2.yaml", Method::kCentralized, GainReading::kTimeScaling, 0.19, 28.99, 23.91}));

TEST(PaperReferenceShape, ObjectFollowsTheSecondOrderErrorResponse) {
  // With E(0) = e0 and Edot(0) = 0, each task-error component of the leader obeys
  // e(t) = e0 (l2 exp(l1 t) - l1 exp(l2 t)) / (l2 - l1), l1,2 the roots of s^2 + 2.1 s + 1.
  // The integrator (rel 1e-8, abs 1e-10) keeps the deviation far below 1e-6.
  const SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml");
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.converged);
  const double d = std::sqrt(2.1 * 2.1 - 4.0), l1 = (-2.1 + d) / 2, l2 = (-2.1 - d) / 2;
  const Eigen::Vector3d e0 = r.samples.front().object_pose - scene.task.goal;
  double worst = 0.0;
  for (const TrajectorySample& s : r.samples) {
    const double shape = (l2 * std::exp(l1 * s.t) - l1 * std::exp(l2 * s.t)) / (l2 - l1);
    worst = std::max(worst, (s.object_pose - scene.task.goal - e0 * shape).norm());
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace tandem
