#pragma once
// A static Euclidean distance field: occupied shapes (OctoMap voxels, mesh triangles, primitive
// solids) marked on a regular grid, the distance transform of the marked cell centres computed by
// dynamicEDT3D, and a smooth query (cubic B-spline, C2) of distance and gradient.
// docs/design.md, "Static distance field", states and derives the bounds quoted here.
//
// Grid: nodes at origin_F + res * (i, j, k), cell = the cube of edge res about a node. A cell is
// marked when it overlaps an axis-aligned box shape (a voxel: the gap along every axis below half
// a cell), or when its node lies within res * sqrt(3) / 2 (the half diagonal) of any other shape:
// then every cell that meets a shape is marked, so the union U of the marked cells contains the
// shapes and D_U <= D (D: the true distance to the shapes, D_U: to U). For OctoMap voxels at the
// map's resolution the nodes are the voxel centres and U is exactly the voxels (D_U = D).
//
// Query at p: E(x) = distance from x to the nearest marked node (the transform, clamped at
// max_distance_m); S(p) = sum_i w_i(p) E(x_i), the tensor cubic B-spline over the 4x4x4 nodes
// about p (weights >= 0, sum 1, reproduce linear functions, per-axis second moment res^2 / 3);
// f(p) = S(p) - res sqrt(3) / 2.
// Bounds (valid where f < covered_m()):
//   f(p) <= D_U(p) + res <= D(p) + res                       (never more than one cell above)
//   f(p) >= D_U(p) - (1 + (sqrt 3 - 1) / 2) res              (at most 1.37 cells below D_U)
// and D_U >= D - sqrt(3) res for triangles and primitives voxelised at another resolution.

#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <tandem/geometry/octomap.hpp>

#include "geometry/convex_distance.hpp"

namespace tandem::geometry_detail {

/// Cubic B-spline weights of the four nodes about t in [0, 1) (nodes -1, 0, 1, 2) and their
/// derivatives with respect to t; T is double or a vector of doubles (lane by lane).
template <class T>
[[gnu::always_inline]] inline void bspline_weights(T t, T w[4], T dw[4]) {
  const T s = 1.0 - t, t2 = t * t, t3 = t2 * t;
  w[0] = s * s * s / 6.0;
  w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  w[3] = t3 / 6.0;
  dw[0] = -0.5 * s * s;
  dw[1] = 1.5 * t2 - 2.0 * t;
  dw[2] = -1.5 * t2 + t + 0.5;
  dw[3] = 0.5 * t2;
}

/// An occupied shape, in the field's frame F.
struct OccupiedShape {
  enum class Kind { kBox, kTriangle, kSegment, kCylinder };
  Kind kind = Kind::kBox;
  Obb box;                                   ///< kBox (a voxel, a box obstacle), kCylinder (pose)
  Eigen::Vector3d p[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};                    ///< kTriangle vertices; kSegment p[0], p[1]
  double radius = 0.0;                       ///< kSegment (sphere, capsule), kCylinder
  double half_length = 0.0;                  ///< kCylinder, along the pose's z axis
};

/// The occupied voxels of a map as box shapes in the map frame.
std::vector<OccupiedShape> voxel_shapes(const OccupiedVoxels& voxels);

/// Distance from p_F to a shape (0 inside a solid).
double shape_distance(const OccupiedShape& s, const Eigen::Vector3d& p_F);
/// Closest point of the triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct DistanceFieldOptions {
  double resolution_m = 0.02;
  double max_distance_m = 1.0;  ///< the transform stops here (clamped beyond)
  /// Grid node coordinates are multiples of the resolution plus this (0.5: OctoMap voxel centres).
  double node_phase = 0.5;
  std::size_t max_cells = 60'000'000;  ///< larger grids are an error (memory: see build stats)
};

/// The node grid a field of `shapes_F` gets: its first node and its node counts per axis.
struct FieldGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Array3d count = Eigen::Array3d::Zero();
};
FieldGrid field_grid(const std::vector<OccupiedShape>& shapes_F, const DistanceFieldOptions& options);

struct FieldSample {
  double distance = 0.0;                        ///< f(p), m (negative deep inside)
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  ///< grad f(p)
};

struct DistanceFieldStats {
  Eigen::Vector3i cells = Eigen::Vector3i::Zero();
  std::size_t marked_cells = 0;
  double build_s = 0.0;          ///< marking plus the transform, wall clock
  double transform_s = 0.0;      ///< dynamicEDT3D's update alone
  std::size_t field_bytes = 0;   ///< the stored field (one float per node)
  std::size_t transform_bytes = 0;  ///< dynamicEDT3D's grids during the build (freed after)
  bool from_cache = false;       ///< read from the field cache (cached_distance_field), not built
  double load_s = 0.0;           ///< reading it, wall clock (from_cache)
};

/// A content key of a field's inputs (FNV-1a over every shape's fields and the options, and
/// the cache format's version): equal keys build equal fields.
std::uint64_t field_key(const std::vector<OccupiedShape>& shapes_F, const DistanceFieldOptions& options);

class DistanceField {
 public:
  /// Marks the shapes and runs the transform. @throws Error for a non-positive resolution or
  /// distance, no shape, or a grid of more than options.max_cells (the message gives its size).
  DistanceField(const std::vector<OccupiedShape>& shapes_F, const DistanceFieldOptions& options);

  double resolution_m() const { return res_; }
  /// f is trusted below this (the spline's support then lies below the clamp).
  double covered_m() const { return covered_; }
  /// The bound by which f may exceed the true distance to the shapes (one cell).
  double overestimate_bound_m() const { return res_; }
  const DistanceFieldStats& stats() const { return stats_; }

  /// f and grad f at p_F; false when p_F is so far from every shape that the grid does not
  /// reach it (then the distance is at least covered_m()).
  bool evaluate(const Eigen::Vector3d& p_F, FieldSample& out) const;
  /// Whether evaluate() answers at p_F (the box of the grid where the spline's support lies).
  bool answers(const Eigen::Vector3d& p_F) const {
    const Eigen::Array3d f = ((p_F - origin_).array() / res_).floor();
    return (f >= 1.0).all() && (f + 2.0 < n_.array().cast<double>()).all();
  }
  /// A cheap lower bound of f(p_F) from the nearest node (+inf outside the grid).
  double lower_bound(const Eigen::Vector3d& p_F) const;
  /// A tighter lower bound from the nearest node at the same cost, E(node) - sqrt(res^2 +
  /// |p - node|^2) - res sqrt(3) / 2 (up to 0.54 res above lower_bound; docs/design.md, "Static
  /// distance field"); like it, it falls by at most |p' - p| from p to p', so a ball of radius r
  /// about p is bounded by it minus r.
  double tight_lower_bound(const Eigen::Vector3d& p_F) const;
  /// A bound of |df / dx_i| along every axis where evaluate() answers (a box of the grid), so
  /// f(p') >= f(p) - axis_slope_bound() |p' - p|_1 for p, p' both answered: the derivative of the
  /// cubic B-spline along an axis is the quadratic B-spline (weights >= 0, sum 1) of E's
  /// differences between neighbouring nodes along it, each at most one cell (E is 1-Lipschitz),
  /// plus the float storage of E (half an ulp of max_distance + the clamp's cells per node).
  double axis_slope_bound() const { return slope_; }
  /// E at node (i, j, k), m (tests).
  double node_distance(int i, int j, int k) const { return e_[index(i, j, k)]; }

  /// Writes the field and `key` to `file` (a temporary beside it, then a rename: whole or not at
  /// all). @throws Error naming the file when it cannot be written.
  void save(const std::string& file, std::uint64_t key) const;
  /// The field `save` wrote for `key`; null when `file` is missing, is not a field of this format
  /// and machine, is truncated, or was written for another key.
  static std::shared_ptr<const DistanceField> load(const std::string& file, std::uint64_t key);
  Eigen::Vector3d node_position(int i, int j, int k) const {
    return origin_ + res_ * Eigen::Vector3d(i, j, k);
  }
  bool node_marked(int i, int j, int k) const { return e_[index(i, j, k)] == 0.0f; }

 private:
  DistanceField() = default;
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * n_.y() + j) * n_.z() + k;
  }

  double res_ = 0.0;
  double max_m_ = 0.0;
  double covered_ = 0.0;
  double slope_ = 1.0;  ///< axis_slope_bound()
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  ///< node (0, 0, 0)
  Eigen::Vector3i n_ = Eigen::Vector3i::Zero();
  std::vector<float> e_;
  DistanceFieldStats stats_;
};

/// The field of `shapes_F`, read from the field cache when it holds one for their content key,
/// else built (and written there for the next process). The cache is the folder of the
/// environment variable TANDEM_FIELD_CACHE (`off`: no cache), else $XDG_CACHE_HOME/tandem/fields,
/// else $HOME/.cache/tandem/fields; a cache that cannot be read or written is skipped (the field
/// is built, as without one). Files are `<key as 16 hex digits>.field`, in this machine's byte order.
std::shared_ptr<const DistanceField> cached_distance_field(const std::vector<OccupiedShape>& shapes_F,
                                                           const DistanceFieldOptions& options);

/// sqrt(3) / 2: a cell's half diagonal over its edge.
inline constexpr double kFieldHalfDiagonal = 0.8660254037844386;

// (Inline: read for every cover sphere of a field pair, several times a right-hand side.)
inline double DistanceField::lower_bound(const Eigen::Vector3d& p_F) const {
  // The nearest node: floor(u + 1/2), by truncation once u + 1/2 >= 0 is checked (std::round is a
  // libm call: 2.4% of a meshed plan's instructions).
  const Eigen::Array3d u = (p_F - origin_).array() / res_ + 0.5;
  if (!((u >= 0.0).all() && (u < n_.array().cast<double>()).all())) return covered_;
  const Eigen::Vector3i i = u.cast<int>().matrix();
  // E is 1-Lipschitz and f >= E - res - hd res (header): f(p) >= E(node) - |p - node| - (1 + hd) res.
  return e_[index(i.x(), i.y(), i.z())] - (p_F - node_position(i.x(), i.y(), i.z())).norm() -
         (1.0 + kFieldHalfDiagonal) * res_;
}

inline double DistanceField::tight_lower_bound(const Eigen::Vector3d& p_F) const {
  const Eigen::Array3d u = (p_F - origin_).array() / res_ + 0.5;
  if (!((u >= 0.0).all() && (u < n_.array().cast<double>()).all())) return covered_;
  const Eigen::Vector3i i = u.cast<int>().matrix();
  // S(p) = sum w_j E(x_j) >= E(n) - sum w_j |x_j - n| (E is 1-Lipschitz), and by Jensen with the
  // spline's weights (>= 0, sum 1, mean p, per-axis second moment res^2 / 3 about p)
  // sum w_j |x_j - n| <= sqrt(sum w_j |x_j - n|^2) = sqrt(res^2 + |p - n|^2); f = S - hd res.
  // From p to p' the root grows by at most |p' - p| (the triangle inequality on (res, p - n)).
  const double spread = std::sqrt(res_ * res_ + (p_F - node_position(i.x(), i.y(), i.z())).squaredNorm());
  return e_[index(i.x(), i.y(), i.z())] - spread - kFieldHalfDiagonal * res_;
}

}  // namespace tandem::geometry_detail
