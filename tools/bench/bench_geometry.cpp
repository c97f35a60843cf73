// Distance-engine throughput (docs/design.md, "FCL, OctoMap and assimp" has the FCL reference costs).
// Run: build-geo/tools/bench/bench_geometry   (or --benchmark_filter=Map)

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <random>

#include <tandem/geometry/fcl_world.hpp>
#include <tandem/geometry/octomap.hpp>
#include <tandem/model/system_model.hpp>

#include "geometry/distance_field.hpp"
#include "geometry/voxel_map.hpp"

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
void map_pair(benchmark::State& state, const GeometrySpec& body, FclWorldOptions options,
              bool jumping, double lift) {
  const SceneModel scene = two_platforms(body, body);
  auto world = make_fcl_world(scene, {{platform(0), map_body()}}, options);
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
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), FclWorldOptions{FclWorldOptions::MapQuery::kConvexProxy}, false, 0.17);
}
void BM_MapProxyMeshJumping(benchmark::State& s) {
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), FclWorldOptions{FclWorldOptions::MapQuery::kConvexProxy}, true, 0.17);
}
GeometrySpec round_base_as_sphere() {
  GeometrySpec g = mesh("meshes/pmb2/base_collision.stl");
  g.proxy = GeometrySpec::Proxy::kSphere;
  return g;
}
void BM_MapSphereProxyMeshGliding(benchmark::State& s) {
  map_pair(s, round_base_as_sphere(), FclWorldOptions{FclWorldOptions::MapQuery::kConvexProxy}, false, 0.3);  // the sphere reaches 0.22 m below the box centre
}
void BM_MapSphereProxyMeshJumping(benchmark::State& s) {
  map_pair(s, round_base_as_sphere(), FclWorldOptions{FclWorldOptions::MapQuery::kConvexProxy}, true, 0.3);
}
void BM_MapProxyCapsuleJumping(benchmark::State& s) {
  map_pair(s, kCapsule, FclWorldOptions{FclWorldOptions::MapQuery::kConvexProxy}, true, 0.35);
}
void BM_MapExactMeshJumping(benchmark::State& s) {
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), FclWorldOptions{FclWorldOptions::MapQuery::kExactOctree}, true, 0.17);
}
void BM_MapExactCapsuleJumping(benchmark::State& s) {
  map_pair(s, kCapsule, FclWorldOptions{FclWorldOptions::MapQuery::kExactOctree}, true, 0.35);
}

// The same map pairs answered from the distance field (FclWorldOptions::StaticDistance::kField;
// the field is built once, before the timing).
FclWorldOptions field_options() {
  FclWorldOptions o;
  o.static_distance = FclWorldOptions::StaticDistance::kField;
  return o;
}
void BM_MapFieldMeshGliding(benchmark::State& s) {  // the PMB2 hull covered by spheres of 5 cm cells
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), field_options(), false, 0.17);
}
void BM_MapFieldMeshJumping(benchmark::State& s) {
  map_pair(s, mesh("meshes/pmb2/base_collision.stl"), field_options(), true, 0.17);
}
void BM_MapFieldSphereProxyMeshJumping(benchmark::State& s) {
  map_pair(s, round_base_as_sphere(), field_options(), true, 0.3);
}
void BM_MapFieldCapsuleJumping(benchmark::State& s) {
  map_pair(s, kCapsule, field_options(), true, 0.35);
}

// One field query (distance and gradient) at points 0-0.5 m from geb079's voxels.
void BM_FieldPointQuery(benchmark::State& state) {
  ObstacleSpec map;
  map.octomap_file = repo_file("meshes/maps/geb079.bt");
  const auto voxels = geometry_detail::load_voxel_map(map);
  const std::vector<geometry_detail::OccupiedShape> shapes = geometry_detail::voxel_shapes(voxels->voxels());
  geometry_detail::DistanceFieldOptions o;
  o.resolution_m = voxels->voxels().resolution_m;
  const geometry_detail::DistanceField field(shapes, o);
  std::mt19937 rng(4);
  std::uniform_int_distribution<std::size_t> pick(0, shapes.size() - 1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1024; ++i)
    points.push_back(shapes[pick(rng)].box.X_FB.translation() + Eigen::Vector3d(u(rng), u(rng), u(rng)));
  geometry_detail::FieldSample sample;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.evaluate(points[k++ & 1023], sample));
    benchmark::DoNotOptimize(sample);
  }
}

// A moving PMB2 hull near a static Husky chassis mesh (a static meshed obstacle): exact FCL
// mesh-mesh against the field of the obstacle (2 cm) and the hull's sphere cover (5 cm cells).
void obstacle_pair(benchmark::State& state, FclWorldOptions options) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), mesh("meshes/pmb2/base_collision.stl"));
  ObstacleSpec chassis;
  chassis.name = "chassis";
  chassis.geometry = mesh("meshes/husky/base_link.stl");
  scene.obstacles.push_back(chassis);
  options.field_resolution_m = 0.02;
  auto world = make_fcl_world(scene, {{platform(1), {BodyId::Kind::kObstacle, -1, 1}}}, options);
  run_pairs(state, *world, near_poses(0.67));
}
void BM_ObstacleMeshExact(benchmark::State& s) { obstacle_pair(s, {}); }
void BM_ObstacleMeshField(benchmark::State& s) { obstacle_pair(s, field_options()); }

// Field build time and memory (one iteration each): geb079 in the height band of
// scenes/geb079-corridor.yaml, freiburg1_360 without its floor and ceiling (z in [0.05, 2.0] m).
void field_build(benchmark::State& state, const std::string& file, double lo, double hi) {
  ObstacleSpec map;
  map.octomap_file = repo_file(file);
  map.occupancy_min_z_m = lo;
  map.occupancy_max_z_m = hi;
  const auto voxels = geometry_detail::load_voxel_map(map);
  const std::vector<geometry_detail::OccupiedShape> shapes = geometry_detail::voxel_shapes(voxels->voxels());
  geometry_detail::DistanceFieldOptions o;
  o.resolution_m = voxels->voxels().resolution_m;
  for (auto _ : state) {
    rusage before{};
    getrusage(RUSAGE_SELF, &before);
    const geometry_detail::DistanceField field(shapes, o);
    rusage after{};
    getrusage(RUSAGE_SELF, &after);
    const auto& st = field.stats();
    state.counters["cells_M"] = static_cast<double>(st.cells.prod()) / 1e6;
    state.counters["voxels"] = static_cast<double>(shapes.size());
    state.counters["build_s"] = st.build_s;
    state.counters["transform_s"] = st.transform_s;
    state.counters["field_MB"] = static_cast<double>(st.field_bytes) / 1e6;
    state.counters["transient_MB"] = static_cast<double>(st.transform_bytes) / 1e6;
    state.counters["maxrss_growth_MB"] = static_cast<double>(after.ru_maxrss - before.ru_maxrss) / 1e3;
  }
}
void BM_FieldBuildGeb079(benchmark::State& s) { field_build(s, "meshes/maps/geb079.bt", 0.0, 3.0); }
void BM_FieldBuildFreiburg1_360(benchmark::State& s) { field_build(s, "meshes/maps/freiburg1_360.bt", 0.05, 2.0); }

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
BENCHMARK(BM_MapFieldMeshGliding);
BENCHMARK(BM_MapFieldMeshJumping);
BENCHMARK(BM_MapFieldSphereProxyMeshJumping);
BENCHMARK(BM_MapFieldCapsuleJumping);
BENCHMARK(BM_FieldPointQuery);
BENCHMARK(BM_ObstacleMeshExact);
BENCHMARK(BM_ObstacleMeshField);
BENCHMARK(BM_FieldBuildGeb079)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FieldBuildFreiburg1_360)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tandem

BENCHMARK_MAIN();
