#pragma once
// The stages of plan() (tandem/planning/plan.hpp): the route (route_stage.cpp) in front of the
// generator with its gain search and timing stage (gain_search.cpp).

#include <tandem/planning/plan.hpp>

namespace tandem::planning {

/// The generator's plan of `scene` (constant gains or the gain search) and its timing stage,
/// with the reference of `options` (none: the goal at rest).
PlanResult plan_without_route(const SceneModel& scene, const PlanOptions& options);

/// Plans task.route (its mode is not straight), then plan_without_route() tracking the route's
/// timed reference; PlanStatus::kNoRoute, before any integration, when there is no route.
/// @throws Error for invalid input (as plan_route() and plan()).
PlanResult plan_along_route(const SceneModel& scene, const PlanOptions& options);

}  // namespace tandem::planning
