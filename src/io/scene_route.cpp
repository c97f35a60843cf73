// Scene loader, part 4: task.route (docs/scene-format.md, "task.route").

#include <string>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>

#include "io/scene_parts.hpp"

namespace tandem::io_detail {
namespace {

/// Waypoints of one route: each is checked along the whole route, so a bound keeps a scene from
/// asking for an unbounded amount of checking.
constexpr size_t kMaxWaypoints = 1000;
/// RRT-Connect samples: 10^7 are minutes of search and gigabytes of trees.
constexpr long long kMaxIterations = 10000000;
/// The distance fields hold 5 bytes a cell per layer; below 5 mm a building is gigabytes.
constexpr double kMinCell_m = 0.005;
/// Each further radius is up to two more routes for plan() to track.
constexpr size_t kMaxRetryRadii = 4;
/// A screen looser than this predicts nothing of the full plan.
constexpr double kMaxScreenRelTol = 0.01;

void read_planner(YamlReader& route, RouteSettings& s) {
  std::optional<YamlReader> planner = route.optional_map("planner");
  if (!planner) return;
  if (std::optional<YamlReader> seed = planner->optional("seed")) {
    const long long v = seed->as_integer();
    if (v < 0 || v > 4294967295LL) seed->fail("an integer from 0 to 4294967295");
    s.seed = static_cast<unsigned>(v);
  }
  if (std::optional<YamlReader> iterations = planner->optional("max_iterations")) {
    const long long v = iterations->as_integer();
    if (v < 1 || v > kMaxIterations) iterations->fail("an integer from 1 to " + std::to_string(kMaxIterations));
    s.max_iterations = static_cast<long>(v);
  }
  s.time_budget_s = planner->number_or("time_budget_s", s.time_budget_s, kPositive);
  if (std::optional<YamlReader> rs = planner->optional("reeds_shepp"))
    s.reeds_shepp = rs->as_choice<RouteSettings::ReedsShepp>({{"off", RouteSettings::ReedsShepp::kOff},
                                                              {"only", RouteSettings::ReedsShepp::kOnly},
                                                              {"retry", RouteSettings::ReedsShepp::kRetry}});
  s.turning_radius_m = planner->number_or("turning_radius_m", s.turning_radius_m, kPositive);
  if (std::optional<YamlReader> radii = planner->optional("retry_radii_m")) {
    for (const YamlReader& entry : radii->as_list(1, kMaxRetryRadii)) s.retry_radii_m.push_back(entry.as_number(kPositive));
  }
  if (std::optional<YamlReader> screen = planner->optional("screen_rel_tol")) {
    s.screen_rel_tol = screen->as_number(kNonNegative);
    if (s.screen_rel_tol > kMaxScreenRelTol) screen->fail("0 (no screens) or a tolerance of at most 0.01");
  }
  planner->finish();
}

void read_footprint(YamlReader& route, RouteSettings& s) {
  std::optional<YamlReader> footprint = route.optional_map("footprint");
  if (!footprint) return;
  s.platform_slack_m = footprint->number_or("platform_slack_m", s.platform_slack_m, kNonNegative);
  s.arm_slack_m = footprint->number_or("arm_slack_m", s.arm_slack_m, kNonNegative);
  s.min_clearance_m = footprint->number_or("min_clearance_m", s.min_clearance_m, kNonNegative);
  s.preferred_clearance_m = footprint->number_or("preferred_clearance_m", s.preferred_clearance_m, kNonNegative);
  if (std::optional<YamlReader> unknown = footprint->optional("unknown"))
    s.unknown_is_free = unknown->as_choice<bool>({{"occupied", false}, {"free", true}});
  if (std::optional<YamlReader> cell = footprint->optional("cell_m")) {
    s.cell_m = cell->as_number(kPositive);
    if (s.cell_m < kMinCell_m) cell->fail("a cell of at least 0.005 m");
  }
  footprint->finish();
}

void read_reference(YamlReader& route, RouteSettings& s) {
  std::optional<YamlReader> reference = route.optional_map("reference");
  if (!reference) return;
  s.max_speed_mps = reference->number_or("max_speed_mps", s.max_speed_mps, kPositive);
  s.max_acceleration_mps2 = reference->number_or("max_acceleration_mps2", s.max_acceleration_mps2, kPositive);
  s.max_jerk_mps3 = reference->number_or("max_jerk_mps3", s.max_jerk_mps3, kPositive);
  s.max_angular_speed_radps = reference->number_or("max_angular_speed_radps", s.max_angular_speed_radps, kPositive);
  s.max_angular_acceleration_radps2 =
      reference->number_or("max_angular_acceleration_radps2", s.max_angular_acceleration_radps2, kPositive);
  s.max_angular_jerk_radps3 = reference->number_or("max_angular_jerk_radps3", s.max_angular_jerk_radps3, kPositive);
  reference->finish();
}

void read_waypoints(YamlReader& route, RouteSettings& s) {
  std::optional<YamlReader> list = route.optional("waypoints");
  if (s.mode != RouteSettings::Mode::kWaypoints) {
    if (list) list->fail("no waypoints unless mode is waypoints");
    return;
  }
  if (!list) route.fail_at("waypoints", "a list of 1 to 1000 poses [x, y, phi] (mode waypoints)", "nothing");
  for (const YamlReader& entry : list->as_list(1, kMaxWaypoints)) {
    if (!entry.node().IsSequence() || entry.node().size() != 3) entry.fail("a pose [x, y, phi]", describe_with_size(entry.node()));
    const std::vector<double> p = entry.as_numbers(3);
    s.waypoints.emplace_back(p[0], p[1], p[2]);
  }
}

}  // namespace

RouteSettings read_route(YamlReader& task, const SceneModel& scene) {
  RouteSettings s;
  s.min_clearance_m = scene.collision.delta_m;  // the default: the plan's own margin
  std::optional<YamlReader> route = task.optional_map("route");
  if (!route) return s;
  if (std::optional<YamlReader> mode = route->optional("mode")) {
    s.mode = mode->as_choice<RouteSettings::Mode>({{"straight", RouteSettings::Mode::kStraight},
                                                   {"auto", RouteSettings::Mode::kAuto},
                                                   {"waypoints", RouteSettings::Mode::kWaypoints}});
  }
  read_waypoints(*route, s);
  read_planner(*route, s);
  read_footprint(*route, s);
  if (std::optional<YamlReader> bounds = route->optional("bounds_m")) {
    if (!bounds->node().IsSequence() || bounds->node().size() != 4)
      bounds->fail("a list [x0, x1, y0, y1]", describe_with_size(bounds->node()));
    const std::vector<double> b = bounds->as_numbers(4);
    if (!(b[0] < b[1] && b[2] < b[3])) bounds->fail("bounds [x0, x1, y0, y1] with x0 < x1 and y0 < y1");
    s.bounds_m = Eigen::Vector4d(b[0], b[1], b[2], b[3]);
  }
  s.corner_m = route->number_or("corner_m", s.corner_m, kPositive);
  read_reference(*route, s);
  route->finish();
  return s;
}

}  // namespace tandem::io_detail

namespace tandem {

void set_route_mode(SceneModel& scene, RouteSettings::Mode mode) {
  throw_unless(mode != RouteSettings::Mode::kWaypoints || !scene.task.route.waypoints.empty(),
               scene.source_file + ": route mode waypoints: task.route.waypoints is empty (give the object's waypoints "
                                   "in the scene, or use route auto)");
  scene.task.route.mode = mode;
}

}  // namespace tandem
