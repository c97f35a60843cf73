#pragma once
// Distances between two moving bodies through round covers (collision.moving_distance: spheres,
// docs/design.md, "Moving pairs through sphere covers"). A body's cover is a set of round
// elements, segments swept by a radius: a sphere or capsule body is its own single element
// (exact); a mesh, cylinder or box body is covered by the spheres of cover_spheres() (every point
// of its surface inside some sphere). The distance of two covers is the smallest closed-form
// element-element distance (segment-segment core distance minus both radii), found through a
// two-level cull: the clusters (neighbouring elements under one bounding sphere) of both covers
// are paired, sorted by their lower bound and opened nearest first until the bound reaches the
// best distance found.
//
// Conservative: the true distance is reached between two surface points, each inside an element,
// so the cover distance never exceeds it. Error bound: every point of a cover sphere of radius r
// lies within 2 r of a surface point inside it (the sphere holds surface points and has radius r
// about its centre), so cover distance >= true distance - 2 (r_A + r_B), r the largest sphere
// radius of each body (0 for an exact element; r <= cell sqrt(3) / 2).

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <vector>

#include "geometry/body_geometry.hpp"
#include "geometry/sphere_set.hpp"

namespace tandem::geometry_detail {

/// A segment (a_G, b_G) swept by `radius`, in a body's geometry frame G (a == b: a sphere).
struct RoundElement {
  Eigen::Vector3d a_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_G = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct RoundCover {
  std::vector<RoundElement> elements;   ///< sorted by cluster
  std::vector<CoverCluster> clusters;   ///< cluster_by_cell (geometry/sphere_set.hpp)
  /// Per element: the farthest point of its core from its cluster's centre plus its radius (so
  /// an element's distance to a core is at least the centre's distance minus this).
  std::vector<double> element_reach;
  /// A sphere about all the clusters (a query culls the clusters of the other cover against it).
  Eigen::Vector3d centre_G = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double core_reach = 0.0;  ///< the farthest point of an element core from centre_G
  /// Unique per make_round_cover call (copies share it: they are equal), 0 for a cover not made
  /// by it; cover_distance's temporal coherence keys on it (an address could be reused).
  std::uint64_t id = 0;
  bool exact = false;                   ///< the elements are the geometry itself (sphere, capsule)
  double max_sphere_radius_m = 0.0;     ///< of the covering spheres (0 when exact)
  /// The bound by which the cover distance of this body may fall below the true one: 2 r.
  double underestimate_bound_m() const { return 2.0 * max_sphere_radius_m; }
};

/// The cover of `geometry`: its own segment for a sphere or capsule, else cover_spheres(cell_m)
/// grouped into clusters of a grid of 4 cells. @throws Error for a cell that is not > 0.
RoundCover make_round_cover(const BodyGeometry& geometry, double cell_m);

/// The closest pair of two covers, in W: core points (on the element axes) and the radii of
/// the two elements; distance = |core_B - core_A| - radius_A - radius_B (0 on overlap).
struct CoverWitness {
  double distance = 0.0;
  Eigen::Vector3d core_WA = Eigen::Vector3d::Zero();
  Eigen::Vector3d core_WB = Eigen::Vector3d::Zero();
  double radius_a = 0.0, radius_b = 0.0;
};

/// Scratch space of cover_distance (reused between calls: no allocation once it has grown).
struct CoverPairWorkspace {
  struct Candidate {
    double lower_bound;
    int i, j;
  };
  std::vector<Candidate> candidates;
  std::vector<int> columns;                 ///< B's clusters that A's sphere leaves in
  /// Temporal coherence (cover_distance): for the covers of ids memo_a, memo_b at the relative
  /// pose memo_X_AB, a lower bound of every element distance (ids 0: none).
  std::uint64_t memo_a = 0, memo_b = 0;
  Eigen::Isometry3d memo_X_AB = Eigen::Isometry3d::Identity();
  double memo_lower = 0.0;
  std::vector<Eigen::Vector3d> centres_WB;  ///< cluster centres of B in W
};

/// The smallest element distance of covers A (at X_WA) and B (at X_WB), if it is below seed_m.
std::optional<CoverWitness> cover_distance(const RoundCover& a, const Eigen::Isometry3d& X_WA,
                                           const RoundCover& b, const Eigen::Isometry3d& X_WB,
                                           double seed_m, CoverPairWorkspace& workspace);

}  // namespace tandem::geometry_detail
