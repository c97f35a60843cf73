// The timing stage (timing: optimal, TOPP-RA) against the generator's own compute (issue 13's
// target: the stage below the generator's time for case 1). The stage re-times the path of
// `tandem plan scenes/paper-case2.yaml --reading time-scaling` (the case-1 path), prepared once.
// BM_TimingStage's counter x_generator is the stage's CPU time over the case-1 leader-follower
// generator's, both taken in this process (the generator's as the median of 5 runs).
// Run: build/tools/bench/bench_timing --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <string>
#include <vector>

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

/// CPU time of this thread, s (the machine is shared: wall times swing with its load).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The case-1 leader-follower generator's CPU time, median of 5 runs, measured once.
double generator_case1_cpu_s() {
  static const double median = [] {
    const tandem::SceneModel s = scene("paper-case1.yaml", tandem::Method::kLeaderFollower);
    std::vector<double> times;
    for (int k = 0; k < 5; ++k) {
      const double start = cpu_seconds();
      benchmark::DoNotOptimize(tandem::plan(s).steps);
      times.push_back(cpu_seconds() - start);
    }
    std::nth_element(times.begin(), times.begin() + 2, times.end());
    return times[2];
  }();
  return median;
}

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
  const double generator_s = generator_case1_cpu_s();
  double T = 0, stage_s = 0;
  size_t grid = 0;
  for (auto _ : state) {
    const double start = cpu_seconds();
    const tandem::PlanResult r = tandem::timing::retime_plan(s, generated);
    stage_s += cpu_seconds() - start;
    T = r.final_time_s;
    grid = r.timing ? r.timing->s.size() : 0;
  }
  state.counters["T_s"] = T;
  state.counters["grid_points"] = static_cast<double>(grid);
  state.counters["x_generator"] = stage_s / static_cast<double>(state.iterations()) / generator_s;
  state.SetLabel(std::string(label(method)) + (state.range(1) ? ", optimized split" : ", minimum-norm split"));
}
BENCHMARK(BM_TimingStage)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
