#include <gtest/gtest.h>

#include "support/paper_system.hpp"
#include <tandem/planning/plan.hpp>

namespace tandem {

TEST(PaperRun, LeaderFollowerCase1Smoke) {
  const SceneModel scene = test::paper_scene(Method::kLeaderFollower);
  PlanOptions o;
  const PlanResult r = plan_once(scene, o);
  std::printf("status %s (%s) T = %.3f steps %ld rhs %ld time %.3f cond %.3g\n", status_name(r.status), r.message.c_str(),
              r.final_time_s, r.steps, r.rhs_evaluations, r.compute_time_s, r.metrics.cond_E_max);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.metrics.hessian_floor_lift_max, 0.0);  // the floor never acts in the paper's runs
}

TEST(PaperRun, CentralizedCase1Smoke) {
  const SceneModel scene = test::paper_scene(Method::kCentralized);
  const PlanResult r = plan_once(scene, {});
  std::printf("status %s (%s) T = %.3f steps %ld rhs %ld time %.3f cond %.3g\n", status_name(r.status), r.message.c_str(),
              r.final_time_s, r.steps, r.rhs_evaluations, r.compute_time_s, r.metrics.cond_E_max);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.metrics.hessian_floor_lift_max, 0.0);  // the floor never acts in the paper's runs
}

}  // namespace tandem
