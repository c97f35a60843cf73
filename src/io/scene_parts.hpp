#pragma once
// The parts of the scene loader, one per top-level section (scene_loader.cpp reads the robots,
// the object and the task; scene_geometry.cpp the geometry and the obstacles;
// scene_settings.cpp the collision, generator and output settings).

#include <filesystem>
#include <string>

#include <tandem/model/geometry_spec.hpp>
#include <tandem/model/system_model.hpp>

#include "io/yaml_reader.hpp"

namespace tandem::io_detail {

/// The allowed characters of robot and obstacle names, as written into messages.
inline constexpr const char* kNameRule = "a name of letters, digits, '_' and '-'";
bool is_valid_name(const std::string& name);

/// Reads `key` (a name matching kNameRule).
std::string read_name(YamlReader& map, const std::string& key);

/// A file named in the scene, resolved against `base_dir` (unless absolute); the resolved path
/// must be an existing regular file.
std::string resolve_existing_file(const YamlReader& value, const std::filesystem::path& base_dir);

/// `origin: {xyz_m: [x, y, z], rpy_rad: [roll, pitch, yaw]}`, both optional (zero); rpy are
/// fixed-axis angles as in URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d read_origin(YamlReader& origin);

/// A `<geometry>` mapping: exactly one of box, cylinder, capsule, sphere, mesh, and an optional
/// origin.
GeometrySpec read_geometry(YamlReader& geometry, const std::filesystem::path& base_dir);

/// The optional `obstacles` list (names unique).
std::vector<ObstacleSpec> read_obstacles(YamlReader& root, const std::filesystem::path& base_dir);

/// The optional `collision` section; body names in the pairs are checked against `scene`, whose
/// robots and obstacles must already be read.
CollisionSettings read_collision(YamlReader& root, const SceneModel& scene);

/// The optional `task.route` mapping (scene_route.cpp); min_clearance_m defaults to the
/// collision margin of `scene`, whose collision settings must already be read.
RouteSettings read_route(YamlReader& task, const SceneModel& scene);

/// The optional `generator` section; free_joints are checked against the robots of `scene`.
GeneratorSettings read_generator(YamlReader& root, const SceneModel& scene);

/// The optional `output` section; the sample count rate_hz x (time_limit_s + max_step_s) of
/// `generator` is bounded.
OutputSettings read_output(YamlReader& root, const GeneratorSettings& generator);

}  // namespace tandem::io_detail
