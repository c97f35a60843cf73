// Benchmarks of the core (Google Benchmark): one right-hand-side evaluation of each generator at
// the paper's start, and whole case-1 plans (with and without the 100 Hz output sampling).
// Run: build/tools/bench/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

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
    generator->acceleration(q, qd, qdd);
    benchmark::DoNotOptimize(qdd.data());
  }
  state.SetLabel(method == tandem::Method::kLeaderFollower ? "leader-follower" : "centralized");
}
BENCHMARK(BM_RightHandSide)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// One right-hand side of the meshed paper scene (scenes/paper-meshes.yaml: mesh platforms and
/// beam, capsule links, a column) with its collision penalties, at the start (no pair active)
/// and 1 s before the end (the link-column pair active), beside the analytic case-1 one above.
void BM_RightHandSideMeshes(benchmark::State& state) {
  const tandem::SceneModel scene =
      tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-meshes.yaml");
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
    generator->acceleration(q, qd, qdd);
    benchmark::DoNotOptimize(qdd.data());
  }
  state.SetLabel(state.range(0) == 0 ? "meshes, at the start" : "meshes, 1 s before the end (penalty active)");
}
BENCHMARK(BM_RightHandSideMeshes)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_WholePlanCase1(benchmark::State& state) {
  const auto method = static_cast<tandem::Method>(state.range(0));
  const tandem::SceneModel scene = paper_scene(method);
  tandem::PlanOptions options;
  options.sample_output = state.range(1) != 0;
  double motion = 0.0;
  for (auto _ : state) {
    const tandem::PlanResult r = tandem::plan(scene, options);
    motion = r.final_time_s;
    benchmark::DoNotOptimize(r.steps);
  }
  state.counters["motion_s"] = motion;
  state.counters["realtime_factor"] = benchmark::Counter(motion * state.iterations(), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(method == tandem::Method::kLeaderFollower ? "leader-follower" : "centralized") +
                 (options.sample_output ? ", 100 Hz output" : ", no output"));
}
BENCHMARK(BM_WholePlanCase1)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
