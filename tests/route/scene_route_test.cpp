// task.route in scene files: defaults, every key, and errors that name the key path.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>

#include "io/scene_json.hpp"
#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

std::string paper_text() {
  std::ifstream in(test::kSourceDir + "/scenes/paper-case1.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// paper-case1.yaml with `route` (YAML lines, indented under task) added to its task.
SceneModel with_route(const std::string& route) {
  std::string text = paper_text();
  const std::string goal = "  goal: [4.0, 2.0, -pi/2]";
  const size_t at = text.find(goal);
  EXPECT_NE(at, std::string::npos);
  text.insert(text.find('\n', at) + 1, "  route:\n" + route);
  return parse_scene(text, "scene.yaml", test::kSourceDir + "/scenes");
}

std::string error_of(const std::string& route) {
  try {
    with_route(route);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneRoute, DefaultIsStraight) {
  const SceneModel scene = test::paper_scene_file();
  EXPECT_EQ(scene.task.route.mode, RouteSettings::Mode::kStraight);
  EXPECT_EQ(scene.task.route.min_clearance_m, scene.collision.delta_m);
}

TEST(SceneRoute, EveryKey) {
  const SceneModel s = with_route(
      "    mode: auto\n"
      "    planner: {seed: 42, max_iterations: 500, time_budget_s: 2.5}\n"
      "    footprint: {platform_slack_m: 0.2, arm_slack_m: 0.01, min_clearance_m: 0.07, preferred_clearance_m: 0.5,\n"
      "                unknown: free, cell_m: 0.02}\n"
      "    bounds_m: [-1, 9, -2, 6]\n"
      "    corner_m: 0.6\n"
      "    reference: {max_speed_mps: 0.5, max_acceleration_mps2: 0.6, max_jerk_mps3: 2, max_angular_speed_radps: 0.7,\n"
      "                max_angular_acceleration_radps2: 0.8, max_angular_jerk_radps3: 3}\n");
  const RouteSettings& r = s.task.route;
  EXPECT_EQ(r.mode, RouteSettings::Mode::kAuto);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.max_iterations, 500);
  EXPECT_EQ(r.time_budget_s, 2.5);
  EXPECT_EQ(r.platform_slack_m, 0.2);
  EXPECT_EQ(r.arm_slack_m, 0.01);
  EXPECT_EQ(r.min_clearance_m, 0.07);
  EXPECT_EQ(r.preferred_clearance_m, 0.5);
  EXPECT_TRUE(r.unknown_is_free);
  EXPECT_EQ(r.cell_m, 0.02);
  ASSERT_TRUE(r.bounds_m.has_value());
  EXPECT_EQ(*r.bounds_m, Eigen::Vector4d(-1, 9, -2, 6));
  EXPECT_EQ(r.corner_m, 0.6);
  EXPECT_EQ(r.max_speed_mps, 0.5);
  EXPECT_EQ(r.max_acceleration_mps2, 0.6);
  EXPECT_EQ(r.max_jerk_mps3, 2.0);
  EXPECT_EQ(r.max_angular_speed_radps, 0.7);
  EXPECT_EQ(r.max_angular_acceleration_radps2, 0.8);
  EXPECT_EQ(r.max_angular_jerk_radps3, 3.0);
}

// The Reeds-Shepp keys: off by default (radius 1 m), `only` and `retry` read, and echoed in the
// scene echo only when on (an echo without them reads back as off).
TEST(SceneRoute, ReedsSheppKeys) {
  EXPECT_EQ(with_route("    mode: auto\n").task.route.reeds_shepp, RouteSettings::ReedsShepp::kOff);
  EXPECT_EQ(with_route("    mode: auto\n").task.route.turning_radius_m, 1.0);
  const SceneModel only = with_route("    mode: auto\n    planner: {reeds_shepp: only, turning_radius_m: 2.5}\n");
  EXPECT_EQ(only.task.route.reeds_shepp, RouteSettings::ReedsShepp::kOnly);
  EXPECT_EQ(only.task.route.turning_radius_m, 2.5);
  EXPECT_EQ(with_route("    mode: auto\n    planner: {reeds_shepp: retry}\n").task.route.reeds_shepp,
            RouteSettings::ReedsShepp::kRetry);
  const SceneModel radii = with_route("    mode: auto\n    planner: {reeds_shepp: retry, retry_radii_m: [1, 0.5]}\n");
  EXPECT_EQ(radii.task.route.retry_radii_m, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(parse_scene(io::scene_to_json(radii).dump(2), "echo", "/").task.route.retry_radii_m, radii.task.route.retry_radii_m);
  EXPECT_NE(error_of("    planner: {retry_radii_m: [1, 0]}\n").find("task.route.planner.retry_radii_m[1]: expected a positive number"),
            std::string::npos)
      << error_of("    planner: {retry_radii_m: [1, 0]}\n");
  const SceneModel echoed = parse_scene(io::scene_to_json(only).dump(2), "echo", "/");
  EXPECT_EQ(echoed.task.route.reeds_shepp, RouteSettings::ReedsShepp::kOnly);
  EXPECT_EQ(echoed.task.route.turning_radius_m, 2.5);
  EXPECT_EQ(io::scene_to_json(with_route("    mode: auto\n")).dump().find("reeds_shepp"), std::string::npos);
  EXPECT_NE(error_of("    planner: {reeds_shepp: sometimes}\n")
                .find("task.route.planner.reeds_shepp: expected one of off, only, retry, got sometimes"),
            std::string::npos);
  EXPECT_NE(error_of("    planner: {turning_radius_m: 0}\n").find("task.route.planner.turning_radius_m: expected a positive number"),
            std::string::npos);
}

TEST(SceneRoute, ScreenTolerance) {
  EXPECT_EQ(with_route("    mode: auto\n").task.route.screen_rel_tol, 1e-6);
  const SceneModel off = with_route("    mode: auto\n    planner: {screen_rel_tol: 0}\n");
  EXPECT_EQ(off.task.route.screen_rel_tol, 0.0);
  EXPECT_EQ(parse_scene(io::scene_to_json(off).dump(2), "echo", "/").task.route.screen_rel_tol, 0.0);
  const SceneModel loose = with_route("    mode: auto\n    planner: {screen_rel_tol: 1e-5}\n");
  EXPECT_EQ(parse_scene(io::scene_to_json(loose).dump(2), "echo", "/").task.route.screen_rel_tol, 1e-5);
  // The default is not echoed (older echoes stay as they were).
  EXPECT_EQ(io::scene_to_json(with_route("    mode: auto\n")).dump().find("screen_rel_tol"), std::string::npos);
  EXPECT_NE(error_of("    planner: {screen_rel_tol: -1}\n").find("task.route.planner.screen_rel_tol: expected a non-negative number"),
            std::string::npos)
      << error_of("    planner: {screen_rel_tol: -1}\n");
  EXPECT_NE(error_of("    planner: {screen_rel_tol: 0.5}\n").find("task.route.planner.screen_rel_tol: expected 0 (no screens)"),
            std::string::npos)
      << error_of("    planner: {screen_rel_tol: 0.5}\n");
}

TEST(SceneRoute, Waypoints) {
  const SceneModel s = with_route("    mode: waypoints\n    waypoints: [[1, 2, pi/2], [3, 2, 0]]\n");
  ASSERT_EQ(s.task.route.waypoints.size(), 2u);
  EXPECT_EQ(s.task.route.waypoints[0], Eigen::Vector3d(1, 2, M_PI / 2));
}

TEST(SceneRoute, ErrorsNameTheKey) {
  const auto expect = [](const std::string& route, const std::string& part) {
    const std::string m = error_of(route);
    EXPECT_NE(m.find("scene.yaml: "), std::string::npos) << m;
    EXPECT_NE(m.find(part), std::string::npos) << m;
  };
  expect("    mode: sideways\n", "task.route.mode: expected one of straight, auto, waypoints, got sideways");
  expect("    mode: auto\n    waypoints: [[1, 2, 0]]\n", "task.route.waypoints: expected no waypoints unless mode is waypoints");
  expect("    mode: waypoints\n", "task.route.waypoints: expected a list of 1 to 1000 poses");
  expect("    mode: waypoints\n    waypoints: [[1, 2]]\n", "task.route.waypoints[0]: expected a pose [x, y, phi]");
  expect("    planner: {max_iterations: 0}\n", "task.route.planner.max_iterations: expected an integer from 1 to 10000000");
  expect("    planner: {seed: -1}\n", "task.route.planner.seed: expected an integer from 0 to 4294967295");
  expect("    planner: {time_budget_s: 0}\n", "task.route.planner.time_budget_s: expected a positive number, got 0");
  expect("    footprint: {unknown: maybe}\n", "task.route.footprint.unknown: expected one of occupied, free, got maybe");
  expect("    footprint: {cell_m: 0.001}\n", "task.route.footprint.cell_m: expected a cell of at least 0.005 m");
  expect("    footprint: {platform_slack_m: -0.1}\n", "task.route.footprint.platform_slack_m: expected a non-negative number");
  expect("    bounds_m: [0, 0, 1, 2]\n", "task.route.bounds_m: expected bounds [x0, x1, y0, y1] with x0 < x1 and y0 < y1");
  expect("    reference: {max_speed_mps: 0}\n", "task.route.reference.max_speed_mps: expected a positive number");
  expect("    corner: 0.5\n", "task.route");  // unknown key
}

}  // namespace
}  // namespace tandem
