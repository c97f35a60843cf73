// One layer of the footprint field: the distance transform, the conservative lookup and the
// process-wide cache (layer_grid.hpp).

#include "route/layer_grid.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <list>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>

namespace tandem::route_detail {
namespace {

/// Stands for "no obstacle in this layer" (beyond any footprint).
constexpr float kFar = 1e9f;
/// Layers kept by the cache: a sweep plans many tasks on one scene, a service a few scenes.
constexpr size_t kCachedLayers = 8;

void write_matrix(std::ostringstream& key, const Eigen::Isometry3d& X) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) key << X.matrix()(r, c) << ',';
}

/// Everything a layer depends on, as text.
std::string cache_key(const SceneModel& scene, const LayerRequest& q) {
  std::ostringstream key;
  key.precision(17);
  key << q.z_min_m << ',' << q.z_max_m << ',' << q.bounds_m.transpose() << ',' << q.cell_m << ',' << q.unknown_is_free << ';';
  for (const ObstacleSpec& o : scene.obstacles) {
    if (o.type == ObstacleSpec::Type::kOctomap) {
      std::error_code ec;
      key << "map," << std::filesystem::absolute(o.octomap_file, ec).lexically_normal().string() << ','
          << o.occupancy_threshold << ',' << o.occupancy_min_z_m << ',' << o.occupancy_max_z_m << ',';
      write_matrix(key, o.X_WM);
    } else {
      const GeometrySpec& g = o.geometry;
      key << "geometry," << static_cast<int>(g.type) << ',' << g.size_m.transpose() << ',' << g.radius_m << ','
          << g.length_m << ',' << g.mesh_file << ',' << g.mesh_scale.transpose() << ',' << static_cast<int>(g.proxy) << ',';
      write_matrix(key, g.X_BG);
    }
    key << ';';
  }
  return key.str();
}

std::shared_ptr<LayerGrid> build_layer(const SceneModel& scene, SceneMaps& maps, const LayerRequest& q) {
  const auto t0 = std::chrono::steady_clock::now();
  auto layer = std::make_shared<LayerGrid>();
  layer->z_min_m = q.z_min_m;
  layer->z_max_m = q.z_max_m;
  layer->cell_m = q.cell_m;
  // Origin on a multiple of the cell, so that map voxels (edges on multiples of their
  // resolution) nest in the cells when the cell divides the resolution.
  layer->origin_W = Eigen::Vector2d(std::floor(q.bounds_m[0] / q.cell_m), std::floor(q.bounds_m[2] / q.cell_m)) * q.cell_m;
  layer->nx = std::max(2, static_cast<int>(std::ceil((q.bounds_m[1] - layer->origin_W.x()) / q.cell_m)));
  layer->ny = std::max(2, static_cast<int>(std::ceil((q.bounds_m[3] - layer->origin_W.y()) / q.cell_m)));
  bool any_map = false;
  for (const ObstacleSpec& o : scene.obstacles) any_map = any_map || o.type == ObstacleSpec::Type::kOctomap;
  layer->outside_occupied = any_map && !q.unknown_is_free;

  const std::vector<unsigned char> state = rasterise_layer(scene, maps, q, layer->nx, layer->ny, layer->origin_W);
  layer->occupied.resize(state.size());
  cv::Mat free_mask(layer->ny, layer->nx, CV_8U);
  size_t occupied_cells = 0;
  for (int j = 0; j < layer->ny; ++j)
    for (int i = 0; i < layer->nx; ++i) {
      const size_t k = static_cast<size_t>(j) * layer->nx + i;
      layer->occupied[k] = state[k] == kOccupied;
      occupied_cells += layer->occupied[k];
      free_mask.at<unsigned char>(j, i) = layer->occupied[k] ? 0 : 255;
    }
  layer->distance_m.assign(state.size(), kFar);
  if (occupied_cells > 0) {
    // Exact Euclidean distance transform (DIST_MASK_PRECISE: Felzenszwalb and Huttenlocher), in
    // cells from each cell's centre to the nearest occupied cell's centre.
    cv::Mat distance;
    cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    for (int j = 0; j < layer->ny; ++j)
      for (int i = 0; i < layer->nx; ++i)
        layer->distance_m[static_cast<size_t>(j) * layer->nx + i] = distance.at<float>(j, i) * static_cast<float>(q.cell_m);
  }
  layer->build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return layer;
}

}  // namespace

double LayerGrid::lower_bound(const Eigen::Vector2d& p_W) const {
  const double fx = (p_W.x() - origin_W.x()) / cell_m - 0.5;
  const double fy = (p_W.y() - origin_W.y()) / cell_m - 0.5;
  // The four centres around p (the nearest four when p lies beyond the border centres).
  const int ix = std::clamp(static_cast<int>(std::floor(fx)), 0, nx - 2);
  const int iy = std::clamp(static_cast<int>(std::floor(fy)), 0, ny - 2);
  // Each centre c gives D(p) >= D(c) - |p - c| (D is 1-Lipschitz), wherever p is.
  double best = -1e300;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      const double dx = (fx - (ix + a)) * cell_m, dy = (fy - (iy + b)) * cell_m;
      best = std::max(best, distance_m[static_cast<size_t>(iy + b) * nx + (ix + a)] - std::sqrt(dx * dx + dy * dy));
    }
  // From the nearest occupied centre to its square: at most half a cell's diagonal.
  const double inside = best - cell_m * M_SQRT1_2;
  const double gap_x = std::max({0.0, -fx, fx - (nx - 1)}) * cell_m, gap_y = std::max({0.0, -fy, fy - (ny - 1)}) * cell_m;
  if (gap_x == 0.0 && gap_y == 0.0) return inside;
  // Beyond the border centres: unknown space taken as occupied, or (no such space) every
  // obstacle lies in the grid's cells, at least the gap minus half a cell's diagonal away.
  const double gap = std::hypot(gap_x, gap_y);
  if (outside_occupied) return -gap - cell_m;
  return std::max(inside, gap - cell_m * M_SQRT1_2);
}

std::shared_ptr<const LayerGrid> layer_for(const SceneModel& scene, SceneMaps& maps, const LayerRequest& request,
                                          bool& built) {
  static std::mutex mutex;
  static std::list<std::pair<std::string, std::shared_ptr<const LayerGrid>>> recent;
  const std::string key = cache_key(scene, request);
  built = false;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto it = recent.begin(); it != recent.end(); ++it)
      if (it->first == key) {
        recent.splice(recent.begin(), recent, it);
        return recent.front().second;
      }
  }
  std::shared_ptr<const LayerGrid> layer = build_layer(scene, maps, request);  // outside the lock: may take a while
  built = true;
  std::lock_guard<std::mutex> lock(mutex);
  recent.emplace_front(key, layer);
  if (recent.size() > kCachedLayers) recent.pop_back();
  return layer;
}

}  // namespace tandem::route_detail
