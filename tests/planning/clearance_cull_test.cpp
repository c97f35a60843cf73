// The clearance report's culling (src/planning/clearance.cpp, ClearanceCull): exact pair queries
// skipped where a bound on the bodies' motion since an exactly measured sample proves that the
// query cannot change any figure of the report. Each test compares the culled report with the
// report of the same world whose reach is unknown (CollisionWorld::reach_m's default: nothing is
// culled), on seeded random smooth trajectories of the paper's robots around obstacles.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "geometry/body_geometry.hpp"
#include <tandem/collision/sphere_world.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>

namespace tandem {
namespace {

/// Forwards to `inner`, counting the pair distances it computes; with `cull` false it hides the
/// bodies' reach, so compute_clearance() measures every pair at every sample.
class CountingWorld final : public CollisionWorld {
 public:
  CountingWorld(CollisionWorld& inner, bool cull) : inner_(inner), cull_(cull) {}
  const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const override { return inner_.checked_pairs(); }
  void distances(const BodyPoses& poses, const DistanceRequest& request, DistanceResult& result) override {
    inner_.distances(poses, request, result);
    queries += static_cast<long>(result.pairs.size());
  }
  double reach_m(const BodyId& body) const override {
    return cull_ ? inner_.reach_m(body) : CollisionWorld::reach_m(body);
  }
  long queries = 0;

 private:
  CollisionWorld& inner_;
  bool cull_;
};

/// paper-meshes.yaml with its column moved next to the start, within reach of the trajectories below.
SceneModel paper_meshes() {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-meshes.yaml");
  scene.obstacles.at(0).geometry.X_BG.translation() = Eigen::Vector3d(0.8, -0.3, 0.6);
  return scene;
}

/// `count` samples at 100 Hz: the start configuration plus seeded sums of slow sines (platform
/// positions up to 1.2 m, headings and joints up to 0.8 rad; periods 3-12 s), a motion like a
/// plan's (a few cm and a few hundredths of a radian per sample). The closed chain is not kept:
/// the report places each body from q alone.
std::vector<TrajectorySample> wandering(const SceneModel& scene, unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = scene.coordinate_count();
  Eigen::VectorXd q0(n), amplitude(n), omega(n), phase(n);
  for (int i = 0; i < scene.robot_count(); ++i) {
    const int o = scene.coordinate_offset(i);
    q0.segment(o, scene.robots[i].coordinate_count()) = scene.robots[i].initial_q;
    for (int c = 0; c < scene.robots[i].coordinate_count(); ++c)
      amplitude[o + c] = (c < 2 ? 1.2 : (c == 3 || c == 4 ? 0.0 : 0.8)) * unit(rng);  // wheels do not move bodies
  }
  for (int c = 0; c < n; ++c) {
    omega[c] = 2.0 * M_PI / (3.0 + 9.0 * unit(rng));
    phase[c] = 2.0 * M_PI * unit(rng);
  }
  std::vector<TrajectorySample> samples(count);
  for (int k = 0; k < count; ++k) {
    samples[k].t = 0.01 * k;
    samples[k].q = q0;
    for (int c = 0; c < n; ++c) samples[k].q[c] += amplitude[c] * (std::sin(omega[c] * samples[k].t + phase[c]) - std::sin(phase[c]));
  }
  return samples;
}

/// Every figure of the two reports, within `tolerance_m` for distances (0: bit for bit).
void expect_same_report(const ClearanceReport& culled, const ClearanceReport& full, double tolerance_m) {
  ASSERT_EQ(culled.status, ClearanceStatus::kComplete);
  ASSERT_EQ(full.status, ClearanceStatus::kComplete);
  EXPECT_NEAR(culled.min_clearance_m, full.min_clearance_m, tolerance_m);
  EXPECT_EQ(culled.violations(), full.violations());
  EXPECT_EQ(culled.warnings, full.warnings);
  ASSERT_EQ(culled.pairs.size(), full.pairs.size());
  for (size_t i = 0; i < full.pairs.size(); ++i) {
    const PairClearance &c = culled.pairs[i], &f = full.pairs[i];
    EXPECT_NEAR(c.min_distance_m, f.min_distance_m, tolerance_m) << "pair " << i;
    EXPECT_EQ(c.violations, f.violations) << "pair " << i;
    EXPECT_NEAR(c.time_below_activation_s, f.time_below_activation_s, 1e-12) << "pair " << i;
    if (tolerance_m == 0.0) {  // (with GJK pairs a tie within the tolerance may pick another sample)
      EXPECT_EQ(c.t_min_s, f.t_min_s) << "pair " << i;
      EXPECT_EQ(c.witness_a, f.witness_a) << "pair " << i;
      EXPECT_EQ(c.witness_b, f.witness_b) << "pair " << i;
    }
  }
  ASSERT_EQ(culled.t, full.t);
  ASSERT_EQ(culled.class_min.size(), full.class_min.size());
  for (size_t k = 0; k < full.class_min.size(); ++k)
    for (int c = 0; c < 5; ++c) {
      if (std::isinf(full.class_min[k][c])) {
        EXPECT_TRUE(std::isinf(culled.class_min[k][c])) << "sample " << k << ", class " << c;
      } else {
        EXPECT_NEAR(culled.class_min[k][c], full.class_min[k][c], tolerance_m) << "sample " << k << ", class " << c;
      }
    }
}

/// A sphere world over the scene's checked pairs: each moving body 1-4 seeded spheres up to 0.6 m
/// from its frame's origin (so that turning moves them, as it moves a link's far end), the column 6 spheres in a cluster near the robots' start.
SphereCollisionWorld sphere_world(const SceneModel& scene, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto pairs = default_checked_pairs(scene, bodies_with_geometry(scene));
  std::vector<SphereSet> sets;
  for (const auto& [a, b] : pairs)
    for (const BodyId& body : {a, b}) {
      if (std::any_of(sets.begin(), sets.end(), [&](const SphereSet& s) { return s.body == body; })) continue;
      SphereSet s;
      s.body = body;
      const int spheres = body.is_static() ? 6 : 1 + static_cast<int>(4 * unit(rng)) % 4;
      for (int i = 0; i < spheres; ++i) {
        const Eigen::Vector3d c = body.is_static()
                                      ? Eigen::Vector3d(0.5 + 2.0 * unit(rng), -0.5 + 2.5 * unit(rng), 0.4)
                                      : Eigen::Vector3d(1.2 * unit(rng) - 0.6, 1.2 * unit(rng) - 0.6, 0.1 * unit(rng));
        s.centres.push_back(c);
        s.radii_m.push_back(0.05 + 0.2 * unit(rng));
      }
      sets.push_back(std::move(s));
    }
  return SphereCollisionWorld(std::move(sets), pairs);
}

// Seeded property: in a closed-form world (every distance a function of the poses alone) the
// culled report equals the full one bit for bit, violations and activation times included, and
// the culling leaves out most queries (the anchors alone are 1/32 of them).
TEST(ClearanceCull, SphereWorldReportsAreTheFullOnesBitForBit) {
  const SceneModel scene = paper_meshes();
  long culled_queries = 0, full_queries = 0, violations = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SphereCollisionWorld world = sphere_world(scene, seed);
    const std::vector<TrajectorySample> samples = wandering(scene, seed, 1200);
    CountingWorld culling(world, true), every(world, false);
    const ClearanceReport culled = compute_clearance(scene, culling, samples);
    const ClearanceReport full = compute_clearance(scene, every, samples);
    expect_same_report(culled, full, 0.0);
    culled_queries += culling.queries;
    full_queries += every.queries;
    violations += full.violations();
  }
  EXPECT_GT(violations, 0) << "the draws should bring some pairs below delta";
  EXPECT_EQ(full_queries, 6L * 1200L * static_cast<long>(default_checked_pairs(scene, bodies_with_geometry(scene)).size()));
  EXPECT_LT(culled_queries, full_queries / 2) << culled_queries << " of " << full_queries;
  std::printf("sphere worlds: %ld of %ld pair queries (%ld violations)\n", culled_queries, full_queries, violations);
}

// The FCL world of paper-meshes (PMB2 hull meshes, capsule links, the beam's mesh, the column):
// the same figures within 5e-5 m, the accuracy of FCL's GJK pairs (sphere or capsule against a
// mesh, include/tandem/geometry/fcl_world.hpp), whose answers depend slightly on the queries
// before them (the witness seeds) in the full report as much as in the culled one.
TEST(ClearanceCull, FclWorldReportsAreTheFullOnes) {
  const SceneModel scene = paper_meshes();
  for (unsigned seed = 1; seed <= 1; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::vector<TrajectorySample> samples = wandering(scene, 100 + seed, 800);
    std::unique_ptr<CollisionWorld> a = make_scene_world(scene), b = make_scene_world(scene);
    CountingWorld culling(*a, true), every(*b, false);
    const ClearanceReport culled = compute_clearance(scene, culling, samples);
    const ClearanceReport full = compute_clearance(scene, every, samples);
    expect_same_report(culled, full, 5e-5);
    EXPECT_GT(full.violations(), 0) << "the draw should bring some pairs below delta";
    EXPECT_LT(culling.queries, every.queries / 2) << culling.queries << " of " << every.queries;
    std::printf("FCL world: %ld of %ld pair queries (%ld violations)\n", culling.queries, every.queries, full.violations());
  }
}

// The reach FclWorld reports holds every vertex of a mesh body, placed by its geometry origin.
TEST(ClearanceCull, FclReachHoldsTheGeometry) {
  const SceneModel scene = paper_meshes();
  std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  const BodyId platform{BodyId::Kind::kPlatform, 0, -1};
  const GeometrySpec& spec = scene.robots[0].platform.geometry;
  ASSERT_EQ(spec.type, GeometrySpec::Type::kMesh);
  const geometry_detail::BodyGeometry g = geometry_detail::make_body_geometry(spec, "leader/platform");
  double farthest = 0.0;
  for (const Eigen::Vector3d& v : g.mesh->vertices) farthest = std::max(farthest, (spec.X_BG * v).norm());
  const double reach = world->reach_m(platform);
  EXPECT_GE(reach, farthest);
  EXPECT_LT(reach, farthest + 0.3) << "a bound, but not a useless one";  // the box about a 0.5 m round hull
  EXPECT_TRUE(std::isinf(world->reach_m(BodyId{BodyId::Kind::kObstacle, -1, 0})));  // static: never moves
}

}  // namespace
}  // namespace tandem
