#include "geometry/enclosure.hpp"

#include <algorithm>

#include <tandem/model/system_model.hpp>

#include "geometry/body_geometry.hpp"

namespace tandem::geometry_detail {
namespace {

/// Whether the ray p + s dir, s > 0, meets the triangle (a, b, c) (Moller-Trumbore).
bool ray_meets_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& dir, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  constexpr double kParallel = 1e-14;
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < kParallel * e1.norm() * e2.norm()) return false;
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = dir.dot(qv) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(qv) / det > 0.0;
}

bool is_mesh(const GeometrySpec& g) { return g.type == GeometrySpec::Type::kMesh; }

Eigen::Isometry3d geometry_pose(const BodyId& b, const GeometrySpec& g, const BodyPoses& poses) {
  return b.is_static() ? g.X_BG : poses.pose(b) * g.X_BG;
}

/// The centre of a body's geometry in W: its mesh's bounding-box centre, or a primitive's origin.
Eigen::Vector3d geometry_centre_W(const SceneModel& scene, const BodyId& b, const BodyPoses& poses) {
  const GeometrySpec& g = spec_of(scene, b);
  Eigen::Vector3d c_G = Eigen::Vector3d::Zero();
  if (is_mesh(g)) {
    const MeshBounds bounds = mesh_bounds(*make_body_geometry(g, body_name(scene, b)).mesh);
    c_G = 0.5 * (bounds.min_G + bounds.max_G);
  }
  return geometry_pose(b, g, poses) * c_G;
}

bool encloses(const SceneModel& scene, const BodyId& outer, const BodyId& inner, const BodyPoses& poses) {
  if (outer.kind == BodyId::Kind::kMap || inner.kind == BodyId::Kind::kMap) return false;
  const GeometrySpec& g = spec_of(scene, outer);
  if (!is_mesh(g)) return false;
  const BodyGeometry geometry = make_body_geometry(g, body_name(scene, outer));
  return mesh_surrounds_point(*geometry.mesh, geometry_pose(outer, g, poses), geometry_centre_W(scene, inner, poses));
}

}  // namespace

bool mesh_surrounds_point(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_G = X_WG.inverse() * p_W;
  const Eigen::Matrix3d R_GW = X_WG.linear().transpose();
  int free_directions = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      // Tilted off the axis by ~1 degree: an axis ray through the middle of a symmetric mesh
      // runs exactly through vertices and edges (a fan's centre), where rounding can miss
      // every triangle.
      const Eigen::Vector3d dir_W =
          (sign * Eigen::Vector3d::Unit(axis) + 0.0173 * Eigen::Vector3d::Unit((axis + 1) % 3) +
           0.0119 * Eigen::Vector3d::Unit((axis + 2) % 3)).normalized();
      const Eigen::Vector3d dir_G = R_GW * dir_W;
      const bool met = std::any_of(mesh.triangles.begin(), mesh.triangles.end(), [&](const Eigen::Vector3i& t) {
        return ray_meets_triangle(p_G, dir_G, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
      });
      if (!met && ++free_directions > 1) return false;
    }
  }
  return true;
}

std::vector<Enclosure> find_enclosures(const SceneModel& scene, const std::vector<std::pair<BodyId, BodyId>>& pairs,
                                       const BodyPoses& poses) {
  std::vector<Enclosure> found;
  for (const auto& [a, b] : pairs) {
    if (encloses(scene, a, b, poses)) found.push_back({a, b});
    if (encloses(scene, b, a, poses)) found.push_back({b, a});
  }
  return found;
}

}  // namespace tandem::geometry_detail
