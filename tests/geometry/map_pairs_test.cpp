// Map pairs: FCL's octree traversal against brute force over the occupied voxels as boxes, the
// convex-proxy query (the default) against both, witness consistency, map pose, all_pairs.

#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <limits>
#include <memory>
#include <random>
#include <tuple>

#include <tandem/core/error.hpp>
#include <tandem/geometry/fcl_world.hpp>
#include <tandem/geometry/octomap.hpp>

#include "geometry/convex_distance.hpp"
#include "geometry/scene_builder.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;
using MapQuery = FclWorldOptions::MapQuery;

SceneModel scene_with_map(const GeometrySpec& body, const ObstacleSpec& map) {
  SceneModel scene = two_platforms(body, body);
  scene.obstacles.push_back(map);
  return scene;
}

const std::vector<std::pair<BodyId, BodyId>> kBothOrders = {{platform(0), map_body(0)},
                                                            {map_body(0), platform(0)}};

// Brute force: FCL distance of `shape` at X_WG to every occupied voxel as an fcl::Box, skipping
// only voxels that a valid lower bound (centre distance minus both bounding radii) puts beyond
// the best so far. Returns +inf when nothing is within `limit`.
double brute_force(const fcl::CollisionGeometryd& shape, double bounding_radius,
                   const Eigen::Isometry3d& X_WG, const OccupiedVoxels& v, double limit) {
  double best = limit;
  for (std::size_t i = 0; i < v.centres_M.size(); ++i) {
    const Eigen::Vector3d c_W = v.X_WM * v.centres_M[i];
    const double lower = (c_W - X_WG.translation()).norm() - bounding_radius - 0.87 * v.sizes_m[i];
    if (lower >= best) continue;
    fcl::Boxd cube(v.sizes_m[i], v.sizes_m[i], v.sizes_m[i]);
    Eigen::Isometry3d X_WC = v.X_WM;
    X_WC.translation() = c_W;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    result.min_distance = best;
    fcl::distance(&shape, X_WG, &cube, X_WC, request, result);
    best = std::min(best, std::max(0.0, result.min_distance));
  }
  return best < limit ? best : std::numeric_limits<double>::infinity();
}

// Brute force in closed form (certified exact in convex_distance_test.cpp): the proxy's
// independent reference, without the bucket grid, the cache and the culling under test.
double brute_force_closed_form(const GeometrySpec& spec, const Eigen::Isometry3d& X_WG,
                               const OccupiedVoxels& v, double limit) {
  using geometry_detail::SweptPrimitive;
  SweptPrimitive s;
  s.core = spec.type == GeometrySpec::Type::kSphere ? SweptPrimitive::Core::kPoint
                                                    : SweptPrimitive::Core::kSegment;
  const double half = spec.type == GeometrySpec::Type::kSphere ? 0.0 : 0.5 * spec.length_m;
  s.p0_F = X_WG * Eigen::Vector3d(0, 0, -half);
  s.p1_F = X_WG * Eigen::Vector3d(0, 0, half);
  s.radius = spec.radius_m;
  const Eigen::Vector3d centre = X_WG.translation();
  const double bounding_radius = half + spec.radius_m;
  double best = limit;
  for (std::size_t i = 0; i < v.centres_M.size(); ++i) {
    // A valid lower bound (centre distance minus both bounding radii) skips far voxels.
    const Eigen::Vector3d c_W = v.X_WM * v.centres_M[i];
    if ((c_W - centre).norm() - bounding_radius - 0.87 * v.sizes_m[i] >= best) continue;
    SweptPrimitive cube;
    cube.core = SweptPrimitive::Core::kBox;
    cube.box.X_FB = v.X_WM;
    cube.box.X_FB.translation() = c_W;
    cube.box.half.setConstant(0.5 * v.sizes_m[i]);
    best = std::min(best, geometry_detail::swept_distance(s, cube).distance);
  }
  return best < limit ? best : std::numeric_limits<double>::infinity();
}

// Query poses near occupied space: a random occupied voxel, offset by up to 0.3 m, rotated.
Eigen::Isometry3d pose_near_map(std::mt19937& rng, const OccupiedVoxels& v) {
  std::uniform_int_distribution<std::size_t> pick(0, v.centres_M.size() - 1);
  return random_pose(rng, v.X_WM * v.centres_M[pick(rng)], 0.3);
}

// Poses of a ground robot part: above a random occupied voxel (floor, furniture, wall top),
// `lift` plus up to 0.3 m higher, yawed. Many still touch a wall; callers reject those.
Eigen::Isometry3d pose_above_map(std::mt19937& rng, const OccupiedVoxels& v, double lift) {
  std::uniform_int_distribution<std::size_t> pick(0, v.centres_M.size() - 1);
  std::uniform_real_distribution<double> up(0.0, 0.3), yaw(-M_PI, M_PI);
  const Eigen::Vector3d c = v.X_WM * v.centres_M[pick(rng)];
  return Eigen::Translation3d(c + Eigen::Vector3d(0, 0, lift + up(rng))) *
         Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ());
}

double reported(const DistanceResult& r, const BodyId& a) {
  for (const auto& p : r.pairs)
    if (p.a == a) return p.distance_m;
  return std::numeric_limits<double>::infinity();
}

struct ShapeCase {
  GeometrySpec spec;
  std::shared_ptr<fcl::CollisionGeometryd> fcl_shape;
  double bounding_radius;
};

std::vector<ShapeCase> query_shapes() {
  return {{sphere(0.12), std::make_shared<fcl::Sphered>(0.12), 0.12},
          {capsule(0.06, 0.3), std::make_shared<fcl::Capsuled>(0.06, 0.3), 0.21}};
}

// Both map queries against brute force, on both maps (the freiburg map gets a rotated, shifted
// pose to check X_WM). The proxy query must equal the closed-form brute force to rounding
// (1e-9). FCL's per-box distances go through GJK, which stops at its convergence tolerance:
// measured up to 7e-8 m for spheres and 2.2e-5 m for capsules, between the octree, the FCL
// brute force and the exact closed form; allowed 1e-6 m and 5e-5 m.
TEST(MapPairs, OctreeAndProxyMatchBruteForce) {
  ObstacleSpec geb = octomap("meshes/maps/geb079.bt");
  ObstacleSpec freiburg = octomap("meshes/maps/freiburg1_360.bt");
  freiburg.X_WM = Eigen::Translation3d(1.0, -2.0, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  std::mt19937 rng(11);
  for (const ObstacleSpec& map : {geb, freiburg}) {
    const OccupiedVoxels v = load_occupied_voxels(map);
    for (const ShapeCase& shape : query_shapes()) {
      const SceneModel scene = scene_with_map(shape.spec, map);
      auto exact = make_fcl_world(scene, kBothOrders, {MapQuery::kExactOctree});
      auto proxy = make_fcl_world(scene, kBothOrders, {MapQuery::kConvexProxy});
      DistanceRequest request;
      request.activation_distance_m = 0.3;
      const double gjk_tol = shape.spec.type == GeometrySpec::Type::kSphere ? 1e-6 : 5e-5;
      int compared = 0;
      for (int trial = 0; trial < 40; ++trial) {
        const Eigen::Isometry3d X_WG = pose_near_map(rng, v);
        const BodyPoses poses = two_poses(X_WG, X_WG);
        DistanceResult re, rp;
        exact->distances(poses, request, re);
        proxy->distances(poses, request, rp);
        const double fcl_truth = brute_force(*shape.fcl_shape, shape.bounding_radius, X_WG, v, 0.3);
        const double truth = brute_force_closed_form(shape.spec, X_WG, v, 0.3);
        if (std::isinf(truth)) {
          EXPECT_TRUE(rp.pairs.empty());
          continue;
        }
        ++compared;
        EXPECT_NEAR(fcl_truth, truth, gjk_tol);
        EXPECT_NEAR(reported(re, platform(0)), fcl_truth, gjk_tol) << map.octomap_file << " " << trial;
        EXPECT_NEAR(reported(rp, platform(0)), truth, 1e-9) << map.octomap_file << " " << trial;
        EXPECT_EQ(reported(re, map_body(0)), reported(re, platform(0)));  // reversed order
        EXPECT_EQ(reported(rp, map_body(0)), reported(rp, platform(0)));
      }
      EXPECT_GE(compared, 20);
    }
  }
}

// Mesh bodies: the proxy (oriented bounding box) distance never exceeds the exact FCL
// octree distance (up to the 1e-5 m GJK tolerance of FCL's triangle-box distances), and the gap
// stays small for box-like parts. The measured gap is printed for the record.
TEST(MapPairs, MeshProxyIsConservative) {
  const ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  const OccupiedVoxels v = load_occupied_voxels(map);
  std::mt19937 rng(5);
  // (file, lift above the voxel, poses): the exact husky queries (8k triangles against the
  // octree) take ~0.2 s each, so fewer of them.
  const std::vector<std::tuple<const char*, double, int>> bodies = {
      {"meshes/husky/base_link.stl", 0.05, 20}, {"meshes/objects/2x4x48.dae", 0.09, 50}};
  for (const auto& [file, lift, wanted] : bodies) {
    const SceneModel scene = scene_with_map(mesh(file), map);
    auto exact = make_fcl_world(scene, kBothOrders, {MapQuery::kExactOctree});
    auto proxy = make_fcl_world(scene, kBothOrders, {MapQuery::kConvexProxy});
    DistanceRequest request;
    request.activation_distance_m = 0.3;
    double worst_gap = 0.0;
    int compared = 0;
    for (int trial = 0; trial < 400 && compared < wanted; ++trial) {
      const Eigen::Isometry3d X_WG = pose_above_map(rng, v, lift);
      DistanceResult re, rp;
      proxy->distances(two_poses(X_WG, X_WG), request, rp);
      if (rp.pairs.empty()) continue;  // the exact distance is larger still: out of range
      exact->distances(two_poses(X_WG, X_WG), request, re);
      const double d_exact = reported(re, platform(0)), d_proxy = reported(rp, platform(0));
      EXPECT_LE(d_proxy, d_exact + 1e-5) << file << " trial " << trial;
      if (std::isinf(d_exact) || d_proxy <= 0.0) continue;
      ++compared;
      worst_gap = std::max(worst_gap, d_exact - d_proxy);
    }
    EXPECT_GE(compared, wanted);
    std::printf("%s: proxy below exact by at most %.3f m over %d poses\n", file, worst_gap, compared);
  }
}

struct MapWitnessCase {
  const char* name;
  GeometrySpec body;
  MapQuery query;
  double tolerance;  // m; see the test comment
  double lift = 0.0;  // > 0: ground-robot poses above the map (pose_above_map), else free poses
};

void PrintTo(const MapWitnessCase& c, std::ostream* os) { *os << c.name; }

class MapWitness : public ::testing::TestWithParam<MapWitnessCase> {};

// p_WB = p_WA + d nhat, |nhat| = 1, the reversed pair gives the same distance and swapped
// points, and moving A by +(d/2) nhat halves the distance (exactly for the convex proxy against
// a union of cubes; to GJK tolerance for FCL's octree against a mesh: measured < 1e-6, allowed
// 1e-5).
TEST_P(MapWitness, ConsistentOverRandomPoses) {
  const MapWitnessCase& c = GetParam();
  const ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  const OccupiedVoxels v = load_occupied_voxels(map);
  auto world = make_fcl_world(scene_with_map(c.body, map), kBothOrders, {c.query});
  DistanceRequest request;
  request.activation_distance_m = 0.3;
  std::mt19937 rng(3);
  // Poses are screened with the cheap proxy world (its distance is a lower bound) so that the
  // slow exact octree queries are spent on poses that are in range.
  auto screen = make_fcl_world(scene_with_map(c.body, map), kBothOrders, {MapQuery::kConvexProxy});
  int separated = 0;
  for (int trial = 0; trial < 3000 && separated < 200; ++trial) {
    Eigen::Isometry3d X_WG = c.lift > 0 ? pose_above_map(rng, v, c.lift) : pose_near_map(rng, v);
    DistanceResult r, moved;
    screen->distances(two_poses(X_WG, X_WG), request, r);
    if (r.pairs.empty() || r.pairs[0].distance_m < 1e-3) continue;
    world->distances(two_poses(X_WG, X_WG), request, r);
    if (r.pairs.size() != 2 || r.pairs[0].distance_m < 1e-3) continue;
    ++separated;
    const PairDistance& ab = r.pairs[0];  // (platform, map)
    const PairDistance& ba = r.pairs[1];  // (map, platform)
    ASSERT_TRUE(ab.a == platform(0) && ba.a == map_body(0));
    EXPECT_NEAR(ab.nhat_AB_W.norm(), 1.0, 1e-12);
    EXPECT_LE((ab.p_WA + ab.distance_m * ab.nhat_AB_W - ab.p_WB).norm(), c.tolerance);
    EXPECT_EQ(ab.distance_m, ba.distance_m);
    EXPECT_LE((ab.p_WA - ba.p_WB).norm(), 1e-12);
    EXPECT_LE((ab.p_WB - ba.p_WA).norm(), 1e-12);
    X_WG.translation() += 0.5 * ab.distance_m * ab.nhat_AB_W;
    world->distances(two_poses(X_WG, X_WG), request, moved);
    ASSERT_FALSE(moved.pairs.empty());
    EXPECT_NEAR(moved.pairs[0].distance_m, 0.5 * ab.distance_m, c.tolerance) << c.name << " " << trial;
  }
  EXPECT_GE(separated, 200);
}

INSTANTIATE_TEST_SUITE_P(
    Bodies, MapWitness,
    ::testing::Values(MapWitnessCase{"capsule_proxy", capsule(0.06, 0.3), MapQuery::kConvexProxy, 1e-9},
                      MapWitnessCase{"box_proxy", box(0.3, 0.2, 0.1), MapQuery::kConvexProxy, 1e-9},
                      MapWitnessCase{"mesh_proxy", mesh("meshes/pmb2/base_collision.stl"),
                                     MapQuery::kConvexProxy, 1e-9, 0.12},
                      MapWitnessCase{"mesh_exact", mesh("meshes/pmb2/base_collision.stl"),
                                     MapQuery::kExactOctree, 1e-5, 0.12}),
    [](const auto& info) { return std::string(info.param.name); });

// all_pairs: a body 2 m above the corridor floor gets its exact distance (found within the
// 4 m radius); one 20 m above the map gets the largest radius and no normal; a sphere sunk in
// the floor is in contact: distance 0, no normal.
TEST(MapPairs, AllPairsAndContact) {
  const ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  const OccupiedVoxels v = load_occupied_voxels(map);
  for (MapQuery query : {MapQuery::kConvexProxy, MapQuery::kExactOctree}) {
    auto world = make_fcl_world(scene_with_map(sphere(0.1), map), kBothOrders, {query});
    DistanceRequest all;
    all.all_pairs = true;
    const auto at = [](double x, double y, double z) {
      return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
    };
    DistanceResult r;
    world->distances(two_poses(at(0, 0, 40), at(0, 0, 40)), all, r);
    ASSERT_EQ(r.pairs.size(), 2u);
    EXPECT_EQ(r.pairs[0].distance_m, 4.0);
    EXPECT_EQ(r.pairs[0].nhat_AB_W.norm(), 0.0);
    EXPECT_EQ(r.narrow_phase_queries, 2);

    // Nearest voxel to a point 1.5 m above the floor, by brute force over all voxels.
    const Eigen::Vector3d p(2.0, 0.0, 1.5);
    const double truth = brute_force_closed_form(sphere(0.1), at(p.x(), p.y(), p.z()), v, 10.0);
    ASSERT_GT(truth, 0.25);
    world->distances(two_poses(at(p.x(), p.y(), p.z()), at(0, 0, 0)), all, r);
    EXPECT_NEAR(r.pairs[0].distance_m, truth, 1e-6);
    EXPECT_NEAR(r.pairs[0].nhat_AB_W.norm(), 1.0, 1e-9);

    // Not all_pairs: the same pose is beyond the activation distance, culled.
    world->distances(two_poses(at(p.x(), p.y(), p.z()), at(0, 0, 0)), DistanceRequest{}, r);
    EXPECT_TRUE(r.pairs.empty());
    EXPECT_EQ(r.culled_pairs, 2);

    // Inside an occupied voxel.
    const Eigen::Vector3d c = v.centres_M[v.centres_M.size() / 2];
    world->distances(two_poses(at(c.x(), c.y(), c.z()), at(0, 0, 0)), DistanceRequest{}, r);
    ASSERT_EQ(r.pairs.size(), 2u);
    EXPECT_EQ(r.pairs[0].distance_m, 0.0);
    EXPECT_EQ(r.pairs[0].nhat_AB_W.norm(), 0.0);
  }
}

// all_pairs through the proxy visits the voxel buckets ring by ring and stops early: seeded
// poses from touching to ~3.5 m away from the map (both maps, freiburg rotated and shifted) get
// the closed-form brute force's distance over every voxel within the 4 m radius, to rounding
// (1e-9, the same closed forms on both sides), and a witness pair that is that far apart.
TEST(MapPairs, AllPairsRingSearchMatchesBruteForce) {
  ObstacleSpec geb = octomap("meshes/maps/geb079.bt");
  ObstacleSpec freiburg = octomap("meshes/maps/freiburg1_360.bt");
  freiburg.X_WM = Eigen::Translation3d(1.0, -2.0, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  std::mt19937 rng(5);
  DistanceRequest all;
  all.all_pairs = true;
  for (const ObstacleSpec& map : {geb, freiburg}) {
    const OccupiedVoxels v = load_occupied_voxels(map);
    for (const ShapeCase& shape : query_shapes()) {
      auto world = make_fcl_world(scene_with_map(shape.spec, map), kBothOrders, {MapQuery::kConvexProxy});
      int far = 0;
      for (int trial = 0; trial < 24; ++trial) {
        const Eigen::Isometry3d X_WG = random_pose(rng, v.X_WM * v.centres_M[rng() % v.centres_M.size()], 3.5);
        DistanceResult r;
        world->distances(two_poses(X_WG, X_WG), all, r);
        const double truth = brute_force_closed_form(shape.spec, X_WG, v, 4.0);
        ASSERT_EQ(r.pairs.size(), 2u);
        const PairDistance& d = r.pairs[0];
        if (std::isinf(truth)) {
          EXPECT_EQ(d.distance_m, 4.0) << map.octomap_file << " " << trial;
          continue;
        }
        far += truth > 1.0;
        EXPECT_NEAR(d.distance_m, truth, 1e-9) << map.octomap_file << " " << trial;
        if (d.distance_m > 0.0)
          EXPECT_NEAR((d.p_WB - d.p_WA).norm(), d.distance_m, 1e-9) << map.octomap_file << " " << trial;
      }
      EXPECT_GE(far, 2) << "the draws should include pairs beyond the first rings";
    }
  }
}

// all_pairs map queries start from the pair's last nearest voxel (VoxelMap::nearest_within's
// hint, which a clearance report's consecutive samples make tight). Along seeded slow paths near
// both maps (1 cm and 0.02 rad a step, as 100 Hz samples of a plan) and for a sphere, a capsule
// and a box (the box core's own culls), every answer of the world that keeps its hints equals,
// bit for bit, the answer of a fresh world at that pose: distance and witness points. A wrong
// hint rule (the hint kept without the search meeting it again in its place, or ties broken by
// measuring order) changes witnesses where a flat wall makes equal distances.
TEST(MapPairs, AllPairsHintKeepsEveryAnswerBitForBit) {
  ObstacleSpec geb = octomap("meshes/maps/geb079.bt");
  ObstacleSpec freiburg = octomap("meshes/maps/freiburg1_360.bt");
  freiburg.X_WM = Eigen::Translation3d(1.0, -2.0, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  std::mt19937 rng(11);
  std::normal_distribution<double> step(0.0, 1.0);
  DistanceRequest all;
  all.all_pairs = true;
  int answers = 0, close = 0;
  for (const ObstacleSpec& map : {geb, freiburg}) {
    const OccupiedVoxels v = load_occupied_voxels(map);
    for (const GeometrySpec& spec : {sphere(0.12), capsule(0.06, 0.3), box(0.4, 0.3, 0.2)}) {
      auto kept = make_fcl_world(scene_with_map(spec, map), kBothOrders, {MapQuery::kConvexProxy});
      for (int path = 0; path < 3; ++path) {
        Eigen::Isometry3d X_WG = pose_near_map(rng, v);
        for (int k = 0; k < 40; ++k) {
          X_WG.translation() += 0.01 * Eigen::Vector3d(step(rng), step(rng), 0.3 * step(rng));
          X_WG.linear() = X_WG.linear() * Eigen::AngleAxisd(0.02 * step(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
          auto fresh = make_fcl_world(scene_with_map(spec, map), kBothOrders, {MapQuery::kConvexProxy});
          DistanceResult a, b;
          kept->distances(two_poses(X_WG, X_WG), all, a);
          fresh->distances(two_poses(X_WG, X_WG), all, b);
          ASSERT_EQ(a.pairs.size(), b.pairs.size());
          for (size_t i = 0; i < a.pairs.size(); ++i) {
            EXPECT_EQ(a.pairs[i].distance_m, b.pairs[i].distance_m) << map.octomap_file << " path " << path << " step " << k;
            EXPECT_EQ(a.pairs[i].p_WA, b.pairs[i].p_WA) << map.octomap_file << " path " << path << " step " << k;
            EXPECT_EQ(a.pairs[i].p_WB, b.pairs[i].p_WB) << map.octomap_file << " path " << path << " step " << k;
            ++answers;
            close += a.pairs[i].distance_m < 0.3;
          }
        }
      }
    }
  }
  EXPECT_GT(close, answers / 4) << "the paths should stay near the maps";
}

// The height band (ObstacleSpec::occupancy_{min,max}_z_m, scene key octomap.z_range_m) keeps
// exactly the occupied volume whose voxel centres lie in the band: pruned leaves are copied as
// their finest voxels and re-pruned, so the leaves may differ but the volume may not (compared
// in units of the finest voxel, exact in double). Nothing outside the band survives.
TEST(MapPairs, HeightBandKeepsExactlyTheVoxelsInTheBand) {
  ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  const OccupiedVoxels all = load_occupied_voxels(map);
  map.occupancy_min_z_m = 0.0;
  map.occupancy_max_z_m = 1.0;
  const OccupiedVoxels kept = load_occupied_voxels(map);
  const double unit = std::pow(all.resolution_m, 3);
  double volume_in_band = 0.0, volume_kept = 0.0;
  for (std::size_t i = 0; i < all.centres_M.size(); ++i) {
    const double z = all.centres_M[i].z();
    if (z >= 0.0 && z <= 1.0) volume_in_band += std::round(std::pow(all.sizes_m[i], 3) / unit);
  }
  for (std::size_t i = 0; i < kept.centres_M.size(); ++i) {
    // A re-pruned leaf can be centred off the band's edge only if all its children were inside.
    EXPECT_GE(kept.centres_M[i].z() + 0.5 * kept.sizes_m[i], 0.0);
    EXPECT_LE(kept.centres_M[i].z() - 0.5 * kept.sizes_m[i], 1.0);
    volume_kept += std::round(std::pow(kept.sizes_m[i], 3) / unit);
  }
  EXPECT_EQ(volume_kept, volume_in_band);
  EXPECT_LT(kept.centres_M.size(), all.centres_M.size() / 2);  // the floor and ceiling were most
  std::printf("geb079: %zu occupied leaves, %zu with centres in z [0, 1] m\n", all.centres_M.size(),
              kept.centres_M.size());
}

// Both map queries see the cropped map: at poses just above the corridor floor, the exact FCL
// octree query and the proxy query equal brute force over the kept voxels (tolerances as in
// OctreeAndProxyMatchBruteForce), and none of them reports the dropped floor.
TEST(MapPairs, HeightBandAppliesToBothQueries) {
  ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  map.occupancy_min_z_m = 0.0;
  map.occupancy_max_z_m = 3.0;
  const OccupiedVoxels kept = load_occupied_voxels(map);
  const SceneModel scene = scene_with_map(sphere(0.12), map);
  auto exact = make_fcl_world(scene, kBothOrders, {MapQuery::kExactOctree});
  auto proxy = make_fcl_world(scene, kBothOrders, {MapQuery::kConvexProxy});
  DistanceRequest request;
  request.activation_distance_m = 0.5;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> x(-5.0, 26.0), y(-0.9, 0.7);
  int compared = 0, floor_gone = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Isometry3d X_WG(Eigen::Translation3d(x(rng), y(rng), 0.13));  // 1 cm above z = 0
    const double truth = brute_force_closed_form(sphere(0.12), X_WG, kept, 0.5);
    DistanceResult re, rp;
    exact->distances(two_poses(X_WG, X_WG), request, re);
    proxy->distances(two_poses(X_WG, X_WG), request, rp);
    if (std::isinf(truth)) {
      EXPECT_TRUE(rp.pairs.empty()) << trial;
      EXPECT_TRUE(re.pairs.empty()) << trial;
      continue;
    }
    ++compared;
    if (truth > 0.011) ++floor_gone;  // the floor was 0.01 m below the sphere
    EXPECT_NEAR(reported(rp, platform(0)), truth, 1e-9) << trial;
    EXPECT_NEAR(reported(re, platform(0)), truth, 1e-6) << trial;
  }
  EXPECT_GE(compared, 5);
  EXPECT_GE(floor_gone, compared / 2);  // the others touch walls or furniture
  ObstacleSpec inverted = octomap("meshes/maps/geb079.bt");
  inverted.occupancy_min_z_m = 1.0;
  inverted.occupancy_max_z_m = 0.0;
  EXPECT_THROW(load_occupied_voxels(inverted), Error);
  ObstacleSpec above = octomap("meshes/maps/geb079.bt");
  above.occupancy_min_z_m = 50.0;  // nothing left: an error, not an empty (crashing) octree
  EXPECT_THROW(load_occupied_voxels(above), Error);
}

// The sphere proxy of a mesh holds every vertex (so its map distance is a lower bound of the
// exact one, within FCL's GJK tolerance of 1e-5 m for triangle-box distances), and it is what
// makes a round base facing a flat wall well posed: turning the base by +-1e-4 rad about its
// axis moves its witness point by less than 1 mm (the sphere's nearest point depends on the
// wall only), while the box proxy's witness jumps between two corners of the face that is
// parallel to the wall (the reason for the option; docs/scenes.md, geb079-corridor).
TEST(MapPairs, SphereProxyIsConservativeAndSmoothFacingAWall) {
  ObstacleSpec map = octomap("meshes/maps/geb079.bt");
  map.occupancy_min_z_m = 0.0;
  map.occupancy_max_z_m = 3.0;
  GeometrySpec round_base = mesh("meshes/pmb2/base_collision.stl");
  round_base.X_BG = Eigen::Translation3d(0, 0, 0.0735);
  GeometrySpec as_sphere = round_base;
  as_sphere.proxy = GeometrySpec::Proxy::kSphere;
  auto sphere_world = make_fcl_world(scene_with_map(as_sphere, map), kBothOrders, {MapQuery::kConvexProxy});
  auto box_world = make_fcl_world(scene_with_map(round_base, map), kBothOrders, {MapQuery::kConvexProxy});
  auto exact_world = make_fcl_world(scene_with_map(round_base, map), kBothOrders, {MapQuery::kExactOctree});
  DistanceRequest request;
  request.activation_distance_m = 0.5;
  // The geb079 corridor's east end wall stands at x = 27.84 m; the base faces it (heading pi).
  const auto base_at = [](double heading) {
    return Eigen::Isometry3d(Eigen::Translation3d(27.3, 0.0, 0.0) *
                             Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()));
  };
  const auto witness = [&](CollisionWorld& world, double heading) {
    const Eigen::Isometry3d X_WB = base_at(heading);
    DistanceResult r;
    world.distances(two_poses(X_WB * round_base.X_BG, X_WB * round_base.X_BG), request, r);
    EXPECT_FALSE(r.pairs.empty());
    return r.pairs.empty() ? PairDistance{} : r.pairs[0];
  };
  const PairDistance s0 = witness(*sphere_world, M_PI - 1e-4), s1 = witness(*sphere_world, M_PI + 1e-4);
  const PairDistance b0 = witness(*box_world, M_PI - 1e-4), b1 = witness(*box_world, M_PI + 1e-4);
  const PairDistance e = witness(*exact_world, M_PI);
  EXPECT_LT((s0.p_WA - s1.p_WA).norm(), 1e-3);
  EXPECT_GT((b0.p_WA - b1.p_WA).norm(), 0.1);
  EXPECT_LE(s0.distance_m, e.distance_m + 1e-5);
  EXPECT_LE(b0.distance_m, e.distance_m + 1e-5);
  std::printf("base facing the wall: exact %.4f m, sphere proxy %.4f m, box proxy %.4f m\n",
              e.distance_m, s0.distance_m, b0.distance_m);

  // Conservative over random poses above the corridor floor.
  const OccupiedVoxels v = load_occupied_voxels(map);
  std::mt19937 rng(23);
  int compared = 0;
  for (int trial = 0; trial < 300 && compared < 20; ++trial) {
    const Eigen::Isometry3d X_WG = pose_above_map(rng, v, 0.08) * round_base.X_BG;
    DistanceResult rs, rx;
    sphere_world->distances(two_poses(X_WG, X_WG), request, rs);
    if (rs.pairs.empty() || rs.pairs[0].distance_m <= 0.0) continue;
    exact_world->distances(two_poses(X_WG, X_WG), request, rx);
    ++compared;
    EXPECT_LE(reported(rs, platform(0)), reported(rx, platform(0)) + 1e-5) << trial;
  }
  EXPECT_GE(compared, 20);
}

}  // namespace
}  // namespace tandem
