#pragma once
/// @file
/// One plan of a scene as `tandem plan` runs it, and its verdict: the scene's collision world
/// (penalties when `collision.enabled`), plan(), the exact clearance report whenever the scene
/// has collision geometry, and whether the plan is accepted (exit code 0). `tandem plan` and
/// `tandem sweep` both call plan_scene(), so a sweep row and a CLI plan of the same task agree.

#include <functional>
#include <optional>
#include <string>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

struct ScenePlan {
  PlanResult result;
  std::optional<ClearanceReport> clearance;  ///< when some pair of the scene can be checked
  bool accepted = false;                     ///< see plan_accepted()
};

/// Whether a plan counts as a success (`tandem plan` exits 0): converged, every torque within
/// its limit, and, when collision is enabled and a clearance report exists, no sample closer
/// than delta.
bool plan_accepted(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance);

/// Plans `scene` (constant or auto-scaled gains, as the scene says) and computes its verdict.
/// `progress` as PlanOptions::progress.
/// @throws Error for invalid input (as plan() and make_scene_world()).
ScenePlan plan_scene(const SceneModel& scene, const std::function<bool(double, double)>& progress = {});

/// Writes what `tandem plan` writes into `dir` (which must exist): trajectory.csv,
/// summary.json and, with a clearance report, clearance.json and clearance.csv (each file whole
/// or not at all). @throws Error when a file cannot be written.
void write_plan_outputs(const SceneModel& scene, const ScenePlan& plan, const std::string& dir);

}  // namespace tandem
