#pragma once
/// @file
/// Routes for the object (issue 11, design.md "Routes"): the global layer that carries the object
/// between two poses a straight line cannot join. The route module knows nothing of the
/// generator: it plans in SE(2) against the formation's conservative footprint
/// (tandem/route/footprint.hpp, footprint_field.hpp) and hands back a smooth timed reference
/// p_d(t) of the object pose (tandem/route/reference.hpp) for the generator to track.
///
/// Modes (task.route.mode):
/// - straight: nothing is planned (the paper's task rows drive straight to the goal); plan_route
///   only reports the straight line's footprint clearance.
/// - auto: the straight motion if its footprint is clear (the shorter turn first, then the other
///   way round), else OMPL's RRT-Connect with an iteration budget, the path simplified with a
///   clearance term, smoothed and timed. The turning direction is the route's.
/// - waypoints: start, the scene's waypoints, goal, checked, smoothed and timed.
///
/// With task.route.planner.reeds_shepp `only`, an auto route is a Reeds-Shepp route instead: the
/// object moves along its own x axis (forward or backward) on arcs of at least turning_radius_m,
/// the shortest such path if clear, else RRT-Connect in OMPL's Reeds-Shepp space; the reference
/// is one curve per stretch between cusps, each timed from rest to rest. (`retry` leaves
/// plan_route's routes free: plan() then asks for Reeds-Shepp ones itself, with `only`.)

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/route/footprint_field.hpp>
#include <tandem/route/reference.hpp>

namespace tandem {

enum class RouteStatus {
  kStraight,  ///< mode straight: no route, no reference
  kFound,     ///< a route and its reference
  kNoRoute,   ///< no route: start or goal footprint in collision, none within the budget, ...
};

const char* route_status_name(RouteStatus status);  ///< "straight", "found", "no_route"

struct RouteStatistics {
  double planning_time_s = 0.0;    ///< the whole plan_route call, wall clock
  double field_time_s = 0.0;       ///< building the footprint field (0 when it came from the cache)
  double search_time_s = 0.0;      ///< RRT-Connect
  double simplify_time_s = 0.0;    ///< OMPL's path simplifier
  double smoothing_time_s = 0.0;   ///< curve and timing
  long states_checked = 0;         ///< footprint queries (validity, motion checks, clearance term, curve check)
  long iterations = 0;             ///< RRT-Connect samples
  long tree_states = 0;            ///< states in both RRT-Connect trees
  bool direct = false;             ///< the straight motion was clear: no search
  bool time_budget_hit = false;    ///< the search ended on the wall-clock budget
  int smoothing_rounds = 0;        ///< curves built until one kept the clearance
  double path_length_m = 0.0;      ///< (x, y) length of the curve
  double rotation_rad = 0.0;       ///< total |dphi| along the curve
  double min_clearance_m = 0.0;    ///< footprint clearance along the curve (a lower bound; +inf without obstacles)
  double max_deviation_m = 0.0;    ///< largest (x, y) distance of the curve from the start-goal line
  double reference_duration_s = 0.0;  ///< T of the timed reference (kFound)
};

struct RouteResult {
  RouteStatus status = RouteStatus::kStraight;
  std::string message;             ///< what happened; for kNoRoute the reason
  RouteSettings::Mode mode = RouteSettings::Mode::kStraight;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< the object's start pose
  /// The pose the route ends at: the goal, its phi unwrapped along the route (it may differ from
  /// task.goal's phi by a multiple of 2 pi; the generator's stop must use this one).
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  int turn = 0;                    ///< sign of the net rotation: +1 counter-clockwise, -1 clockwise, 0 none
  std::vector<Eigen::Vector3d> waypoints;  ///< the simplified polyline start .. goal, phi unwrapped
  std::optional<RouteReference> reference;  ///< kFound
  RouteStatistics stats;
  int variant = 0;                 ///< plan_route's `variant` that gave this route
  Footprint footprint;             ///< the formation's footprint the route was planned with
};

/// Plans the route of `scene.task.route` from the object's start pose (robot 0's start
/// configuration) to task.goal. Builds the footprint field (or takes its layers from the cache).
/// `variant` > 0 asks an auto route for an alternative (plan() tries them when the generator
/// cannot track the first): variant 1 of a clear straight motion turns the other way round
/// (kNoRoute when only one way is clear, or for variant 2 and on); variant k of a searched route
/// searches with the seed task.route.planner.seed + 1000 k. A waypoint route has no variants.
/// @throws Error for invalid input (unreadable maps or meshes, bad limits); expected outcomes
///         (no route) are a status.
RouteResult plan_route(const SceneModel& scene, int variant = 0);

/// The same with a field built by the caller for this scene (a sweep builds it once).
RouteResult plan_route(const SceneModel& scene, const FootprintField& field, int variant = 0);

/// The object's start pose (x, y, phi) of `scene`: f_1 of robot 0's start configuration.
Eigen::Vector3d route_start_pose(const SceneModel& scene);

}  // namespace tandem
