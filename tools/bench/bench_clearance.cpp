// The exact clearance report (compute_clearance, docs/design.md "The clearance report's culling"),
// culled (the default) against every pair queried at every sample, on the converged plans of
// bundled scenes (planned once, before the timings). Ratios: the two arguments of one scene.
// Run: build/tools/bench/bench_clearance   (or --benchmark_filter=pallets)

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/planning/checked_plan.hpp>
#include <tandem/planning/clearance.hpp>

namespace tandem {
namespace {

/// Forwards to `inner` but hides the bodies' reach: compute_clearance() then queries every pair
/// at every sample (the report before the culling).
class EveryQueryWorld final : public CollisionWorld {
 public:
  explicit EveryQueryWorld(CollisionWorld& inner) : inner_(inner) {}
  const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const override { return inner_.checked_pairs(); }
  void distances(const BodyPoses& poses, const DistanceRequest& request, DistanceResult& result) override {
    inner_.distances(poses, request, result);
  }

 private:
  CollisionWorld& inner_;
};

struct Planned {
  SceneModel scene;
  std::vector<TrajectorySample> samples;
};

const Planned& planned(const std::string& name) {
  static std::map<std::string, Planned> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Planned p;
    p.scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + name + ".yaml");
    CheckedPlanOptions options;
    p.samples = plan_checked(p.scene, options).result.samples;
    it = cache.emplace(name, std::move(p)).first;
  }
  return it->second;
}

void report(benchmark::State& state, const char* name) {
  const Planned& p = planned(name);
  std::unique_ptr<CollisionWorld> world = make_scene_world(p.scene);
  EveryQueryWorld every(*world);
  CollisionWorld& used = state.range(0) == 1 ? *world : static_cast<CollisionWorld&>(every);
  double min_clearance = 0.0;
  for (auto _ : state) min_clearance = compute_clearance(p.scene, used, p.samples).min_clearance_m;
  state.counters["samples"] = static_cast<double>(p.samples.size());
  state.counters["pairs"] = static_cast<double>(world->checked_pairs().size());
  state.counters["min_clearance_m"] = min_clearance;
}

// Arg 0: every query; 1: culled.
BENCHMARK_CAPTURE(report, pallets, "geb079-route-pallets")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(report, doorway, "geb079-route-doorway")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(report, corridor, "geb079-corridor")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(report, paper_meshes, "paper-meshes")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace tandem

BENCHMARK_MAIN();
