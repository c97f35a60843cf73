// The FCL world: witness consistency and order independence over random poses, per pair type.

#include <gtest/gtest.h>

#include <tandem/core/error.hpp>
#include <tandem/geometry/fcl_world.hpp>

#include <cstdio>
#include <ostream>

#include "geometry/scene_builder.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

struct PairCase {
  const char* name;
  GeometrySpec a;
  GeometrySpec b;
  double spread_m;   // B's centre within +-spread of A's centre
  double tolerance;  // witness / halving tolerance, m (justified in cases())
  double normal_tolerance = 1e-6;  // |nhat_ab + nhat_ba|
};

// Tolerances: closed forms are exact to rounding (1e-9). FCL's mesh-mesh and mesh-box use
// closed-form triangle distances (1e-9 too; measured 4e-16). Pairs through FCL's GJK
// (cylinders, capsule-triangle) stop at GJK's convergence tolerance: measured worst 2.1e-6
// (cylinder-box) and 2.0e-5 (capsule-mesh) over these poses; 5e-5 leaves 2.5x margin and is
// still far below what matters for a 5 cm safety margin. GJK's witness points are less exact
// than its distance (the distance is stationary at the optimum, the points are not): the
// normals of the two orders differ by up to 5.7e-3 (cylinder-box, 0.33 deg); allow 1e-2.
// Exact pairs: 1e-6 (2 x 1e-9 m over d >= 1 mm, plus margin).
std::vector<PairCase> cases() {
  const GeometrySpec husky = mesh("meshes/husky/base_link.stl");
  const GeometrySpec pmb2 = mesh("meshes/pmb2/base_collision.stl");
  const GeometrySpec beam = mesh("meshes/objects/2x4x48.dae");
  return {
      {"box-box", box(0.6, 0.4, 0.3), box(0.3, 0.5, 0.2), 0.8, 1e-9},
      {"capsule-box", capsule(0.05, 0.4), box(0.3, 0.5, 0.2), 0.6, 1e-9},
      {"sphere-capsule", sphere(0.1), capsule(0.05, 0.4), 0.5, 1e-9},
      {"cylinder-box", cylinder(0.1, 0.3), box(0.3, 0.5, 0.2), 0.6, 5e-5, 1e-2},
      {"mesh-mesh", husky, pmb2, 1.0, 1e-9},
      {"mesh-mesh-same", pmb2, pmb2, 0.8, 1e-9},
      {"mesh-box", beam, box(0.3, 0.5, 0.2), 0.9, 1e-9},
      {"capsule-mesh", capsule(0.05, 0.4), husky, 0.8, 5e-5, 1e-2},
  };
}

// gtest prints parameters in test names and failures: the case name, not its bytes.
void PrintTo(const PairCase& c, std::ostream* os) { *os << c.name; }

const PairDistance* find_pair(const DistanceResult& r, const BodyId& a, const BodyId& b) {
  for (const auto& p : r.pairs)
    if (p.a == a && p.b == b) return &p;
  return nullptr;
}

class WorldPairs : public ::testing::TestWithParam<PairCase> {};

TEST_P(WorldPairs, WitnessesConsistentAndOrderIndependent) {
  const PairCase& c = GetParam();
  const SceneModel scene = two_platforms(c.a, c.b);
  // Both orders in one world: order independence is checked on the same poses.
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), platform(1)},
                                                        {platform(1), platform(0)}};
  auto world = make_fcl_world(scene, pairs);
  DistanceRequest request;
  request.all_pairs = true;
  std::mt19937 rng(7);
  DistanceResult r, moved;
  int separated = 0;
  double worst = 0.0, worst_normal = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Isometry3d X_WA = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
    Eigen::Isometry3d X_WB = random_pose(rng, Eigen::Vector3d::Zero(), c.spread_m);
    world->distances(two_poses(X_WA, X_WB), request, r);
    ASSERT_EQ(r.pairs.size(), 2u);
    const PairDistance& ab = *find_pair(r, platform(0), platform(1));
    const PairDistance& ba = *find_pair(r, platform(1), platform(0));
    EXPECT_NEAR(ab.distance_m, ba.distance_m, c.tolerance);
    if (ab.distance_m <= 1e-3) {
      EXPECT_EQ(ab.nhat_AB_W.norm(), ab.distance_m > 0 ? 1.0 : 0.0);
      continue;
    }
    ++separated;
    EXPECT_NEAR(ab.nhat_AB_W.norm(), 1.0, 1e-12);
    const double residual = (ab.p_WA + ab.distance_m * ab.nhat_AB_W - ab.p_WB).norm();
    EXPECT_LE(residual, c.tolerance) << c.name << " trial " << trial;
    // Swapped order: same distance, and the points swap roles (a valid witness pair of the
    // reversed pair; with flat features several pairs are closest, so compare the normals, whose
    // direction error is at most the point error over the distance).
    EXPECT_LE((ab.nhat_AB_W + ba.nhat_AB_W).norm(), c.normal_tolerance)
        << c.name << " trial " << trial;
    worst_normal = std::max(worst_normal, (ab.nhat_AB_W + ba.nhat_AB_W).norm());
    // Moving B by -(d/2) nhat: the distance is exactly d/2 (it changes by at most the
    // translation, and the moved witness pair is d/2 apart).
    X_WB.translation() -= 0.5 * ab.distance_m * ab.nhat_AB_W;
    world->distances(two_poses(X_WA, X_WB), request, moved);
    const double half = find_pair(moved, platform(0), platform(1))->distance_m;
    EXPECT_NEAR(half, 0.5 * ab.distance_m, c.tolerance) << c.name << " trial " << trial;
    worst = std::max(worst, std::abs(half - 0.5 * ab.distance_m));
  }
  EXPECT_GE(separated, 200) << c.name;
  std::printf("%s: %d separated poses, worst halving error %.2e m, normal mismatch %.2e\n",
              c.name, separated, worst, worst_normal);
}

INSTANTIATE_TEST_SUITE_P(PairTypes, WorldPairs, ::testing::ValuesIn(cases()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

void expect_world_error(const SceneModel& scene, const std::vector<std::pair<BodyId, BodyId>>& pairs,
                        const std::string& what) {
  try {
    make_fcl_world(scene, pairs);
    ADD_FAILURE() << "no error, expected one mentioning " << what;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(FclWorld, InvalidScenesThrowNamingTheBody) {
  const SceneModel scene = two_platforms(box(1, 1, 1), GeometrySpec{});
  expect_world_error(scene, {{platform(0), platform(1)}}, "follower/platform has no collision geometry");
  expect_world_error(scene, {{platform(0), platform(5)}}, "unknown body robot5/platform");
  expect_world_error(scene, {{platform(0), obstacle_body(0)}}, "unknown obstacle body obstacle:0");
  expect_world_error(two_platforms(box(1, -1, 1), box(1, 1, 1)), {{platform(0), platform(1)}},
                     "leader/platform: geometry.size_m: expected a positive number, got -1");
  const SceneModel missing = two_platforms(mesh("meshes/nothing_here.stl"), box(1, 1, 1));
  expect_world_error(missing, {{platform(0), platform(1)}}, "meshes/nothing_here.stl: mesh file not found");
  SceneModel maps = two_platforms(box(1, 1, 1), box(1, 1, 1));
  maps.obstacles = {octomap("meshes/maps/geb079.bt", "a"), octomap("meshes/maps/geb079.bt", "b")};
  expect_world_error(maps, {{map_body(0), map_body(1)}}, "two maps cannot be checked");
}

// Culling and counters: far pairs cost no narrow phase; a static obstacle is placed by its
// X_BG (= X_WG); the reported pairs keep the checked-pair order.
TEST(FclWorld, CullsFarPairsAndPlacesObstacles) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), capsule(0.1, 0.5));
  ObstacleSpec shelf;
  shelf.name = "shelf";
  shelf.geometry = box(0.4, 2.0, 1.0);
  shelf.geometry.X_BG.translation() = Eigen::Vector3d(3.0, 0.0, 0.5);
  scene.obstacles.push_back(shelf);
  const std::vector<std::pair<BodyId, BodyId>> pairs = {
      {platform(0), platform(1)}, {platform(0), obstacle_body(0)}, {platform(1), obstacle_body(0)}};
  auto world = make_fcl_world(scene, pairs);
  ASSERT_EQ(world->checked_pairs().size(), 3u);
  DistanceResult r;
  const auto at = [](double x) { return Eigen::Isometry3d(Eigen::Translation3d(x, 0.0, 0.0)); };
  world->distances(two_poses(at(-5.0), at(5.0)), DistanceRequest{}, r);
  EXPECT_TRUE(r.pairs.empty());
  EXPECT_EQ(r.culled_pairs, 3);
  EXPECT_EQ(r.narrow_phase_queries, 0);
  // Capsule axis along z, radius 0.1: 0.1 m from the shelf face at x = 2.8 when at x = 2.6.
  world->distances(two_poses(at(-5.0), at(2.6)), DistanceRequest{}, r);
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_TRUE(r.pairs[0].a == platform(1) && r.pairs[0].b == obstacle_body(0));
  EXPECT_NEAR(r.pairs[0].distance_m, 0.1, 1e-12);
  EXPECT_NEAR((r.pairs[0].nhat_AB_W - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_EQ(r.culled_pairs, 2);
  EXPECT_EQ(r.narrow_phase_queries, 1);
  // Overlap: contact is distance 0 without a normal.
  world->distances(two_poses(at(2.6), at(2.75)), DistanceRequest{}, r);
  ASSERT_EQ(r.pairs.size(), 3u);
  for (const auto& p : r.pairs) {
    EXPECT_EQ(p.distance_m, 0.0);
    EXPECT_EQ(p.nhat_AB_W.norm(), 0.0);
  }
}

}  // namespace
}  // namespace tandem
