// The static distance field (see geometry/distance_field.hpp and docs/design.md, "Static distance field").

#include "geometry/distance_field.hpp"

#include <dynamicEDT3D/dynamicEDT3D.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <limits>
#include <memory>
#include <string>

#include <tandem/core/error.hpp>

namespace tandem::geometry_detail {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return a;  // degenerate triangle: its vertices are still shapes
  return a + ab * (vb / denom) + ac * (vc / denom);
}

std::vector<OccupiedShape> voxel_shapes(const OccupiedVoxels& voxels) {
  std::vector<OccupiedShape> shapes(voxels.centres_M.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    shapes[i].box.X_FB.translation() = voxels.centres_M[i];
    shapes[i].box.half.setConstant(0.5 * voxels.sizes_m[i]);
  }
  return shapes;
}

double shape_distance(const OccupiedShape& s, const Eigen::Vector3d& p_F) {
  switch (s.kind) {
    case OccupiedShape::Kind::kBox: return point_box_distance(p_F, s.box).distance;
    case OccupiedShape::Kind::kTriangle:
      return (p_F - closest_point_on_triangle(p_F, s.p[0], s.p[1], s.p[2])).norm();
    case OccupiedShape::Kind::kSegment: {
      const Eigen::Vector3d d = s.p[1] - s.p[0];
      const double l2 = d.squaredNorm();
      const double t = l2 > 0.0 ? std::clamp((p_F - s.p[0]).dot(d) / l2, 0.0, 1.0) : 0.0;
      return std::max(0.0, (p_F - (s.p[0] + t * d)).norm() - s.radius);
    }
    case OccupiedShape::Kind::kCylinder: {
      const Eigen::Vector3d q = s.box.X_FB.inverse() * p_F;
      const double radial = std::max(0.0, q.head<2>().norm() - s.radius);
      const double axial = std::max(0.0, std::abs(q.z()) - s.half_length);
      return std::hypot(radial, axial);
    }
  }
  return 0.0;
}

namespace {

Eigen::AlignedBox3d shape_bounds(const OccupiedShape& s) {
  Eigen::AlignedBox3d b;
  switch (s.kind) {
    case OccupiedShape::Kind::kBox: {
      const Eigen::Vector3d e = s.box.X_FB.linear().cwiseAbs() * s.box.half;
      b.extend(s.box.X_FB.translation() - e);
      b.extend(s.box.X_FB.translation() + e);
      break;
    }
    case OccupiedShape::Kind::kTriangle:
      for (const auto& v : s.p) b.extend(v);
      break;
    case OccupiedShape::Kind::kSegment:
      b.extend(s.p[0]);
      b.extend(s.p[1]);
      b = Eigen::AlignedBox3d(b.min().array() - s.radius, b.max().array() + s.radius);
      break;
    case OccupiedShape::Kind::kCylinder: {
      const Eigen::Vector3d e = s.box.X_FB.linear().cwiseAbs() *
                                Eigen::Vector3d(s.radius, s.radius, s.half_length);
      b.extend(s.box.X_FB.translation() - e);
      b.extend(s.box.X_FB.translation() + e);
      break;
    }
  }
  return b;
}

// bspline_weights (distance_field.hpp) for two parameters at once, one per lane of a pair of
// doubles: lane by lane the same operations in the same order, so the same weights bit for bit
// (the target has no fused multiply-add, so nothing is contracted in either).
using Lanes2 = double __attribute__((vector_size(16)));

constexpr double kHalfDiagonal = kFieldHalfDiagonal;  // sqrt(3) / 2

// DistanceField::axis_slope_bound(): 1 plus two float roundings of E (each at most 2^-24 of the
// clamp, max_m) per cell of difference, doubled for margin.
double slope_bound(double max_m, double res) { return 1.0 + 4.0 * std::ldexp(max_m, -24) / res; }
constexpr double kCoveredCells = 5.5;  // see DistanceField(): the clamp lies this far above covered

}  // namespace

FieldGrid field_grid(const std::vector<OccupiedShape>& shapes_F, const DistanceFieldOptions& options) {
  const double res = options.resolution_m;
  Eigen::AlignedBox3d bounds;
  for (const OccupiedShape& s : shapes_F) bounds.extend(shape_bounds(s));
  // The clamp (max distance + kCoveredCells cells) plus the spline's support beyond it.
  const double margin = options.max_distance_m + kCoveredCells * res + 3.0 * res;
  const Eigen::Array3d lo = bounds.min().array() - margin, hi = bounds.max().array() + margin;
  const Eigen::Array3d first = (lo / res - options.node_phase).floor();
  FieldGrid grid;
  grid.origin = ((first + options.node_phase) * res).matrix();
  grid.count = ((hi - grid.origin.array()) / res).ceil() + 1.0;
  return grid;
}

DistanceField::DistanceField(const std::vector<OccupiedShape>& shapes_F,
                             const DistanceFieldOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  res_ = options.resolution_m;
  throw_unless(std::isfinite(res_) && res_ > 0.0,
               "distance field: resolution: expected a number > 0, got " + std::to_string(res_));
  throw_unless(std::isfinite(options.max_distance_m) && options.max_distance_m > 0.0,
               "distance field: max distance: expected a number > 0, got " +
                   std::to_string(options.max_distance_m));
  throw_unless(!shapes_F.empty(), "distance field: no occupied shape to build it from");
  // f < covered => S < covered + hd res => E(p) < S + res and every node of the support lies
  // within 2 sqrt(3) res of p, so below E(p) + 3.47 res < the clamp: the spline saw no clamped node.
  covered_ = options.max_distance_m;
  max_m_ = covered_ + kCoveredCells * res_;
  slope_ = slope_bound(max_m_, res_);
  const FieldGrid grid = field_grid(shapes_F, options);
  origin_ = grid.origin;
  const Eigen::Array3d count = grid.count;
  const double cells = count.prod();
  throw_unless(count.minCoeff() >= 4.0 && cells <= static_cast<double>(options.max_cells),
               "distance field: a grid of " + std::to_string(static_cast<long long>(count.x())) + " x " +
                   std::to_string(static_cast<long long>(count.y())) + " x " +
                   std::to_string(static_cast<long long>(count.z())) + " cells at resolution " +
                   std::to_string(res_) + " m exceeds " + std::to_string(options.max_cells) +
                   " cells: coarsen collision.field_resolution_m or lower collision.field_max_distance_m");
  n_ = count.cast<int>().matrix();
  stats_.cells = n_;

  // Mark the nodes within the half diagonal of a shape (every cube meeting the shape).
  std::vector<char> marked(static_cast<std::size_t>(cells), 0);
  const double reach = kHalfDiagonal * res_ * (1.0 + 1e-9);
  for (const OccupiedShape& s : shapes_F) {
    const Eigen::AlignedBox3d b = shape_bounds(s);
    // An axis-aligned box (a voxel) meets the cell of a node exactly when the gap along every
    // axis is below half a cell (cells that only touch it, within 1e-3 of a cell, do not count):
    // U is then exactly the voxels at the map's own resolution. Other shapes: the Euclidean test
    // above (a superset).
    const bool aligned = s.kind == OccupiedShape::Kind::kBox && s.box.X_FB.linear().isIdentity(0.0);
    const auto cube_overlaps_box = [&](const Eigen::Vector3d& node) {
      const Eigen::Array3d gap = (node - s.box.X_FB.translation()).array().abs() - s.box.half.array();
      return gap.maxCoeff() < 0.5 * res_ * (1.0 - 2e-3);  // OctoMap's centres are floats: ~2e-6 m at 30 m
    };
    const Eigen::Vector3i i_lo =
        ((b.min().array() - reach - origin_.array()) / res_).ceil().cast<int>().max(0).matrix();
    const Eigen::Vector3i i_hi = ((b.max().array() + reach - origin_.array()) / res_)
                                     .floor()
                                     .cast<int>()
                                     .min(n_.array() - 1)
                                     .matrix();
    for (int i = i_lo.x(); i <= i_hi.x(); ++i)
      for (int j = i_lo.y(); j <= i_hi.y(); ++j)
        for (int k = i_lo.z(); k <= i_hi.z(); ++k) {
          char& m = marked[index(i, j, k)];
          if (!m && (aligned ? cube_overlaps_box(node_position(i, j, k)) : shape_distance(s, node_position(i, j, k)) <= reach))
            m = 1;
        }
  }

  // The transform: dynamicEDT3D (brushfire propagation of the nearest marked node).
  const int max_cells = static_cast<int>(std::ceil(max_m_ / res_)) + 1;
  const Clock::time_point transform_started = Clock::now();
  {
    auto edt = std::make_unique<DynamicEDT3D>(max_cells * max_cells);
    edt->initializeEmpty(n_.x(), n_.y(), n_.z(), true);  // occupyCell() writes its grid map
    for (int i = 0; i < n_.x(); ++i)
      for (int j = 0; j < n_.y(); ++j)
        for (int k = 0; k < n_.z(); ++k)
          if (marked[index(i, j, k)]) {
            edt->occupyCell(i, j, k);
            ++stats_.marked_cells;
          }
    throw_unless(stats_.marked_cells > 0, "distance field: no grid node lies on an occupied shape");
    edt->update(true);
    e_.resize(marked.size());
    const float clamp = static_cast<float>(max_m_);
    for (int i = 0; i < n_.x(); ++i)
      for (int j = 0; j < n_.y(); ++j)
        for (int k = 0; k < n_.z(); ++k) {
          const int sq = edt->getSQCellDistance(i, j, k);
          e_[index(i, j, k)] =
              marked[index(i, j, k)] ? 0.0f
                                     : std::min(clamp, static_cast<float>(std::sqrt(static_cast<double>(sq)) * res_));
        }
  }
  const Clock::time_point done = Clock::now();
  stats_.transform_s = std::chrono::duration<double>(done - transform_started).count();
  stats_.build_s = std::chrono::duration<double>(done - started).count();
  stats_.field_bytes = e_.size() * sizeof(float);
  // DynamicEDT3D's per-cell record (float, 4 ints, char, bool: 24 bytes with padding) and its
  // grid map (1 byte), our marking grid (1 byte), and their pointer tables.
  stats_.transform_bytes = static_cast<std::size_t>(cells) * (24 + 1 + 1) +
                           static_cast<std::size_t>(n_.x()) * n_.y() * sizeof(void*);
}

bool DistanceField::evaluate(const Eigen::Vector3d& p_F, FieldSample& out) const {
  const Eigen::Array3d u = (p_F - origin_).array() / res_;
  // floor(u) >= 1 and floor(u) + 2 < n, i.e. u >= 1 and u < n - 2 (n - 2 is an integer); then
  // floor(u) is the truncation (one conversion: the target has no SSE4.1 rounding, and Eigen's
  // floor takes some 40 instructions), and t = u - floor(u) as before, bit for bit.
  if (!((u >= 1.0).all() && (u < (n_.array() - 2).cast<double>()).all())) return false;
  const Eigen::Vector3i i0 = u.cast<int>().matrix();
  const Eigen::Array3d t = u - i0.array().cast<double>();
  Lanes2 wxy[4], dxy[4];
  bspline_weights<Lanes2>(Lanes2{t.x(), t.y()}, wxy, dxy);
  double wz[4], dz[4];
  bspline_weights<double>(t.z(), wz, dz);
  // The tensor product summed over y, then x, then z last: the z rows are contiguous, so each
  // row is two pairs of floats (one conversion each), and two lanes carry z = (0, 1) and (2, 3)
  // through the sums. T, U: a plane's rows with wy and dy; V, X, Y: the planes with wx on T, dx
  // on T and wx on U; then value = wz . V, gz = dz . V, gx = wz . X, gy = wz . Y. (The same
  // function as the scalar sums over z first, in another order: they differ by rounding, 1e-16
  // relative.) The x and y weights are broadcast to both lanes once, before the sums; the
  // operations and their order are unchanged.
  using V2 = Lanes2;
  alignas(16) V2 wx[4], wy[4], dx[4], dy[4];
  for (int a = 0; a < 4; ++a) {
    wx[a] = V2{wxy[a][0], wxy[a][0]};
    wy[a] = V2{wxy[a][1], wxy[a][1]};
    dx[a] = V2{dxy[a][0], dxy[a][0]};
    dy[a] = V2{dxy[a][1], dxy[a][1]};
  }
  const auto load2 = [](const float* p) {  // two floats as two doubles (exact)
#if defined(__SSE2__)
    return V2(_mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)))));
#else
    using F2 = float __attribute__((vector_size(8)));
    F2 f;
    std::memcpy(&f, p, sizeof f);
    return __builtin_convertvector(f, V2);
#endif
  };
  const std::size_t stride_y = static_cast<std::size_t>(n_.z());
  const std::size_t stride_x = static_cast<std::size_t>(n_.y()) * stride_y;
  const float* base = &e_[index(i0.x() - 1, i0.y() - 1, i0.z() - 1)];
  // The sums with weights alone (T over y, V over x) start at their first product instead of
  // 0 + it: E >= +0 (never -0) and the weights are >= +0, so every product is >= +0, and
  // 0 + p = p for those. (The sums with a derivative weight keep their 0 +: a product -0 would
  // turn +0 there.)
  V2 v01 = {0.0, 0.0}, v23 = {0.0, 0.0}, x01 = {0.0, 0.0}, x23 = {0.0, 0.0}, y01 = {0.0, 0.0}, y23 = {0.0, 0.0};
#pragma GCC unroll 4
  for (int a = 0; a < 4; ++a) {
    const float* plane = base + a * stride_x;
    const V2 s01 = load2(plane), s23 = load2(plane + 2);
    V2 t01 = wy[0] * s01, t23 = wy[0] * s23, u01 = V2{0.0, 0.0} + dy[0] * s01, u23 = V2{0.0, 0.0} + dy[0] * s23;
#pragma GCC unroll 3
    for (int b = 1; b < 4; ++b) {
      const float* row = plane + b * stride_y;
      const V2 r01 = load2(row), r23 = load2(row + 2);
      t01 += wy[b] * r01;
      t23 += wy[b] * r23;
      u01 += dy[b] * r01;
      u23 += dy[b] * r23;
    }
    if (a == 0) {
      v01 = wx[0] * t01;
      v23 = wx[0] * t23;
    } else {
      v01 += wx[a] * t01;
      v23 += wx[a] * t23;
    }
    x01 += dx[a] * t01;
    x23 += dx[a] * t23;
    y01 += wx[a] * u01;
    y23 += wx[a] * u23;
  }
  const V2 wz01 = {wz[0], wz[1]}, wz23 = {wz[2], wz[3]}, dz01 = {dz[0], dz[1]}, dz23 = {dz[2], dz[3]};
  const V2 value_v = wz01 * v01 + wz23 * v23, gz_v = dz01 * v01 + dz23 * v23;
  const V2 gx_v = wz01 * x01 + wz23 * x23, gy_v = wz01 * y01 + wz23 * y23;
  const double value = value_v[0] + value_v[1], gx = gx_v[0] + gx_v[1], gy = gy_v[0] + gy_v[1], gz = gz_v[0] + gz_v[1];
  out.distance = value - kHalfDiagonal * res_;
  out.gradient = Eigen::Vector3d(gx, gy, gz) / res_;
  return true;
}

}  // namespace tandem::geometry_detail

// The field cache (cached_distance_field): a content key, and the fields' files.

namespace tandem::geometry_detail {
namespace {

constexpr char kFieldMagic[8] = {'T', 'A', 'N', 'D', 'F', 'L', 'D', '1'};
constexpr std::uint32_t kFieldFormat = 1;  // bump when the build or the file layout changes

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void number(double v) { bytes(&v, sizeof v); }
  void vector(const Eigen::Vector3d& v) { bytes(v.data(), 3 * sizeof(double)); }
};

/// The header of a field file: everything but the node values.
struct FieldHeader {
  char magic[8];
  std::uint32_t format, endian;
  std::uint64_t key;
  double res, max_m, covered, origin[3];
  std::int32_t n[3];
  std::int32_t unused = 0;  // no padding left uninitialised
  std::uint64_t marked_cells, values;
};

std::string cache_folder() {
  const char* set = std::getenv("TANDEM_FIELD_CACHE");
  if (set && *set) return std::string(set) == "off" ? std::string() : std::string(set);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/tandem/fields";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/tandem/fields";
  return "";
}

}  // namespace

std::uint64_t field_key(const std::vector<OccupiedShape>& shapes_F, const DistanceFieldOptions& options) {
  Fnv1a f;
  f.bytes(&kFieldFormat, sizeof kFieldFormat);
  for (double v : {options.resolution_m, options.max_distance_m, options.node_phase}) f.number(v);
  const std::uint64_t max_cells = options.max_cells, count = shapes_F.size();
  f.bytes(&max_cells, sizeof max_cells);
  f.bytes(&count, sizeof count);
  for (const OccupiedShape& s : shapes_F) {
    const int kind = static_cast<int>(s.kind);
    f.bytes(&kind, sizeof kind);
    f.bytes(s.box.X_FB.matrix().data(), 16 * sizeof(double));
    f.vector(s.box.half);
    for (const Eigen::Vector3d& p : s.p) f.vector(p);
    f.number(s.radius);
    f.number(s.half_length);
  }
  return f.h;
}

void DistanceField::save(const std::string& file, std::uint64_t key) const {
  FieldHeader h{};
  std::copy(std::begin(kFieldMagic), std::end(kFieldMagic), h.magic);
  h.format = kFieldFormat;
  h.endian = 0x01020304u;
  h.key = key;
  h.res = res_;
  h.max_m = max_m_;
  h.covered = covered_;
  for (int i = 0; i < 3; ++i) {
    h.origin[i] = origin_[i];
    h.n[i] = n_[i];
  }
  h.marked_cells = stats_.marked_cells;
  h.values = e_.size();
  const std::string temporary = file + ".tmp" + std::to_string(::getpid()) + "-" +
                                std::to_string(reinterpret_cast<std::uintptr_t>(this));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(e_.data()), static_cast<std::streamsize>(e_.size() * sizeof(float)));
    throw_unless(static_cast<bool>(out.flush()), file + ": cannot write the distance field");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, file, ec);
  if (ec) std::filesystem::remove(temporary, ec);
  throw_unless(!ec, file + ": cannot write the distance field");
}

std::shared_ptr<const DistanceField> DistanceField::load(const std::string& file, std::uint64_t key) {
  const auto started = std::chrono::steady_clock::now();
  std::ifstream in(file, std::ios::binary);
  FieldHeader h{};
  if (!in || !in.read(reinterpret_cast<char*>(&h), sizeof h)) return nullptr;
  if (!std::equal(std::begin(kFieldMagic), std::end(kFieldMagic), h.magic) || h.format != kFieldFormat ||
      h.endian != 0x01020304u || h.key != key || h.n[0] < 4 || h.n[1] < 4 || h.n[2] < 4 ||
      h.values != static_cast<std::uint64_t>(h.n[0]) * h.n[1] * h.n[2])
    return nullptr;
  std::shared_ptr<DistanceField> f(new DistanceField());
  f->res_ = h.res;
  f->max_m_ = h.max_m;
  f->covered_ = h.covered;
  f->slope_ = slope_bound(h.max_m, h.res);
  f->origin_ = Eigen::Vector3d(h.origin[0], h.origin[1], h.origin[2]);
  f->n_ = Eigen::Vector3i(h.n[0], h.n[1], h.n[2]);
  f->e_.resize(h.values);
  if (!in.read(reinterpret_cast<char*>(f->e_.data()), static_cast<std::streamsize>(h.values * sizeof(float))) ||
      in.peek() != std::char_traits<char>::eof())
    return nullptr;
  f->stats_.cells = f->n_;
  f->stats_.marked_cells = h.marked_cells;
  f->stats_.field_bytes = f->e_.size() * sizeof(float);
  f->stats_.from_cache = true;
  f->stats_.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return f;
}

std::shared_ptr<const DistanceField> cached_distance_field(const std::vector<OccupiedShape>& shapes_F,
                                                           const DistanceFieldOptions& options) {
  const std::string folder = cache_folder();
  if (folder.empty()) return std::make_shared<const DistanceField>(shapes_F, options);
  const std::uint64_t key = field_key(shapes_F, options);
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.field", static_cast<unsigned long long>(key));
  const std::string file = folder + "/" + name;
  if (auto hit = DistanceField::load(file, key)) return hit;
  auto built = std::make_shared<const DistanceField>(shapes_F, options);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  try {
    if (!ec) built->save(file, key);
  } catch (const Error&) {
    // An unwritable cache costs the next process a build, nothing else.
  }
  return built;
}

}  // namespace tandem::geometry_detail
