#include <tandem/planning/scene_plan.hpp>

#include <memory>

#include <tandem/io/outputs.hpp>

namespace tandem {

bool plan_accepted(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance) {
  const bool clear = !scene.collision.enabled || clearance == nullptr || clearance->violations() == 0;
  return result.converged && result.limits_satisfied && clear;
}

ScenePlan plan_scene(const SceneModel& scene, const std::function<bool(double, double)>& progress) {
  // The world is built for every plan: it keeps caches between queries (CollisionWorld), so a
  // fresh one makes the plan independent of what ran before it.
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  PlanOptions options;
  options.progress = progress;
  if (scene.collision.enabled) options.world = world.get();
  ScenePlan out;
  out.result = plan(scene, options);
  if (world) out.clearance = compute_clearance(scene, *world, out.result.samples);
  out.accepted = plan_accepted(scene, out.result, out.clearance ? &*out.clearance : nullptr);
  return out;
}

void write_plan_outputs(const SceneModel& scene, const ScenePlan& plan, const std::string& dir) {
  write_trajectory_csv(scene, plan.result, dir + "/trajectory.csv");
  write_summary_json(scene, plan.result, dir + "/summary.json");
  if (plan.clearance) write_clearance(scene, *plan.clearance, dir);
}

}  // namespace tandem
