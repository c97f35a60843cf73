// plan_route: auto routes around obstacles, determinism, the named no_route failures, waypoints
// and the straight mode.

#include <gtest/gtest.h>

#include <tandem/route/route.hpp>

#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

/// The paper formation (its object standing along y, 3.9 m of robots from end to end) in front of
/// a wall across the field at x = 5 with a 2.6 m gap at y in [2, 4.6]: the straight line is blocked.
SceneModel wall_scene() {
  SceneModel s = test::paper_scene_at({0.0, 0.0, M_PI / 2}, {10.0, 0.0, M_PI / 2});
  s.obstacles.push_back(test::box_obstacle("south", 5.0, -4.0, 0.3, 12.0));
  s.obstacles.push_back(test::box_obstacle("north", 5.0, 10.6, 0.3, 12.0));
  s.task.route.mode = RouteSettings::Mode::kAuto;
  return s;
}

/// Exact 2D clearance of the footprint at `pose` from the scene's box obstacles (dense samples).
double exact_clearance(const SceneModel& scene, const Footprint& fp, const Eigen::Vector3d& pose) {
  double least = 1e9;
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  for (const FootprintElement& e : fp.elements) {
    const Eigen::Vector2d a = pose.head<2>() + Eigen::Vector2d(c * e.p0_O.x() - s * e.p0_O.y(), s * e.p0_O.x() + c * e.p0_O.y());
    const Eigen::Vector2d b = pose.head<2>() + Eigen::Vector2d(c * e.p1_O.x() - s * e.p1_O.y(), s * e.p1_O.x() + c * e.p1_O.y());
    const int n = 1 + static_cast<int>((b - a).norm() / 0.005);
    for (const ObstacleSpec& o : scene.obstacles)
      for (int i = 0; i <= n; ++i) least = std::min(least, test::rectangle_distance(o, a + (double(i) / n) * (b - a)) - e.radius_m);
  }
  return least;
}

TEST(PlanRoute, AroundAWallThroughItsGap) {
  const SceneModel scene = wall_scene();
  const RouteResult r = plan_route(scene);
  ASSERT_EQ(r.status, RouteStatus::kFound) << r.message;
  ASSERT_TRUE(r.reference.has_value());
  EXPECT_FALSE(r.stats.direct);
  EXPECT_GT(r.stats.iterations, 0);
  EXPECT_GE(r.stats.max_deviation_m, 0.5);  // visibly bent
  EXPECT_GE(r.stats.min_clearance_m, scene.task.route.min_clearance_m);
  EXPECT_GT(r.stats.states_checked, 0);
  // The reference starts at the object's start, ends at the goal (phi up to 2 pi k), at rest.
  EXPECT_LT((r.reference->at(0.0).p - route_start_pose(scene)).norm(), 1e-9);
  const Eigen::Vector3d end = r.reference->at(r.reference->duration_s()).p;
  EXPECT_LT((end.head<2>() - scene.task.goal.head<2>()).norm(), 1e-9);
  EXPECT_NEAR(std::remainder(end.z() - scene.task.goal.z(), 2 * M_PI), 0.0, 1e-9);
  EXPECT_EQ(end, r.goal);
  // Independent check along the timed reference: the exact distance from the footprint's
  // capsules to the walls (5 mm samples) keeps the margin at 2000 instants.
  const Footprint fp = formation_footprint(scene);
  for (int k = 0; k <= 2000; ++k) {
    const Eigen::Vector3d p = r.reference->at(r.reference->duration_s() * k / 2000.0).p;
    ASSERT_GE(exact_clearance(scene, fp, p), scene.task.route.min_clearance_m) << "t = " << k << "/2000";
  }
}

// Same scene, same seed: the same route, bit for bit, whatever OMPL's global random state (another
// route with another seed planned in between). Another seed: still a route.
TEST(PlanRoute, SeededAndDeterministic) {
  SceneModel scene = wall_scene();
  const RouteResult first = plan_route(scene);
  scene.task.route.seed = 77;
  const RouteResult other = plan_route(scene);
  EXPECT_EQ(other.status, RouteStatus::kFound) << other.message;
  scene.task.route.seed = 1;
  const RouteResult again = plan_route(scene);
  ASSERT_EQ(first.status, RouteStatus::kFound);
  ASSERT_EQ(first.waypoints.size(), again.waypoints.size());
  for (size_t i = 0; i < first.waypoints.size(); ++i) EXPECT_EQ(first.waypoints[i], again.waypoints[i]);
  EXPECT_EQ(first.stats.iterations, again.stats.iterations);
  EXPECT_EQ(first.reference->duration_s(), again.reference->duration_s());
}

TEST(PlanRoute, StraightWhenClear) {
  SceneModel scene = test::paper_scene_at({0.0, 0.0, 3.0}, {4.0, 1.0, -3.0});
  scene.task.route.mode = RouteSettings::Mode::kAuto;
  const RouteResult r = plan_route(scene);
  ASSERT_EQ(r.status, RouteStatus::kFound) << r.message;
  EXPECT_TRUE(r.stats.direct);
  EXPECT_EQ(r.stats.iterations, 0);
  EXPECT_EQ(r.waypoints.size(), 2u);
  EXPECT_NEAR(r.goal.z(), 2 * M_PI - 3.0, 1e-12);  // the shorter turn: counter-clockwise through pi
  EXPECT_EQ(r.turn, 1);
  EXPECT_LT(r.stats.max_deviation_m, 1e-9);
}

TEST(PlanRoute, GoalFootprintInCollision) {
  SceneModel scene = wall_scene();
  scene.task.goal << 5.0, 0.0, M_PI / 2;  // inside the south wall
  const RouteResult r = plan_route(scene);
  EXPECT_EQ(r.status, RouteStatus::kNoRoute);
  EXPECT_NE(r.message.find("goal footprint in collision"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("clearance"), std::string::npos) << r.message;
}

TEST(PlanRoute, StartFootprintInCollision) {
  SceneModel scene = wall_scene();
  scene.obstacles.push_back(test::box_obstacle("crate", 0.0, 0.0, 0.5, 0.5));  // under the beam's middle
  const RouteResult r = plan_route(scene);
  EXPECT_EQ(r.status, RouteStatus::kNoRoute);
  EXPECT_NE(r.message.find("start footprint in collision"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("object"), std::string::npos) << r.message;  // the beam is what touches
}

// The goal in a closed pen: no route within a budget of 3000 iterations, said so (two searches:
// with the smoothing allowance, then at the bare min_clearance_m).
TEST(PlanRoute, NoRouteWithinTheBudget) {
  SceneModel scene = test::paper_scene_at({0.0, 0.0, M_PI / 2}, {12.0, 0.0, M_PI / 2});
  for (const auto& [name, x, y, sx, sy] : {std::tuple{"w", 8.0, 0.0, 0.3, 8.0}, std::tuple{"e", 16.0, 0.0, 0.3, 8.0},
                                           std::tuple{"s", 12.0, -4.0, 8.0, 0.3}, std::tuple{"n", 12.0, 4.0, 8.0, 0.3}})
    scene.obstacles.push_back(test::box_obstacle(name, x, y, sx, sy));
  scene.task.route.mode = RouteSettings::Mode::kAuto;
  scene.task.route.max_iterations = 3000;
  const RouteResult r = plan_route(scene);
  EXPECT_EQ(r.status, RouteStatus::kNoRoute);
  EXPECT_NE(r.message.find("no route within the budget"), std::string::npos) << r.message;
  EXPECT_EQ(r.stats.iterations, 2 * 3000);
  EXPECT_FALSE(r.stats.time_budget_hit);
}

TEST(PlanRoute, WaypointsChecked) {
  SceneModel scene = wall_scene();
  scene.task.route.mode = RouteSettings::Mode::kWaypoints;
  scene.task.route.waypoints = {{2.5, 2.5, 0.0}, {7.5, 2.5, 0.0}};  // turned, the robots north of the beam, through the gap
  const RouteResult through = plan_route(scene);
  ASSERT_EQ(through.status, RouteStatus::kFound) << through.message;
  EXPECT_EQ(through.waypoints.size(), 4u);
  EXPECT_EQ(through.stats.iterations, 0);
  scene.task.route.waypoints = {{2.5, 0.0, M_PI / 2}, {7.5, 0.0, M_PI / 2}};  // into the wall
  const RouteResult blocked = plan_route(scene);
  EXPECT_EQ(blocked.status, RouteStatus::kNoRoute);
  EXPECT_NE(blocked.message.find("waypoint segment 2"), std::string::npos) << blocked.message;
}

TEST(PlanRoute, StraightModePlansNothing) {
  SceneModel scene = wall_scene();
  scene.task.route.mode = RouteSettings::Mode::kStraight;
  const RouteResult r = plan_route(scene);
  EXPECT_EQ(r.status, RouteStatus::kStraight);
  EXPECT_FALSE(r.reference.has_value());
  EXPECT_LT(r.stats.min_clearance_m, 0.0);  // the straight line runs into the wall
}

}  // namespace
}  // namespace tandem
