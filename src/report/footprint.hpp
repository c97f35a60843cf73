#pragma once
// Outlines of collision geometry on the ground plane, for the top views: the convex hull of the
// shape's points projected along z, and the height range the shape spans. Exact for boxes and
// meshes (their vertices); cylinders, capsules and spheres are sampled on their rims (a 48-gon,
// within 0.2 % of the radius). Rotations are applied in full, so a rotated obstacle is drawn
// rotated (a box tilted about x or y projects to a hexagon).

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include <tandem/model/geometry_spec.hpp>

namespace tandem::report {

using P2 = std::array<double, 2>;

struct Outline {
  std::vector<P2> hull;  ///< convex, counter-clockwise, in the frame F of X_FB (empty: no geometry)
  double z_lo = 0.0, z_hi = 0.0;  ///< height range in F, m
  bool empty() const { return hull.empty(); }
};

/// The outline of `g` (attached to body B with its X_BG) in a frame F, given X_FB.
/// @throws Error naming the mesh file when a mesh cannot be read.
Outline outline(const GeometrySpec& g, const Eigen::Isometry3d& X_FB);

/// Whether `g` is a sphere, or a cylinder whose axis stays vertical under X_FB: its outline is
/// then a circle (centre, radius), drawn as one.
bool outline_is_circle(const GeometrySpec& g, const Eigen::Isometry3d& X_FB, P2& centre, double& radius);

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
std::vector<P2> convex_hull(std::vector<P2> points);

}  // namespace tandem::report
