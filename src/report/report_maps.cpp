// The map slice of the report: the occupied voxels of each OctoMap obstacle that overlap the
// height band of the moving bodies, within the region the plan covers.

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

#include <tandem/geometry/octomap.hpp>

#include "report/report_data.hpp"

namespace tandem::report {
namespace {

constexpr std::size_t kMaxMapSquares = 30000;

struct Band {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(const GeometrySpec& g, double plane_height_m) {
    const Outline o = outline(g, Eigen::Isometry3d::Identity());
    if (o.empty()) return;
    lo = std::min(lo, plane_height_m + o.z_lo);
    hi = std::max(hi, plane_height_m + o.z_hi);
  }
};

/// Lowest to highest point of the platform, link and object geometries ([0, 1] m without any).
Band moving_band(const SceneModel& scene) {
  Band band;
  for (const RobotModel& r : scene.robots) {
    band.add(r.platform.geometry, 0.0);
    for (const LinkModel& l : r.arm.links) band.add(l.geometry, r.arm.plane_height_m);
  }
  band.add(scene.object.geometry, scene.object.plane_height_m);
  if (!(band.lo <= band.hi)) band.lo = 0.0, band.hi = 1.0;
  return band;
}

struct Box2 {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity(), y1 = -std::numeric_limits<double>::infinity();
  void add(double x, double y) { x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y); }
  bool overlaps(double x, double y, double h) const { return x + h >= x0 && x - h <= x1 && y + h >= y0 && y - h <= y1; }
};

/// The platforms' and the object's paths, widened by the longest reach, half the object and 1 m.
Box2 plan_region(const ReportData& d) {
  Box2 crop;
  double reach = 0.0;
  for (const RobotTrack& r : d.robots) {
    double l = r.model->arm.base_offset_m + std::hypot(r.model->grasp.x_m, r.model->grasp.y_m);
    for (const P2& p : r.footprint_P) reach = std::max(reach, std::hypot(p[0], p[1]));
    for (const LinkModel& link : r.model->arm.links) l += link.length_m;
    reach = std::max(reach, l);
    for (std::size_t k = 0; k < r.x.size(); ++k) crop.add(r.x[k], r.y[k]);
  }
  double object = 0.0;
  for (const P2& p : d.object_footprint_O) object = std::max(object, std::hypot(p[0], p[1]));
  const double margin = reach + object + 1.0;
  crop.x0 -= margin, crop.x1 += margin, crop.y0 -= margin, crop.y1 += margin;
  return crop;
}

/// Very dense maps: merged into coarser cells so the SVG stays small. Returns the cell size.
double coarsen(std::vector<std::array<double, 3>>& squares, double resolution_m) {
  double cell = resolution_m;
  while (squares.size() > kMaxMapSquares) {
    cell *= 2.0;
    std::set<std::pair<long long, long long>> cells;
    for (const auto& s : squares) {
      const long long i0 = std::llround(std::floor((s[0] - 0.5 * s[2]) / cell + 1e-9));
      const long long i1 = std::llround(std::floor((s[0] + 0.5 * s[2]) / cell - 1e-9));
      const long long j0 = std::llround(std::floor((s[1] - 0.5 * s[2]) / cell + 1e-9));
      const long long j1 = std::llround(std::floor((s[1] + 0.5 * s[2]) / cell - 1e-9));
      for (long long i = i0; i <= i1; ++i)
        for (long long j = j0; j <= j1; ++j) cells.emplace(i, j);
    }
    squares.clear();
    for (const auto& [i, j] : cells) squares.push_back({(i + 0.5) * cell, (j + 0.5) * cell, cell});
  }
  return cell;
}

MapSlice map_slice(const ObstacleSpec& spec, const Band& band, const Box2& crop, std::vector<std::string>& notes) {
  const OccupiedVoxels v = load_occupied_voxels(spec);
  MapSlice slice;
  slice.name = spec.name;
  slice.file = spec.octomap_file;
  slice.z_lo = band.lo;
  slice.z_hi = band.hi;
  slice.X_WM = v.X_WM;
  slice.axis_aligned = v.X_WM.linear().isIdentity(1e-12);
  if (std::abs(v.X_WM.linear()(2, 2) - 1.0) > 1e-12)
    notes.push_back("map '" + spec.name + "' is tilted (roll or pitch): drawn with its yaw only");
  // Keys on a grid of half the finest voxel: cube centres of every level land on it; voxels
  // stacked in z are drawn once.
  std::set<std::tuple<long long, long long, long long>> seen;
  const double q = 0.5 * v.resolution_m;
  for (std::size_t i = 0; i < v.centres_M.size(); ++i) {
    const Eigen::Vector3d& c_M = v.centres_M[i];
    const Eigen::Vector3d c_W = v.X_WM * c_M;
    const double h = 0.5 * v.sizes_m[i];
    if (c_W.z() + h <= band.lo || c_W.z() - h >= band.hi || !crop.overlaps(c_W.x(), c_W.y(), h)) continue;
    if (seen.emplace(std::llround(c_M.x() / q), std::llround(c_M.y() / q), std::llround(v.sizes_m[i] / q)).second)
      slice.squares.push_back({c_M.x(), c_M.y(), v.sizes_m[i]});
  }
  const double cell = coarsen(slice.squares, v.resolution_m);
  if (cell > v.resolution_m) {
    std::ostringstream n;
    n << "map '" << spec.name << "' drawn on a " << cell << " m grid (finest voxel " << v.resolution_m << " m)";
    notes.push_back(n.str());
  }
  return slice;
}

}  // namespace

void add_map_slices(ReportData& d) {
  const Band band = moving_band(*d.scene);
  const Box2 crop = plan_region(d);
  for (const ObstacleSpec& o : d.scene->obstacles)
    if (o.type == ObstacleSpec::Type::kOctomap) d.maps.push_back(map_slice(o, band, crop, d.notes));
}

}  // namespace tandem::report
