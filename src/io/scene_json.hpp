#pragma once
// The scene echo: a SceneModel written back as a `tandem-scene/1` document (JSON, which the
// YAML scene parser reads as it is). scene_to_json is the inverse of parse_scene: every key the
// model holds is written, numbers in the shortest form that reads back to the same double,
// origins as `{xyz_m, rpy_rad}`, mesh and map paths absolute, so that
// parse_scene(scene_to_json(s).dump(), ...) == s for every scene parse_scene returned
// (tests/io/scene_roundtrip_test.cpp). summary.json stores it under `parameters`.

#include <nlohmann/json.hpp>

#include <tandem/model/system_model.hpp>

namespace tandem::io {

/// The scene as a tandem-scene/1 document, keys in the order of docs/scene-format.md.
/// SceneModel::source_file is not part of the scene (summary.json keeps it under `provenance`).
nlohmann::ordered_json scene_to_json(const SceneModel& scene);

}  // namespace tandem::io
