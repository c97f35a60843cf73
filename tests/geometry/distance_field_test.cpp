// The static distance field (geometry/distance_field.hpp) and the sphere covers
// (geometry/sphere_set.hpp): the transform against brute force, the field against exact FCL
// distances near real map voxels and meshes (never above by more than the stated bound, one cell),
// the gradient against central differences, continuity across cells, the covers' conservativeness,
// and the field pairs of the FCL world against its exact pairs.

#include <gtest/gtest.h>

#include <fcl/geometry/shape/sphere.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>

#include <tandem/core/error.hpp>
#include <tandem/geometry/fcl_world.hpp>
#include <tandem/geometry/mesh.hpp>
#include <tandem/geometry/octomap.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

#include "geometry/body_geometry.hpp"
#include "geometry/distance_field.hpp"
#include "geometry/fcl_distance.hpp"
#include "geometry/scene_builder.hpp"
#include "geometry/sphere_set.hpp"
#include "geometry/voxel_map.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;
using geometry_detail::DistanceField;
using geometry_detail::DistanceFieldOptions;
using geometry_detail::FieldSample;
using geometry_detail::OccupiedShape;
using geometry_detail::voxel_shapes;

ObstacleSpec field_test_geb079() {
  ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  map.occupancy_min_z_m = 0.0;  // as scenes/geb079-corridor.yaml
  map.occupancy_max_z_m = 3.0;
  return map;
}

std::vector<OccupiedShape> triangle_shapes(const TriangleMesh& mesh) {
  std::vector<OccupiedShape> shapes;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    OccupiedShape s;
    s.kind = OccupiedShape::Kind::kTriangle;
    for (int c = 0; c < 3; ++c) s.p[c] = mesh.vertices[t[c]];
    shapes.push_back(s);
  }
  return shapes;
}

/// A mesh file's geometry, its field at 2 cm covering 0.5 m (as the bound tests below query it) and
/// its bounding box.
struct MeshField {
  geometry_detail::BodyGeometry geometry;
  DistanceField field;
  MeshBounds bounds;
};

MeshField mesh_field_2cm(const char* file) {
  GeometrySpec spec = mesh(file);
  auto g = geometry_detail::make_body_geometry(spec, file);
  DistanceFieldOptions o;
  o.resolution_m = 0.02;
  o.max_distance_m = 0.5;
  DistanceField field(triangle_shapes(*g.mesh), o);
  const MeshBounds b = mesh_bounds(*g.mesh);
  return {std::move(g), std::move(field), b};
}

/// A seeded point in the box `b` grown by 0.3 m on every side (x, y, z drawn in that order).
Eigen::Vector3d point_about(const MeshBounds& b, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(b.min_G.x() - 0.3, b.max_G.x() + 0.3), uy(b.min_G.y() - 0.3, b.max_G.y() + 0.3),
      uz(b.min_G.z() - 0.3, b.max_G.z() + 0.3);
  const double x = ux(rng), y = uy(rng);
  return {x, y, uz(rng)};
}

// Exact FCL distance from a point (a sphere of 1 um, its radius added back) to `geometry` at X_WG.
double fcl_point_distance(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& X_WG,
                          const Eigen::Vector3d& p_W) {
  constexpr double kTiny = 1e-6;
  const fcl::Sphered point(kTiny);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() = p_W;
  const auto w = geometry_detail::fcl_distance(point, X_WP, geometry, X_WG, 2.0, false);
  return w ? w->distance + (w->distance > 0.0 ? kTiny : 0.0) : 2.0;
}

TEST(DistanceField, TransformMatchesBruteForceOverMarkedNodes) {
  // dynamicEDT3D propagates the nearest obstacle cell between neighbours (brushfire), which is
  // not exact in every configuration: measure how far E strays from the true distance between
  // node centres. The bounds of the header assume it is exact; the tolerance below is what they
  // can absorb in the lower-bound direction (E too large would make f overestimate).
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(0, 23);
  std::vector<OccupiedShape> shapes;
  for (int i = 0; i < 60; ++i) {
    OccupiedShape s;
    s.box.X_FB.translation() = Eigen::Vector3d(cell(rng) + 0.5, cell(rng) + 0.5, cell(rng) + 0.5);
    s.box.half.setConstant(0.5);
    shapes.push_back(s);
  }
  DistanceFieldOptions o;
  o.resolution_m = 1.0;
  o.max_distance_m = 30.0;
  const DistanceField field(shapes, o);
  const Eigen::Vector3i n = field.stats().cells;
  EXPECT_EQ(field.stats().marked_cells, [&] {
    std::vector<Eigen::Vector3d> c;
    for (const auto& s : shapes)
      if (std::find(c.begin(), c.end(), s.box.X_FB.translation()) == c.end()) c.push_back(s.box.X_FB.translation());
    return c.size();
  }());
  double worst_over = 0.0, worst_under = 0.0;
  for (int i = 0; i < n.x(); i += 2)
    for (int j = 0; j < n.y(); j += 2)
      for (int k = 0; k < n.z(); k += 2) {
        const Eigen::Vector3d p = field.node_position(i, j, k);
        double truth = std::numeric_limits<double>::infinity();
        for (const auto& s : shapes) truth = std::min(truth, (p - s.box.X_FB.translation()).norm());
        if (truth >= field.covered_m()) continue;  // clamped there
        const double e = field.node_distance(i, j, k);
        worst_over = std::max(worst_over, e - truth);
        worst_under = std::max(worst_under, truth - e);
      }
  std::printf("transform vs brute force (cells): over %.4f, under %.4f\n", worst_over, worst_under);
  EXPECT_LE(worst_over, 1e-5);   // measured 0 here (see the printout)
  EXPECT_LE(worst_under, 1e-5);
}

TEST(DistanceField, GradientMatchesCentralDifferencesAndIsContinuousAcrossCells) {
  const TriangleMesh mesh = load_mesh(repo_file("meshes/pmb2/base_collision.stl"), Eigen::Vector3d::Ones());
  DistanceFieldOptions o;
  o.resolution_m = 0.02;
  o.max_distance_m = 0.4;
  const DistanceField field(triangle_shapes(mesh), o);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  int checked = 0;
  double worst_fd = 0.0, worst_jump_value = 0.0, worst_jump_gradient = 0.0;
  while (checked < 300) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    FieldSample s;
    if (!field.evaluate(p, s) || s.distance > 0.3) continue;
    ++checked;
    // Central differences: the spline is a cubic per cell, so the truncation error is
    // h^2 / 6 |f'''| with |f'''| <~ 8 max|E| / res^3 = 8 * 0.4 / 8e-6 = 4e5 m^-2: below 1e-7 for
    // h = 1e-6 m; rounding adds ~1e-16 / 1e-6 = 1e-10. Tolerance 1e-6.
    constexpr double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      FieldSample plus, minus;
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(a);
      ASSERT_TRUE(field.evaluate(p + d, plus) && field.evaluate(p - d, minus));
      worst_fd = std::max(worst_fd, std::abs((plus.distance - minus.distance) / (2 * h) - s.gradient[a]));
    }
    // Continuity: step across the nearest cell face along x (C2 spline: value and gradient agree).
    const double res = field.resolution_m();
    // The spline's pieces meet at the node planes.
    const double x0 = field.node_position(0, 0, 0).x();
    Eigen::Vector3d q = p;
    q.x() = x0 + std::floor((p.x() - x0) / res) * res;
    FieldSample left, right;
    ASSERT_TRUE(field.evaluate(q - Eigen::Vector3d(1e-10, 0, 0), left) && field.evaluate(q + Eigen::Vector3d(1e-10, 0, 0), right));
    worst_jump_value = std::max(worst_jump_value, std::abs(left.distance - right.distance));
    worst_jump_gradient = std::max(worst_jump_gradient, (left.gradient - right.gradient).norm());
  }
  EXPECT_LT(worst_fd, 1e-6);
  EXPECT_LT(worst_jump_value, 1e-8);     // f' <= sqrt(3) times 2e-10 m
  EXPECT_LT(worst_jump_gradient, 1e-5);  // f'' <= ~ 2 / res times 2e-10 m, plus rounding of 1e-16 / 1e-10
}

TEST(DistanceField, NeverAboveExactFclByMoreThanOneCellNearGeb079Voxels) {
  const ObstacleSpec spec = field_test_geb079();
  const auto map = geometry_detail::load_voxel_map(spec);
  // The field of the corridor's east part (x >= 17 m) keeps the test fast; the probes lie at
  // x >= 18 m, so every voxel within their 0.6 m is in it and the exact FCL distance to the whole
  // map is the distance to the part.
  OccupiedVoxels v = map->voxels();
  OccupiedVoxels part;
  part.resolution_m = v.resolution_m;
  for (std::size_t i = 0; i < v.centres_M.size(); ++i)
    if (v.centres_M[i].x() >= 17.0) {
      part.centres_M.push_back(v.centres_M[i]);
      part.sizes_m.push_back(v.sizes_m[i]);
    }
  DistanceFieldOptions o;
  o.resolution_m = v.resolution_m;
  o.max_distance_m = 0.7;
  const DistanceField field(voxel_shapes(part), o);
  std::printf("geb079 field: %d x %d x %d cells, %zu marked, build %.3f s (transform %.3f s), field %.1f MB, "
              "transform %.1f MB\n",
              field.stats().cells.x(), field.stats().cells.y(), field.stats().cells.z(), field.stats().marked_cells,
              field.stats().build_s, field.stats().transform_s, field.stats().field_bytes / 1e6,
              field.stats().transform_bytes / 1e6);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, part.centres_M.size() - 1);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  int checked = 0;
  double worst_over = -1.0, worst_under = -1.0;
  while (checked < 200) {
    const Eigen::Vector3d p = part.centres_M[pick(rng)] + Eigen::Vector3d(u(rng), u(rng), u(rng));
    if (p.x() < 18.0) continue;
    const double exact = fcl_point_distance(*map->fcl_octree(), Eigen::Isometry3d::Identity(), p);
    if (exact <= 0.0 || exact > 0.6) continue;
    FieldSample s;
    ASSERT_TRUE(field.evaluate(p, s));
    ++checked;
    worst_over = std::max(worst_over, s.distance - exact);
    worst_under = std::max(worst_under, exact - s.distance);
    // The stated bound: f <= D + res (docs/design.md, "Static distance field").
    EXPECT_LE(s.distance, exact + field.overestimate_bound_m() + 1e-9) << "at " << p.transpose();
    // And below by at most (1 + (sqrt 3 - 1) / 2) res for voxels at the map's resolution.
    EXPECT_GE(s.distance, exact - 1.3661 * field.resolution_m() - 1e-9) << "at " << p.transpose();
    EXPECT_GE(field.lower_bound(p), -1e9);
    EXPECT_LE(field.lower_bound(p), s.distance + 1e-9);
    EXPECT_LE(field.tight_lower_bound(p), s.distance + 1e-9);
  }
  std::printf("geb079 (res %.2f m): field - exact in [%.4f, %.4f] m over %d points\n", v.resolution_m, -worst_under,
              worst_over, checked);
}

TEST(DistanceField, NeverAboveExactFclByMoreThanOneCellNearMeshes) {
  for (const char* file : {"meshes/pmb2/base_collision.stl", "meshes/objects/2x4x48.dae"}) {
    const MeshField m = mesh_field_2cm(file);
    const auto& g = m.geometry;
    const DistanceField& field = m.field;
    std::mt19937 rng(5);
    int checked = 0;
    double worst_over = -1.0, worst_under = -1.0;
    while (checked < 200) {
      const Eigen::Vector3d p = point_about(m.bounds, rng);
      const double exact = fcl_point_distance(*g.fcl_geometry, Eigen::Isometry3d::Identity(), p);
      if (exact <= 0.0 || exact > 0.4) continue;
      FieldSample s;
      ASSERT_TRUE(field.evaluate(p, s));
      ++checked;
      worst_over = std::max(worst_over, s.distance - exact);
      worst_under = std::max(worst_under, exact - s.distance);
      EXPECT_LE(s.distance, exact + field.overestimate_bound_m() + 1e-9) << file << " at " << p.transpose();
      // Triangles: D_U >= D - sqrt(3) res on top of the 1.37 cells (header).
      EXPECT_GE(s.distance, exact - (1.3661 + 1.7321) * field.resolution_m() - 1e-9) << file;
      EXPECT_LE(field.lower_bound(p), s.distance + 1e-9);
    }
    std::printf("%s (res 0.02 m): field - exact in [%.4f, %.4f] m\n", file, -worst_under, worst_over);
  }
}

// DistanceField::tight_lower_bound (docs/design.md, "Static distance field"): never above f, never
// below lower_bound (sqrt(res^2 + a^2) <= res + a), and a bound for balls: f(p') >= tight(p) -
// |p' - p| for p' near p, as the culling of a cover sphere of radius |p' - p| about p uses it.
// Seeded points about the PMB2 hull's field at 2 cm, pairs up to 6 cm apart; the tolerance 1e-9 m
// covers the float storage of E (the same for lower_bound). It must also be tighter somewhere
// (the point of it): by more than 0.2 cells on average (measured 0.36).
TEST(DistanceField, TightLowerBoundBoundsTheFieldAndBallsAboutAPoint) {
  const MeshField m = mesh_field_2cm("meshes/pmb2/base_collision.stl");
  const DistanceField& field = m.field;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> offset(-0.035, 0.035);
  int checked = 0;
  double gain = 0.0;
  while (checked < 2000) {
    const Eigen::Vector3d p = point_about(m.bounds, rng);
    FieldSample s;
    if (!field.evaluate(p, s) || s.distance >= field.covered_m()) continue;
    const double tight = field.tight_lower_bound(p), loose = field.lower_bound(p);
    EXPECT_LE(tight, s.distance + 1e-9) << "at " << p.transpose();
    EXPECT_GE(tight, loose - 1e-12) << "at " << p.transpose();
    const Eigen::Vector3d q = p + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    FieldSample t;
    if (field.evaluate(q, t) && t.distance < field.covered_m())
      EXPECT_GE(t.distance, tight - (q - p).norm() - 1e-9) << "at " << p.transpose() << " and " << q.transpose();
    gain += tight - loose;
    ++checked;
  }
  std::printf("tight_lower_bound: %.3f cells above lower_bound on average\n", gain / checked / field.resolution_m());
  EXPECT_GT(gain / checked, 0.2 * field.resolution_m());
}

// DistanceField::evaluate's sums in their documented order, written out in scalars: over y from
// 0, then over x (the sums of weights alone from their first product, the same bits as from 0:
// every product is >= +0), then z as (0 + 2) + (1 + 3). The plans' trajectories are pinned bit
// for bit to these sums, so the comparison is exact (no tolerance): a reordering, a fused
// multiply-add or a skipped 0 + in a sum that can hold -0 fails it. Seeded points about the PMB2
// hull's field at 2 cm.
TEST(DistanceField, EvaluateSumsInTheirDocumentedOrderBitForBit) {
  const MeshField m = mesh_field_2cm("meshes/pmb2/base_collision.stl");
  const DistanceField& field = m.field;
  const double res = field.resolution_m();
  const Eigen::Vector3d origin = field.node_position(0, 0, 0);
  std::mt19937 rng(23);
  int checked = 0;
  while (checked < 2000) {
    const Eigen::Vector3d p = point_about(m.bounds, rng);
    FieldSample s;
    if (!field.evaluate(p, s)) continue;
    const Eigen::Array3d u = (p - origin).array() / res;
    const Eigen::Vector3i i0 = u.cast<int>().matrix();
    const Eigen::Array3d t = u - i0.array().cast<double>();
    double wx[4], wy[4], wz[4], dx[4], dy[4], dz[4];
    geometry_detail::bspline_weights(t.x(), wx, dx);
    geometry_detail::bspline_weights(t.y(), wy, dy);
    geometry_detail::bspline_weights(t.z(), wz, dz);
    double v[4], x[4], y[4];
    for (int c = 0; c < 4; ++c) {
      v[c] = 0.0, x[c] = 0.0, y[c] = 0.0;
      for (int a = 0; a < 4; ++a) {
        double ty = 0.0, uy = 0.0;
        for (int b = 0; b < 4; ++b) {
          const double e = field.node_distance(i0.x() - 1 + a, i0.y() - 1 + b, i0.z() - 1 + c);
          ty += wy[b] * e;
          uy += dy[b] * e;
        }
        v[c] += wx[a] * ty;
        x[c] += dx[a] * ty;
        y[c] += wx[a] * uy;
      }
    }
    const auto z_sum = [](const double w[4], const double f[4]) { return (w[0] * f[0] + w[2] * f[2]) + (w[1] * f[1] + w[3] * f[3]); };
    const double value = z_sum(wz, v);
    EXPECT_EQ(s.distance, value - geometry_detail::kFieldHalfDiagonal * res) << "at " << p.transpose();
    EXPECT_EQ(s.gradient.x(), z_sum(wz, x) / res) << "at " << p.transpose();
    EXPECT_EQ(s.gradient.y(), z_sum(wz, y) / res) << "at " << p.transpose();
    EXPECT_EQ(s.gradient.z(), z_sum(dz, v) / res) << "at " << p.transpose();
    ++checked;
  }
}

// DistanceField::axis_slope_bound(), which the field pairs' temporal coherence relies on:
// f(q) >= f(p) - slope |q - p|_1 for seeded points p, q up to 6 cm apart about the PMB2 hull's
// field at 2 cm, and every component of grad f within the slope. Tolerance 1e-12 m: the spline's
// double sums (the bound itself carries the float storage of E). The bound must be nearly reached
// somewhere (a component above 0.9), or it would be a needless slack.
TEST(DistanceField, AxisSlopeBoundsTheFieldAlongEveryAxis) {
  const MeshField m = mesh_field_2cm("meshes/pmb2/base_collision.stl");
  const DistanceField& field = m.field;
  const double slope = field.axis_slope_bound();
  EXPECT_GT(slope, 1.0);
  EXPECT_LT(slope, 1.0 + 1e-4);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> offset(-0.06, 0.06);
  int checked = 0;
  double steepest = 0.0;
  while (checked < 3000) {
    const Eigen::Vector3d p = point_about(m.bounds, rng);
    const Eigen::Vector3d q = p + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    FieldSample sp, sq;
    if (!field.evaluate(p, sp) || !field.evaluate(q, sq)) continue;
    ASSERT_TRUE(field.answers(p));
    EXPECT_GE(sq.distance, sp.distance - slope * (q - p).lpNorm<1>() - 1e-12) << "at " << p.transpose() << " and " << q.transpose();
    EXPECT_LE(sp.gradient.cwiseAbs().maxCoeff(), slope + 1e-12) << "at " << p.transpose();
    steepest = std::max(steepest, sp.gradient.cwiseAbs().maxCoeff());
    ++checked;
  }
  EXPECT_GT(steepest, 0.9);
  FieldSample outside;
  const Eigen::Vector3d far_away(100.0, 100.0, 100.0);
  EXPECT_FALSE(field.answers(far_away));
  EXPECT_FALSE(field.evaluate(far_away, outside));
}

// The field cache: a second build of the same shapes and options is read back, node for node
// equal (exact: the same floats), and answers every query as the built one; other options are
// another key; a truncated or foreign file is built again; `off` writes nothing.
TEST(DistanceField, CacheReadsBackTheSameFieldByContentKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("tandem_field_cache_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(::setenv("TANDEM_FIELD_CACHE", dir.c_str(), 1), 0);
  OccupiedShape box;
  box.box.half = Eigen::Vector3d(0.3, 0.2, 0.1);
  box.box.X_FB.translation() = Eigen::Vector3d(0.5, -0.2, 0.3);
  OccupiedShape rod;
  rod.kind = OccupiedShape::Kind::kSegment;
  rod.p[0] = Eigen::Vector3d(-0.4, 0.1, 0.0);
  rod.p[1] = Eigen::Vector3d(-0.1, 0.4, 0.5);
  rod.radius = 0.05;
  DistanceFieldOptions o;
  o.resolution_m = 0.05;
  o.max_distance_m = 0.3;
  const auto built = geometry_detail::cached_distance_field({box, rod}, o);
  EXPECT_FALSE(built->stats().from_cache);
  const auto read = geometry_detail::cached_distance_field({box, rod}, o);
  ASSERT_TRUE(read->stats().from_cache);
  ASSERT_EQ(read->stats().cells, built->stats().cells);
  EXPECT_EQ(read->stats().marked_cells, built->stats().marked_cells);
  const Eigen::Vector3i n = built->stats().cells;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) ASSERT_EQ(read->node_distance(i, j, k), built->node_distance(i, j, k));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.8, 1.0);
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    FieldSample a, b;
    ASSERT_EQ(built->evaluate(p, a), read->evaluate(p, b));
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.gradient, b.gradient);
  }
  DistanceFieldOptions finer = o;
  finer.resolution_m = 0.04;
  EXPECT_NE(geometry_detail::field_key({box, rod}, finer), geometry_detail::field_key({box, rod}, o));
  EXPECT_NE(geometry_detail::field_key({box}, o), geometry_detail::field_key({box, rod}, o));
  EXPECT_FALSE(geometry_detail::cached_distance_field({box, rod}, finer)->stats().from_cache);
  // A truncated file is not a field: built again (and rewritten whole).
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    std::filesystem::resize_file(entry.path(), std::filesystem::file_size(entry.path()) / 2);
  EXPECT_FALSE(geometry_detail::cached_distance_field({box, rod}, o)->stats().from_cache);
  EXPECT_TRUE(geometry_detail::cached_distance_field({box, rod}, o)->stats().from_cache);
  // off: nothing read, nothing written.
  std::filesystem::remove_all(dir);
  ASSERT_EQ(::setenv("TANDEM_FIELD_CACHE", "off", 1), 0);
  EXPECT_FALSE(geometry_detail::cached_distance_field({box, rod}, o)->stats().from_cache);
  EXPECT_FALSE(std::filesystem::exists(dir));
  ::unsetenv("TANDEM_FIELD_CACHE");
}

TEST(DistanceField, RejectsBadInput) {
  DistanceFieldOptions o;
  EXPECT_THROW(DistanceField({}, o), Error);
  OccupiedShape s;
  s.box.half.setConstant(0.5);
  o.resolution_m = 0.0;
  EXPECT_THROW(DistanceField({s}, o), Error);
  o.resolution_m = 0.001;
  o.max_distance_m = 5.0;
  o.max_cells = 1000;
  try {
    DistanceField f({s}, o);
    ADD_FAILURE() << "a huge grid was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("collision.field_resolution_m"), std::string::npos) << e.what();
  }
}

// Every vertex and sampled surface point of the body lies in some sphere of its cover.
void expect_covered(const TriangleMesh& surface, const std::vector<geometry_detail::CoverSphere>& cover,
                    const Eigen::Isometry3d& X_GS, const char* what) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto inside = [&](const Eigen::Vector3d& p) {
    for (const auto& s : cover)
      if ((p - s.c_G).norm() <= s.radius * (1.0 + 1e-9) + 1e-12) return true;
    return false;
  };
  for (const auto& v : surface.vertices) ASSERT_TRUE(inside(X_GS * v)) << what << ": vertex " << v.transpose();
  for (const Eigen::Vector3i& t : surface.triangles)
    for (int k = 0; k < 20; ++k) {
      double a = u(rng), b = u(rng);
      if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
      const Eigen::Vector3d p = surface.vertices[t[0]] + a * (surface.vertices[t[1]] - surface.vertices[t[0]]) +
                                b * (surface.vertices[t[2]] - surface.vertices[t[0]]);
      ASSERT_TRUE(inside(X_GS * p)) << what << ": surface point " << p.transpose();
    }
}

TEST(SphereCover, CoversEveryVertexAndSurfacePoint) {
  for (const char* file : {"meshes/pmb2/base_collision.stl", "meshes/objects/2x4x48.dae", "meshes/husky/base_link.stl"}) {
    const auto g = geometry_detail::make_body_geometry(mesh(file), file);
    for (double cell : {0.02, 0.05, 0.1}) {
      const auto cover = geometry_detail::cover_spheres(g, cell);
      double r_max = 0.0;
      for (const auto& s : cover) r_max = std::max(r_max, s.radius);
      std::printf("%s cell %.2f: %zu spheres, largest radius %.4f m\n", file, cell, cover.size(), r_max);
      EXPECT_LE(r_max, 0.5 * std::sqrt(3.0) * cell * (1.0 + 1e-9));
      expect_covered(*g.mesh, cover, Eigen::Isometry3d::Identity(), file);
    }
  }
  // Primitives: a box as its 12 triangles; a capsule and a cylinder through their surfaces
  // sampled as fine meshes (rings of points).
  const auto box_g = geometry_detail::make_body_geometry(box(0.5, 0.3, 0.2), "box");
  expect_covered(geometry_detail::box_mesh(Eigen::Vector3d(0.5, 0.3, 0.2)),
                 geometry_detail::cover_spheres(box_g, 0.05), Eigen::Isometry3d::Identity(), "box");
  for (bool is_capsule : {true, false}) {
    const double r = 0.03, length = 0.44;
    const GeometrySpec spec = is_capsule ? capsule(r, length) : cylinder(r, length);
    const auto cover = geometry_detail::cover_spheres(geometry_detail::make_body_geometry(spec, "prim"), 0.05);
    TriangleMesh ring;  // points only: the side at many heights and angles, the caps / discs
    for (int i = 0; i <= 200; ++i)
      for (int k = 0; k < 24; ++k) {
        const double phi = 2 * M_PI * k / 24, z = -0.5 * length + length * i / 200.0;
        ring.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
      }
    for (int i = 0; i <= 20; ++i)
      for (int k = 0; k < 24; ++k) {
        const double phi = 2 * M_PI * k / 24, t = M_PI / 2 * i / 20.0;
        for (double sign : {-1.0, 1.0}) {
          if (is_capsule)
            ring.vertices.emplace_back(r * std::cos(t) * std::cos(phi), r * std::cos(t) * std::sin(phi),
                                       sign * (0.5 * length + r * std::sin(t)));
          else
            ring.vertices.emplace_back(r * i / 20.0 * std::cos(phi), r * i / 20.0 * std::sin(phi), sign * 0.5 * length);
        }
      }
    expect_covered(ring, cover, Eigen::Isometry3d::Identity(), is_capsule ? "capsule" : "cylinder");
  }
}

// The world's field pairs against its exact pairs: the field distance never exceeds the exact one
// by more than the field's resolution (the cover only lowers it), and the witness model holds.
TEST(FieldWorld, FieldPairsAgainstExactPairsNearGeb079AndAMeshObstacle) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), capsule(0.03, 0.44));
  scene.robots[0].platform.geometry.proxy = GeometrySpec::Proxy::kSphere;
  scene.obstacles.push_back(field_test_geb079());
  scene.obstacles.push_back(post_obstacle(24.0, 0.3));
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), map_body(0)},   {map_body(0), platform(1)},
                                                        {platform(0), obstacle_body(1)}, {obstacle_body(1), platform(1)}};
  FclWorldOptions field_options;
  field_options.static_distance = FclWorldOptions::StaticDistance::kField;
  field_options.field_max_distance_m = 0.75;  // activation 0.3 m + the hull's proxy sphere 0.38 m
  auto field = make_fcl_world(scene, pairs, field_options);
  FclWorldOptions exact_options;
  exact_options.map_query = FclWorldOptions::MapQuery::kExactOctree;
  auto exact = make_fcl_world(scene, pairs, exact_options);
  std::mt19937 rng(23);
  DistanceRequest request;
  request.activation_distance_m = 0.3;
  DistanceResult rf, re;
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const BodyPoses poses = two_poses(random_pose(rng, Eigen::Vector3d(24.0, 0.3, 0.4), 0.5),
                                      random_pose(rng, Eigen::Vector3d(24.0, 0.3, 0.5), 0.4));
    field->distances(poses, request, rf);
    exact->distances(poses, request, re);
    for (const PairDistance& f : rf.pairs) {
      const auto it = std::find_if(re.pairs.begin(), re.pairs.end(), [&](const PairDistance& e) { return e.a == f.a && e.b == f.b; });
      if (it == re.pairs.end()) continue;  // exact distance >= the activation distance: no upper limit to check
      ++compared;
      constexpr double res = 0.08;  // the map's; the obstacle's field takes it too
      EXPECT_LE(f.distance_m, it->distance_m + res + 1e-9);
      if (f.distance_m > 0.0) {
        EXPECT_NEAR((f.p_WB - f.p_WA).norm(), f.distance_m, 1e-9);
        EXPECT_NEAR(f.nhat_AB_W.norm(), 1.0, 1e-9);
        EXPECT_GT(f.round_a_m + f.round_b_m, 0.0);
      }
    }
    // A pair the exact engine puts within the activation distance minus a cell is reported.
    for (const PairDistance& e : re.pairs)
      if (e.distance_m < request.activation_distance_m - 0.08 - 1e-9)
        EXPECT_TRUE(std::any_of(rf.pairs.begin(), rf.pairs.end(), [&](const PairDistance& f) { return f.a == e.a && f.b == e.b; }));
  }
  EXPECT_GT(compared, 20);
  // all_pairs requests (the clearance report) stay exact.
  const BodyPoses poses = two_poses(random_pose(rng, Eigen::Vector3d(24.0, 0.3, 0.4), 0.3),
                                    random_pose(rng, Eigen::Vector3d(24.0, 0.3, 0.5), 0.3));
  DistanceRequest all;
  all.all_pairs = true;
  auto exact_proxy = make_fcl_world(scene, pairs);
  DistanceResult a, b;
  field->distances(poses, all, a);
  exact_proxy->distances(poses, all, b);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); ++i) EXPECT_EQ(a.pairs[i].distance_m, b.pairs[i].distance_m);
}

TEST(FieldWorld, ActivationBeyondTheFieldIsAClearError) {
  SceneModel scene = two_platforms(sphere(0.2), sphere(0.2));
  ObstacleSpec post;
  post.name = "post";
  post.geometry = box(0.1, 0.1, 1.0);
  scene.obstacles.push_back(post);
  FclWorldOptions o;
  o.static_distance = FclWorldOptions::StaticDistance::kField;
  o.field_max_distance_m = 0.3;
  auto world = make_fcl_world(scene, {{platform(0), obstacle_body(0)}}, o);
  DistanceRequest request;
  request.activation_distance_m = 0.2;
  DistanceResult r;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.3, 0, 0);
  try {
    world->distances(two_poses(X, X), request, r);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("collision.field_max_distance_m"), std::string::npos) << e.what();
  }
}

// kObstacleField (`static_distance: auto`): an obstacle's pair reads the same 2 cm field as kField
// while the obstacles' grids fit kAutoFieldCells, and every pair reads the exact engine once they
// do not. Posts of 0.1 x 0.1 x 1 m: about 2.5 M nodes each at 2 cm (1.17 m of margin around
// them), so one fits and 20 (about 50 M) do not. Equality is exact: the same field or the same
// FCL query.
TEST(FieldWorld, AutoGivesObstaclesFieldsWithinTheBudgetAndExactBeyondIt) {
  const auto distances = [](const SceneModel& scene, const std::vector<std::pair<BodyId, BodyId>>& pairs,
                            FclWorldOptions::StaticDistance mode) {
    FclWorldOptions o;
    o.static_distance = mode;
    DistanceRequest request;
    request.activation_distance_m = 0.5;
    DistanceResult r;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0.4, 0.05, 0.5);
    make_fcl_world(scene, pairs, o)->distances(two_poses(X, X), request, r);
    std::vector<double> d;
    for (const PairDistance& p : r.pairs) d.push_back(p.distance_m);
    return d;
  };
  for (const int posts : {1, 20}) {
    SceneModel scene = two_platforms(sphere(0.2), sphere(0.2));
    std::vector<std::pair<BodyId, BodyId>> pairs;
    for (int k = 0; k < posts; ++k) {
      ObstacleSpec post;
      post.name = "post" + std::to_string(k);
      post.geometry = box(0.1, 0.1, 1.0);
      post.geometry.X_BG.translation() = Eigen::Vector3d(0.0, 3.0 * k, 0.5);
      scene.obstacles.push_back(post);
      pairs.push_back({platform(0), obstacle_body(k)});
    }
    const auto automatic = distances(scene, pairs, FclWorldOptions::StaticDistance::kObstacleField);
    const auto exact = distances(scene, pairs, FclWorldOptions::StaticDistance::kExact);
    ASSERT_FALSE(automatic.empty()) << posts;
    if (posts == 1) {
      EXPECT_EQ(automatic, distances(scene, pairs, FclWorldOptions::StaticDistance::kField));
      EXPECT_NE(automatic, exact);  // the field is conservative, not exact
    } else {
      EXPECT_EQ(automatic, exact);
    }
  }
}

// scenes/geb079-corridor.yaml with `collision.static_distance: field`: the penalties see the field
// (make_planning_world), the plan converges and the exact clearance (make_scene_world, FCL and the
// closed-form map queries) keeps delta. Measured: min clearance 0.1632 m (the plan with exact
// distances: 0.1441 m), delta 0.04 m; docs/PERFORMANCE.md's 0.136 m / 0.115 m were taken with the
// scene's earlier goal (25.45 m). The exact report runs on every 4th output sample (25 Hz) to keep
// the test near 5 s: between them a body moves at most ~1 cm at this scene's speeds (platforms
// <= 0.3 m/s, the arm's tips well under 1 m/s), far inside the 12 cm margin.
TEST(FieldWorld, Geb079CorridorPlansWithTheFieldAndKeepsDeltaInTheExactReport) {
  SceneModel scene = load_scene(repo_file("scenes/geb079-corridor.yaml"));
  scene.collision.static_distance = CollisionSettings::StaticDistance::kField;
  scene.generator.wall_time_limit_s = 900.0;  // sanitizer builds
  // Activation 0.24 m + the hulls' proxy spheres 0.38 m: 0.7 m is enough, and f below it is the
  // same as with the default 1 m (the spline then sees no clamped node), so the plan is too; a
  // smaller field builds faster.
  scene.collision.field_max_distance_m = 0.7;
  PlanResult r;
  const ClearanceReport c = plan_and_exact_clearance(scene, r);
  ASSERT_TRUE(r.converged);
  std::printf("geb079-corridor with the field: min clearance %.4f m (exact), delta %.3f m\n", c.min_clearance_m,
              scene.collision.delta_m);
  EXPECT_GE(c.min_clearance_m, scene.collision.delta_m);
  EXPECT_EQ(c.violations(), 0);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

// collision.cover_softness (docs/design.md, "A soft minimum over the cover spheres"): a field
// pair's distance is D = -k log sum exp(-d_i / k) over its spheres' distances d_i within the
// window of the minimum, k = softness * the cover's largest sphere radius. Checked at seeded
// random poses of a PMB2 hull and a capsule beside a meshed post: D <= the minimum (the world
// without softness) <= D + k ln(n); the terms hold the minimum and lie within the window; D is
// the soft minimum of the terms; and D's derivative along a translation of the moving body
// (central differences, h = 1e-6) is the softmax-weighted sum of the terms' witness-model
// derivatives nhat_i . v. The model takes the field's gradient as unit, which it is up to the
// spline's smoothing of the transform (|grad f| within a few per cent off features): tolerance
// 0.05 |v|, and the median error must be far smaller (2e-3 |v|; measured 6.3e-4, worst 8.2e-3).
TEST(FieldWorld, SoftMinimumBoundsAndItsDerivativeAlongAMotion) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), capsule(0.03, 0.44));
  scene.obstacles.push_back(post_obstacle(0.0, 0.3));
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), obstacle_body(0)}, {obstacle_body(0), platform(1)}};
  FclWorldOptions hard_options;
  hard_options.static_distance = FclWorldOptions::StaticDistance::kObstacleField;
  FclWorldOptions soft_options = hard_options;
  soft_options.cover_softness = 0.2;
  auto hard = make_fcl_world(scene, pairs, hard_options);
  auto soft = make_fcl_world(scene, pairs, soft_options);
  std::mt19937 rng(41);
  DistanceRequest request;
  request.activation_distance_m = 0.4;
  DistanceResult rh, rs;
  int compared = 0, differentiated = 0;
  std::vector<double> errors;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Isometry3d X0 = random_pose(rng, Eigen::Vector3d(0.0, 0.3, 0.3), 0.4);
    const Eigen::Isometry3d X1 = random_pose(rng, Eigen::Vector3d(0.0, 0.3, 0.5), 0.4);
    hard->distances(two_poses(X0, X1), request, rh);
    soft->distances(two_poses(X0, X1), request, rs);
    for (const PairDistance& h : rh.pairs) {
      if (!(h.distance_m > 1e-3)) continue;
      const auto it = std::find_if(rs.pairs.begin(), rs.pairs.end(), [&](const PairDistance& s) { return s.a == h.a && s.b == h.b; });
      ASSERT_NE(it, rs.pairs.end()) << "a pair within the band without softness is within it with softness";
      const PairDistance s = *it;
      if (!(s.distance_m > 0.0)) {  // contact: the soft minimum reached 0 (k ln n above the minimum)
        EXPECT_LT(h.distance_m, 0.2 * 0.05 * std::log(1000.0));
        continue;
      }
      ASSERT_GT(s.term_count, 0);
      const double k = s.soft_min_temperature_m;
      EXPECT_GT(k, 0.0);
      EXPECT_LE(k, 0.2 * 0.05 * std::sqrt(3.0) / 2.0 + 1e-12) << "k = softness * a sphere radius (<= cell sqrt(3) / 2)";
      double lowest = 1e9, sum = 0.0;
      for (int i = 0; i < s.term_count; ++i) {
        const WitnessTerm& t = rs.terms[s.first_term + i];
        lowest = std::min(lowest, t.distance_m);
        EXPECT_LT(t.distance_m, h.distance_m + FclWorldOptions::kSoftMinWindow * k + 1e-12);
        EXPECT_NEAR(t.nhat_AB_W.norm(), 1.0, 1e-9);
        sum += std::exp(-(t.distance_m - h.distance_m) / k);
      }
      EXPECT_NEAR(lowest, h.distance_m, 1e-12) << "the nearest sphere is a term";
      EXPECT_NEAR(s.distance_m, h.distance_m - k * std::log(sum), 1e-12);
      EXPECT_LE(s.distance_m, h.distance_m + 1e-15);
      EXPECT_GE(s.distance_m, h.distance_m - k * std::log(static_cast<double>(s.term_count)) - 1e-12);
      ++compared;
      // D along a translation v of the moving body against sum w_i nhat_i . (dp_moving / ds).
      const bool first_moves = h.a.kind == BodyId::Kind::kPlatform;
      Eigen::Vector3d v;
      for (int c = 0; c < 3; ++c) v[c] = std::normal_distribution<double>(0.0, 1.0)(rng);
      double model = 0.0;
      for (int i = 0; i < s.term_count; ++i) {
        const WitnessTerm& t = rs.terms[s.first_term + i];
        const double w = std::exp(-(t.distance_m - s.distance_m) / k);
        model += w * (first_moves ? -1.0 : 1.0) * t.nhat_AB_W.dot(v);
      }
      constexpr double kH = 1e-6;
      double d[2] = {0.0, 0.0};
      bool found = true;
      for (int side = 0; side < 2; ++side) {
        Eigen::Isometry3d Y0 = X0, Y1 = X1;
        (first_moves ? Y0 : Y1).translation() += (side == 0 ? kH : -kH) * v;
        soft->distances(two_poses(Y0, Y1), request, rs);
        const auto p = std::find_if(rs.pairs.begin(), rs.pairs.end(), [&](const PairDistance& x) { return x.a == h.a && x.b == h.b; });
        found = found && p != rs.pairs.end();
        if (p != rs.pairs.end()) d[side] = p->distance_m;
      }
      if (!found) continue;
      const double error = std::abs((d[0] - d[1]) / (2 * kH) - model) / v.norm();
      EXPECT_LT(error, 0.05);
      errors.push_back(error);
      ++differentiated;
      soft->distances(two_poses(X0, X1), request, rs);  // (rs back at this trial's poses)
    }
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors.empty() ? 1.0 : errors[errors.size() / 2];
  std::printf("soft minimum: %d pairs compared, %d derivatives, median |fd - model| / |v| %.2e, worst %.2e\n", compared,
              differentiated, median, errors.empty() ? 0.0 : errors.back());
  EXPECT_GT(compared, 20);
  EXPECT_GT(differentiated, 20);
  EXPECT_LT(median, 2e-3);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

// A field pair enters the activation band continuously with the soft minimum: it is reported once
// its soft minimum D falls below the activation distance, not once its nearest sphere does (D
// lies up to k ln n below that sphere's distance, so the penalty would start at kappa(seed -
// k ln n) > 0: a jump of the right-hand side at every entry; docs/design.md, "A soft minimum over
// the cover spheres"). A PMB2 hull at seeded orientations walks straight at a meshed post in
// steps of 0.25 mm: the first reported D lies within a step of the seed (the soft minimum of
// distances that change by at most |grad f| <= 1.1 per metre of translation: tolerance 1.1 steps
// + 1e-9), and D changes by at most that per step afterwards. The hull's soft minimum here spans
// 34 to 63 spheres at the entry: a pair reported once its nearest sphere entered (the code before
// this test) entered at D 7 to 18 mm below the seed, and failed the first check in every trial.
// The field pairs' temporal coherence (each cover sphere bounded from its last centre before
// the field is read) changes no answer: one world queried along seeded random walks of a PMB2
// hull and a capsule beside a meshed post (steps of 0.1-20 mm, now and then a jump of up to
// 0.4 m or a pose far away), against a new world at every pose, which has no past. Every
// reported number must be equal bit for bit: a sphere the bound skips is neither the nearest
// nor a term of the soft minimum. Also the culled pairs and the field queries' count.
TEST(FieldWorld, CoherentSphereBoundsKeepEveryAnswerBitForBit) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), capsule(0.03, 0.44));
  scene.obstacles.push_back(post_obstacle(0.0, 0.3));
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), obstacle_body(0)}, {obstacle_body(0), platform(1)}};
  FclWorldOptions options;
  options.static_distance = FclWorldOptions::StaticDistance::kObstacleField;
  options.cover_softness = 0.1;
  auto walker = make_fcl_world(scene, pairs, options);
  std::mt19937 rng(47);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), chance(0.0, 1.0);
  DistanceRequest request;
  request.activation_distance_m = 0.54;
  DistanceResult rw, rf;
  Eigen::Isometry3d X0 = random_pose(rng, Eigen::Vector3d(0.0, 0.3, 0.3), 0.3);
  Eigen::Isometry3d X1 = random_pose(rng, Eigen::Vector3d(0.0, 0.3, 0.5), 0.3);
  const Eigen::Isometry3d far_away = Eigen::Translation3d(20.0, 20.0, 20.0) * Eigen::Isometry3d::Identity();
  int reported = 0, terms = 0;
  for (int step = 0; step < 150; ++step) {
    const double r = chance(rng);
    if (r < 0.05) {
      X0 = random_pose(rng, Eigen::Vector3d(0.0, 0.3, 0.3), 0.4);
    } else {
      const double size = r < 0.5 ? 1e-4 : r < 0.9 ? 2e-3 : 2e-2;
      X0.translation() += size * Eigen::Vector3d(unit(rng), unit(rng), 0.2 * unit(rng));
      X0.linear() = Eigen::AngleAxisd(10.0 * size * unit(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * X0.linear();
    }
    X1.translation() += 2e-3 * Eigen::Vector3d(unit(rng), unit(rng), 0.0);
    const Eigen::Isometry3d Y1 = chance(rng) < 0.05 ? far_away : X1;
    walker->distances(two_poses(X0, Y1), request, rw);
    make_fcl_world(scene, pairs, options)->distances(two_poses(X0, Y1), request, rf);
    ASSERT_EQ(rw.pairs.size(), rf.pairs.size()) << "step " << step;
    ASSERT_EQ(rw.terms.size(), rf.terms.size()) << "step " << step;
    EXPECT_EQ(rw.culled_pairs, rf.culled_pairs);
    EXPECT_EQ(rw.narrow_phase_queries, rf.narrow_phase_queries);
    for (std::size_t k = 0; k < rw.pairs.size(); ++k) {
      const PairDistance &w = rw.pairs[k], &f = rf.pairs[k];
      EXPECT_EQ(w.distance_m, f.distance_m) << "step " << step;
      EXPECT_EQ(w.p_WA, f.p_WA);
      EXPECT_EQ(w.p_WB, f.p_WB);
      EXPECT_EQ(w.nhat_AB_W, f.nhat_AB_W);
      EXPECT_EQ(w.term_count, f.term_count);
      EXPECT_EQ(w.soft_min_temperature_m, f.soft_min_temperature_m);
    }
    for (std::size_t k = 0; k < rw.terms.size(); ++k) {
      EXPECT_EQ(rw.terms[k].distance_m, rf.terms[k].distance_m) << "step " << step;
      EXPECT_EQ(rw.terms[k].p_WA, rf.terms[k].p_WA);
      EXPECT_EQ(rw.terms[k].p_WB, rf.terms[k].p_WB);
      EXPECT_EQ(rw.terms[k].nhat_AB_W, rf.terms[k].nhat_AB_W);
    }
    reported += static_cast<int>(rw.pairs.size());
    terms += static_cast<int>(rw.terms.size());
  }
  std::printf("coherent field pairs: %d pairs reported, %d terms\n", reported, terms);
  EXPECT_GE(reported, 100);  // the walk stays mostly in the band: the comparison has content
  EXPECT_GE(terms, 2 * reported);
}

TEST(FieldWorld, SoftMinimumPairsEnterTheBandContinuously) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), capsule(0.03, 0.44));
  scene.obstacles.push_back(post_obstacle(0.0, 0.3));
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), obstacle_body(0)}};
  FclWorldOptions options;
  options.static_distance = FclWorldOptions::StaticDistance::kObstacleField;
  options.cover_softness = 0.2;
  auto world = make_fcl_world(scene, pairs, options);
  std::mt19937 rng(43);
  DistanceRequest request;
  request.activation_distance_m = 0.4;
  DistanceResult r;
  constexpr double kStep = 2.5e-4;
  const Eigen::Isometry3d far_away = Eigen::Translation3d(20.0, 20.0, 20.0) * Eigen::Isometry3d::Identity();
  int entries = 0;
  double largest_gap = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    const Eigen::Isometry3d start = random_pose(rng, Eigen::Vector3d(0.0, 0.3, 0.5), 0.0);
    Eigen::Vector3d towards;  // a horizontal approach from a random side, at the post's mid-height
    const double angle = std::uniform_real_distribution<double>(0.0, 2.0 * 3.14159265358979)(rng);
    towards << std::cos(angle), std::sin(angle), 0.0;
    double previous = -1.0;
    bool entered = false;
    for (double s = 1.5; s > 0.0; s -= kStep) {
      Eigen::Isometry3d X = start;
      X.translation() = Eigen::Vector3d(0.0, 0.3, 0.5) + s * towards;
      world->distances(two_poses(X, far_away), request, r);
      if (r.pairs.empty()) {
        ASSERT_FALSE(entered) << "trial " << trial << ": the pair left the band on the way in at " << s << " m";
        continue;
      }
      const PairDistance& p = r.pairs.front();
      if (p.distance_m < 0.3) break;  // well inside the band: the entry is what is checked
      if (!entered) {
        EXPECT_GE(p.distance_m, request.activation_distance_m - 1.1 * kStep - 1e-9)
            << "trial " << trial << ": entered the band at D = " << p.distance_m << " m (terms " << p.term_count << ")";
        largest_gap = std::max(largest_gap, request.activation_distance_m - p.distance_m);
        entered = true;
        ++entries;
      } else {
        EXPECT_LE(std::abs(p.distance_m - previous), 1.1 * kStep + 1e-9) << "trial " << trial << " at " << s << " m";
      }
      previous = p.distance_m;
    }
  }
  std::printf("soft minimum entries: %d, largest seed - D at the first report %.2e m\n", entries, largest_gap);
  EXPECT_GE(entries, 10);
}

}  // namespace
}  // namespace tandem
