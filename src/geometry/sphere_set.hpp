#pragma once
// Sphere sets that cover a body's collision geometry, for queries against the static distance
// field (docs/design.md, "Static distance field"). Conservative: every point of the body's
// surface lies inside some sphere, so the smallest (field distance at a centre - radius) over
// the set never exceeds the field distance of the body itself.

#include <Eigen/Geometry>

#include <algorithm>
#include <tuple>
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

/// Neighbouring cover elements [begin, end) of a sorted list and a sphere about them (centre_G,
/// radius) that holds them: a query culls a cluster's elements together.
struct CoverCluster {
  int begin = 0, end = 0;
  Eigen::Vector3d centre_G = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Sorts `items` (stably) by the cell of a grid of edge `cell_m`, anchored at the lowest corner of
/// their centres' box, that holds each item's `centre`, and returns one cluster per occupied cell:
/// centred on the box of the cell's items' `ends` (a sphere's centre, a segment's two ends),
/// radius the largest |end - centre| + the item's `radius`.
template <class Item, class Centre, class Ends, class Radius>
std::vector<CoverCluster> cluster_by_cell(std::vector<Item>& items, double cell_m, Centre centre, Ends ends,
                                          Radius radius) {
  Eigen::AlignedBox3d box;
  for (const Item& item : items) box.extend(centre(item));
  const auto key = [&](const Item& item) {
    const Eigen::Vector3i k = ((centre(item) - box.min()) / cell_m).array().floor().template cast<int>();
    return std::make_tuple(k.x(), k.y(), k.z());
  };
  std::stable_sort(items.begin(), items.end(), [&](const Item& x, const Item& y) { return key(x) < key(y); });
  std::vector<CoverCluster> clusters;
  const int n = static_cast<int>(items.size());
  for (int i = 0; i < n;) {
    CoverCluster c;
    c.begin = i;
    Eigen::AlignedBox3d b;
    while (i < n && key(items[i]) == key(items[c.begin]))
      for (const Eigen::Vector3d& e : ends(items[i++])) b.extend(e);
    c.end = i;
    c.centre_G = b.center();
    for (int j = c.begin; j < c.end; ++j)
      for (const Eigen::Vector3d& e : ends(items[j])) c.radius = std::max(c.radius, (e - c.centre_G).norm() + radius(items[j]));
    clusters.push_back(c);
  }
  return clusters;
}

}  // namespace tandem::geometry_detail
