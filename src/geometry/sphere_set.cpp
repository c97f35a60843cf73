// Sphere covers of body geometry (see geometry/sphere_set.hpp).

#include "geometry/sphere_set.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

#include <tandem/core/error.hpp>

namespace tandem::geometry_detail {
namespace {

using Polygon = std::vector<Eigen::Vector3d>;

// Sutherland-Hodgman: the part of `poly` with x[axis] >= bound (keep_above) or <= bound.
Polygon clip_plane(const Polygon& poly, int axis, double bound, bool keep_above) {
  Polygon out;
  const auto inside = [&](const Eigen::Vector3d& p) { return keep_above ? p[axis] >= bound : p[axis] <= bound; };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const bool ia = inside(a), ib = inside(b);
    if (ia) out.push_back(a);
    if (ia != ib) {
      const double t = (bound - a[axis]) / (b[axis] - a[axis]);
      Eigen::Vector3d p = a + t * (b - a);
      p[axis] = bound;
      out.push_back(p);
    }
  }
  return out;
}

Polygon clip_to_box(Polygon poly, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for (int axis = 0; axis < 3 && !poly.empty(); ++axis) {
    poly = clip_plane(poly, axis, lo[axis], true);
    if (!poly.empty()) poly = clip_plane(poly, axis, hi[axis], false);
  }
  return poly;
}

std::vector<CoverSphere> spheres_along_axis(double half_length, double r, double max_spacing, bool slabs) {
  std::vector<CoverSphere> out;
  if (slabs) {  // cylinder: n slabs of thickness t <= r, each in the sphere about its centre
    const int n = std::max(1, static_cast<int>(std::ceil(2.0 * half_length / r)));
    const double t = 2.0 * half_length / n;
    for (int i = 0; i < n; ++i)
      out.push_back({Eigen::Vector3d(0, 0, -half_length + (i + 0.5) * t), std::hypot(r, 0.5 * t)});
    return out;
  }
  // capsule: centres on the segment, spacing s <= r; a surface point beside the segment is
  // within sqrt(r^2 + (s/2)^2) of the nearest centre, a point of a cap within r of an end.
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * half_length / max_spacing)));
  const double s = 2.0 * half_length / n;
  for (int i = 0; i <= n; ++i)
    out.push_back({Eigen::Vector3d(0, 0, -half_length + i * s), std::hypot(r, 0.5 * s)});
  return out;
}

}  // namespace

std::vector<CoverSphere> mesh_spheres(const TriangleMesh& mesh, double cell_m) {
  throw_unless(std::isfinite(cell_m) && cell_m > 0.0,
               "sphere cover: cell size: expected a number > 0, got " + std::to_string(cell_m));
  const MeshBounds b = mesh_bounds(mesh);
  throw_unless(b.min_G.allFinite() && b.max_G.allFinite(), "sphere cover: the mesh has no vertex");
  const Eigen::Vector3d size = b.size();
  Eigen::Vector3i n;
  Eigen::Vector3d cell;
  for (int a = 0; a < 3; ++a) {
    n[a] = std::max(1, static_cast<int>(std::ceil(size[a] / cell_m)));
    cell[a] = size[a] > 0.0 ? size[a] / n[a] : cell_m;
  }
  const auto cell_of = [&](double x, int a) {
    return std::clamp(static_cast<int>(std::floor((x - b.min_G[a]) / cell[a])), 0, n[a] - 1);
  };
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3d>> points;  // per cell
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Polygon tri = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double mn = std::min({tri[0][a], tri[1][a], tri[2][a]}), mx = std::max({tri[0][a], tri[1][a], tri[2][a]});
      lo[a] = cell_of(mn, a);
      hi[a] = cell_of(mx, a);
    }
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const Eigen::Vector3d c_lo = b.min_G + cell.cwiseProduct(Eigen::Vector3d(i, j, k));
          // Cells on the grid's edge reach to the bounds exactly (rounding in cell_of).
          Eigen::Vector3d c_hi = c_lo + cell;
          Eigen::Vector3d l = c_lo;
          for (int a = 0; a < 3; ++a) {
            const int idx = a == 0 ? i : a == 1 ? j : k;
            if (idx == 0) l[a] = -std::numeric_limits<double>::infinity();
            if (idx == n[a] - 1) c_hi[a] = std::numeric_limits<double>::infinity();
          }
          const Polygon clipped = clip_to_box(tri, l, c_hi);
          if (clipped.empty()) continue;
          auto& list = points[(static_cast<std::int64_t>(i) * n.y() + j) * n.z() + k];
          list.insert(list.end(), clipped.begin(), clipped.end());
        }
  }
  std::vector<std::pair<std::int64_t, CoverSphere>> spheres;
  for (const auto& [key, list] : points) {
    Eigen::AlignedBox3d box;
    for (const auto& p : list) box.extend(p);
    CoverSphere s;
    s.c_G = box.center();
    for (const auto& p : list) s.radius = std::max(s.radius, (p - s.c_G).norm());
    s.radius = std::max(s.radius * (1.0 + 1e-12), 1e-9);  // rounding of the norms
    spheres.emplace_back(key, s);
  }
  std::sort(spheres.begin(), spheres.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<CoverSphere> out;
  for (const auto& [key, s] : spheres) out.push_back(s);
  return out;
}

std::vector<CoverSphere> cover_spheres(const BodyGeometry& g, double cell_m) {
  throw_unless(std::isfinite(cell_m) && cell_m > 0.0,
               "collision.sphere_cell_m: expected a number > 0, got " + std::to_string(cell_m));
  const GeometrySpec& spec = g.spec;
  const bool round_proxy = spec.proxy == GeometrySpec::Proxy::kSphere &&
                           (spec.type == GeometrySpec::Type::kMesh || spec.type == GeometrySpec::Type::kCylinder);
  if (round_proxy) return {{g.proxy_G.p0_F, g.proxy_G.radius}};
  switch (spec.type) {
    case GeometrySpec::Type::kSphere: return {{Eigen::Vector3d::Zero(), spec.radius_m}};
    case GeometrySpec::Type::kCapsule:
      return spheres_along_axis(0.5 * spec.length_m, spec.radius_m, std::min(spec.radius_m, cell_m), false);
    case GeometrySpec::Type::kCylinder:
      return spheres_along_axis(0.5 * spec.length_m, spec.radius_m, spec.radius_m, true);
    case GeometrySpec::Type::kBox: return mesh_spheres(box_mesh(spec.size_m), cell_m);
    case GeometrySpec::Type::kMesh: return mesh_spheres(*g.mesh, cell_m);
    case GeometrySpec::Type::kNone: break;
  }
  throw Error("sphere cover: a body without collision geometry");
}

}  // namespace tandem::geometry_detail
