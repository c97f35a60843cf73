#pragma once
/// @file
/// Scene files: the YAML description of a cooperative system, its task and the generator
/// settings, read into a SceneModel by a strict validator. The format (`tandem-scene/1`) is
/// documented key by key in docs/scene-format.md; scenes/paper-case1.yaml and
/// scenes/paper-case2.yaml are the two cases of Pajak 2018, Sec. 7.
///
/// Every problem (malformed YAML, an unknown, missing or repeated key, a wrong type, a value out
/// of range, a missing mesh or map file, ...) is one tandem::Error whose message names the file,
/// the key path, what was expected and what was found:
/// `scenes/x.yaml: robots[1].arm.links[0].length_m: expected a positive number, got -0.5`.
/// Checks that need the kinematics (a start outside the joint limits, the start pose of the
/// object) are left to the planner.

#include <string>

#include <tandem/model/system_model.hpp>

namespace tandem {

/// Reads the scene file `file`. Mesh and OctoMap paths in it are resolved against the folder of
/// `file`; SceneModel::source_file is `file` as given.
/// @throws tandem::Error when the file cannot be read or the scene is invalid.
SceneModel load_scene(const std::string& file);

/// Reads a scene from the text `yaml_text`. `source_name` names it in messages and becomes
/// SceneModel::source_file; relative mesh and OctoMap paths are resolved against `base_dir`.
/// @throws tandem::Error when the scene is invalid.
SceneModel parse_scene(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir);

/// Sets task.route.mode (the `--route` option of tandem plan, sweep and route, the service's
/// `route` field).
/// @throws Error naming the scene file when `mode` is waypoints and task.route.waypoints is empty.
void set_route_mode(SceneModel& scene, RouteSettings::Mode mode);

}  // namespace tandem
