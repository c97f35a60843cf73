#pragma once
// Closed-form distances between "swept" convex primitives: a core (point, segment or box)
// inflated by a radius. Sphere = point + r, capsule = segment + r, box = box + 0. They replace
// FCL's GJK for primitive pairs (docs/design.md, "FCL, OctoMap and assimp": GJK is off by up to centimetres for
// face-parallel boxes and for capsule-box pairs) and serve the voxel-map queries.
//
// Exactness: every routine is exact up to floating-point rounding (about 1e-12 m for inputs of
// a few metres), because the closest pair of two disjoint convex polytopes is always reached
// between a vertex and the other body or between two edges (see box_box_distance).

#include <Eigen/Geometry>

namespace tandem::geometry_detail {

/// Distance and witness points of two bodies A and B in a common frame F.
/// `distance` is 0 when they touch or overlap; p_FA and p_FB are then unspecified.
struct Witness {
  double distance = 0.0;
  Eigen::Vector3d p_FA = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_FB = Eigen::Vector3d::Zero();
};

/// An oriented box: pose X_FB of its centre frame and half extents along its axes.
struct Obb {
  Eigen::Isometry3d X_FB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

/// A swept primitive: the core inflated by `radius`.
struct SweptPrimitive {
  enum class Core { kPoint, kSegment, kBox };
  Core core = Core::kPoint;
  Eigen::Vector3d p0_F = Eigen::Vector3d::Zero();  ///< point, or segment start
  Eigen::Vector3d p1_F = Eigen::Vector3d::Zero();  ///< segment end (== p0 for a point)
  Obb box;                                         ///< for kBox
  double radius = 0.0;
};

Witness point_box_distance(const Eigen::Vector3d& p_F, const Obb& box);
Witness segment_segment_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                 const Eigen::Vector3d& b0, const Eigen::Vector3d& b1);
Witness segment_box_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Obb& box);
Witness box_box_distance(const Obb& a, const Obb& b);
/// A lower bound of the distance of two boxes: the largest gap along the 15 separating axes
/// (exact when the closest features are a face and anything, or two edges); <= 0 on overlap.
double box_box_separation(const Obb& a, const Obb& b);

/// Exact distance between two swept primitives (core distance minus both radii, witness points
/// moved onto the inflated surfaces). Contact (distance <= 0) gives distance 0.
Witness swept_distance(const SweptPrimitive& a, const SweptPrimitive& b);

/// X p: Eigen's own product (the homogeneous 4x4 matrix times (p, 1), the same operations bit
/// for bit), but inlined: GCC leaves Eigen's out of line, a call per cover sphere of a field pair
/// and per element of a cover pair.
[[gnu::always_inline]] inline Eigen::Vector3d apply_pose(const Eigen::Isometry3d& X, const Eigen::Vector3d& p) {
  Eigen::Vector4d rhs;
  rhs.head<3>() = p;
  rhs[3] = 1.0;
  const Eigen::Vector4d res(X.matrix() * rhs);
  return res.head<3>();
}

/// The same primitive expressed in another frame: returns it with X_GF applied.
SweptPrimitive transformed(const SweptPrimitive& s, const Eigen::Isometry3d& X_GF);

}  // namespace tandem::geometry_detail
