#pragma once
// POST /v1/plans bodies, parsed and checked before a plan is queued: the scene (by name under the
// scene root, inline YAML text or an inline JSON object), the overrides, and the collision world
// the plan will use. Everything that can be rejected is rejected here, with a RequestError.
//
// Body: {"scene": NAME} | {"scene_yaml": TEXT} | {"scene_json": OBJECT}, plus optional
// "method" (leader-follower | centralized), "reading" (literal | time-scaling),
// "gains" (constant | auto), "timing" (paper | optimal), "route" (straight | auto | waypoints) and
// "task": {"goal": [x, y, phi], "start": [x, y, phi]}.

#include <memory>
#include <string>

#include <tandem/model/system_model.hpp>

namespace tandem::service {

class SceneRoot;

struct PlanRequest {
  /// The scene with the overrides applied. Its collision world is built by the worker process
  /// (FCL never runs in the service process itself).
  std::shared_ptr<const SceneModel> scene;
};

/// Parses and validates a request body (JSON text).
/// @throws RequestError naming the problem (4xx); tandem::Error messages become 400 invalid_scene.
PlanRequest parse_plan_request(const std::string& body, const SceneRoot& root);

}  // namespace tandem::service
