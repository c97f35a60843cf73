#pragma once
/// @file
/// OctoMap files (.bt binary, .ot full) as static obstacles. OctoMap and FCL types stay in
/// src/geometry; this header gives the occupied voxels as plain data (tests, visualisation).

#include <Eigen/Core>
#include <string>
#include <vector>

#include <tandem/model/geometry_spec.hpp>

namespace tandem {

/// The occupied leaves of a map: axis-aligned cubes in the map frame M (metres). Pruned leaves
/// stay whole (a cube of 2^k times the resolution).
struct OccupiedVoxels {
  double resolution_m = 0.0;                  ///< finest voxel edge length
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  ///< pose of the map frame in W
  std::vector<Eigen::Vector3d> centres_M;     ///< cube centres in M
  std::vector<double> sizes_m;                ///< cube edge lengths
};

/// Reads `map.octomap_file` and keeps the leaves whose occupancy probability is at least
/// `map.occupancy_threshold` and whose centre lies in [occupancy_min_z_m, occupancy_max_z_m]
/// (map frame).
/// @throws Error naming the file when it is missing or unreadable, not an occupancy OcTree,
///         when the threshold is not in (0, 1), or when no voxel is occupied (FCL crashes on
///         empty octrees, docs/design.md, "FCL, OctoMap and assimp"), or when the z range is inverted.
OccupiedVoxels load_occupied_voxels(const ObstacleSpec& map);

}  // namespace tandem
