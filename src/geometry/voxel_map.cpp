// OctoMap loading and the voxel bucket grid.

#include "geometry/voxel_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <tandem/core/error.hpp>

namespace tandem {
namespace geometry_detail {

std::shared_ptr<octomap::OcTree> read_octree(const std::string& file) {
  std::error_code ec;
  throw_unless(std::filesystem::is_regular_file(file, ec), file + ": octomap file not found");
  throw_unless(std::filesystem::file_size(file, ec) > 0 && !ec, file + ": octomap file is empty");
  const std::string ext = std::filesystem::path(file).extension().string();
  if (ext == ".bt") {
    auto tree = std::make_shared<octomap::OcTree>(0.1);
    throw_unless(tree->readBinary(file) && tree->getResolution() > 0.0,
                 file + ": cannot read the binary OctoMap (.bt)");
    return tree;
  }
  throw_unless(ext == ".ot", file + ": octomap file: expected extension .bt or .ot, got '" +
                                 ext + "'");
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(file));
  throw_unless(any != nullptr, file + ": cannot read the OctoMap (.ot)");
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  throw_unless(tree != nullptr, file + ": expected an occupancy OcTree, got '" +
                                    any->getTreeType() + "'");
  any.release();
  return std::shared_ptr<octomap::OcTree>(tree);
}

}  // namespace geometry_detail

namespace {

using geometry_detail::read_octree;

// A copy of `tree` without the occupied leaves whose centre lies outside [min_z, max_z] (map
// frame), so that the FCL octree and the voxel grid both see the cropped map. (OcTree::deleteNode
// trips an assertion of OctoMap 1.9 on pruned trees, so the kept leaves are copied instead; a
// pruned leaf is copied as its finest voxels and the copy pruned again.)
std::shared_ptr<octomap::OcTree> cropped_to_height_band(const octomap::OcTree& tree, double min_z,
                                                        double max_z) {
  auto kept = std::make_shared<octomap::OcTree>(tree.getResolution());
  kept->setOccupancyThres(tree.getOccupancyThres());
  kept->setClampingThresMin(tree.getClampingThresMin());
  kept->setClampingThresMax(tree.getClampingThresMax());
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const double z = it.getZ();
    if (!tree.isNodeOccupied(*it) || z < min_z || z > max_z) continue;
    const int span = 1 << (max_depth - it.getDepth());  // finest voxels per edge
    const octomap::OcTreeKey base = tree.coordToKey(it.getX() - 0.5 * it.getSize() + 0.5 * tree.getResolution(),
                                                    it.getY() - 0.5 * it.getSize() + 0.5 * tree.getResolution(),
                                                    z - 0.5 * it.getSize() + 0.5 * tree.getResolution());
    for (int i = 0; i < span; ++i)
      for (int j = 0; j < span; ++j)
        for (int k = 0; k < span; ++k)
          kept->setNodeValue(octomap::OcTreeKey(base[0] + i, base[1] + j, base[2] + k), it->getLogOdds(), true);
  }
  kept->updateInnerOccupancy();
  kept->prune();
  return kept;
}

/// The thresholded (and cropped) tree of a map as read from its file, read at most once per
/// process while the file keeps its size and modification time: a plan reads the map when its
/// scene is loaded and again for its collision world (measured on the geb079 route sweep: two
/// reads per process, 1.4% of task 54's CPU time planned alone). The last few are kept.
std::shared_ptr<const octomap::OcTree> read_thresholded_uncached(const ObstacleSpec& map);

std::shared_ptr<const octomap::OcTree> read_thresholded(const ObstacleSpec& map) {
  constexpr size_t kKeptMaps = 4;
  using Key = std::tuple<std::string, std::uintmax_t, std::filesystem::file_time_type::rep, double, double, double>;
  static std::mutex mutex;
  static std::vector<std::pair<Key, std::shared_ptr<const octomap::OcTree>>> kept;  // the most recent last
  std::error_code size_ec, time_ec;
  const std::uintmax_t size = std::filesystem::file_size(map.octomap_file, size_ec);
  const auto written = std::filesystem::last_write_time(map.octomap_file, time_ec);
  if (size_ec || time_ec) return read_thresholded_uncached(map);  // its errors are the reader's
  const Key key{std::filesystem::absolute(map.octomap_file).lexically_normal().string(), size,
                written.time_since_epoch().count(), map.occupancy_threshold, map.occupancy_min_z_m, map.occupancy_max_z_m};
  {
    std::lock_guard lock(mutex);
    for (auto it = kept.begin(); it != kept.end(); ++it) {
      if (it->first != key) continue;
      std::rotate(it, it + 1, kept.end());
      return kept.back().second;
    }
  }
  std::shared_ptr<const octomap::OcTree> tree = read_thresholded_uncached(map);
  std::lock_guard lock(mutex);
  kept.emplace_back(key, tree);
  if (kept.size() > kKeptMaps) kept.erase(kept.begin());
  return tree;
}

std::shared_ptr<const octomap::OcTree> read_thresholded_uncached(const ObstacleSpec& map) {
  throw_unless(map.occupancy_threshold > 0.0 && map.occupancy_threshold < 1.0,
               map.octomap_file + ": occupancy_threshold: expected a number in (0, 1), got " +
                   std::to_string(map.occupancy_threshold));
  throw_unless(!(map.occupancy_min_z_m > map.occupancy_max_z_m) && !std::isnan(map.occupancy_min_z_m) &&
                   !std::isnan(map.occupancy_max_z_m),
               map.octomap_file + ": occupancy z range: expected lo <= hi, got [" +
                   std::to_string(map.occupancy_min_z_m) + ", " + std::to_string(map.occupancy_max_z_m) + "]");
  auto tree = read_octree(map.octomap_file);
  tree->setOccupancyThres(map.occupancy_threshold);
  if (!map.has_height_band()) return tree;
  return cropped_to_height_band(*tree, map.occupancy_min_z_m, map.occupancy_max_z_m);
}

std::string height_band_text(const ObstacleSpec& map) {
  if (!map.has_height_band()) return "";
  return " with its centre at z in [" + std::to_string(map.occupancy_min_z_m) + ", " +
         std::to_string(map.occupancy_max_z_m) + "] m";
}

OccupiedVoxels occupied_leaves(const octomap::OcTree& tree, const ObstacleSpec& map) {
  OccupiedVoxels v;
  v.resolution_m = tree.getResolution();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    v.centres_M.emplace_back(c.x(), c.y(), c.z());
    v.sizes_m.push_back(it.getSize());
  }
  throw_unless(!v.centres_M.empty(),
               map.octomap_file + ": the map has no voxel with occupancy >= " +
                   std::to_string(map.occupancy_threshold) + height_band_text(map) +
                   " (an empty map is not an obstacle)");
  return v;
}

}  // namespace

OccupiedVoxels load_occupied_voxels(const ObstacleSpec& map) {
  OccupiedVoxels v = occupied_leaves(*read_thresholded(map), map);
  v.X_WM = map.X_WM;
  return v;
}

namespace geometry_detail {

Eigen::AlignedBox3d bounds(const SweptPrimitive& s) {
  Eigen::AlignedBox3d b;
  if (s.core == SweptPrimitive::Core::kBox) {
    const Eigen::Vector3d e = s.box.X_FB.linear().cwiseAbs() * s.box.half;
    b.extend(s.box.X_FB.translation() - e);
    b.extend(s.box.X_FB.translation() + e);
  } else {
    b.extend(s.p0_F);
    b.extend(s.p1_F);
  }
  return {b.min().array() - s.radius, b.max().array() + s.radius};
}

namespace {

/// The squared gap between an axis-aligned box and the cube of centre c and half edge h (0 when
/// they overlap): a lower bound of the squared distance of anything inside the box to the cube.
double box_gap_squared(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& c, double h) {
  const Eigen::Array3d gap = ((box.min().array() - c.array() - h).max(c.array() - h - box.max().array())).max(0.0);
  return gap.matrix().squaredNorm();
}

}  // namespace

VoxelMap::VoxelMap(const ObstacleSpec& map) {
  const std::shared_ptr<const octomap::OcTree> tree = read_thresholded(map);
  voxels_ = occupied_leaves(*tree, map);
  // fcl::OcTree reads the occupancy threshold from the octomap tree when it is built.
  fcl_octree_ = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(tree));
  fcl_octree_->computeLocalAABB();
  cell_size_m_ = std::max(0.25, 4.0 * voxels_.resolution_m);
  first_cell_.setConstant(std::numeric_limits<int>::max());
  last_cell_.setConstant(std::numeric_limits<int>::min());
  for (int i = 0; i < static_cast<int>(voxels_.centres_M.size()); ++i) {
    const double h = 0.5 * voxels_.sizes_m[i];
    const Eigen::Vector3i lo = ((voxels_.centres_M[i].array() - h) / cell_size_m_).floor().cast<int>();
    const Eigen::Vector3i hi = ((voxels_.centres_M[i].array() + h) / cell_size_m_).floor().cast<int>();
    first_cell_ = first_cell_.cwiseMin(lo);
    last_cell_ = last_cell_.cwiseMax(hi);
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) cells_[cell_key({x, y, z})].push_back(i);
  }
}

std::uint64_t VoxelMap::cell_key(const Eigen::Vector3i& cell) const {
  constexpr std::int64_t kOffset = 1 << 20;  // cells of >= 0.25 m: +-262 km
  const auto u = [](int c) { return static_cast<std::uint64_t>(c + kOffset) & 0x1FFFFF; };
  return (u(cell.x()) << 42) | (u(cell.y()) << 21) | u(cell.z());
}

void VoxelMap::fill_candidates(const Eigen::AlignedBox3d& region_M, std::vector<int>& out) const {
  out.clear();
  const Eigen::Vector3i lo = (region_M.min().array() / cell_size_m_).floor().cast<int>();
  const Eigen::Vector3i hi = (region_M.max().array() / cell_size_m_).floor().cast<int>();
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const auto it = cells_.find(cell_key({x, y, z}));
        if (it == cells_.end()) continue;
        for (int i : it->second) {
          const double h = 0.5 * voxels_.sizes_m[i];
          const Eigen::AlignedBox3d cube(voxels_.centres_M[i].array() - h,
                                         voxels_.centres_M[i].array() + h);
          if (cube.intersects(region_M)) out.push_back(i);
        }
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::optional<Witness> VoxelMap::nearest(const SweptPrimitive& proxy_M, double seed_m,
                                         VoxelQueryCache& cache) const {
  constexpr double kCacheMargin = 0.25;  // m of slack around the query box
  Eigen::AlignedBox3d query = bounds(proxy_M);
  query = Eigen::AlignedBox3d(query.min().array() - seed_m, query.max().array() + seed_m);
  // Refill when the body left the cached region, or when the region is far larger than needed
  // (after an all_pairs search with a large radius).
  const bool oversized = !cache.region_M.isEmpty() &&
                         (cache.region_M.sizes() - query.sizes()).maxCoeff() > 4.0 * kCacheMargin;
  if (cache.region_M.isEmpty() || !cache.region_M.contains(query) || oversized) {
    cache.region_M = Eigen::AlignedBox3d(query.min().array() - kCacheMargin,
                                         query.max().array() + kCacheMargin);
    fill_candidates(cache.region_M, cache.candidates);
    ++cache.refills;
  }
  // Pass 1: a cheap lower bound per cube, the larger of (distance from the cube centre to the
  // proxy core minus both radii) and (the gap between the proxy's and the cube's bounding boxes).
  const Eigen::AlignedBox3d proxy_box = bounds(proxy_M);
  const std::size_t n = cache.candidates.size();
  cache.lower_bounds.resize(n);
  std::size_t first = n;
  for (std::size_t k = 0; k < n; ++k) {
    const int i = cache.candidates[k];
    const Eigen::Vector3d& c = voxels_.centres_M[i];
    const double h = 0.5 * voxels_.sizes_m[i];
    double& bound = cache.lower_bounds[k];
    const double gap_squared = box_gap_squared(proxy_box, c, h);
    if (gap_squared >= seed_m * seed_m) {  // most of the cached region: outside the query box
      bound = std::numeric_limits<double>::infinity();
      continue;
    }
    bound = std::max(centre_lower_bound(i, proxy_M), std::sqrt(gap_squared));
    if (first == n || cache.lower_bounds[k] < cache.lower_bounds[first]) first = k;
  }
  // Pass 2: exact distances, the most promising cube first so that the rest prune well. Cubes
  // are numbered in the order they are measured, so of equal distances the first measured stays.
  OrderedNearest nearest{seed_m, -1, std::nullopt, -1};
  long measured = 0;
  const auto try_cube = [&](std::size_t k) {
    const RingCandidate c{cache.lower_bounds[k], measured++, cache.candidates[k]};
    if (nearest.may_improve(c.lower, c.visit)) try_ordered(c, proxy_M, nearest);
  };
  if (first < n) try_cube(first);
  for (std::size_t k = 0; k < n && nearest.best > 0.0; ++k)
    if (k != first) try_cube(k);
  return nearest.found;
}

void VoxelMap::gather_cell(const Eigen::Vector3i& cell, const Eigen::AlignedBox3d& proxy_box, double best,
                           long& visit, std::vector<RingCandidate>& ring) const {
  const auto it = cells_.find(cell_key(cell));
  if (it == cells_.end()) return;
  for (int i : it->second) {
    ++visit;
    const double gap_squared = box_gap_squared(proxy_box, voxels_.centres_M[i], 0.5 * voxels_.sizes_m[i]);
    if (gap_squared <= best * best) ring.push_back({std::sqrt(gap_squared), visit, i});
  }
}

void VoxelMap::search_ring(std::vector<RingCandidate>& ring, const SweptPrimitive& proxy_M,
                           OrderedNearest& nearest) const {
  if (ring.empty()) return;
  std::size_t first = 0;
  for (std::size_t k = 1; k < ring.size(); ++k)
    if (ring[k].lower < ring[first].lower) first = k;
  if (nearest.may_improve(ring[first].lower, ring[first].visit)) try_ordered(ring[first], proxy_M, nearest);
  for (std::size_t k = 0; k < ring.size(); ++k) {  // (at best 0 too: the first-visited contact)
    RingCandidate& c = ring[k];
    if (k == first || !nearest.may_improve(c.lower, c.visit)) continue;
    c.lower = std::max(c.lower, centre_lower_bound(c.voxel, proxy_M));
    if (nearest.may_improve(c.lower, c.visit)) try_ordered(c, proxy_M, nearest);
  }
}

void VoxelMap::try_ordered(const RingCandidate& c, const SweptPrimitive& proxy_M, OrderedNearest& nearest) const {
  SweptPrimitive cube;
  cube.core = SweptPrimitive::Core::kBox;
  cube.box.X_FB.translation() = voxels_.centres_M[c.voxel];
  cube.box.half.setConstant(0.5 * voxels_.sizes_m[c.voxel]);
  if (proxy_M.core == SweptPrimitive::Core::kBox && !nearest.may_improve(box_box_separation(proxy_M.box, cube.box), c.visit))
    return;
  const Witness w = swept_distance(proxy_M, cube);
  if (w.distance < nearest.best || (w.distance == nearest.best && c.visit < nearest.best_visit)) {
    nearest.best = w.distance;
    nearest.best_visit = c.visit;
    nearest.best_voxel = c.voxel;
    nearest.found = w;
  }
}

double VoxelMap::centre_lower_bound(int i, const SweptPrimitive& proxy_M) const {
  const Eigen::Vector3d& c = voxels_.centres_M[i];
  const double centre_distance = proxy_M.core == SweptPrimitive::Core::kBox
                                     ? point_box_distance(c, proxy_M.box).distance
                                     : segment_segment_distance(proxy_M.p0_F, proxy_M.p1_F, c, c).distance;
  return centre_distance - proxy_M.radius - std::sqrt(3.0) * (0.5 * voxels_.sizes_m[i]);
}

std::optional<Witness> VoxelMap::nearest_within(const SweptPrimitive& proxy_M, double radius_m,
                                                int* last_nearest) const {
  const Eigen::AlignedBox3d proxy_box = bounds(proxy_M);
  const Eigen::Vector3i lo = (proxy_box.min().array() / cell_size_m_).floor().cast<int>();
  const Eigen::Vector3i hi = (proxy_box.max().array() / cell_size_m_).floor().cast<int>();
  OrderedNearest nearest{radius_m, -1, std::nullopt, -1};
  // The hint is measured as if visited last: the search meets it again in its place and keeps
  // the first-visited cube of the least distance, as without the hint.
  constexpr long kUnvisited = std::numeric_limits<long>::max();
  if (last_nearest && *last_nearest >= 0 && *last_nearest < static_cast<int>(voxels_.centres_M.size()))
    try_ordered({0.0, kUnvisited, *last_nearest}, proxy_M, nearest);
  std::vector<RingCandidate> ring;
  long visit = 0;
  // Ring k: the cells at Chebyshev index distance k from [lo, hi]. Every point of such a cell is
  // more than (k - 1) cells from the proxy's bounds, so the rings stop there once that reaches best.
  // A contact (best 0) ends the search once a visited cube gave it: the hint's must be met again.
  for (int k = 0; (nearest.best > 0.0 || nearest.best_visit == kUnvisited) && (k == 0 || (k - 1) * cell_size_m_ < nearest.best);
       ++k) {
    const Eigen::Vector3i a = lo.array() - k, b = hi.array() + k;
    const Eigen::Vector3i from = a.cwiseMax(first_cell_), to = b.cwiseMin(last_cell_);
    const auto in_map_z = [&](int z) { return z >= first_cell_.z() && z <= last_cell_.z(); };
    ring.clear();
    for (int x = from.x(); x <= to.x(); ++x)
      for (int y = from.y(); y <= to.y(); ++y) {
        if (k == 0 || x == a.x() || x == b.x() || y == a.y() || y == b.y()) {
          for (int z = from.z(); z <= to.z(); ++z) gather_cell({x, y, z}, proxy_box, nearest.best, visit, ring);
          continue;
        }
        if (in_map_z(a.z())) gather_cell({x, y, a.z()}, proxy_box, nearest.best, visit, ring);
        if (in_map_z(b.z())) gather_cell({x, y, b.z()}, proxy_box, nearest.best, visit, ring);
      }
    search_ring(ring, proxy_M, nearest);
  }
  if (last_nearest) *last_nearest = nearest.best_voxel;
  return nearest.found;
}

std::shared_ptr<const VoxelMap> load_voxel_map(const ObstacleSpec& map) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, double, double, double>, std::weak_ptr<const VoxelMap>> cache;
  const auto key = std::make_tuple(std::filesystem::absolute(map.octomap_file).lexically_normal().string(),
                                   map.occupancy_threshold, map.occupancy_min_z_m, map.occupancy_max_z_m);
  std::lock_guard lock(mutex);
  if (auto hit = cache[key].lock()) return hit;
  auto loaded = std::make_shared<const VoxelMap>(map);
  cache[key] = loaded;
  return loaded;
}

}  // namespace geometry_detail
}  // namespace tandem
