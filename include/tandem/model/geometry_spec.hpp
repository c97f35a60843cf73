#pragma once
/// @file
/// Collision geometry as described in a scene: a primitive or a mesh file, placed in its body
/// frame. The geometry backend (tandem/geometry) turns these into FCL objects.

#include <Eigen/Geometry>
#include <limits>
#include <string>

namespace tandem {

/// One collision geometry attached to a body frame B.
/// Primitive conventions (as FCL): box centred on its origin with full extents `size_m`;
/// cylinder and capsule centred on their origin with their axis along the geometry z axis,
/// `length_m` the length of the cylindrical part; sphere centred on its origin.
struct GeometrySpec {
  enum class Type { kNone, kBox, kCylinder, kCapsule, kSphere, kMesh };
  Type type = Type::kNone;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< box full extents (x, y, z), m
  double radius_m = 0.0;                             ///< cylinder, capsule, sphere
  double length_m = 0.0;                             ///< cylinder, capsule
  std::string mesh_file;  ///< mesh path, already resolved against the scene file's folder
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< per-axis scale applied to the mesh
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();  ///< pose of the geometry in body frame B
  /// The convex shape that stands in for a mesh or a cylinder against OctoMaps (and bounds it
  /// for culling): its oriented bounding box, or its bounding sphere. A sphere has a unique
  /// nearest point, so a round body (a round base) facing a flat wall of voxels keeps a smooth
  /// distance; a box facing it face to face does not. Spheres, capsules and boxes are their own
  /// proxy.
  enum class Proxy { kBox, kSphere };
  Proxy proxy = Proxy::kBox;
};

/// A static obstacle in the world frame W.
struct ObstacleSpec {
  enum class Type { kGeometry, kOctomap };
  Type type = Type::kGeometry;
  std::string name;
  GeometrySpec geometry;                  ///< for kGeometry; X_BG is then X_WG (pose in world)
  std::string octomap_file;               ///< for kOctomap (.bt or .ot), resolved path
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  ///< pose of the map frame in W
  double occupancy_threshold = 0.5;       ///< a voxel is an obstacle when its probability >= this
  /// Height band kept, in the map frame M (m): an occupied voxel counts only when the z of its
  /// centre lies in [lo, hi]. Removes the floor (and the ceiling) a sensor mapped, as
  /// octomap_server's occupancy_min_z / occupancy_max_z do. Default: everything.
  double occupancy_min_z_m = -std::numeric_limits<double>::infinity();
  double occupancy_max_z_m = std::numeric_limits<double>::infinity();
  /// Whether the height band drops anything (either bound is finite).
  bool has_height_band() const {
    return occupancy_min_z_m > -std::numeric_limits<double>::infinity() ||
           occupancy_max_z_m < std::numeric_limits<double>::infinity();
  }
};

}  // namespace tandem
