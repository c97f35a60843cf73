#include <tandem/planning/checked_plan.hpp>

#include <sstream>

namespace tandem {

void apply_clearance_verdict(const SceneModel& scene, const ClearanceReport& report, PlanResult& result) {
  if (report.status != ClearanceStatus::kComplete) return;
  result.clearance_ok = report.violations() == 0;
  if (*result.clearance_ok || result.status != PlanStatus::kConverged) return;
  const PairClearance* worst = nullptr;
  for (const PairClearance& p : report.pairs)
    if (!worst || p.min_distance_m < worst->min_distance_m) worst = &p;
  std::ostringstream s;
  s << "clearance violated: " << body_name(scene, worst->a) << " - " << body_name(scene, worst->b) << " at "
    << worst->min_distance_m << " m (delta " << report.delta_m << " m) at t = " << worst->t_min_s << " s, "
    << report.violations() << " samples below delta (the plan itself converged: " << result.message << ")";
  result.status = PlanStatus::kClearanceViolated;
  result.converged = false;
  result.message = s.str();
}

bool plan_succeeded(const PlanResult& result) {
  return result.converged && result.limits_satisfied && result.clearance_ok.value_or(true);
}

CheckedPlan plan_checked(const SceneModel& scene, const CheckedPlanOptions& options) {
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);  // exact: the verdict
  // The penalties' world: the same one unless the scene asks for distance fields.
  std::unique_ptr<CollisionWorld> field_world;
  if (scene.collision.enabled && !scene.collision.exact_distances()) field_world = make_planning_world(scene);
  PlanOptions plan_options;
  plan_options.progress = options.progress;
  if (scene.collision.enabled) plan_options.world = field_world ? field_world.get() : world.get();
  CheckedPlan checked;
  checked.result = plan(scene, plan_options);
  if (!world || checked.result.status == PlanStatus::kCancelled) return checked;
  checked.clearance = compute_clearance(scene, *world, checked.result.samples, options.clearance_limits);
  apply_clearance_verdict(scene, *checked.clearance, checked.result);
  return checked;
}

}  // namespace tandem
