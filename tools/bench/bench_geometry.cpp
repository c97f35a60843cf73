// Distance-engine throughput (docs/design.md, "FCL, OctoMap and assimp" has the FCL reference costs).
// Run: build-geo/tools/bench/bench_geometry   (or --benchmark_filter=Map)

#include <benchmark/benchmark.h>

#include <random>

#include <tandem/geometry/fcl_world.hpp>
#include <tandem/geometry/octomap.hpp>
#include <tandem/model/system_model.hpp>

namespace tandem {
namespace {

std::string repo_file(const std::string& relative) {
  return std::string(TANDEM_SOURCE_DIR) + "/" + relative;
}

GeometrySpec make(GeometrySpec::Type type, Eigen::Vector3d size, double radius, double length) {
  GeometrySpec g;
  g.type = type;
  g.size_m = size;
  g.radius_m = radius;
  g.length_m = length;
  return g;
}
GeometrySpec mesh(const std::string& file) {
  GeometrySpec g;
  g.type = GeometrySpec::Type::kMesh;
  g.mesh_file = repo_file(file);
  return g;
}
const GeometrySpec kBox = make(GeometrySpec::Type::kBox, {0.6, 0.4, 0.3}, 0, 0);
const GeometrySpec kCapsule = make(GeometrySpec::Type::kCapsule, {0, 0, 0}, 0.05, 0.4);
const GeometrySpec kCylinder = make(GeometrySpec::Type::kCylinder, {0, 0, 0}, 0.1, 0.3);

BodyId platform(int robot) { return {BodyId::Kind::kPlatform, robot, -1}; }
BodyId map_body() { return {BodyId::Kind::kMap, -1, 0}; }

SceneModel two_platforms(const GeometrySpec& a, const GeometrySpec& b) {
  SceneModel scene;
  scene.robots.resize(2);
  scene.robots[0].name = "a";
  scene.robots[1].name = "b";
  scene.robots[0].platform.geometry = a;
  scene.robots[1].platform.geometry = b;
  ObstacleSpec map;
  map.type = ObstacleSpec::Type::kOctomap;
  map.name = "geb079";
  map.octomap_file = repo_file("meshes/maps/geb079.bt");
  scene.obstacles.push_back(map);
  return scene;
}

BodyPoses poses(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  BodyPoses p;
  p.X_WP = {a, b};
  p.X_WL = {{}, {}};
  return p;
}

// B near A (gap 0.02-0.12 m along x, random yaw): narrow phase every time.
std::vector<BodyPoses> near_poses(double half_extent_sum) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> gap(0.02, 0.12), yaw(-0.3, 0.3);
  std::vector<BodyPoses> out;
  for (int i = 0; i < 64; ++i) {
    const Eigen::Isometry3d b = Eigen::Translation3d(half_extent_sum + gap(rng), 0.0, 0.0) *
                                Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ());
    out.push_back(poses(Eigen::Isometry3d::Identity(), b));
  }
  return out;
}

void run_pairs(benchmark::State& state, CollisionWorld& world, const std::vector<BodyPoses>& all) {
  DistanceRequest request;
  DistanceResult result;
  long narrow = 0, culled = 0, pairs = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    world.distances(all[k++ % all.size()], request, result);
    narrow += result.narrow_phase_queries;
    culled += result.culled_pairs;
    pairs += static_cast<long>(world.checked_pairs().size());
    benchmark::DoNotOptimize(result.pairs.data());
  }
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(pairs), benchmark::Counter::kIsRate);
  state.counters["narrow"] = static_cast<double>(narrow) / static_cast<double>(pairs);
  state.counters["culled"] = static_cast<double>(culled) / static_cast<double>(pairs);
}

// B gliding past A at 0.05 m, 0.5 mm per call (an integrator's step): temporal coherence.
std::vector<BodyPoses> gliding_poses(double half_extent_sum) {
  std::vector<BodyPoses> out;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Isometry3d b = Eigen::Translation3d(half_extent_sum + 0.05, -0.1 + 0.0005 * i, 0.0) *
                                Eigen::AngleAxisd(0.001 * i, Eigen::Vector3d::UnitZ());
    out.push_back(poses(Eigen::Isometry3d::Identity(), b));
  }
  return out;
}

void geometry_pair(benchmark::State& state, const GeometrySpec& a, const GeometrySpec& b,
                   double half_extent_sum, bool gliding = false) {
  auto world = make_fcl_world(two_platforms(a, b), {{platform(0), platform(1)}});
  run_pairs(state, *world, gliding ? gliding_poses(half_extent_sum) : near_poses(half_extent_sum));
}

void BM_Culled(benchmark::State& state) {
  // 2 mesh platforms 5 m apart, 64 checked copies of the pair: bounding-volume cull only.
  std::vector<std::pair<BodyId, BodyId>> pairs(64, {platform(0), platform(1)});
  auto world = make_fcl_world(two_platforms(mesh("meshes/husky/base_link.stl"),
                                            mesh("meshes/pmb2/base_collision.stl")), pairs);
  run_pairs(state, *world, {poses(Eigen::Isometry3d::Identity(),
                                  Eigen::Isometry3d(Eigen::Translation3d(5.0, 0.0, 0.0)))});
}
void BM_NearBoxBox(benchmark::State& s) { geometry_pair(s, kBox, kBox, 0.6); }
void BM_NearCapsuleBox(benchmark::State& s) { geometry_pair(s, kCapsule, kBox, 0.35); }
void BM_NearCylinderBox(benchmark::State& s) { geometry_pair(s, kCylinder, kBox, 0.4); }
void BM_NearMeshBox(benchmark::State& s) {
  geometry_pair(s, mesh("meshes/pmb2/base_collision.stl"), kBox, 0.55);
}
void BM_NearMeshMesh(benchmark::State& s) {
  geometry_pair(s, mesh("meshes/husky/base_link.stl"), mesh("meshes/pmb2/base_collision.stl"), 0.67);
}
void BM_GlidingMeshBox(benchmark::State& s) {
  geometry_pair(s, mesh("meshes/pmb2/base_collision.stl"), kBox, 0.55, true);
}
void BM_GlidingMeshMesh(benchmark::State& s) {
  geometry_pair(s, mesh("meshes/husky/base_link.stl"), mesh("meshes/pmb2/base_collision.stl"), 0.67,
                true);
}

// A platform gliding over the corridor floor of geb079 (1 mm per call: the local voxel cache is
// reused), or jumping to random floor spots (cache refilled every call).
void map_pair(benchmark::State& state, const GeometrySpec& body, FclWorldOptions::MapQuery query,
              bool jumping, double lift) {
  const SceneModel scene = two_platforms(body, body);
  auto world = make_fcl_world(scene, {{platform(0), map_body()}}, {query});
  const OccupiedVoxels v = load_occupied_voxels(scene.obstacles[0]);
  std::vector<BodyPoses> all;
  std::mt19937 rng(2);
  std::uniform_int_distribution<std::size_t> pick(0, v.centres_M.size() - 1);
  DistanceRequest request;
  DistanceResult result;
  for (int attempt = 0; all.size() < 64; ++attempt) {
    if (attempt > 100000) {
      state.SkipWithError("no pose within the activation distance");
      return;
    }
    // Find spots where the body is within the activation distance but not in contact.
    const Eigen::Vector3d c = v.centres_M[pick(rng)];
    Eigen::Isometry3d X(Eigen::Translation3d(c + Eigen::Vector3d(0, 0, lift)));
    const BodyPoses p = poses(X, X);
    world->distances(p, request, result);
    if (result.pairs.empty() || result.pairs[0].distance_m <= 0.0) continue;
    if (!jumping) {
      for (int i = 0; i < 200; ++i) {
        X.translation().x() += 0.001;
        all.push_back(poses(X, X));
      }
      break;
    }
    all.push_back(p);
  }
  run_pairs(state, *world, all);
}
void BM_MapProxyMeshGliding(benchmark::State& s) {
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), FclWorldOptions::MapQuery::kConvexProxy, false, 0.17);
}
void BM_MapProxyMeshJumping(benchmark::State& s) {
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), FclWorldOptions::MapQuery::kConvexProxy, true, 0.17);
}
GeometrySpec round_base_as_sphere() {
  GeometrySpec g = mesh("meshes/pmb2/base_collision.stl");
  g.proxy = GeometrySpec::Proxy::kSphere;
  return g;
}
void BM_MapSphereProxyMeshGliding(benchmark::State& s) {
  map_pair(s, round_base_as_sphere(), FclWorldOptions::MapQuery::kConvexProxy, false, 0.3);  // the sphere reaches 0.22 m below the box centre
}
void BM_MapSphereProxyMeshJumping(benchmark::State& s) {
  map_pair(s, round_base_as_sphere(), FclWorldOptions::MapQuery::kConvexProxy, true, 0.3);
}
void BM_MapProxyCapsuleJumping(benchmark::State& s) {
  map_pair(s, kCapsule, FclWorldOptions::MapQuery::kConvexProxy, true, 0.35);
}
void BM_MapExactMeshJumping(benchmark::State& s) {
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), FclWorldOptions::MapQuery::kExactOctree, true, 0.17);
}
void BM_MapExactCapsuleJumping(benchmark::State& s) {
  map_pair(s, kCapsule, FclWorldOptions::MapQuery::kExactOctree, true, 0.35);
}

BENCHMARK(BM_Culled);
BENCHMARK(BM_NearBoxBox);
BENCHMARK(BM_NearCapsuleBox);
BENCHMARK(BM_NearCylinderBox);
BENCHMARK(BM_NearMeshBox);
BENCHMARK(BM_NearMeshMesh);
BENCHMARK(BM_GlidingMeshBox);
BENCHMARK(BM_GlidingMeshMesh);
BENCHMARK(BM_MapProxyMeshGliding);
BENCHMARK(BM_MapProxyMeshJumping);
BENCHMARK(BM_MapSphereProxyMeshGliding);
BENCHMARK(BM_MapSphereProxyMeshJumping);
BENCHMARK(BM_MapProxyCapsuleJumping);
BENCHMARK(BM_MapExactMeshJumping);
BENCHMARK(BM_MapExactCapsuleJumping);

}  // namespace
}  // namespace tandem

BENCHMARK_MAIN();
