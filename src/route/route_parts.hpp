#pragma once
// The steps of plan_route (route.cpp): the motion check, the OMPL search (search.cpp) and the
// smoothing of the polyline into a curve (smoothing.cpp).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include <tandem/route/footprint_field.hpp>
#include <tandem/route/reference.hpp>

namespace tandem::route_detail {

/// A route curve as its quintic polynomial on each knot span (Taylor coefficients at the span's
/// start, from Eigen's derivatives there): c(u) and its first three derivatives by Horner's rule,
/// equal to RouteCurve::derivatives to rounding (tests/route/reference_test.cpp), for the many
/// evaluations of the reference's timing.
class SpanPolynomials {
 public:
  explicit SpanPolynomials(const RouteCurve& curve);
  /// As RouteCurve::derivatives(u).
  std::array<Eigen::Vector3d, 4> derivatives(double u) const;

 private:
  std::vector<double> knots_;
  std::vector<std::array<Eigen::Vector3d, 6>> coefficients_;  // per span: a_k = c^(k)(u_i) / k!
  int spans_ = 0;
  bool uniform_ = false;  // knots i / spans_: the span found without a search
};

/// The footprint field with the clearance a state must keep, counting the states it checks.
struct StateChecker {
  const FootprintField& field;
  double min_clearance_m = 0.0;
  mutable long states_checked = 0;

  bool valid(const Eigen::Vector3d& pose) const {
    ++states_checked;
    return field.clear(pose, min_clearance_m);
  }
  /// clearance(pose), exact below cap_m.
  double clearance(const Eigen::Vector3d& pose, double cap_m) const {
    ++states_checked;
    return field.clearance(pose, cap_m);
  }
};

/// Whether every pose on the straight segment a -> b (x, y, phi as given: phi not wrapped) keeps
/// the checker's clearance. Steps by the clearance the last pose has to spare (no footprint point
/// moves farther than footprint_displacement), and by at least the footprint's smallest feature
/// where none is to spare: no obstacle thicker than zero fits between two checked poses.
/// `last_valid` (optional) gets the fraction of the segment known clear before the first failure,
/// `blocked_at` the fraction of the first pose found below the clearance.
bool motion_clear(const StateChecker& checker, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  double* last_valid = nullptr, double* blocked_at = nullptr);

/// b with its phi moved by a multiple of 2 pi to within pi of a.z() (the shorter turn).
Eigen::Vector3d nearest_turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

struct SearchRequest {
  Eigen::Vector3d start, goal;          ///< phi of the goal in any turn: the search wraps it
  Eigen::Vector4d bounds_m;             ///< (x0, x1, y0, y1) of the object's position
  double preferred_clearance_m = 0.3;
  unsigned seed = 1;
  long max_iterations = 20000;
  double time_budget_s = 60.0;  ///< wall-clock safety net (RouteSettings::time_budget_s)
  /// > 0: the object moves along its own x axis only (forward or backward), on Reeds-Shepp curves
  /// of this turning radius (OMPL's ReedsSheppStateSpace); 0: free motion in SE(2).
  double turning_radius_m = 0.0;
};

struct SearchResult {
  bool found = false;
  bool time_budget_hit = false;
  std::vector<Eigen::Vector3d> path;    ///< start .. goal, phi unwrapped along it
  long iterations = 0;
  long tree_states = 0;
  double search_time_s = 0.0;
  double simplify_time_s = 0.0;
};

/// The Reeds-Shepp shortest path from a to b (turning radius rho_m > 0) as poses at most
/// spacing_m of (x, y) travel apart, its cusps among them, from a (as given) to b (phi unwrapped
/// along the path).
std::vector<Eigen::Vector3d> reeds_shepp_poses(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m,
                                               double spacing_m);

/// OMPL's Reeds-Shepp distance from a to b (the shortest path's length, m; turning radius rho_m).
double reeds_shepp_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m);

/// OMPL's Reeds-Shepp interpolation from a to b at fraction t of the path (phi wrapped).
Eigen::Vector3d reeds_shepp_interpolate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t, double rho_m);

struct ReedsSheppStep {
  double distance_m = 0.0;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
};

/// The distance from a to b and the pose at fraction t as the Reeds-Shepp searches' state space
/// computes them (the paths from the thread's memo of recent ones, search.cpp): equal to
/// reeds_shepp_distance and reeds_shepp_interpolate bit for bit.
ReedsSheppStep search_space_step(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t, double rho_m);

/// A lower bound of reeds_shepp_distance: max(|d(x, y)|, rho_m |dphi|), dphi wrapped to
/// [-pi, pi] (the path moves the origin by at most its length, turns by at most length / rho),
/// and the length the path needs to turn onto the line from a to b and off it (search.cpp,
/// turning_bound; d + rho (da - sin da) + rho (db - sin db) far from a, da and db the headings'
/// angles off the line's axis).
double reeds_shepp_lower_bound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m);

/// The index of the pose nearest to `query` under reeds_shepp_distance (poses not empty), found
/// as the Reeds-Shepp searches find a tree's nearest state (search.cpp, BoundedNearest): the
/// lower bound first, the exact distance only where the bound does not rule a pose out.
size_t reeds_shepp_nearest(const std::vector<Eigen::Vector3d>& poses, const Eigen::Vector3d& query, double rho_m);

/// As reeds_shepp_nearest for the trees poses[0..n) (n = 1 .. poses.size()), asked in turn of one
/// tree growing by a pose at a time (the repeated query of RRT-Connect's extensions).
std::vector<size_t> reeds_shepp_nearest_growing(const std::vector<Eigen::Vector3d>& poses, const Eigen::Vector3d& query,
                                                double rho_m);

/// Whether every straight piece between consecutive poses is clear (motion_clear); `clear_until`
/// (optional) gets the index of the last pose known clear.
bool poses_clear(const StateChecker& checker, const std::vector<Eigen::Vector3d>& poses, size_t* clear_until = nullptr);

/// RRT-Connect (OMPL) in SE(2) from start to goal, then OMPL's path simplifier with a clearance
/// term; seeded, with an iteration budget (search.cpp).
SearchResult search_route(const StateChecker& checker, const SearchRequest& request);

struct SmoothingResult {
  bool ok = false;
  RouteCurve curve;
  double min_clearance_m = 0.0;         ///< lower bound along the curve
  Eigen::Vector3d worst_pose = Eigen::Vector3d::Zero();
  int rounds = 0;
};

/// The quintic B-spline through the polyline's corners, rounded over corner_m along each edge and
/// less where the curve would come closer than the checker's clearance (smoothing.cpp).
SmoothingResult smooth_polyline(const StateChecker& checker, const std::vector<Eigen::Vector3d>& polyline,
                                double corner_m);

struct PiecewiseResult {
  bool ok = false;
  std::vector<RouteCurve> curves;       ///< the stretches between the cusps, in order
  double min_clearance_m = 0.0;         ///< lower bound along every curve
  Eigen::Vector3d worst_pose = Eigen::Vector3d::Zero();
  int cusps = 0;
};

/// A Reeds-Shepp route's dense poses cut at its cusps (where the object's motion along its x
/// axis changes sign), each stretch resampled evenly along its (x, y) length at most spacing_m
/// apart and those samples taken as the control points of a curve (smoothing.cpp).
PiecewiseResult cusp_pieces(const StateChecker& checker, const std::vector<Eigen::Vector3d>& poses, double spacing_m);

/// How far below the checker's clearance a curve's bound may come and still pass: the curve is
/// checked down to pieces of 1 mm, whose bound loses half their length against the poses at
/// their ends; without it a start or goal whose own clearance is within 0.5 mm of
/// min_clearance_m (which ends_clear and the sweep's draws accept) could never be left.
constexpr double kCurveTolerance_m = 0.505e-3;

/// The route planner's (x, y) state space for a task whose start, goal and waypoints span `box`:
/// task.route.bounds_m if given, else the map's bounds, else `box` padded by the footprint's reach
/// and an open-field margin (route.cpp).
Eigen::Vector4d planner_bounds(const SceneModel& scene, const FootprintField& field, const Eigen::Vector4d& box);

/// Lower bound of the clearance along `curve`, and the pose where it is least.
double curve_clearance(const StateChecker& checker, const RouteCurve& curve, Eigen::Vector3d& worst_pose,
                       double& worst_u);

/// The normalised time law u(tau), tau = t / T in [0, 1], with the ramp share rho: u and its
/// first three derivatives in tau.
struct TimeLaw {
  double rho = 0.25;

  std::array<double, 4> ramp(double x) const {  // speeding up, x = tau / rho in [0, 1]
    const double U = 1.0 / (1.0 - rho);
    const double x2 = x * x, x3 = x2 * x;
    const double H = x3 * x * (2.5 - 3.0 * x + x2);          // integral of h, H(1) = 1/2
    const double h = x3 * (10.0 - 15.0 * x + 6.0 * x2);      // quintic smoothstep
    const double dh = 30.0 * x2 * (1.0 - x) * (1.0 - x);
    const double ddh = 60.0 * x * (1.0 - 3.0 * x + 2.0 * x2);
    return {U * rho * H, U * h, U / rho * dh, U / (rho * rho) * ddh};
  }
  std::array<double, 4> at(double tau) const {
    if (tau <= 0.0) return {0.0, 0.0, 0.0, 0.0};
    if (tau >= 1.0) return {1.0, 0.0, 0.0, 0.0};
    const double U = 1.0 / (1.0 - rho);
    if (tau < rho) return ramp(tau / rho);
    if (tau <= 1.0 - rho) return {U * (tau - 0.5 * rho), U, 0.0, 0.0};
    const std::array<double, 4> r = ramp((1.0 - tau) / rho);  // the mirror image
    return {1.0 - r[0], r[1], -r[2], r[3]};
  }
};

}  // namespace tandem::route_detail
