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

// Physically meaningful ranges (docs/scene-format.md, "Ranges"). They keep every body, mass and
// pose within what double-precision dynamics and FCL's distance queries handle: a mesh scaled by
// 1e300 passed as "positive" and aborted the process inside FCL's GJK (issue 9, D1).
inline constexpr double kMinBodySize_m = 1e-4;    ///< 0.1 mm: any dimension of a body
inline constexpr double kMaxBodySize_m = 1e3;     ///< 1 km
inline constexpr double kMaxCoordinate_m = 1e5;   ///< 100 km from the world (or body) origin
inline constexpr NumberRule kBodySize{kMinBodySize_m, true, "a size in [0.0001, 1000] m", kMaxBodySize_m};
inline constexpr NumberRule kBodySizeOrZero{0.0, true, "a size in [0, 1000] m", kMaxBodySize_m};
inline constexpr NumberRule kBodyOffset{-kMaxBodySize_m, true, "an offset in [-1000, 1000] m", kMaxBodySize_m};
inline constexpr NumberRule kCoordinate{-kMaxCoordinate_m, true, "a coordinate in [-100000, 100000] m",
                                        kMaxCoordinate_m};
inline constexpr NumberRule kMass{1e-4, true, "a mass in [0.0001, 100000] kg", 1e5};
inline constexpr NumberRule kMassOrZero{0.0, true, "a mass in [0, 100000] kg", 1e5};
inline constexpr NumberRule kInertia{0.0, true, "an inertia in [0, 1000000] kg m^2", 1e6};
inline constexpr NumberRule kMeshScale{1e-4, true, "a scale in [0.0001, 10000]", 1e4};
/// OctoMap voxel edge lengths (the finest resolution of the tree).
inline constexpr double kMinMapResolution_m = 1e-3, kMaxMapResolution_m = 10.0;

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

/// The optional `timing` key: `paper` | `optimal`, or a mapping with `mode` and the options.
TimingSettings read_timing(YamlReader& root);

/// The optional `output` section; the sample count rate_hz x (time_limit_s + max_step_s) of
/// `generator` is bounded.
OutputSettings read_output(YamlReader& root, const GeneratorSettings& generator);

}  // namespace tandem::io_detail
