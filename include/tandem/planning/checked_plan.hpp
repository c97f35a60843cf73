#pragma once
/// @file
/// One plan as `tandem plan`, the service's worker processes and `tandem sweep` run it: the
/// generator (with the scene's gain, route and timing stages) against the scene's collision
/// world, then the exact clearance report of its samples, which is part of the verdict: a plan
/// is a success (exit 0) only when it converged, kept every torque limit and kept delta from
/// every checked pair at every sample.

#include <functional>
#include <optional>

#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

struct CheckedPlan {
  /// The plan; a converged plan whose clearance report has a pair below delta ends
  /// PlanStatus::kClearanceViolated. `clearance_ok` is set when the report is complete.
  PlanResult result;
  /// The exact clearance report, when the scene has collision geometry (its status says whether
  /// it covered every sample or was stopped by the limits).
  std::optional<ClearanceReport> clearance;
};

struct CheckedPlanOptions {
  /// As PlanOptions::progress: (motion time t, ||f_1 - p_f||), false cancels.
  std::function<bool(double, double)> progress;
  /// Bounds of the clearance report (time limit, cancellation).
  ClearanceLimits clearance_limits;
};

/// Plans `scene` with its collision world (penalties when collision.enabled) and checks the
/// clearance of the result exactly (always, whether penalties are on or off).
/// @throws Error for invalid input (as plan() and make_scene_world()).
CheckedPlan plan_checked(const SceneModel& scene, const CheckedPlanOptions& options = {});

/// Applies a complete clearance report to `result`: sets `clearance_ok`, and turns a converged
/// result with a pair below delta into kClearanceViolated, naming the closest pair, its distance
/// and its time in the message. Other statuses keep their cause.
void apply_clearance_verdict(const SceneModel& scene, const ClearanceReport& report, PlanResult& result);

/// True for a plan that converged, kept every torque limit and (when checked) every clearance.
bool plan_succeeded(const PlanResult& result);

}  // namespace tandem
