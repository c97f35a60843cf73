// Issue 10, item 1: exit 0 means collision-free. The exact clearance report is part of every
// verdict when the scene has collision geometry, penalties on or off: a converged plan with a
// pair below delta ends `clearance_violated`, naming the pair, its distance and its time.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/checked_plan.hpp>

#include "support/text_file.hpp"
#include "support/source_dir.hpp"

namespace tandem {
namespace {

using test::kSourceDir;

using test::read_text;

/// Paper case 1 (penalties off, as bundled) with a 0.2 m post where the beam passes at t ~ 2 s
/// (the object's straight path runs from (1.15, 0.50) to (4.00, 2.00); at t = 2 s it is at
/// (2.79, 1.36)).
SceneModel case1_with_post_on_the_path() {
  std::string text = read_text(kSourceDir + "/scenes/paper-case1.yaml");
  const std::string post =
      "obstacles:\n  - {name: post, cylinder: {radius_m: 0.1, length_m: 1.0}, origin: {xyz_m: [2.79, 1.36, 0.5]}}\n\ncollision:";
  const std::size_t at = text.find("\ncollision:");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, std::string("\ncollision:").size(), "\n" + post);
  return parse_scene(text, "case1-post.yaml", kSourceDir + "/scenes");
}

TEST(CheckedPlan, APlanThroughAnObstacleWithPenaltiesOffIsClearanceViolated) {
  const SceneModel scene = case1_with_post_on_the_path();
  ASSERT_FALSE(scene.collision.enabled);
  const CheckedPlan checked = plan_checked(scene);
  ASSERT_TRUE(checked.clearance.has_value());
  EXPECT_GT(checked.clearance->violations(), 0);
  EXPECT_EQ(checked.result.status, PlanStatus::kClearanceViolated);
  EXPECT_STREQ(status_name(checked.result.status), "clearance_violated");
  EXPECT_FALSE(checked.result.converged);
  ASSERT_TRUE(checked.result.clearance_ok.has_value());
  EXPECT_FALSE(*checked.result.clearance_ok);
  EXPECT_FALSE(plan_succeeded(checked.result));
  const std::string& m = checked.result.message;
  EXPECT_NE(m.find("obstacle:post"), std::string::npos) << m;  // the pair
  EXPECT_NE(m.find(" m (delta 0.05 m)"), std::string::npos) << m;  // its distance
  EXPECT_NE(m.find("at t = "), std::string::npos) << m;          // its time
  const std::string summary = summary_json(scene, checked.result);
  EXPECT_NE(summary.find("\"clearance_ok\": false"), std::string::npos);
  EXPECT_NE(summary.find("\"status\": \"clearance_violated\""), std::string::npos);
}

TEST(CheckedPlan, APaperPlanIsCheckedAndClear) {
  const SceneModel scene = load_scene(kSourceDir + "/scenes/paper-case1.yaml");
  const CheckedPlan checked = plan_checked(scene);
  ASSERT_TRUE(checked.clearance.has_value());  // platforms, links and beam have geometry
  EXPECT_EQ(checked.result.status, PlanStatus::kConverged);
  ASSERT_TRUE(checked.result.clearance_ok.has_value());
  EXPECT_TRUE(*checked.result.clearance_ok);
  EXPECT_TRUE(plan_succeeded(checked.result));
  EXPECT_NE(summary_json(scene, checked.result).find("\"clearance_ok\": true"), std::string::npos);
}

TEST(CheckedPlan, AViolationKeepsTheStatusOfAnEarlierCause) {
  // A plan that already failed keeps its cause; the report still sets clearance_ok.
  const SceneModel scene = case1_with_post_on_the_path();
  ClearanceReport report;
  report.status = ClearanceStatus::kComplete;
  report.delta_m = 0.05;
  PairClearance pair;
  pair.min_distance_m = 0.01;
  pair.violations = 3;
  report.pairs.push_back(pair);
  PlanResult singular;
  singular.status = PlanStatus::kSingular;
  singular.message = "EE singular";
  apply_clearance_verdict(scene, report, singular);
  EXPECT_EQ(singular.status, PlanStatus::kSingular);
  EXPECT_EQ(singular.message, "EE singular");
  ASSERT_TRUE(singular.clearance_ok.has_value());
  EXPECT_FALSE(*singular.clearance_ok);
}

TEST(CheckedPlan, AnIncompleteReportDecidesNothing) {
  const SceneModel scene = case1_with_post_on_the_path();
  ClearanceReport report;
  report.status = ClearanceStatus::kTimeLimit;
  PlanResult converged;
  converged.status = PlanStatus::kConverged;
  converged.converged = true;
  converged.limits_satisfied = true;
  apply_clearance_verdict(scene, report, converged);
  EXPECT_EQ(converged.status, PlanStatus::kConverged);
  EXPECT_FALSE(converged.clearance_ok.has_value());
}

}  // namespace
}  // namespace tandem
