#pragma once
/// @file
/// 2.5D distance fields of a scene's static geometry, for the footprint of the formation
/// (design.md, "Routes"). One 2D grid per height layer: the layers are the merged height ranges
/// of the footprint elements, and a layer holds every map voxel and every static obstacle whose
/// height range overlaps it. Each grid is an exact Euclidean distance transform (OpenCV) of its
/// occupied cells, built once per scene and shared by every route of that scene in the process.
///
/// Cells: a cell is occupied when an occupied map voxel (in the map's height band) or an obstacle
/// touches its square; free when a free map voxel covers its centre and nothing occupies it;
/// unknown otherwise, and unknown cells count as occupied unless `task.route.unknown` is `free`
/// (a scene without maps has no unknown space). The queries are conservative: the distance from
/// a point to the obstacles is never larger than the true distance to the occupied cells' squares,
/// and smaller by at most 1.42 cells.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/route/footprint.hpp>

namespace tandem {

namespace route_detail {
struct LayerGrid;
}

/// Read-only view of one layer (drawing, tests).
struct FieldLayerView {
  double z_min_m = 0.0, z_max_m = 0.0;   ///< heights the layer covers, m
  Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();  ///< lower-left corner of cell (0, 0) in W, m
  double cell_m = 0.0;
  int nx = 0, ny = 0;
  const float* distance_m = nullptr;     ///< nx * ny, row-major from y = origin: centre-to-centre distance to the nearest occupied cell
  const unsigned char* occupied = nullptr;  ///< nx * ny, 1 = occupied (including unknown counted as occupied)
};

class FootprintField {
 public:
  /// Builds (or takes from the process-wide cache) the layers of `scene`'s maps and static
  /// obstacles for the heights of `footprint`.
  /// @throws Error when a map or mesh cannot be read.
  FootprintField(const SceneModel& scene, Footprint footprint);
  ~FootprintField();
  FootprintField(FootprintField&&) noexcept;

  /// A lower bound of the distance between the footprint at object pose (x, y, phi) in W and the
  /// obstacles, m; zero or negative where they may touch. Bounds at or above `cap_m` may come
  /// back as any value >= cap_m (cheaper: an element whose quick bound passes is not sampled).
  double clearance(const Eigen::Vector3d& pose_W, double cap_m = std::numeric_limits<double>::infinity()) const;
  /// clearance(pose_W) >= min_m, stopping at the first element that fails (faster).
  bool clear(const Eigen::Vector3d& pose_W, double min_m) const;
  /// Index into footprint().elements of the element with the least clearance at pose_W.
  int worst_element(const Eigen::Vector3d& pose_W) const;

  /// Lower bound of the distance from the point p_W to the obstacles of layer `layer`, m.
  double point_distance(int layer, const Eigen::Vector2d& p_W) const;

  const Footprint& footprint() const { return footprint_; }
  /// Extent of the grids in W: (x0, x1, y0, y1), m.
  Eigen::Vector4d grid_bounds_m() const;
  /// Extent of the scene's maps in W (x0, x1, y0, y1), if it has any.
  bool has_map() const { return has_map_; }
  Eigen::Vector4d map_bounds_m() const { return map_bounds_m_; }
  int layer_count() const { return static_cast<int>(layers_.size()); }
  /// The layer footprint element `element` is checked against.
  int element_layer(int element) const { return element_layer_.at(element); }
  FieldLayerView layer(int index) const;
  /// Time spent building the layers in this call, s (0 when all came from the cache).
  double build_time_s() const { return build_time_s_; }
  /// Calls of clearance() and clear() so far (statistics).
  long queries() const { return queries_; }

 private:
  double element_clearance(int element, double c, double s, const Eigen::Vector2d& t, double stop_below) const;

  Footprint footprint_;
  std::vector<std::shared_ptr<const route_detail::LayerGrid>> layers_;
  std::vector<int> element_layer_;   ///< layer index of each footprint element
  std::vector<double> element_step_m_;  ///< sample spacing along each element's segment
  bool has_map_ = false;
  Eigen::Vector4d map_bounds_m_ = Eigen::Vector4d::Zero();
  double build_time_s_ = 0.0;
  mutable long queries_ = 0;
};

}  // namespace tandem
