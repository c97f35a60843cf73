#pragma once
// Sphere sets that cover a body's collision geometry, for queries against the static distance
// field (docs/design.md, "Static distance field"). Conservative: every point of the body's
// surface lies inside some sphere, so the smallest (field distance at a centre - radius) over
// the set never exceeds the field distance of the body itself.

#include <Eigen/Core>

#include <vector>

#include <tandem/geometry/mesh.hpp>

#include "geometry/body_geometry.hpp"

namespace tandem::geometry_detail {

struct CoverSphere {
  Eigen::Vector3d c_G = Eigen::Vector3d::Zero();  ///< centre in the geometry frame G
  double radius = 0.0;
};

/// Covers the surface of `mesh`: a grid of cubes of edge <= cell_m over its bounding box; every
/// triangle is clipped to the cubes it meets, and each cube holding surface gets the smallest
/// sphere about the centre of the clipped points' bounding box that holds all of them (a convex
/// polygon's farthest point from any point is a vertex, so the sphere holds the clipped surface).
/// Radii are at most cell_m sqrt(3) / 2.
std::vector<CoverSphere> mesh_spheres(const TriangleMesh& mesh, double cell_m);

/// The cover of a body: a sphere is itself; a capsule of radius r gets spheres along its axis
/// (spacing s <= r, radius sqrt(r^2 + (s/2)^2)); a cylinder slabs of thickness t <= its radius,
/// one sphere each (radius sqrt(r^2 + (t/2)^2), the slab's circumsphere); a box and a mesh
/// mesh_spheres(); a mesh or cylinder whose proxy is a sphere (GeometrySpec::Proxy::kSphere)
/// its proxy sphere, as the map queries use it.
/// @throws Error for a cell size that is not a positive number.
std::vector<CoverSphere> cover_spheres(const BodyGeometry& geometry, double cell_m);

}  // namespace tandem::geometry_detail
