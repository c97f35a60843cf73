#pragma once
// One OctoMap as used by the distance engine: the FCL octree (exact, slow against meshes) and
// the occupied leaves in a bucket grid (fast closed-form queries against convex proxies).

#include <Eigen/Geometry>
#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include <tandem/geometry/octomap.hpp>

#include "geometry/convex_distance.hpp"

namespace tandem::geometry_detail {

/// Candidate voxels around one query body, reused while the body stays inside `region_M`
/// (temporal coherence between right-hand-side evaluations).
struct VoxelQueryCache {
  Eigen::AlignedBox3d region_M;  ///< empty until the first query
  std::vector<int> candidates;   ///< indices of the voxels whose cube meets region_M
  std::vector<double> lower_bounds;  ///< scratch: per candidate, a lower bound of its distance
  long refills = 0;
  int last_nearest = -1;  ///< nearest_within's last answer (a voxel index), measured first next time
};

class VoxelMap {
 public:
  /// @throws Error as load_occupied_voxels.
  explicit VoxelMap(const ObstacleSpec& map);

  const OccupiedVoxels& voxels() const { return voxels_; }
  /// The whole octree as FCL geometry in the map frame (built once; place it at X_WM).
  const std::shared_ptr<fcl::OcTreed>& fcl_octree() const { return fcl_octree_; }

  /// Exact distance between `proxy_M` (given in the map frame M) and the nearest occupied cube,
  /// if it is below `seed_m`; nullopt when every cube is at least `seed_m` away. p_FA is on the
  /// proxy, p_FB on the cube, both in M.
  std::optional<Witness> nearest(const SweptPrimitive& proxy_M, double seed_m,
                                 VoxelQueryCache& cache) const;

  /// The same answer for a one-off query with a large `radius_m` (a clearance report's
  /// all-pairs search): the bucket cells are visited ring by ring outward from the proxy's
  /// bounds and the search stops once the next ring cannot hold a cube nearer than the best,
  /// so a far pair costs its shell of cells, not every voxel within radius_m.
  /// `last_nearest` (optional, a voxel index or -1): a cube measured first, so that the search
  /// starts from a tight bound (the previous answer of a pair that moved little); it is set to
  /// this answer's cube. The answer does not depend on it.
  std::optional<Witness> nearest_within(const SweptPrimitive& proxy_M, double radius_m,
                                        int* last_nearest = nullptr) const;

 private:
  void fill_candidates(const Eigen::AlignedBox3d& region_M, std::vector<int>& out) const;
  std::uint64_t cell_key(const Eigen::Vector3i& cell) const;
  /// A cube met in nearest_within's ring search: a lower bound of its distance and its place
  /// in the order of the search's visits (the cells ring by ring, each cell's cubes in order).
  struct RingCandidate {
    double lower = 0.0;
    long visit = 0;
    int voxel = 0;
  };
  /// The nearest cube so far: the least distance, and of the cubes at that distance the one
  /// visited first. So the answer does not depend on the order in which cubes are measured.
  struct OrderedNearest {
    double best;
    long best_visit = -1;  ///< nothing ties the search radius
    std::optional<Witness> found;
    int best_voxel = -1;
    /// Whether a cube at `visit` whose distance is at least `lower` can still be the answer.
    bool may_improve(double lower, long visit) const { return lower < best || (lower == best && visit < best_visit); }
  };
  /// Appends the cubes of bucket `cell` whose bounds' gap to the proxy's is below `best`
  /// (numbering every cube of the cell in `visit`).
  void gather_cell(const Eigen::Vector3i& cell, const Eigen::AlignedBox3d& proxy_box, double best, long& visit,
                   std::vector<RingCandidate>& ring) const;
  /// Measures the ring's cubes: the one of least gap first, so that the rest prune well, then
  /// the others unless a bound (the gap, then the distance from the cube's centre) rules them out.
  void search_ring(std::vector<RingCandidate>& ring, const SweptPrimitive& proxy_M, OrderedNearest& nearest) const;
  /// Measures cube c.voxel unless the boxes' separation rules it out, keeping it in `nearest`
  /// when it is nearer (or as near and visited earlier).
  void try_ordered(const RingCandidate& c, const SweptPrimitive& proxy_M, OrderedNearest& nearest) const;
  /// A lower bound of cube i's distance to the proxy: its centre's distance to the proxy's core
  /// minus the proxy's radius and the cube's half diagonal.
  double centre_lower_bound(int i, const SweptPrimitive& proxy_M) const;

  OccupiedVoxels voxels_;
  std::shared_ptr<fcl::OcTreed> fcl_octree_;
  double cell_size_m_ = 0.25;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  Eigen::Vector3i first_cell_ = Eigen::Vector3i::Zero();  ///< the bucket cells' index bounds
  Eigen::Vector3i last_cell_ = Eigen::Vector3i::Zero();
};

/// Reads an OctoMap file (.bt binary or .ot full) as it is: no threshold, no height band.
/// @throws Error naming the file when it is missing, empty, unreadable or not an occupancy OcTree.
std::shared_ptr<octomap::OcTree> read_octree(const std::string& file);

/// Shared, loaded once per (file, threshold) and process; voxels() holds X_WM = identity (the
/// pose is the world's business).
std::shared_ptr<const VoxelMap> load_voxel_map(const ObstacleSpec& map);

/// Axis-aligned bounds of a swept primitive in its frame.
Eigen::AlignedBox3d bounds(const SweptPrimitive& s);

}  // namespace tandem::geometry_detail
