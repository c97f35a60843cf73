// Scene loader, part 1: the document, the robots, the object and the task (the format is in
// docs/scene-format.md).

#include <tandem/io/scene.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <tandem/core/error.hpp>

#include "io/scene_parts.hpp"
#include "generator/limits.hpp"
#include "io/yaml_document.hpp"

namespace tandem {
namespace io_detail {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "tandem-scene/1";
constexpr size_t kMaxLinks = 8;
/// Robots in one scene. The centralized generator works with dense matrices over all
/// coordinates, (5 + K) a robot: 16 robots of 8 links are 208 coordinates; the collision pairs
/// grow with the square of the bodies (9 a robot). The paper has 2.
constexpr size_t kMaxRobots = 16;

/// A list of exactly `size` numbers, with `what` saying what they are in the message.
std::vector<double> numbers_of_size(const YamlReader& list, size_t size, const NumberRule& rule, const std::string& what) {
  if (!list.node().IsSequence() || list.node().size() != size) {
    list.fail("a list of " + std::to_string(size) + " " + what, describe_with_size(list.node()));
  }
  return list.as_numbers(size, rule);
}

PlatformModel read_platform(YamlReader& platform, const fs::path& base_dir) {
  PlatformModel p;
  p.wheel_radius_m = platform.number("wheel_radius_m", kBodySize);
  p.half_axle_m = platform.number("half_axle_m", kBodySize);
  p.mass_kg = platform.number("mass_kg", kMass);
  p.com_x_m = platform.number_or("com_x_m", p.com_x_m, kBodyOffset);
  p.inertia_zz_kgm2 = platform.number("inertia_zz_kgm2", kInertia);
  YamlReader wheel = platform.map("wheel");
  p.wheel_mass_kg = wheel.number("mass_kg", kMassOrZero);
  p.wheel_spin_inertia_kgm2 = wheel.number("spin_inertia_kgm2", kInertia);
  p.wheel_yaw_inertia_kgm2 = wheel.number("yaw_inertia_kgm2", kInertia);
  p.wheel_viscous_friction_Nms = wheel.number_or("viscous_friction_Nms", p.wheel_viscous_friction_Nms, kNonNegative);
  wheel.finish();
  if (std::optional<YamlReader> geometry = platform.optional_map("geometry")) p.geometry = read_geometry(*geometry, base_dir);
  platform.finish();
  return p;
}

LinkModel read_link(YamlReader& link, const fs::path& base_dir) {
  LinkModel l;
  l.length_m = link.number("length_m", kBodySize);
  l.mass_kg = link.number("mass_kg", kMass);
  l.com_m = link.number("com_m", kBodyOffset);
  l.inertia_zz_kgm2 = link.number("inertia_zz_kgm2", kInertia);
  YamlReader limits = link.required("limits_rad", "a list [lower, upper]");
  const std::vector<double> bounds = numbers_of_size(limits, 2, kAnyNumber, "angles [lower, upper]");
  if (bounds[0] >= bounds[1]) limits.fail("limits [lower, upper] with lower < upper");
  l.lower_limit_rad = bounds[0];
  l.upper_limit_rad = bounds[1];
  l.viscous_friction_Nms = link.number_or("viscous_friction_Nms", l.viscous_friction_Nms, kNonNegative);
  if (std::optional<YamlReader> geometry = link.optional_map("geometry")) l.geometry = read_geometry(*geometry, base_dir);
  link.finish();
  return l;
}

ArmModel read_arm(YamlReader& arm, const fs::path& base_dir) {
  ArmModel a;
  a.base_offset_m = arm.number("base_offset_m", kBodySizeOrZero);
  a.plane_height_m = arm.number_or("plane_height_m", a.plane_height_m, kBodySize);
  for (YamlReader link : arm.required("links", "a list of 1 to 8 links").as_list(1, kMaxLinks)) {
    a.links.push_back(read_link(link, base_dir));
  }
  arm.finish();
  return a;
}

GraspModel read_grasp(YamlReader& grasp) {
  GraspModel g;
  g.x_m = grasp.number("x_m", kBodyOffset);
  g.y_m = grasp.number("y_m", kBodyOffset);
  g.phi_rad = grasp.number("phi_rad");
  grasp.finish();
  return g;
}

/// initial_q = (x, y, theta, phi1, phi2, joints...); each joint strictly inside its limits.
Eigen::VectorXd read_initial(YamlReader& initial, const ArmModel& arm) {
  const int joint_count = static_cast<int>(arm.links.size());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kPlatformCoordinates + joint_count);
  q[0] = initial.number("x_m", kCoordinate);
  q[1] = initial.number("y_m", kCoordinate);
  q[2] = initial.number("theta_rad");
  if (std::optional<YamlReader> wheels = initial.optional("wheels_rad")) {
    const std::vector<double> phi = numbers_of_size(*wheels, 2, kAnyNumber, "wheel angles [phi1, phi2]");
    q[3] = phi[0];
    q[4] = phi[1];
  }
  const YamlReader list = initial.required("joints_rad", "a list of joint angles");
  const std::vector<double> joints = numbers_of_size(list, joint_count, kAnyNumber, "joint angles, one per arm link");
  const std::vector<YamlReader> entries = list.as_list();
  for (int k = 0; k < joint_count; ++k) {
    const LinkModel& link = arm.links[k];
    if (!(joints[k] > link.lower_limit_rad && joints[k] < link.upper_limit_rad)) {
      entries[k].fail("an angle strictly inside the joint limits (" + format_number(link.lower_limit_rad) + ", " +
                      format_number(link.upper_limit_rad) + ") of arm.links[" + std::to_string(k) + "].limits_rad");
    }
    q[kPlatformCoordinates + k] = joints[k];
  }
  initial.finish();
  return q;
}

RobotModel read_robot(YamlReader& entry, const fs::path& base_dir) {
  RobotModel r;
  r.name = read_name(entry, "name");
  if (r.name == "robots" || r.name == "obstacles" || r.name == "object") {
    entry.required("name", "").fail("a robot name other than the collision-pair groups robots, obstacles, object");
  }
  YamlReader platform = entry.map("platform");
  r.platform = read_platform(platform, base_dir);
  YamlReader arm = entry.map("arm");
  r.arm = read_arm(arm, base_dir);
  YamlReader grasp = entry.map("grasp");
  r.grasp = read_grasp(grasp);
  YamlReader initial = entry.map("initial");
  r.initial_q = read_initial(initial, r.arm);
  if (std::optional<YamlReader> limits = entry.optional("torque_limits_Nm")) {
    const std::vector<double> u_max = numbers_of_size(
        *limits, r.control_count(), kPositive,
        "positive torque limits (2 wheels, then " + std::to_string(r.joint_count()) + " joints)");
    r.torque_limits = Eigen::Map<const Eigen::VectorXd>(u_max.data(), static_cast<Eigen::Index>(u_max.size()));
  }
  if (std::optional<YamlReader> limits = entry.optional("velocity_limits_rad_s")) {
    const std::vector<double> v_max = numbers_of_size(
        *limits, r.control_count(), kPositive,
        "positive velocity limits in rad/s (2 wheels, then " + std::to_string(r.joint_count()) + " joints)");
    r.velocity_limits = Eigen::Map<const Eigen::VectorXd>(v_max.data(), static_cast<Eigen::Index>(v_max.size()));
  }
  entry.finish();
  return r;
}

std::vector<RobotModel> read_robots(YamlReader& root, const fs::path& base_dir) {
  std::vector<RobotModel> robots;
  std::set<std::string> names;
  const std::vector<YamlReader> entries =
      root.required("robots", "a list of 1 to " + std::to_string(kMaxRobots) + " robots").as_list(1, kMaxRobots);
  for (size_t i = 0; i < entries.size(); ++i) {
    YamlReader entry = entries[i];
    RobotModel robot = read_robot(entry, base_dir);
    if (!names.insert(robot.name).second) entry.required("name", "").fail("a name not used by another robot");
    if (i > 0 && robot.joint_count() != robots.front().joint_count()) {
      // GeneratorSettings::free_joints is one list for all robots, so all arms need the same size.
      entry.fail_at("arm.links", "as many links as robots[0] (" + std::to_string(robots.front().joint_count()) + ")",
                    std::to_string(robot.joint_count()) + " links");
    }
    robots.push_back(std::move(robot));
  }
  return robots;
}

ObjectModel read_object(YamlReader& root, const fs::path& base_dir) {
  ObjectModel o;
  YamlReader object = root.map("object");
  if (object.has("name")) o.name = read_name(object, "name");
  o.mass_kg = object.number("mass_kg", kMass);
  o.inertia_zz_kgm2 = object.number("inertia_zz_kgm2", kInertia);
  o.plane_height_m = object.number_or("plane_height_m", o.plane_height_m, kBodySize);
  if (std::optional<YamlReader> geometry = object.optional_map("geometry")) o.geometry = read_geometry(*geometry, base_dir);
  object.finish();
  return o;
}

TaskModel read_task(YamlReader& root, const SceneModel& scene) {
  TaskModel t;
  YamlReader task = root.map("task");
  const auto pose = [](const YamlReader& list) {
    const std::vector<double> p = numbers_of_size(list, 3, kAnyNumber, "numbers [x, y, phi]");
    const std::vector<YamlReader> entries = list.as_list();
    for (int k = 0; k < 2; ++k)
      if (!kCoordinate.accepts(p[k])) entries[k].fail(kCoordinate.description);
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  if (std::optional<YamlReader> start = task.optional("start")) t.expected_start = pose(*start);
  t.expected_start_tolerance_m = task.number_or("start_tolerance_m", t.expected_start_tolerance_m, kPositive);
  t.goal = pose(task.required("goal", "a list [x, y, phi]"));
  t.route = read_route(task, scene);
  task.finish();
  return t;
}

SceneModel read_scene(YamlReader& root, const fs::path& base_dir) {
  SceneModel scene;
  YamlReader format = root.required("format", std::string("the format tag ") + kFormat);
  if (!format.node().IsScalar() || format.as_string() != kFormat) format.fail(std::string("exactly ") + kFormat);
  scene.name = read_name(root, "name");
  scene.robots = read_robots(root, base_dir);
  scene.object = read_object(root, base_dir);
  scene.obstacles = read_obstacles(root, base_dir);
  scene.collision = read_collision(root, scene);
  scene.task = read_task(root, scene);
  scene.generator = read_generator(root, scene);
  scene.timing = read_timing(root);
  scene.output = read_output(root, scene.generator);
  root.finish();
  return scene;
}

}  // namespace

bool is_valid_name(const std::string& name) {
  // No std::regex: libstdc++ matches it recursively, one stack frame a character, so a long name
  // overflowed the stack.
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  };
  return !name.empty() && std::all_of(name.begin(), name.end(), allowed);
}

std::string read_name(YamlReader& map, const std::string& key) {
  const YamlReader value = map.required(key, kNameRule);
  if (!value.node().IsScalar() || !is_valid_name(value.as_string())) value.fail(kNameRule);
  return value.as_string();
}

}  // namespace io_detail

SceneModel parse_scene(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  io_detail::YamlReader root(io_detail::load_yaml_document(yaml_text, source_name), source_name);
  SceneModel scene = io_detail::read_scene(root, std::filesystem::path(base_dir));
  scene.source_file = source_name;
  gen::check_generator_limits(scene);
  return scene;
}

SceneModel load_scene(const std::string& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw Error(file + ": cannot read the scene file: " +
                (std::filesystem::exists(file, error) ? "not a regular file" : "no such file"));
  }
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (!error) io_detail::check_scene_size(bytes, file);  // before reading it all
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw Error(file + ": cannot read the scene file");
  return parse_scene(text.str(), file, std::filesystem::path(file).parent_path().string());
}

}  // namespace tandem
