#pragma once
// One height layer of the footprint field: an occupancy grid of the scene's static geometry and
// its exact Euclidean distance transform (footprint_field.hpp).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include <tandem/model/system_model.hpp>

namespace octomap {
class OcTree;
}

namespace tandem::route_detail {

/// Cell states while the grid is rasterised.
enum CellState : unsigned char { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// What a layer is built from; equal requests give the same layer (the cache key).
struct LayerRequest {
  double z_min_m = 0.0, z_max_m = 0.0;  ///< heights above the ground the layer covers
  Eigen::Vector4d bounds_m = Eigen::Vector4d::Zero();  ///< grid extent (x0, x1, y0, y1) in W
  double cell_m = 0.04;
  bool unknown_is_free = false;
};

struct LayerGrid {
  double z_min_m = 0.0, z_max_m = 0.0;
  Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();  ///< lower-left corner of cell (0, 0)
  double cell_m = 0.04;
  int nx = 0, ny = 0;
  std::vector<unsigned char> occupied;  ///< 1 = occupied or unknown-as-occupied
  std::vector<float> distance_m;        ///< centre to the nearest occupied centre, m (large if none)
  bool outside_occupied = false;        ///< points beyond the grid are unknown space taken as occupied
  double build_time_s = 0.0;

  /// Lower bound of the distance from p_W to the occupied cells' squares, m (<= 0 inside one).
  double lower_bound(const Eigen::Vector2d& p_W) const;
};

/// The scene's OctoMaps, each read at most once while this lives (a map is 0.5 M nodes to
/// allocate), and their extents, kept for the process.
class SceneMaps {
 public:
  explicit SceneMaps(const SceneModel& scene) : scene_(scene) {}
  /// The tree of obstacle `index` (an OctoMap), read on first use.
  /// @throws Error when it cannot be read.
  const octomap::OcTree& tree(size_t index);
  /// The union of the maps' bounding boxes in W, if the scene has maps.
  bool extent(Eigen::Vector4d& bounds_m);

 private:
  const SceneModel& scene_;
  std::vector<std::shared_ptr<octomap::OcTree>> trees_;
};

/// Rasterises the scene's maps and static obstacles into cell states (layer_raster.cpp).
/// @throws Error when a map or mesh cannot be read.
std::vector<unsigned char> rasterise_layer(const SceneModel& scene, SceneMaps& maps, const LayerRequest& request,
                                           int nx, int ny, const Eigen::Vector2d& origin_W);

/// The extent of the scene's static geometry obstacles in W, if any.
bool obstacle_extent(const SceneModel& scene, Eigen::Vector4d& bounds_m);

/// The layer for `request`, built once per process (a small cache of recent layers); `built`
/// says whether this call built it.
/// @throws Error as rasterise_layer.
std::shared_ptr<const LayerGrid> layer_for(const SceneModel& scene, SceneMaps& maps, const LayerRequest& request,
                                          bool& built);

}  // namespace tandem::route_detail
