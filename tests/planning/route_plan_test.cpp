// plan() with task.route (issue 11, phase 2): the route's timed reference tracked by the
// generator, the ref.* columns only with a route, and an unreachable goal ending no_route before
// any integration.

#include <gtest/gtest.h>

#include <cmath>

#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/checked_plan.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/route/route.hpp>

#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

/// The paper formation (object along y, both platforms 1.15 m behind it at y = -+1.5 m facing +x:
/// a motion in x drives them forward) carried 6 m east past a 0.5 m crate on the leader
/// platform's straight line: the route must bend.
SceneModel crate_scene(Method method) {
  SceneModel s = test::paper_scene_at({0.0, 0.0, M_PI / 2}, {6.0, 0.0, M_PI / 2});
  s.obstacles.push_back(test::box_obstacle("crate", 3.0, -1.5, 0.5, 0.5, 0.3));
  s.task.route.mode = RouteSettings::Mode::kAuto;
  s.generator.method = method;
  return s;
}

double distance_from_line(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d d = (b - a).head<2>(), v = (p - a).head<2>();
  return std::fabs(d.x() * v.y() - d.y() * v.x()) / d.norm();
}

class RoutePlan : public ::testing::TestWithParam<Method> {};

TEST_P(RoutePlan, TracksTheReferenceAroundACrate) {
  const SceneModel scene = crate_scene(GetParam());
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.route);
  ASSERT_EQ(r.route->status, RouteStatus::kFound) << r.route->message;
  // (Route variant 0 of this seed turns the formation by 1.8 rad and backs it up past the goal,
  // where the follower's arm ends pinned at its limits; plan() then tracks another route.)
  ASSERT_EQ(r.status, PlanStatus::kConverged) << r.message;
  EXPECT_LT(r.route->variant, 3);
  ASSERT_FALSE(r.samples.empty());
  // The reference starts at rest where the object is: e(0) = e'(0) = 0, so e'' + Lambda_V e' +
  // Lambda_L e = 0 keeps e = 0 but for the integrator's error (rel_tol 1e-8 on states of a few
  // metres over ~30 s: below 1e-6); 1e-5 m / rad leaves room for that and nothing else.
  double off_line = 0.0;
  for (const TrajectorySample& s : r.samples) {
    EXPECT_LT((s.object_pose - s.reference_pose).norm(), 1e-5) << "t = " << s.t;
    off_line = std::max(off_line, distance_from_line(s.object_pose, route_start_pose(scene), scene.task.goal));
  }
  EXPECT_GE(off_line, 0.5);  // visibly bent: the crate is on the line
  // It ends at the goal (eq. 78's e_p), after the reference arrived.
  EXPECT_GE(r.final_time_s, r.route->reference->duration_s());
  EXPECT_LT((r.samples.back().object_pose - r.route->goal).norm(), scene.generator.e_p);
  EXPECT_NEAR(std::remainder(r.route->goal.z() - scene.task.goal.z(), 2 * M_PI), 0.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, RoutePlan, ::testing::Values(Method::kLeaderFollower, Method::kCentralized),
                         [](const auto& info) { return info.param == Method::kLeaderFollower ? "LeaderFollower" : "Centralized"; });

// plan()'s attempts after the first are screened (no samples, task.route.planner.screen_rel_tol)
// and only a converging screen is planned again at full accuracy: the plan returned is the one
// the attempts give without screens. (Variant 0 of the crate ends with an arm pinned: the plan
// that converges is a later attempt's, found through its screen.)
TEST(RoutePlan, ScreenedAttemptsReturnTheFullPlan) {
  const SceneModel scene = crate_scene(Method::kLeaderFollower);
  ASSERT_GT(scene.task.route.screen_rel_tol, 0.0);
  SceneModel unscreened = scene;
  unscreened.task.route.screen_rel_tol = 0.0;
  const PlanResult a = plan(scene), b = plan(unscreened);
  ASSERT_EQ(a.status, PlanStatus::kConverged) << a.message;
  ASSERT_EQ(b.status, PlanStatus::kConverged) << b.message;
  ASSERT_NE(a.message.find("; route variant"), std::string::npos) << a.message;  // not the first attempt
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.route->variant, b.route->variant);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.final_time_s, b.final_time_s);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) ASSERT_EQ(a.samples[i].q, b.samples[i].q) << "sample " << i;
}

// A screen that fails ends its attempt and is named in the message; the first attempt is never
// screened (a task that no attempt converges reports the first attempt's full failure). Every
// attempt that reaches the reference's arrival ends there unconverged (no motion time beyond it,
// and a stop tolerance of 1 nm that the object does not meet on arrival).
TEST(RoutePlan, FailedScreensAreNamed) {
  SceneModel scene = crate_scene(Method::kLeaderFollower);
  scene.generator.time_limit_s = 0.0;
  scene.generator.e_p = 1e-9;
  const PlanResult r = plan(scene);
  EXPECT_NE(r.status, PlanStatus::kConverged) << r.message;
  EXPECT_NE(r.message.find("variant 1: not_converged (screen)"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("variant 0: not_converged (screen)"), std::string::npos) << r.message;
  EXPECT_FALSE(r.samples.empty());  // the first attempt's full plan
}

TEST(RoutePlan, StraightModeHasNoReferenceColumns) {
  SceneModel scene = test::paper_scene_file();
  const auto has_ref = [](const std::vector<std::string>& columns) {
    return std::find(columns.begin(), columns.end(), "ref.x") != columns.end();
  };
  EXPECT_FALSE(has_reference_columns(scene));
  EXPECT_FALSE(has_ref(trajectory_columns(scene)));
  const PlanResult straight = plan(scene);
  EXPECT_FALSE(straight.route);
  ASSERT_FALSE(straight.samples.empty());
  EXPECT_EQ(trajectory_row(scene, straight.samples[0]).size(), trajectory_columns(scene).size());
  scene.task.route.mode = RouteSettings::Mode::kAuto;
  const std::vector<std::string> columns = trajectory_columns(scene);
  ASSERT_TRUE(has_ref(columns));
  EXPECT_EQ(columns.back(), "ref.phi");
  EXPECT_EQ(trajectory_row(scene, straight.samples[0]).size(), columns.size());
}

TEST(RoutePlan, UnreachableGoalIsNoRoute) {
  SceneModel scene = crate_scene(Method::kLeaderFollower);
  scene.obstacles.push_back(test::box_obstacle("pillar", 6.0, 0.0, 0.3, 0.3, 2.0));  // through the beam at the goal
  const CheckedPlan checked = plan_checked(scene);
  const PlanResult& r = checked.result;
  EXPECT_EQ(r.status, PlanStatus::kNoRoute);
  EXPECT_STREQ(status_name(r.status), "no_route");
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(plan_succeeded(r));
  EXPECT_TRUE(r.samples.empty());  // nothing integrated: no divergence from a goal it cannot reach
  EXPECT_EQ(r.steps, 0);
  EXPECT_NE(r.message.find("goal footprint in collision"), std::string::npos) << r.message;
  ASSERT_TRUE(r.route);
  EXPECT_EQ(r.route->status, RouteStatus::kNoRoute);
}

TEST(RoutePlan, WaypointsWithoutAnyAreAnError) {
  SceneModel scene = test::paper_scene_file();
  EXPECT_THROW(set_route_mode(scene, RouteSettings::Mode::kWaypoints), Error);
  EXPECT_EQ(scene.task.route.mode, RouteSettings::Mode::kStraight);
}

}  // namespace
}  // namespace tandem
