// plan_route: straight, auto and waypoint routes (route.hpp).

#include <tandem/route/route.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "kinematics/planar_kinematics.hpp"
#include "route/route_parts.hpp"
#include <tandem/core/error.hpp>

namespace tandem {
namespace {

using route_detail::StateChecker;

/// Extra clearance the searched polyline keeps beyond min_clearance_m, so that rounding its
/// corners has room to cut them (the curve itself keeps min_clearance_m).
constexpr double kSmoothingAllowance_m = 0.02;
/// Seed offset of each further search variant (plan_route's `variant`).
constexpr unsigned kVariantSeedStep = 1000;
/// Waypoint spacing of a direct Reeds-Shepp route (as the searched ones, search.cpp).
constexpr double kReedsSheppDirectSpacing_m = 0.05;
/// Control point spacing of a Reeds-Shepp route's curves (along the object's (x, y) path).
constexpr double kCuspPieceSpacing_m = 0.25;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string pose_text(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

/// "leader/platform clearance -0.031 m" at pose p.
std::string blocked_text(const FootprintField& field, const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(3);
  const int e = field.worst_element(p);
  s << (e >= 0 ? field.footprint().elements[e].body : std::string("footprint")) << " clearance " << field.clearance(p)
    << " m";
  return s.str();
}

Eigen::Vector4d state_bounds(const SceneModel& scene, const FootprintField& field, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b) {
  Eigen::Vector4d box(std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y()));
  for (const Eigen::Vector3d& w : scene.task.route.waypoints)
    box << std::min(box[0], w.x()), std::max(box[1], w.x()), std::min(box[2], w.y()), std::max(box[3], w.y());
  return route_detail::planner_bounds(scene, field, box);
}

bool inside(const Eigen::Vector4d& box, const Eigen::Vector3d& p) {
  return p.x() >= box[0] && p.x() <= box[1] && p.y() >= box[2] && p.y() <= box[3];
}

/// The polyline of an auto route: straight if clear (the shorter turn, then the other way round),
/// else searched. Empty when there is none (the reason in `message`).
std::vector<Eigen::Vector3d> auto_polyline(const SceneModel& scene, const StateChecker& checker,
                                           const StateChecker& tight_checker, const Eigen::Vector4d& bounds,
                                           int variant, RouteResult& r) {
  const RouteSettings& s = scene.task.route;
  const bool reeds_shepp = s.reeds_shepp == RouteSettings::ReedsShepp::kOnly;
  // Reeds-Shepp routes: variant 0 is the shortest Reeds-Shepp path when it is clear; every other
  // variant (and variant 0 when it is blocked) a search with its own seed.
  if (reeds_shepp && variant == 0) {
    std::vector<Eigen::Vector3d> direct =
        route_detail::reeds_shepp_poses(r.start, scene.task.goal, s.turning_radius_m, kReedsSheppDirectSpacing_m);
    if (route_detail::poses_clear(checker, direct)) {
      r.stats.direct = true;
      return direct;
    }
  }
  const Eigen::Vector3d shorter = route_detail::nearest_turn(r.start, scene.task.goal);
  Eigen::Vector3d longer = shorter;
  longer.z() += shorter.z() > r.start.z() ? -2.0 * M_PI : 2.0 * M_PI;
  // Variant 0: the first clear of the shorter and the longer turn; variant 1: the other one.
  int clear_seen = 0;
  if (!reeds_shepp) {
    for (const Eigen::Vector3d& goal : {shorter, longer})
      if (route_detail::motion_clear(checker, r.start, goal) && clear_seen++ == variant) {
        r.stats.direct = true;
        return {r.start, goal};
      }
  }
  if (clear_seen > 0) {
    r.message = "no further variant: the straight motion is clear " + std::to_string(clear_seen) + " way(s) round";
    return {};
  }
  route_detail::SearchRequest q;
  q.start = r.start;
  q.goal = scene.task.goal;
  q.bounds_m = bounds;
  q.preferred_clearance_m = s.preferred_clearance_m;
  q.seed = s.seed + static_cast<unsigned>(variant) * kVariantSeedStep;
  q.max_iterations = s.max_iterations;
  q.time_budget_s = s.time_budget_s;
  q.turning_radius_m = reeds_shepp ? s.turning_radius_m : 0.0;
  route_detail::SearchResult found = route_detail::search_route(checker, q);
  r.stats.search_time_s = found.search_time_s;
  r.stats.iterations = found.iterations;
  // A passage that only the bare min_clearance_m leaves open: search once more without the
  // smoothing allowance (the same budget again; the curve then rounds its corners tighter).
  if (!found.found && !found.time_budget_hit && checker.min_clearance_m > tight_checker.min_clearance_m) {
    q.seed += 7;
    q.time_budget_s = std::max(0.0, s.time_budget_s - found.search_time_s);
    found = route_detail::search_route(tight_checker, q);
    r.stats.search_time_s += found.search_time_s;
    r.stats.iterations += found.iterations;
  }
  r.stats.tree_states = found.tree_states;
  r.stats.simplify_time_s = found.simplify_time_s;
  r.stats.time_budget_hit = found.time_budget_hit;
  if (!found.found) {
    std::ostringstream m;
    m << "no route within the budget: " << r.stats.iterations << " RRT-Connect iterations in " << r.stats.search_time_s
      << " s (task.route.planner: max_iterations " << s.max_iterations << " per search, time_budget_s " << s.time_budget_s
      << ")" << (found.time_budget_hit ? "; the wall-clock safety net (time_budget_s) ended the search, so this outcome depends on the machine and its load" : "");
    r.message = m.str();
  }
  return found.path;
}

/// The waypoint polyline, every segment checked. Empty when a segment is blocked.
std::vector<Eigen::Vector3d> waypoint_polyline(const SceneModel& scene, const StateChecker& checker, RouteResult& r) {
  std::vector<Eigen::Vector3d> w = {r.start};
  for (const Eigen::Vector3d& p : scene.task.route.waypoints) w.push_back(p);
  w.push_back(scene.task.goal);
  for (size_t k = 0; k + 1 < w.size(); ++k) {
    double blocked = 0.0;
    if (route_detail::motion_clear(checker, w[k], w[k + 1], nullptr, &blocked)) continue;
    const Eigen::Vector3d at = w[k] + blocked * (w[k + 1] - w[k]);
    r.message = "waypoint segment " + std::to_string(k + 1) + " from " + pose_text(w[k]) + " to " + pose_text(w[k + 1]) +
                " is blocked at " + pose_text(at) + ": " + blocked_text(checker.field, at);
    return {};
  }
  return w;
}

void measure_curve(const RouteCurve& curve, const Eigen::Vector3d& a, const Eigen::Vector3d& b, RouteStatistics& st) {
  constexpr int kSamples = 4000;
  const Eigen::Vector2d line = (b - a).head<2>();
  Eigen::Vector3d previous = curve.point(0.0);
  for (int k = 0; k <= kSamples; ++k) {
    const Eigen::Vector3d p = curve.point(static_cast<double>(k) / kSamples);
    st.path_length_m += (p - previous).head<2>().norm();
    st.rotation_rad += std::fabs(p.z() - previous.z());
    const Eigen::Vector2d d = (p - a).head<2>();
    const double t = line.squaredNorm() > 0.0 ? std::clamp(d.dot(line) / line.squaredNorm(), 0.0, 1.0) : 0.0;
    st.max_deviation_m = std::max(st.max_deviation_m, (d - t * line).norm());
    previous = p;
  }
}

ReferenceLimits limits_of(const RouteSettings& s) {
  return {s.max_speed_mps, s.max_acceleration_mps2, s.max_jerk_mps3, s.max_angular_speed_radps,
          s.max_angular_acceleration_radps2, s.max_angular_jerk_radps3};
}

/// The start and goal footprints; false (and the reason) when either is blocked.
bool ends_clear(const SceneModel& scene, const StateChecker& checker, const Eigen::Vector4d& bounds, RouteResult& r) {
  for (const auto& [name, pose] : {std::pair{"start", r.start}, std::pair{"goal", Eigen::Vector3d(scene.task.goal)}}) {
    if (scene.task.route.mode == RouteSettings::Mode::kAuto && !inside(bounds, pose)) {
      r.message = std::string(name) + " " + pose_text(pose) + " outside the route bounds";
      return false;
    }
    if (!checker.valid(pose)) {
      std::ostringstream m;
      m.precision(3);
      m << name << " footprint in collision at " << pose_text(pose) << ": " << blocked_text(checker.field, pose)
        << " < min_clearance_m " << checker.min_clearance_m;
      r.message = m.str();
      return false;
    }
  }
  return true;
}

}  // namespace

const char* route_status_name(RouteStatus status) {
  switch (status) {
    case RouteStatus::kStraight: return "straight";
    case RouteStatus::kFound: return "found";
    case RouteStatus::kNoRoute: return "no_route";
  }
  return "unknown";
}

Eigen::Vector3d route_start_pose(const SceneModel& scene) {
  return kin::object_pose(scene.robots.front(), scene.robots.front().initial_q.data());
}

RouteResult plan_route(const SceneModel& scene, int variant) {
  const auto t0 = std::chrono::steady_clock::now();
  const FootprintField field(scene, formation_footprint(scene));
  RouteResult r = plan_route(scene, field, variant);
  r.stats.field_time_s = field.build_time_s();
  r.stats.planning_time_s = seconds_since(t0);
  return r;
}

RouteResult plan_route(const SceneModel& scene, const FootprintField& field, int variant) {
  const auto t0 = std::chrono::steady_clock::now();
  const RouteSettings& s = scene.task.route;
  RouteResult r;
  r.mode = s.mode;
  r.variant = variant;
  r.footprint = field.footprint();
  r.start = route_start_pose(scene);
  r.goal = scene.task.goal;
  const StateChecker curve_checker{field, s.min_clearance_m};
  // The search keeps the allowance where it can: not beyond what the start and the goal have.
  const double spare = std::min(field.clearance(r.start), field.clearance(scene.task.goal)) - s.min_clearance_m;
  // (1 nm less: (c - m) + m can round above c.)
  const StateChecker search_checker{field, s.min_clearance_m + std::clamp(spare - 1e-9, 0.0, kSmoothingAllowance_m)};
  const auto finish = [&](RouteStatus status) {
    r.status = status;
    r.stats.states_checked = search_checker.states_checked + curve_checker.states_checked;
    r.stats.planning_time_s = seconds_since(t0);
    return r;
  };
  if (s.mode == RouteSettings::Mode::kStraight) {
    // Report only: the footprint along the paper's straight line (phi as written).
    std::vector<Eigen::Vector3d> line;
    for (int k = 0; k <= RouteCurve::kDegree; ++k) line.push_back(r.start + (k / 5.0) * (r.goal - r.start));
    Eigen::Vector3d worst;
    double u = 0.0;
    r.stats.min_clearance_m = field.layer_count() > 0 ? route_detail::curve_clearance(curve_checker, RouteCurve(line), worst, u)
                                                       : std::numeric_limits<double>::infinity();
    r.waypoints = {r.start, r.goal};
    r.turn = r.goal.z() > r.start.z() ? 1 : (r.goal.z() < r.start.z() ? -1 : 0);
    r.message = "straight: no route planned; the straight line's footprint clearance is a lower bound of " +
                std::to_string(r.stats.min_clearance_m) + " m";
    return finish(RouteStatus::kStraight);
  }
  const Eigen::Vector4d bounds = state_bounds(scene, field, r.start, scene.task.goal);
  if (!ends_clear(scene, curve_checker, bounds, r)) return finish(RouteStatus::kNoRoute);
  if (s.mode == RouteSettings::Mode::kWaypoints && variant > 0) {
    r.message = "no further variant: a waypoint route is the scene's own";
    return finish(RouteStatus::kNoRoute);
  }
  r.waypoints = s.mode == RouteSettings::Mode::kAuto ? auto_polyline(scene, search_checker, curve_checker, bounds, variant, r)
                                                      : waypoint_polyline(scene, curve_checker, r);
  if (r.waypoints.empty()) return finish(RouteStatus::kNoRoute);

  const auto t1 = std::chrono::steady_clock::now();
  if (s.mode == RouteSettings::Mode::kAuto && s.reeds_shepp == RouteSettings::ReedsShepp::kOnly) {
    // A Reeds-Shepp route: its dense poses are the control points, one curve per stretch between
    // cusps, each timed from rest to rest.
    route_detail::PiecewiseResult pieces = route_detail::cusp_pieces(curve_checker, r.waypoints, kCuspPieceSpacing_m);
    r.stats.smoothing_rounds = 1;
    r.stats.min_clearance_m = field.layer_count() > 0 ? pieces.min_clearance_m : std::numeric_limits<double>::infinity();
    if (!pieces.ok) {
      r.message = "the Reeds-Shepp route could not be smoothed: the curve comes to " +
                  std::to_string(pieces.min_clearance_m) + " m near " + pose_text(pieces.worst_pose);
      return finish(RouteStatus::kNoRoute);
    }
    for (const RouteCurve& c : pieces.curves) measure_curve(c, r.start, scene.task.goal, r.stats);
    r.reference = RouteReference(std::move(pieces.curves), limits_of(s));
  } else {
    const route_detail::SmoothingResult smooth = route_detail::smooth_polyline(curve_checker, r.waypoints, s.corner_m);
    r.stats.smoothing_rounds = smooth.rounds;
    r.stats.min_clearance_m = field.layer_count() > 0 ? smooth.min_clearance_m : std::numeric_limits<double>::infinity();
    if (!smooth.ok) {
      r.message = "the route could not be smoothed: the curve comes to " + std::to_string(smooth.min_clearance_m) +
                  " m near " + pose_text(smooth.worst_pose);
      return finish(RouteStatus::kNoRoute);
    }
    r.reference = RouteReference(smooth.curve, limits_of(s));
    measure_curve(smooth.curve, r.start, r.goal, r.stats);
  }
  r.goal = r.waypoints.back();
  r.turn = r.goal.z() > r.start.z() + 1e-12 ? 1 : (r.goal.z() < r.start.z() - 1e-12 ? -1 : 0);
  r.stats.reference_duration_s = r.reference->duration_s();
  r.stats.smoothing_time_s = seconds_since(t1);
  std::ostringstream m;
  m.precision(4);
  m << "route found: " << r.waypoints.size() << " waypoints, " << r.stats.path_length_m << " m, "
    << r.reference->duration_s() << " s, ";
  if (std::isfinite(r.stats.min_clearance_m)) m << "footprint clearance >= " << r.stats.min_clearance_m << " m";
  else m << "no obstacles";
  r.message = m.str();
  return finish(RouteStatus::kFound);
}

namespace route_detail {

/// Without a map, the object's positions are drawn this far around `box` (beyond the footprint's reach).
constexpr double kOpenFieldMargin_m = 2.0;

Eigen::Vector4d planner_bounds(const SceneModel& scene, const FootprintField& field, const Eigen::Vector4d& box) {
  if (scene.task.route.bounds_m) return *scene.task.route.bounds_m;
  if (field.has_map()) return field.map_bounds_m();
  const double pad = field.footprint().reach_m + kOpenFieldMargin_m;
  return box + Eigen::Vector4d(-pad, pad, -pad, pad);
}

}  // namespace route_detail

}  // namespace tandem
