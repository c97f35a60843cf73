#pragma once
// Every parameter of a scene as JSON (echoed in summary.json so that a result names its inputs).

#include <nlohmann/json.hpp>

#include <tandem/model/system_model.hpp>

namespace tandem::io {

nlohmann::json scene_to_json(const SceneModel& scene);

}  // namespace tandem::io
