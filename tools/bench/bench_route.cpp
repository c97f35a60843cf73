// Route planning on the real geb079 map (docs/PERFORMANCE.md, "Routes").
// Run: build/tools/bench/bench_route   (or --benchmark_filter=Tasks)
//
// Tasks: seeded random pairs of object poses in the corridor (x in [-5, 27] m, |y| <= 1 m,
// phi within 0.3 rad of the corridor's axis either way), each footprint clear by min_clearance_m,
// for the paper's train (scenes/geb079-route-pallets.yaml, its obstacles removed) and the compact
// formation (scenes/geb079-route-narrowings.yaml; before the doorway scene changed its formation,
// the same robots and footprint keys from scenes/geb079-route-doorway.yaml); start and goal in one free region (or, for the
// no_route case, not). The footprint field and the region grid are built once per scene, as a
// sweep does; the per-task times are plan_route alone.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include <fstream>
#include <sstream>

#include <tandem/io/scene.hpp>
#include <tandem/route/free_regions.hpp>
#include <tandem/route/route.hpp>
#include <tandem/sweep/sweep.hpp>

namespace tandem {
namespace {

SceneModel scene_named(const std::string& name, bool keep_boxes) {
  SceneModel s = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + name);
  if (!keep_boxes) s.obstacles.resize(1);  // the map only
  s.task.route.mode = RouteSettings::Mode::kAuto;
  return s;
}

/// The robots moved rigidly so that the object starts at `start`.
void move_start(SceneModel& s, const Eigen::Vector3d& start) {
  const Eigen::Vector3d p0 = route_start_pose(s);
  const double turn = start.z() - p0.z(), c = std::cos(turn), sn = std::sin(turn);
  for (RobotModel& r : s.robots) {
    const double dx = r.initial_q[0] - p0.x(), dy = r.initial_q[1] - p0.y();
    r.initial_q[0] = start.x() + c * dx - sn * dy;
    r.initial_q[1] = start.y() + sn * dx + c * dy;
    r.initial_q[2] += turn;
  }
}

Eigen::Vector3d clear_pose(const FootprintField& field, double min_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-5.0, 27.0), y(-1.0, 1.0), tilt(-0.3, 0.3);
  std::bernoulli_distribution flip(0.5);
  while (true) {
    const Eigen::Vector3d p(x(rng), y(rng), (flip(rng) ? M_PI : 0.0) + tilt(rng));
    if (field.clear(p, min_m)) return p;
  }
}

/// 20 tasks whose start and goal are in one free region of the corridor (FreeRegions, 0.1 m x 72
/// headings), and 10 whose are not (the first ones drawn of each kind).
void run_tasks(benchmark::State& state, const std::string& scene_name, bool connected) {
  SceneModel scene = scene_named(scene_name, false);
  const FootprintField field(scene, formation_footprint(scene));
  FreeRegionOptions options;
  options.min_clearance_m = scene.task.route.min_clearance_m;
  const FreeRegions regions(field, Eigen::Vector4d(-6.5, 28.5, -1.6, 1.6), options);
  std::mt19937 rng(2024);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> tasks;
  for (int drawn = 0; drawn < 100000 && tasks.size() < (connected ? 20u : 10u); ++drawn) {
    const Eigen::Vector3d a = clear_pose(field, scene.task.route.min_clearance_m, rng);
    const Eigen::Vector3d b = clear_pose(field, scene.task.route.min_clearance_m, rng);
    const int ra = regions.region_of(a), rb = regions.region_of(b);
    if (ra >= 0 && rb >= 0 && (ra == rb) == connected) tasks.emplace_back(a, b);
  }
  std::vector<double> times;
  long found = 0, direct = 0;
  for (auto _ : state) {
    for (const auto& [a, b] : tasks) {
      SceneModel task = scene;
      move_start(task, a);
      task.task.goal = b;
      const RouteResult r = plan_route(task, field);
      times.push_back(r.stats.planning_time_s);
      found += r.status == RouteStatus::kFound;
      direct += r.stats.direct;
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["tasks"] = static_cast<double>(tasks.size());
  state.counters["median_s"] = times[times.size() / 2];
  state.counters["p95_s"] = times[static_cast<size_t>(0.95 * (times.size() - 1))];
  state.counters["max_s"] = times.back();
  state.counters["found_share"] = static_cast<double>(found) / times.size();
  state.counters["direct_share"] = static_cast<double>(direct) / times.size();
}

void BM_RouteTasks(benchmark::State& state, const char* scene, bool connected) { run_tasks(state, scene, connected); }
BENCHMARK_CAPTURE(BM_RouteTasks, paper_train_connected, "geb079-route-pallets.yaml", true)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_RouteTasks, paper_train_disconnected, "geb079-route-pallets.yaml", false)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_RouteTasks, compact_connected, "geb079-route-narrowings.yaml", true)
    ->Unit(benchmark::kMillisecond)->Iterations(1);

/// Whole route plans (route, generator, exact clearance report: `tandem sweep`'s unit of work) of
/// six tasks of the geb079 route sweep (tools/bench/scenes/route-tasks.csv, drawn by
/// docs/robustness.md "Routes through geb079"; all six converge) with
/// geb079-route-narrowings.yaml's settings and the moving pairs exact (0) or through the covers
/// (1, the default). Counters: the median and the smallest of T / compute_time_s over the tasks
/// (real-time factors of the plans; compute_time_s leaves out the route and the report).
void BM_RouteWholePlans(benchmark::State& state) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/geb079-route-narrowings.yaml");
  scene.collision.moving_distance = state.range(0) == 0 ? CollisionSettings::MovingDistance::kExact
                                                        : CollisionSettings::MovingDistance::kSpheres;
  const std::string file = std::string(TANDEM_SOURCE_DIR) + "/tools/bench/scenes/route-tasks.csv";
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<sweep::SweepTask> tasks = sweep::read_tasks_csv(text.str(), file);
  std::vector<double> factors;
  long converged = 0;
  for (auto _ : state) {
    for (const sweep::SweepTask& task : tasks) {
      const sweep::SweepRow row = sweep::run_task(scene, task).row;
      converged += row.status == "converged";
      factors.push_back(row.final_time_s / row.compute_time_s);
    }
  }
  std::sort(factors.begin(), factors.end());
  state.counters["tasks"] = static_cast<double>(tasks.size());
  state.counters["converged_share"] = static_cast<double>(converged) / static_cast<double>(factors.size());
  state.counters["realtime_median"] = factors[factors.size() / 2];
  state.counters["realtime_min"] = factors.front();
}
BENCHMARK(BM_RouteWholePlans)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

/// One bundled scene's whole route, the field from the cache (planning only).
void BM_RouteBundled(benchmark::State& state, const char* name) {
  const SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + name);
  const FootprintField field(scene, formation_footprint(scene));
  for (auto _ : state) benchmark::DoNotOptimize(plan_route(scene, field));
}
BENCHMARK_CAPTURE(BM_RouteBundled, pallets, "geb079-route-pallets.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RouteBundled, doorway, "geb079-route-doorway.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RouteBundled, narrowings, "geb079-route-narrowings.yaml")->Unit(benchmark::kMillisecond);

/// Footprint queries: one validity check (clear) and one clearance value, random corridor poses.
void BM_FootprintQuery(benchmark::State& state) {
  const SceneModel scene = scene_named("geb079-route-pallets.yaml", true);
  const FootprintField field(scene, formation_footprint(scene));
  std::mt19937 rng(3);
  std::vector<Eigen::Vector3d> poses;
  std::uniform_real_distribution<double> x(-5.0, 27.0), y(-1.0, 1.0), phi(-M_PI, M_PI);
  for (int k = 0; k < 1024; ++k) poses.emplace_back(x(rng), y(rng), phi(rng));
  size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& p = poses[i++ & 1023];
    if (state.range(0) == 0) benchmark::DoNotOptimize(field.clear(p, 0.04));
    else benchmark::DoNotOptimize(field.clearance(p));
  }
}
BENCHMARK(BM_FootprintQuery)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// Building the layers of geb079 (the cache is bypassed: each iteration changes the cell).
void BM_FieldBuild(benchmark::State& state) {
  SceneModel scene = scene_named("geb079-route-pallets.yaml", true);
  double cell = 0.04;
  for (auto _ : state) {
    scene.task.route.cell_m = (cell += 1e-9);
    benchmark::DoNotOptimize(FootprintField(scene, formation_footprint(scene)));
  }
}
BENCHMARK(BM_FieldBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The connected-region grid of the corridor for the paper train (0.1 m x 72 headings).
void BM_FreeRegions(benchmark::State& state) {
  const SceneModel scene = scene_named("geb079-route-pallets.yaml", false);
  const FootprintField field(scene, formation_footprint(scene));
  FreeRegionOptions options;
  options.min_clearance_m = scene.task.route.min_clearance_m;
  for (auto _ : state) benchmark::DoNotOptimize(FreeRegions(field, Eigen::Vector4d(-6.5, 28.5, -1.6, 1.6), options));
}
BENCHMARK(BM_FreeRegions)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace tandem
BENCHMARK_MAIN();
