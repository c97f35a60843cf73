// Rasterising maps and static obstacles into the cell states of one layer (layer_grid.hpp).

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "geometry/body_geometry.hpp"
#include "geometry/voxel_map.hpp"
#include "route/layer_grid.hpp"

namespace tandem::route_detail {
namespace {

/// The cells of one layer while they are marked.
struct Raster {
  const LayerRequest& request;
  int nx, ny;
  Eigen::Vector2d origin_W;
  std::vector<unsigned char>& state;

  Eigen::Vector2d centre(int ix, int iy) const {
    return origin_W + request.cell_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  /// Cell index range [i0, i1] x [j0, j1] of the cells that meet the box [lo, hi] (clamped).
  bool cell_range(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int& i0, int& i1, int& j0, int& j1) const {
    // A box edge on a cell edge (voxels nest in the cells) does not reach into the next cell.
    constexpr double kEdge = 1e-9;
    i0 = std::max(0, static_cast<int>(std::floor((lo.x() - origin_W.x()) / request.cell_m + kEdge)));
    j0 = std::max(0, static_cast<int>(std::floor((lo.y() - origin_W.y()) / request.cell_m + kEdge)));
    i1 = std::min(nx - 1, static_cast<int>(std::floor((hi.x() - origin_W.x()) / request.cell_m - kEdge)));
    j1 = std::min(ny - 1, static_cast<int>(std::floor((hi.y() - origin_W.y()) / request.cell_m - kEdge)));
    return i0 <= i1 && j0 <= j1;
  }
  void raise(int ix, int iy, CellState s) {
    unsigned char& c = state[static_cast<size_t>(iy) * nx + ix];
    c = std::max<unsigned char>(c, s);
  }
  bool overlaps_heights(double z0, double z1) const { return z1 > request.z_min_m && z0 < request.z_max_m; }
};

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Convex hull, counter-clockwise (Andrew's monotone chain); 1 or 2 points for degenerate input.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Distance from p to a convex polygon (counter-clockwise; 0 inside).
double polygon_distance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull) {
  if (hull.size() == 1) return (p - hull[0]).norm();
  bool inside = hull.size() >= 3;
  double d = 1e300;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) < 0) inside = false;
    d = std::min(d, point_segment_distance(p, a, b));
  }
  return inside ? 0.0 : d;
}

/// Marks occupied every cell whose square meets the convex hull of `points` inflated by `radius`.
void mark_convex(Raster& r, const std::vector<Eigen::Vector2d>& points, double radius) {
  const std::vector<Eigen::Vector2d> hull = convex_hull(points);
  Eigen::Vector2d lo = hull[0], hi = hull[0];
  for (const auto& p : hull) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double reach = radius + r.request.cell_m * M_SQRT1_2;  // a cell's square lies within this of its centre
  int i0, i1, j0, j1;
  if (!r.cell_range(lo.array() - reach, hi.array() + reach, i0, i1, j0, j1)) return;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (polygon_distance(r.centre(i, j), hull) <= reach) r.raise(i, j, kOccupied);
}

void mark_mesh_obstacle(Raster& r, const TriangleMesh& mesh, const Eigen::Isometry3d& X_WG) {
  std::vector<Eigen::Vector3d> v_W;
  v_W.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) v_W.push_back(X_WG * v);
  for (const Eigen::Vector3i& t : mesh.triangles) {  // each triangle where its own heights meet the layer
    const double z0 = std::min({v_W[t[0]].z(), v_W[t[1]].z(), v_W[t[2]].z()});
    const double z1 = std::max({v_W[t[0]].z(), v_W[t[1]].z(), v_W[t[2]].z()});
    if (!r.overlaps_heights(z0, z1) && !(z0 == z1 && z0 >= r.request.z_min_m && z0 <= r.request.z_max_m)) continue;
    mark_convex(r, {v_W[t[0]].head<2>(), v_W[t[1]].head<2>(), v_W[t[2]].head<2>()}, 0.0);
  }
}

void mark_geometry_obstacle(Raster& r, const ObstacleSpec& obstacle) {
  const geometry_detail::BodyGeometry g = geometry_detail::make_body_geometry(obstacle.geometry, "obstacle:" + obstacle.name);
  if (g.mesh) return mark_mesh_obstacle(r, *g.mesh, obstacle.geometry.X_BG);
  const geometry_detail::SweptPrimitive& p = g.proxy_G;
  std::vector<Eigen::Vector3d> corners_G = {p.p0_F, p.p1_F};
  if (p.core == geometry_detail::SweptPrimitive::Core::kBox) {
    corners_G.clear();
    for (int k = 0; k < 8; ++k)
      corners_G.push_back(p.box.X_FB * Eigen::Vector3d((k & 1) ? p.box.half.x() : -p.box.half.x(),
                                                       (k & 2) ? p.box.half.y() : -p.box.half.y(),
                                                       (k & 4) ? p.box.half.z() : -p.box.half.z()));
  }
  std::vector<Eigen::Vector2d> points;
  double z0 = 1e300, z1 = -1e300;
  for (const auto& c : corners_G) {
    const Eigen::Vector3d w = obstacle.geometry.X_BG * c;
    points.push_back(w.head<2>());
    z0 = std::min(z0, w.z() - p.radius);
    z1 = std::max(z1, w.z() + p.radius);
  }
  if (r.overlaps_heights(z0, z1)) mark_convex(r, points, p.radius);
}

/// One leaf of a map: a cube of edge `size` centred at c_M (map frame).
void mark_leaf(Raster& r, const Eigen::Isometry3d& X_WM, const Eigen::Vector3d& c_M, double size, bool occupied) {
  const double h = 0.5 * size;
  Eigen::Vector3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d w = X_WM * (c_M + Eigen::Vector3d((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h));
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  if (!r.overlaps_heights(lo.z(), hi.z())) return;
  int i0, i1, j0, j1;
  if (!r.cell_range(lo.head<2>(), hi.head<2>(), i0, i1, j0, j1)) return;
  const bool axis_aligned = X_WM.linear().isIdentity(1e-12);
  const Eigen::Vector2d c_W = (X_WM * c_M).head<2>();
  const double z_mid = 0.5 * (std::max(lo.z(), r.request.z_min_m) + std::min(hi.z(), r.request.z_max_m));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      if (occupied) {
        r.raise(i, j, kOccupied);  // the cell meets the cube's bounding box
        continue;
      }
      // Free only where the cell's centre lies in the cube (a cell only touched stays as it was).
      const Eigen::Vector2d c = r.centre(i, j);
      const bool inside = axis_aligned
                              ? (c - c_W).cwiseAbs().maxCoeff() <= h
                              : (X_WM.inverse() * Eigen::Vector3d(c.x(), c.y(), z_mid) - c_M).cwiseAbs().maxCoeff() <= h;
      if (inside) r.raise(i, j, kFree);
    }
}

void mark_map(Raster& r, const ObstacleSpec& map, const octomap::OcTree& tree) {
  const double threshold = octomap::logodds(map.occupancy_threshold);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const Eigen::Vector3d c_M(it.getX(), it.getY(), it.getZ());
    // An occupied voxel outside the height band is no obstacle (a mapped floor), but known space.
    const bool occupied = it->getLogOdds() >= threshold && c_M.z() >= map.occupancy_min_z_m && c_M.z() <= map.occupancy_max_z_m;
    mark_leaf(r, map.X_WM, c_M, it.getSize(), occupied);
  }
}

}  // namespace

std::vector<unsigned char> rasterise_layer(const SceneModel& scene, SceneMaps& maps, const LayerRequest& request,
                                           int nx, int ny, const Eigen::Vector2d& origin_W) {
  std::vector<unsigned char> state(static_cast<size_t>(nx) * ny, kUnknown);
  Raster r{request, nx, ny, origin_W, state};
  bool any_map = false;
  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const ObstacleSpec& o = scene.obstacles[i];
    if (o.type == ObstacleSpec::Type::kOctomap) {
      mark_map(r, o, maps.tree(i));
      any_map = true;
    } else {
      mark_geometry_obstacle(r, o);
    }
  }
  // Unknown space: occupied in a mapped scene unless the scene says otherwise; a scene without
  // maps has none (everything that is not an obstacle is free).
  const bool unknown_free = request.unknown_is_free || !any_map;
  for (unsigned char& c : state)
    if (c == kUnknown) c = unknown_free ? kFree : kOccupied;
  return state;
}

const octomap::OcTree& SceneMaps::tree(size_t index) {
  if (trees_.size() < scene_.obstacles.size()) trees_.resize(scene_.obstacles.size());
  if (!trees_[index]) trees_[index] = geometry_detail::read_octree(scene_.obstacles[index].octomap_file);
  return *trees_[index];
}

bool SceneMaps::extent(Eigen::Vector4d& bounds_m) {
  static std::mutex mutex;
  static std::map<std::string, Eigen::Vector4d> known;  // by file and pose
  bool any = false;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (size_t i = 0; i < scene_.obstacles.size(); ++i) {
    const ObstacleSpec& o = scene_.obstacles[i];
    if (o.type != ObstacleSpec::Type::kOctomap) continue;
    std::ostringstream key;
    key.precision(17);
    std::error_code ec;
    key << std::filesystem::absolute(o.octomap_file, ec).lexically_normal().string() << ';' << o.X_WM.matrix();
    Eigen::Vector4d box;
    std::unique_lock<std::mutex> lock(mutex);
    const auto found = known.find(key.str());
    if (found != known.end()) {
      box = found->second;
    } else {
      lock.unlock();
      double x0, y0, z0, x1, y1, z1;
      tree(i).getMetricMin(x0, y0, z0);
      tree(i).getMetricMax(x1, y1, z1);
      Eigen::Vector2d a(1e300, 1e300), b(-1e300, -1e300);
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d w = o.X_WM * Eigen::Vector3d((k & 1) ? x1 : x0, (k & 2) ? y1 : y0, (k & 4) ? z1 : z0);
        a = a.cwiseMin(w.head<2>());
        b = b.cwiseMax(w.head<2>());
      }
      box << a.x(), b.x(), a.y(), b.y();
      lock.lock();
      known[key.str()] = box;
    }
    lo = lo.cwiseMin(Eigen::Vector2d(box[0], box[2]));
    hi = hi.cwiseMax(Eigen::Vector2d(box[1], box[3]));
    any = true;
  }
  if (any) bounds_m << lo.x(), hi.x(), lo.y(), hi.y();
  return any;
}

bool obstacle_extent(const SceneModel& scene, Eigen::Vector4d& bounds_m) {
  bool any = false;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const ObstacleSpec& o : scene.obstacles) {
    if (o.type != ObstacleSpec::Type::kGeometry) continue;
    const geometry_detail::BodyGeometry g = geometry_detail::make_body_geometry(o.geometry, "obstacle:" + o.name);
    const Eigen::AlignedBox3d box = geometry_detail::bounds(geometry_detail::transformed(g.proxy_G, o.geometry.X_BG));
    lo = lo.cwiseMin(box.min().head<2>());
    hi = hi.cwiseMax(box.max().head<2>());
    any = true;
  }
  if (any) bounds_m << lo.x(), hi.x(), lo.y(), hi.y();
  return any;
}

}  // namespace tandem::route_detail
