#pragma once
/// @file
/// One plan of a scene as `tandem plan` runs it, and its verdict: the scene's collision world
/// (penalties when `collision.enabled`), plan(), the exact clearance report whenever the scene
/// has collision geometry (bounded by ClearanceLimits), and whether the plan is accepted (exit
/// code 0). `tandem plan` and `tandem sweep` both call plan_scene(), so a sweep row and a CLI
/// plan of the same task agree.

#include <functional>
#include <optional>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

struct ScenePlan {
  PlanResult result;
  /// The exact clearance report, when some pair of the scene can be checked and the plan was
  /// not cancelled (its status says whether it covered every sample).
  std::optional<ClearanceReport> clearance;
  bool accepted = false;  ///< see plan_accepted()
};

struct ScenePlanOptions {
  /// As PlanOptions::progress: (motion time t, ||f_1 - p_f||), false cancels.
  std::function<bool(double, double)> progress;
  /// Bounds of the clearance report (time limit, cancellation).
  ClearanceLimits clearance_limits;
};

/// Whether a plan counts as a success (`tandem plan` exits 0): converged, every torque within
/// its limit, a clearance report (if any) complete and, when collision is enabled, no sample
/// closer than delta.
bool plan_accepted(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance);

/// Plans `scene` (constant or auto-scaled gains, as the scene says) and computes its verdict.
/// @throws Error for invalid input (as plan() and make_scene_world()).
ScenePlan plan_scene(const SceneModel& scene, const ScenePlanOptions& options = {});

}  // namespace tandem
