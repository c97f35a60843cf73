// Benchmarks of the core (Google Benchmark): one right-hand-side evaluation of each generator at
// the paper's start, and whole case-1 plans (with and without the 100 Hz output sampling).
// Run: build/tools/bench/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "generator/generator.hpp"
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace {

tandem::SceneModel paper_scene(tandem::Method method) {
  tandem::SceneModel s = tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml");
  s.generator.method = method;
  return s;
}

void BM_RightHandSide(benchmark::State& state) {
  const auto method = static_cast<tandem::Method>(state.range(0));
  const tandem::SceneModel scene = paper_scene(method);
  auto generator = tandem::gen::make_generator(scene, nullptr);
  const Eigen::VectorXd q = tandem::consistent_start(scene);
  Eigen::VectorXd qd = Eigen::VectorXd::Constant(q.size(), 0.1), qdd;
  for (auto _ : state) {
    generator->acceleration(0.0, q, qd, qdd);
    benchmark::DoNotOptimize(qdd.data());
  }
  state.SetLabel(tandem::method_name(method));
}
BENCHMARK(BM_RightHandSide)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// One right-hand side of a scene with collision penalties, at the start and 1 s before the end
/// (where the bundled scenes have their closest pair inside the activation band), beside the
/// analytic case-1 one above (BM_RightHandSide/0: no geometry at all).
void right_hand_side_with_geometry(benchmark::State& state, const std::string& scene_file,
                                   const std::string& what) {
  const tandem::SceneModel scene = tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + scene_file);
  auto world = tandem::make_scene_world(scene);
  auto generator = tandem::gen::make_generator(scene, world.get());
  Eigen::VectorXd q = tandem::consistent_start(scene), qd = Eigen::VectorXd::Zero(q.size()), qdd;
  if (state.range(0) == 1) {
    tandem::PlanOptions options;
    options.world = world.get();
    const tandem::PlanResult r = tandem::plan(scene, options);
    const auto& s = r.samples[r.samples.size() - 101];
    q = s.q;
    qd = s.qd;
  }
  for (auto _ : state) {
    generator->acceleration(0.0, q, qd, qdd);
    benchmark::DoNotOptimize(qdd.data());
  }
  state.SetLabel(what + (state.range(0) == 0 ? ", at the start" : ", 1 s before the end (penalty active)"));
}

/// scenes/paper-meshes.yaml: mesh platforms and beam, capsule links, a column (link-column active).
void BM_RightHandSideMeshes(benchmark::State& state) {
  right_hand_side_with_geometry(state, "paper-meshes.yaml", "meshes");
}
BENCHMARK(BM_RightHandSideMeshes)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// scenes/geb079-corridor.yaml: the same bodies and the real OctoMap geb079 (platform-map active).
void BM_RightHandSideMeshesMap(benchmark::State& state) {
  right_hand_side_with_geometry(state, "geb079-corridor.yaml", "meshes + OctoMap geb079");
}
BENCHMARK(BM_RightHandSideMeshesMap)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// Plans `scene` once per iteration; counters: the motion time and the real-time factor.
void time_whole_plans(benchmark::State& state, const tandem::SceneModel& scene, const tandem::PlanOptions& options) {
  double motion = 0.0, rhs = 0.0;
  for (auto _ : state) {
    const tandem::PlanResult r = tandem::plan(scene, options);
    motion = r.final_time_s;
    rhs = static_cast<double>(r.rhs_evaluations);
    benchmark::DoNotOptimize(r.steps);
  }
  state.counters["motion_s"] = motion;
  state.counters["rhs"] = rhs;
  state.counters["realtime_factor"] = benchmark::Counter(motion * state.iterations(), benchmark::Counter::kIsRate);
}

/// Whole plans of the bundled scenes with obstacles (100 Hz output; clearance not included).
void BM_WholePlanScene(benchmark::State& state, const std::string& scene_file) {
  const tandem::SceneModel scene = tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + scene_file);
  auto world = tandem::make_scene_world(scene);
  tandem::PlanOptions options;
  options.world = world.get();
  time_whole_plans(state, scene, options);
}
BENCHMARK_CAPTURE(BM_WholePlanScene, geb079_corridor, std::string("geb079-corridor.yaml"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WholePlanScene, paper_meshes, std::string("paper-meshes.yaml"))->Unit(benchmark::kMillisecond);

/// A world that counts the pairs it reports per call (those the penalties evaluate).
class CountingWorld final : public tandem::CollisionWorld {
 public:
  explicit CountingWorld(std::unique_ptr<tandem::CollisionWorld> world) : world_(std::move(world)) {}
  const std::vector<std::pair<tandem::BodyId, tandem::BodyId>>& checked_pairs() const override {
    return world_->checked_pairs();
  }
  void distances(const tandem::BodyPoses& poses, const tandem::DistanceRequest& request,
                 tandem::DistanceResult& result) override {
    world_->distances(poses, request, result);
    ++calls;
    reported += static_cast<long>(result.pairs.size());
  }
  long calls = 0, reported = 0;

 private:
  std::unique_ptr<tandem::CollisionWorld> world_;
};

/// Whole plans (100 Hz output) of paper-meshes and tools/bench/scenes/static-meshes.yaml with the
/// distance settings of the penalties' world (make_planning_world): every distance exact (0),
/// `collision.static_distance: field` with exact moving pairs (1), the field with
/// `collision.moving_distance: spheres` (2) or `refined` (3), and the defaults (4: `static_distance:
/// auto`, moving spheres); beside BM_WholePlanCase1/0/1 (docs/PERFORMANCE.md).
void BM_WholePlanDistances(benchmark::State& state, const std::string& scene_path) {
  using Moving = tandem::CollisionSettings::MovingDistance;
  tandem::SceneModel scene = tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/" + scene_path);
  const int variant = static_cast<int>(state.range(0));
  using Static = tandem::CollisionSettings::StaticDistance;
  static const Static kStatic[] = {Static::kExact, Static::kField, Static::kField, Static::kField, Static::kAuto};
  scene.collision.static_distance = kStatic[variant];
  static const Moving kMoving[] = {Moving::kExact, Moving::kExact, Moving::kSpheres, Moving::kRefined, Moving::kSpheres};
  scene.collision.moving_distance = kMoving[variant];
  CountingWorld world(tandem::make_planning_world(scene));
  tandem::PlanOptions options;
  options.world = &world;
  time_whole_plans(state, scene, options);
  state.counters["pairs_in_band"] = static_cast<double>(world.reported) / static_cast<double>(world.calls);
  static const char* const kLabels[] = {"exact", "static field", "static field, moving spheres",
                                        "static field, moving refined", "the defaults"};
  state.SetLabel(kLabels[variant]);
}
BENCHMARK_CAPTURE(BM_WholePlanDistances, paper_meshes, std::string("scenes/paper-meshes.yaml"))
    ->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WholePlanDistances, static_meshes, std::string("tools/bench/scenes/static-meshes.yaml"))
    ->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

/// The defaults (variant 4 above) with `collision.cover_softness` = range(0) / 100 and, for
/// range(1) = 1, `collision.penalty: cubic-c3` (docs/PERFORMANCE.md, "A soft minimum over the
/// cover spheres").
void BM_WholePlanSoftCovers(benchmark::State& state, const std::string& scene_path) {
  tandem::SceneModel scene = tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/" + scene_path);
  scene.collision.cover_softness = static_cast<double>(state.range(0)) / 100.0;
  if (state.range(1) == 1) scene.collision.shape = tandem::CollisionSettings::Shape::kCubicC3;
  CountingWorld world(tandem::make_planning_world(scene));
  tandem::PlanOptions options;
  options.world = &world;
  time_whole_plans(state, scene, options);
  state.counters["pairs_in_band"] = static_cast<double>(world.reported) / static_cast<double>(world.calls);
  state.SetLabel("cover_softness " + std::to_string(scene.collision.cover_softness) +
                 (state.range(1) == 1 ? ", cubic-c3" : ""));
}
BENCHMARK_CAPTURE(BM_WholePlanSoftCovers, paper_meshes, std::string("scenes/paper-meshes.yaml"))
    ->ArgsProduct({{0, 2, 5, 10, 20}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WholePlanSoftCovers, static_meshes, std::string("tools/bench/scenes/static-meshes.yaml"))
    ->ArgsProduct({{0, 2, 5, 10, 20}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_WholePlanCase1(benchmark::State& state) {
  const auto method = static_cast<tandem::Method>(state.range(0));
  tandem::PlanOptions options;
  options.sample_output = state.range(1) != 0;
  time_whole_plans(state, paper_scene(method), options);
  state.SetLabel(std::string(tandem::method_name(method)) +
                 (options.sample_output ? ", 100 Hz output" : ", no output"));
}
BENCHMARK(BM_WholePlanCase1)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Unit(benchmark::kMillisecond);

/// Whole case-1 plans (no output) with other integrator settings; counter rhs: right-hand sides.
/// range(1): 0 the scene's (Dormand-Prince 5(4), rtol 1e-8, steps up to 0.05 s), 1 the same with
/// steps up to 0.2 s, 2 Fehlberg 7(8) at rtol 1e-11 (the default's accuracy, docs/PERFORMANCE.md)
/// with steps up to 0.2 s.
void BM_WholePlanCase1Integrator(benchmark::State& state) {
  const auto method = static_cast<tandem::Method>(state.range(0));
  tandem::SceneModel scene = paper_scene(method);
  const char* what = "dopri5, rtol 1e-8, max step 0.05 s";
  if (state.range(1) >= 1) {
    scene.generator.max_step_s = 0.2;
    what = "dopri5, rtol 1e-8, max step 0.2 s";
  }
  if (state.range(1) == 2) {
    scene.generator.integrator = tandem::IntegratorMethod::kFehlberg78;
    scene.generator.rel_tol = 1e-11;
    scene.generator.abs_tol = 1e-12;
    what = "rkf78, rtol 1e-11, max step 0.2 s";
  }
  tandem::PlanOptions options;
  options.sample_output = false;
  long rhs = 0;
  for (auto _ : state) rhs = tandem::plan(scene, options).rhs_evaluations;
  state.counters["rhs"] = static_cast<double>(rhs);
  state.SetLabel(std::string(tandem::method_name(method)) + ", " + what);
}
BENCHMARK(BM_WholePlanCase1Integrator)
    ->Args({0, 0})->Args({0, 1})->Args({0, 2})->Args({1, 0})->Args({1, 1})->Args({1, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
