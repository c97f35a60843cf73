// The footprint field: layers per merged height range, and the footprint queries
// (footprint_field.hpp).

#include <tandem/route/footprint_field.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "route/layer_grid.hpp"
#include "core/numbers.hpp"

namespace tandem {
namespace {


/// Height ranges of the elements, overlapping ones merged (a merged layer holds every obstacle
/// of both ranges: conservative for both).
std::vector<std::pair<double, double>> merged_heights(const Footprint& fp) {
  std::vector<std::pair<double, double>> ranges;
  for (const FootprintElement& e : fp.elements) ranges.emplace_back(e.z_min_m, e.z_max_m);
  std::sort(ranges.begin(), ranges.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& r : ranges) {
    if (!merged.empty() && r.first <= merged.back().second) merged.back().second = std::max(merged.back().second, r.second);
    else merged.push_back(r);
  }
  return merged;
}

}  // namespace

FootprintField::FootprintField(const SceneModel& scene, Footprint footprint) : footprint_(std::move(footprint)) {
  const RouteSettings& route = scene.task.route;
  route_detail::SceneMaps scene_maps(scene);
  Eigen::Vector4d maps, obstacles;
  has_map_ = scene_maps.extent(maps);
  if (has_map_) map_bounds_m_ = maps;
  const bool has_obstacles = route_detail::obstacle_extent(scene, obstacles);
  if ((!has_map_ && !has_obstacles) || footprint_.elements.empty()) return;  // nothing to be near
  Eigen::Vector4d extent = has_map_ ? maps : obstacles;
  if (has_map_ && has_obstacles) extent << std::min(maps[0], obstacles[0]), std::max(maps[1], obstacles[1]),
                                           std::min(maps[2], obstacles[2]), std::max(maps[3], obstacles[3]);
  if (route.bounds_m) extent << std::min(extent[0], (*route.bounds_m)[0]), std::max(extent[1], (*route.bounds_m)[1]),
                                std::min(extent[2], (*route.bounds_m)[2]), std::max(extent[3], (*route.bounds_m)[3]);
  // Room for the whole footprint around every object position inside the extent.
  const double pad = footprint_.reach_m + 2.0 * route.cell_m;
  extent += Eigen::Vector4d(-pad, pad, -pad, pad);

  const std::vector<std::pair<double, double>> heights = merged_heights(footprint_);
  for (const auto& [z0, z1] : heights) {
    route_detail::LayerRequest request;
    request.z_min_m = z0;
    request.z_max_m = z1;
    request.bounds_m = extent;
    request.cell_m = route.cell_m;
    request.unknown_is_free = route.unknown_is_free;
    bool built = false;
    layers_.push_back(route_detail::layer_for(scene, scene_maps, request, built));
    if (built) build_time_s_ += layers_.back()->build_time_s;
  }
  for (const FootprintElement& e : footprint_.elements) {
    int layer = 0;
    while (!(e.z_min_m >= heights[layer].first && e.z_max_m <= heights[layer].second)) ++layer;
    element_layer_.push_back(layer);
    // Samples along a segment at most one cell apart: the capsule's bound loses half a spacing.
    element_step_m_.push_back(route.cell_m);
  }
}

FootprintField::~FootprintField() = default;
FootprintField::FootprintField(FootprintField&&) noexcept = default;

double FootprintField::element_clearance(int element, double c, double s, const Eigen::Vector2d& t,
                                         double stop_below) const {
  const FootprintElement& e = footprint_.elements[element];
  const route_detail::LayerGrid& grid = *layers_[element_layer_[element]];
  const Eigen::Vector2d p0 = t + Eigen::Vector2d(c * e.p0_O.x() - s * e.p0_O.y(), s * e.p0_O.x() + c * e.p0_O.y());
  const Eigen::Vector2d p1 = t + Eigen::Vector2d(c * e.p1_O.x() - s * e.p1_O.y(), s * e.p1_O.x() + c * e.p1_O.y());
  const double length = (p1 - p0).norm();
  if (length == 0.0) return grid.lower_bound(p0) - e.radius_m;
  // Every point of the segment is within length / 2 of its middle.
  const double whole = grid.lower_bound(0.5 * (p0 + p1)) - 0.5 * length - e.radius_m;
  if (whole >= stop_below) return whole;
  const int n = static_cast<int>(std::ceil(length / element_step_m_[element]));
  double nearest = kInfinity;
  for (int k = 0; k <= n; ++k) nearest = std::min(nearest, grid.lower_bound(p0 + (static_cast<double>(k) / n) * (p1 - p0)));
  // Between two samples a point is within half their spacing of one of them.
  return std::max(whole, nearest - 0.5 * length / n - e.radius_m);
}

double FootprintField::clearance(const Eigen::Vector3d& pose_W, double cap_m) const {
  ++queries_;
  if (layers_.empty()) return cap_m;
  const double c = std::cos(pose_W.z()), s = std::sin(pose_W.z());
  double least = cap_m;
  for (int e = 0; e < static_cast<int>(footprint_.elements.size()); ++e)
    least = std::min(least, element_clearance(e, c, s, pose_W.head<2>(), cap_m));
  return least;
}

bool FootprintField::clear(const Eigen::Vector3d& pose_W, double min_m) const {
  ++queries_;
  if (layers_.empty()) return true;
  const double c = std::cos(pose_W.z()), s = std::sin(pose_W.z());
  for (int e = 0; e < static_cast<int>(footprint_.elements.size()); ++e)
    if (element_clearance(e, c, s, pose_W.head<2>(), min_m) < min_m) return false;
  return true;
}

int FootprintField::worst_element(const Eigen::Vector3d& pose_W) const {
  if (layers_.empty()) return footprint_.elements.empty() ? -1 : 0;
  const double c = std::cos(pose_W.z()), s = std::sin(pose_W.z());
  int worst = 0;
  double least = kInfinity;
  for (int e = 0; e < static_cast<int>(footprint_.elements.size()); ++e) {
    const double d = element_clearance(e, c, s, pose_W.head<2>(), kInfinity);
    if (d < least) {
      least = d;
      worst = e;
    }
  }
  return worst;
}

double FootprintField::point_distance(int layer, const Eigen::Vector2d& p_W) const {
  return layers_.empty() ? kInfinity : layers_.at(layer)->lower_bound(p_W);
}

Eigen::Vector4d FootprintField::grid_bounds_m() const {
  if (layers_.empty()) return Eigen::Vector4d::Zero();
  const route_detail::LayerGrid& g = *layers_.front();
  return {g.origin_W.x(), g.origin_W.x() + g.nx * g.cell_m, g.origin_W.y(), g.origin_W.y() + g.ny * g.cell_m};
}

FieldLayerView FootprintField::layer(int index) const {
  const route_detail::LayerGrid& g = *layers_.at(index);
  return {g.z_min_m, g.z_max_m, g.origin_W, g.cell_m, g.nx, g.ny, g.distance_m.data(), g.occupied.data()};
}

}  // namespace tandem
