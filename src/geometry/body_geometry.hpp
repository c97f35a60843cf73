#pragma once
// Collision geometry of one body: the FCL geometry for exact queries and a convex proxy that
// bounds it (exact for spheres, capsules and boxes; an oriented box for meshes and cylinders).

#include <fcl/geometry/collision_geometry.h>

#include <memory>
#include <string>

#include <tandem/collision/collision_world.hpp>
#include <tandem/geometry/mesh.hpp>
#include <tandem/model/geometry_spec.hpp>

#include "geometry/convex_distance.hpp"

namespace tandem::geometry_detail {

struct BodyGeometry {
  GeometrySpec spec;  ///< as given; spec.X_BG places it in the body (or world) frame
  std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry;  ///< in frame G; shared between worlds
  std::shared_ptr<const TriangleMesh> mesh;               ///< for meshes, else null
  /// For boxes: the box as a 12-triangle BVH, used against meshes. FCL's mesh-mesh traversal
  /// prunes with the seed and uses exact triangle distances; its mesh-vs-shape traversal ran
  /// GJK on every triangle (0.45 ms for 576 triangles, whatever the seed).
  std::shared_ptr<fcl::CollisionGeometryd> fcl_as_mesh;
  SweptPrimitive proxy_G;   ///< convex set containing the geometry, in frame G
  bool proxy_is_exact = false;  ///< proxy_G is the geometry itself (sphere, capsule, box)
};

/// The geometry spec of a non-map body of the scene (the spec of an obstacle places it in W).
/// @throws Error for an unknown body, a map or an obstacle that is a map.
const GeometrySpec& spec_of(const SceneModel& scene, const BodyId& b);

/// Builds the geometry of `spec`; `owner` names the body in error messages.
/// Meshes are loaded and their BVH built once per (file, scale) and process.
/// @throws Error for a missing/zero/negative dimension or an unreadable mesh.
BodyGeometry make_body_geometry(const GeometrySpec& spec, const std::string& owner);

/// The surface of a box of full extents `size` centred on its origin, as 12 triangles
/// (counter-clockwise seen from outside).
TriangleMesh box_mesh(const Eigen::Vector3d& size);

/// A tight oriented bounding box of the vertices: the smaller of the box along the mesh axes
/// and the box along the principal axes of the vertices. Contains every vertex.
Obb bounding_obb(const TriangleMesh& mesh);

}  // namespace tandem::geometry_detail
