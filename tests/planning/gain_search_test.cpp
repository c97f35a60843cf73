// Automatic gain selection (Sec. 4.4, 5.3): the chosen constant lambda_L keeps every torque
// within its limit over the whole run, and a gain 1% larger would not (the search's relative
// tolerance is 0.5%, so the chosen gain sits within 0.5% of the boundary).

#include <gtest/gtest.h>

#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

TEST(GainSearch, LargestConstantGainWithinTheTorqueLimits) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case2.yaml");
  scene.generator.gain_mode = GainMode::kAutoScale;
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.limits_satisfied);
  EXPECT_LE(r.metrics.max_torque_ratio, 1.0);
  EXPECT_GT(r.lambda_L, scene.generator.lambda_L);  // the paper's 0.18 leaves 9% of torque unused here
  EXPECT_GE(r.gain_search.size(), 3u);
  SceneModel larger = scene;
  larger.generator.gain_mode = GainMode::kConstant;
  larger.generator.lambda_L = 1.01 * r.lambda_L;
  const PlanResult over = plan(larger);
  EXPECT_GT(over.metrics.max_torque_ratio, 1.0) << "lambda_L " << larger.generator.lambda_L;
  std::printf("auto gain: lambda_L = %.5f, peak ratio %.4f, T = %.2f s, %zu trial runs\n", r.lambda_L,
              r.metrics.max_torque_ratio, r.final_time_s, r.gain_search.size());
}

}  // namespace
}  // namespace tandem
