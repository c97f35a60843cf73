#pragma once
/// @file
/// Triangle meshes read from files (STL binary/ASCII, OBJ, COLLADA, PLY) through assimp, which
/// stays out of this header.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace tandem {

/// An indexed triangle mesh in its own frame (the geometry frame G), metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   ///< p_GV, m
  std::vector<Eigen::Vector3i> triangles;  ///< indices into `vertices`, counter-clockwise as read
};

/// Axis-aligned bounding box of a mesh's vertices in frame G, m. {+inf,-inf} for no vertices.
struct MeshBounds {
  Eigen::Vector3d min_G;
  Eigen::Vector3d max_G;
  Eigen::Vector3d size() const { return max_G - min_G; }
};
MeshBounds mesh_bounds(const TriangleMesh& mesh);

/// Reads `file` and returns all its triangles in the file's root frame, in metres.
///
/// - The node tree is walked and the node transforms multiplied in, so parts placed by
///   `<node>`/`<instance_node>` land where the file puts them.
/// - COLLADA: the `<unit meter="...">` factor is applied (it comes through the root transform);
///   `<up_axis>` is ignored (many robot DAE files say Y_UP for Z-up geometry, as ROS does).
/// - STL carries no unit: pass `scale` = (0.001, 0.001, 0.001) for millimetre files.
/// - Points and lines are dropped; polygons are triangulated; identical vertices are joined.
/// `scale` is applied per axis after the file's own transforms (as URDF `<mesh scale>`).
/// @throws Error naming the file when it is missing, empty, unreadable or corrupt, when it holds
///         no triangles, or when `scale` has a zero or non-finite entry (a negative entry mirrors
///         the mesh; the triangle winding is then flipped to stay counter-clockwise).
TriangleMesh load_mesh(const std::string& file, const Eigen::Vector3d& scale);

}  // namespace tandem
