// Benchmarks of the core (Google Benchmark): one right-hand-side evaluation of each generator at
// the paper's start, and whole case-1 plans (with and without the 100 Hz output sampling).
// Run: build/tools/bench/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "generator/generator.hpp"
#include <tandem/io/scene.hpp>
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
