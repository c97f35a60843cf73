#include "report/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tandem/geometry/mesh.hpp>

namespace tandem::report {
namespace {

constexpr int kRimPoints = 48;

/// A circle of `radius` about `centre` in the plane normal to `axis` (unit), in frame G.
void add_circle(std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double radius) {
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  for (int k = 0; k < kRimPoints; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kRimPoints;
    points.push_back(centre + radius * (std::cos(a) * u + std::sin(a) * v));
  }
}

/// A sphere sampled on three great circles and the circles between them: enough for its
/// projection (a disc) along any direction.
void add_sphere(std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre, double radius) {
  for (int k = 0; k < kRimPoints / 2; ++k) {
    const double polar = std::numbers::pi * k / (kRimPoints / 2);
    const Eigen::Vector3d axis(std::cos(polar), std::sin(polar), 0.0);
    add_circle(points, centre, axis, radius);
  }
  add_circle(points, centre, Eigen::Vector3d::UnitZ(), radius);
}

/// Points of the shape in its own frame G whose hull is the shape (or samples it closely).
std::vector<Eigen::Vector3d> shape_points(const GeometrySpec& g) {
  std::vector<Eigen::Vector3d> points;
  switch (g.type) {
    case GeometrySpec::Type::kBox:
      for (int corner = 0; corner < 8; ++corner)
        points.push_back(0.5 * g.size_m.cwiseProduct(
                                   Eigen::Vector3d(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1)));
      break;
    case GeometrySpec::Type::kCylinder:
      for (double z : {-0.5 * g.length_m, 0.5 * g.length_m})
        add_circle(points, Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ(), g.radius_m);
      break;
    case GeometrySpec::Type::kCapsule:
      for (double z : {-0.5 * g.length_m, 0.5 * g.length_m}) add_sphere(points, Eigen::Vector3d(0, 0, z), g.radius_m);
      break;
    case GeometrySpec::Type::kSphere: add_sphere(points, Eigen::Vector3d::Zero(), g.radius_m); break;
    case GeometrySpec::Type::kMesh: points = load_mesh(g.mesh_file, g.mesh_scale).vertices; break;
    case GeometrySpec::Type::kNone: break;
  }
  return points;
}

double cross(const P2& o, const P2& a, const P2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

}  // namespace

std::vector<P2> convex_hull(std::vector<P2> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

Outline outline(const GeometrySpec& g, const Eigen::Isometry3d& X_FB) {
  Outline out;
  const std::vector<Eigen::Vector3d> points = shape_points(g);
  if (points.empty()) return out;
  const Eigen::Isometry3d X_FG = X_FB * g.X_BG;
  std::vector<P2> xy;
  out.z_lo = std::numeric_limits<double>::infinity();
  out.z_hi = -out.z_lo;
  for (const Eigen::Vector3d& p_G : points) {
    const Eigen::Vector3d p_F = X_FG * p_G;
    xy.push_back({p_F.x(), p_F.y()});
    out.z_lo = std::min(out.z_lo, p_F.z());
    out.z_hi = std::max(out.z_hi, p_F.z());
  }
  out.hull = convex_hull(std::move(xy));
  return out;
}

bool outline_is_circle(const GeometrySpec& g, const Eigen::Isometry3d& X_FB, P2& centre, double& radius) {
  const Eigen::Isometry3d X_FG = X_FB * g.X_BG;
  const bool vertical_cylinder =
      g.type == GeometrySpec::Type::kCylinder && std::abs(std::abs(X_FG.linear()(2, 2)) - 1.0) < 1e-12;
  if (g.type != GeometrySpec::Type::kSphere && !vertical_cylinder) return false;
  centre = {X_FG.translation().x(), X_FG.translation().y()};
  radius = g.radius_m;
  return true;
}

}  // namespace tandem::report
