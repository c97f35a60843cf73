// Outcomes raised inside the right-hand side reach the result as statuses: a caller's
// cancellation is `cancelled` (not a time limit), with the motion time it stopped at.

#include <gtest/gtest.h>

#include "support/paper_system.hpp"
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

TEST(StopChannel, ACancelledPlanEndsCancelled) {
  const SceneModel scene = test::paper_scene();
  PlanOptions options;
  options.progress = [](double t, double) { return t < 1.0; };
  const PlanResult r = plan(scene, options);
  EXPECT_EQ(r.status, PlanStatus::kCancelled);
  EXPECT_STREQ(status_name(r.status), "cancelled");
  EXPECT_FALSE(r.converged);
  EXPECT_GE(r.final_time_s, 1.0);
  EXPECT_LT(r.final_time_s, 1.1);  // the first step past t = 1 s (steps are at most 0.05 s)
  EXPECT_NE(r.message.find("cancelled"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace tandem
