// The timing stage (timing: optimal, TOPP-RA) against the generator's own compute (issue 13's
// target: the stage below the generator's time for case 1). The stage re-times the path of
// `tandem plan scenes/paper-case2.yaml --reading time-scaling` (the case-1 path), prepared once.
// Run: build/tools/bench/bench_timing --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace {

tandem::SceneModel scene(const std::string& file, tandem::Method method) {
  tandem::SceneModel s = tandem::load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + file);
  s.generator.method = method;
  s.generator.reading = tandem::GainReading::kTimeScaling;
  return s;
}

const char* label(tandem::Method m) { return m == tandem::Method::kLeaderFollower ? "leader-follower" : "centralized"; }

/// The generator alone (timing: paper), case 1, 100 Hz output.
void BM_GeneratorCase1(benchmark::State& state) {
  const auto method = static_cast<tandem::Method>(state.range(0));
  const tandem::SceneModel s = scene("paper-case1.yaml", method);
  for (auto _ : state) benchmark::DoNotOptimize(tandem::plan(s).steps);
  state.SetLabel(label(method));
}
BENCHMARK(BM_GeneratorCase1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The stage alone on the case-2 (time-scaling) path: grid, TOPP-RA, 100 Hz output samples.
void BM_TimingStage(benchmark::State& state) {
  const auto method = static_cast<tandem::Method>(state.range(0));
  tandem::SceneModel s = scene("paper-case2.yaml", method);
  const tandem::PlanResult generated = tandem::plan(s);
  s.timing.mode = tandem::TimingMode::kOptimal;
  s.timing.torque_split = state.range(1) ? tandem::TorqueSplit::kOptimized : tandem::TorqueSplit::kMinimumNorm;
  double T = 0;
  size_t grid = 0;
  for (auto _ : state) {
    const tandem::PlanResult r = tandem::timing::retime_plan(s, generated);
    T = r.final_time_s;
    grid = r.timing ? r.timing->s.size() : 0;
  }
  state.counters["T_s"] = T;
  state.counters["grid_points"] = static_cast<double>(grid);
  state.SetLabel(std::string(label(method)) + (state.range(1) ? ", optimized split" : ", minimum-norm split"));
}
BENCHMARK(BM_TimingStage)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
