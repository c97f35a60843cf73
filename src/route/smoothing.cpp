// From the route's polyline to a quintic B-spline that keeps the footprint clear (route_parts.hpp).
//
// Control polygon: the polyline's vertices, and around each interior vertex W_k three points on
// each of its edges at (1/3, 2/3, 1) z_k from it (z_k: the corner length). On straight stretches
// the control points are collinear, so the curve is the polyline itself; it leaves it only near a
// corner, within the triangle of the corner's outer points. Where the curve comes too close to an
// obstacle, the corner nearest to that place is halved and the curve built again: as z_k -> 0
// the curve converges to the polyline, whose states keep a margin above the curve's clearance.

#include <algorithm>
#include <cmath>

#include "route/route_parts.hpp"

namespace tandem::route_detail {
namespace {

/// Fewer corner halvings than this leave a corner of corner_m / 2^10 (0.4 mm for 0.4 m).
constexpr int kMaxRounds = 10;

struct Polygon {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> corner_of_point;  ///< the interior vertex a point belongs to (-1: a stretch)
};

/// Points strictly between a and b, at most `spacing` apart (metric length `length`).
void add_stretch(Polygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double length, double spacing) {
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  for (int i = 1; i < pieces; ++i) {
    poly.points.push_back(a + (static_cast<double>(i) / pieces) * (b - a));
    poly.corner_of_point.push_back(-1);
  }
}

Polygon control_polygon(const Footprint& fp, const std::vector<Eigen::Vector3d>& w, const std::vector<double>& corner,
                        double corner_m) {
  const int n = static_cast<int>(w.size());
  std::vector<double> edge(n - 1);
  for (int k = 0; k + 1 < n; ++k) edge[k] = footprint_displacement(fp, w[k], w[k + 1]);
  // Each corner takes at most 45% of either edge, so two corners never overlap.
  std::vector<double> z(n, 0.0);
  for (int k = 1; k + 1 < n; ++k) z[k] = std::min({corner[k], 0.45 * edge[k - 1], 0.45 * edge[k]});
  // Stretches get a control point every corner_m (a straight route six evenly spaced ones):
  // with uniform knots the object then slows down to about a third of its stretch speed in a
  // full corner (points z_k / 3 apart), and more in a corner that had to be made tighter.
  const double spacing = n == 2 ? std::max(1e-9, edge[0] / 5.0) : std::max(1e-3, corner_m);
  Polygon poly;
  poly.points.push_back(w[0]);
  poly.corner_of_point.push_back(-1);
  for (int k = 0; k + 1 < n; ++k) {
    const Eigen::Vector3d dir = edge[k] > 0.0 ? Eigen::Vector3d((w[k + 1] - w[k]) / edge[k]) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d from = w[k] + z[k] * dir, to = w[k + 1] - z[k + 1] * dir;
    if (k > 0)
      for (int j = 1; j <= 3; ++j) {
        poly.points.push_back(w[k] + (j / 3.0) * z[k] * dir);
        poly.corner_of_point.push_back(k);
      }
    add_stretch(poly, from, to, std::max(0.0, edge[k] - z[k] - z[k + 1]), spacing);
    if (k + 2 < n)
      for (int j = 3; j >= 1; --j) {
        poly.points.push_back(w[k + 1] - (j / 3.0) * z[k + 1] * dir);
        poly.corner_of_point.push_back(k + 1);
      }
    if (k + 2 < n) {
      poly.points.push_back(w[k + 1]);
      poly.corner_of_point.push_back(k + 1);
    }
  }
  poly.points.push_back(w[n - 1]);
  poly.corner_of_point.push_back(-1);
  // A short polygon is padded with points on its first edge (still the same straight line).
  while (poly.points.size() < RouteCurve::kDegree + 1) {
    poly.points.insert(poly.points.begin() + 1, 0.5 * (poly.points[0] + poly.points[1]));
    poly.corner_of_point.insert(poly.corner_of_point.begin() + 1, -1);
  }
  return poly;
}

/// The corner whose control points govern the curve at parameter u (-1: none).
int corner_at(const Polygon& poly, double u) {
  const int n = static_cast<int>(poly.points.size());
  const int spans = n - RouteCurve::kDegree;  // uniform interior knots
  const int span = std::clamp(static_cast<int>(std::floor(u * spans)), 0, spans - 1);
  int best = -1;
  for (int i = span; i <= span + RouteCurve::kDegree; ++i)  // the six control points of that span
    if (poly.corner_of_point[i] >= 0) best = poly.corner_of_point[i];
  return best;
}

/// Polyline without repeated poses.
std::vector<Eigen::Vector3d> without_repeats(const std::vector<Eigen::Vector3d>& w) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : w)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  if (out.size() == 1) out.push_back(out.front());
  return out;
}

}  // namespace

namespace {

/// One piece of the curve between two checked poses.
struct Piece {
  double u0, u1;
  Eigen::Vector3d p0, p1;
  double c0, c1;
};

}  // namespace

double curve_clearance(const StateChecker& checker, const RouteCurve& curve, Eigen::Vector3d& worst_pose,
                       double& worst_u) {
  const Footprint& fp = checker.field.footprint();
  // Poses at most `step` apart in the footprint metric (an interval is halved until they are:
  // the curve's parametric speed varies with its control points); a piece whose bound falls
  // short of the checker's clearance is halved further, down to 1 mm.
  const double step = std::max(1e-3, 0.5 * std::max(fp.smallest_feature_m, 0.02));
  constexpr int kCoarse = 256;
  constexpr double kFinest_m = 1e-3;
  double least = std::numeric_limits<double>::infinity();
  worst_pose = curve.point(0.0);
  worst_u = 0.0;
  std::vector<Piece> stack;
  const auto check = [&](double u) {
    const Eigen::Vector3d p = curve.point(u);
    return std::pair{p, checker.clearance(p, 1e300)};
  };
  auto [p_prev, c_prev] = check(0.0);
  for (int k = kCoarse; k >= 1; --k) {  // pushed in reverse: popped from u = 0 on
    const auto [p, c] = check(static_cast<double>(kCoarse - k + 1) / kCoarse);
    stack.push_back({static_cast<double>(kCoarse - k) / kCoarse, static_cast<double>(kCoarse - k + 1) / kCoarse, p_prev, p, c_prev, c});
    p_prev = p;
    c_prev = c;
  }
  std::reverse(stack.begin(), stack.end());
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const double length = footprint_displacement(fp, piece.p0, piece.p1);
    // Between two poses a pose is within half their arc (~ chord, +1%) of one of them.
    const double bound = std::min(piece.c0, piece.c1) - 0.505 * length;
    const bool settled = length <= step && (bound >= checker.min_clearance_m || length <= kFinest_m);
    if (!settled) {
      const double um = 0.5 * (piece.u0 + piece.u1);
      const auto [pm, cm] = check(um);
      stack.push_back({um, piece.u1, pm, piece.p1, cm, piece.c1});
      stack.push_back({piece.u0, um, piece.p0, pm, piece.c0, cm});
      continue;
    }
    if (bound < least) {
      least = bound;
      worst_pose = piece.c0 < piece.c1 ? piece.p0 : piece.p1;
      worst_u = piece.c0 < piece.c1 ? piece.u0 : piece.u1;
    }
  }
  return least;
}

SmoothingResult smooth_polyline(const StateChecker& checker, const std::vector<Eigen::Vector3d>& polyline,
                                double corner_m) {
  const std::vector<Eigen::Vector3d> w = without_repeats(polyline);
  std::vector<double> corner(w.size(), corner_m);
  SmoothingResult r;
  for (r.rounds = 1; r.rounds <= kMaxRounds; ++r.rounds) {
    const Polygon poly = control_polygon(checker.field.footprint(), w, corner, corner_m);
    r.curve = RouteCurve(poly.points);
    double worst_u = 0.0;
    r.min_clearance_m = curve_clearance(checker, r.curve, r.worst_pose, worst_u);
    if (r.min_clearance_m >= checker.min_clearance_m - kCurveTolerance_m) {
      r.ok = true;
      return r;
    }
    const int k = corner_at(poly, worst_u);
    if (k < 0) return r;  // a straight stretch is too close: the polyline itself is
    corner[k] *= 0.5;
  }
  return r;
}

namespace {

/// +1 when a -> b moves the object forward along its x axis (at the middle heading), -1 backward,
/// 0 when it does not move in (x, y).
int travel_sign(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d d = (b - a).head<2>();
  if (d.norm() < 1e-9) return 0;
  const double phi = 0.5 * (a.z() + b.z());
  return d.dot(Eigen::Vector2d(std::cos(phi), std::sin(phi))) >= 0.0 ? 1 : -1;
}

/// Poses evenly spaced along the (x, y) length of the polyline w (linear in between), at least
/// RouteCurve::kDegree + 1 of them, the first and last w's.
std::vector<Eigen::Vector3d> even_samples(const std::vector<Eigen::Vector3d>& w, double spacing_m) {
  std::vector<double> at = {0.0};
  for (size_t i = 1; i < w.size(); ++i) at.push_back(at.back() + (w[i] - w[i - 1]).head<2>().norm());
  const double length = at.back();
  const int pieces = std::max(RouteCurve::kDegree, static_cast<int>(std::ceil(length / spacing_m)));
  std::vector<Eigen::Vector3d> out;
  size_t j = 1;
  for (int k = 0; k <= pieces; ++k) {
    const double s = length * k / pieces;
    while (j + 1 < w.size() && at[j] < s) ++j;
    const double span = at[j] - at[j - 1];
    const double f = span > 0.0 ? std::clamp((s - at[j - 1]) / span, 0.0, 1.0) : 1.0;
    out.push_back(w[j - 1] + f * (w[j] - w[j - 1]));
  }
  out.front() = w.front();
  out.back() = w.back();
  return out;
}

}  // namespace

PiecewiseResult cusp_pieces(const StateChecker& checker, const std::vector<Eigen::Vector3d>& poses, double spacing_m) {
  PiecewiseResult r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  const std::vector<Eigen::Vector3d> w = without_repeats(poses);
  std::vector<std::vector<Eigen::Vector3d>> stretches = {{w.front()}};
  int sign = 0;
  for (size_t i = 1; i < w.size(); ++i) {
    const int s = travel_sign(w[i - 1], w[i]);
    if (s != 0 && sign != 0 && s != sign) {  // a cusp at w[i - 1]
      stretches.push_back({w[i - 1]});
      ++r.cusps;
    }
    if (s != 0) sign = s;
    stretches.back().push_back(w[i]);
  }
  for (const std::vector<Eigen::Vector3d>& stretch : stretches) {
    r.curves.emplace_back(even_samples(stretch, spacing_m));
    Eigen::Vector3d worst;
    double u = 0.0;
    const double c = curve_clearance(checker, r.curves.back(), worst, u);
    if (c < r.min_clearance_m) {
      r.min_clearance_m = c;
      r.worst_pose = worst;
    }
  }
  r.ok = r.min_clearance_m >= checker.min_clearance_m - kCurveTolerance_m;
  return r;
}

}  // namespace tandem::route_detail
