#include <tandem/planning/scene_plan.hpp>

#include <memory>

namespace tandem {

bool plan_accepted(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance) {
  if (clearance && clearance->status != ClearanceStatus::kComplete) return false;
  const bool clear = !scene.collision.enabled || clearance == nullptr || clearance->violations() == 0;
  return result.converged && result.limits_satisfied && clear;
}

ScenePlan plan_scene(const SceneModel& scene, const ScenePlanOptions& options) {
  // The world is built for every plan: it keeps caches between queries (CollisionWorld), so a
  // fresh one makes the plan independent of what ran before it.
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  PlanOptions plan_options;
  plan_options.progress = options.progress;
  if (scene.collision.enabled) plan_options.world = world.get();
  ScenePlan out;
  out.result = plan(scene, plan_options);
  if (world && out.result.status != PlanStatus::kCancelled)
    out.clearance = compute_clearance(scene, *world, out.result.samples, options.clearance_limits);
  out.accepted = plan_accepted(scene, out.result, out.clearance ? &*out.clearance : nullptr);
  return out;
}

}  // namespace tandem
