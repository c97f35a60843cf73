// The strict validator: one test (at least) per class of error. Each starts from a valid scene,
// breaks one thing, and checks that the message names the file, the key path and the value.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include "support/source_dir.hpp"
#include "io/scene_messages.hpp"

namespace tandem {
namespace {

using test::expect_message;
using test::kSourceDir;

constexpr const char* kValidScene = R"(
format: tandem-scene/1
name: two-robots
robots:
  - name: leader
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      inertia_zz_kgm2: 0.8
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.00064, yaw_inertia_kgm2: 0.00032}
    arm:
      base_offset_m: 0.3
      links:
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 0.05, limits_rad: [-2*pi/5, 2*pi/5]}
        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 0.04, limits_rad: [-pi/3, pi/3]}
        - {length_m: 0.3, mass_kg: 1, com_m: 0.15, inertia_zz_kgm2: 0.0075, limits_rad: [-pi/3, pi/3]}
    grasp: {x_m: 0.845, y_m: 0, phi_rad: 0}
    initial: {x_m: 0, y_m: -1, theta_rad: 0, joints_rad: [0, pi/4, pi/4]}
  - name: follower
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      inertia_zz_kgm2: 0.8
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.00064, yaw_inertia_kgm2: 0.00032}
    arm:
      base_offset_m: 0.3
      links:
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 0.05, limits_rad: [-2*pi/5, 2*pi/5]}
        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 0.04, limits_rad: [-pi/3, pi/3]}
        - {length_m: 0.3, mass_kg: 1, com_m: 0.15, inertia_zz_kgm2: 0.0075, limits_rad: [-pi/3, pi/3]}
    grasp: {x_m: 0.845, y_m: 0, phi_rad: pi}
    initial: {x_m: 0, y_m: 2, theta_rad: 0, joints_rad: [0, -pi/4, -pi/4]}
object: {mass_kg: 2, inertia_zz_kgm2: 0.476}
task: {goal: [4.0, 2.0, -pi/2]}
)";

YAML::Node valid_scene() { return YAML::Load(kValidScene); }

/// A plain scalar written as in a file (`.nan`, `pi/4`), for assignment into a node.
YAML::Node plain(const std::string& text) { return YAML::Load(text); }

std::string emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

/// The message of the tandem::Error that parsing `text` throws ("" and a failure if none).
std::string error_of_text(const std::string& text) {
  try {
    parse_scene(text, "x.yaml", kSourceDir + "/tests/data");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no tandem::Error for the scene\n" << text;
  return "";
}

std::string error_of(const YAML::Node& scene) { return error_of_text(emit(scene)); }

TEST(SceneValidation, TheBaseSceneIsValid) {
  const SceneModel s = parse_scene(kValidScene, "x.yaml", "");
  EXPECT_EQ(s.source_file, "x.yaml");
  EXPECT_EQ(s.robot_count(), 2);
  // Optional keys take the struct defaults.
  EXPECT_EQ(s.robots[0].platform.com_x_m, PlatformModel{}.com_x_m);
  EXPECT_EQ(s.robots[0].arm.plane_height_m, ArmModel{}.plane_height_m);
  EXPECT_EQ(s.robots[0].arm.links[0].viscous_friction_Nms, 0.0);
  EXPECT_EQ(s.robots[0].platform.geometry.type, GeometrySpec::Type::kNone);
  EXPECT_EQ(s.robots[0].initial_q[3], 0.0);
  EXPECT_EQ(s.robots[0].torque_limits.size(), 0);
  EXPECT_EQ(s.object.name, ObjectModel{}.name);
  EXPECT_FALSE(s.task.expected_start.has_value());
  EXPECT_EQ(s.collision.enabled, CollisionSettings{}.enabled);
  EXPECT_EQ(s.generator.free_joints, GeneratorSettings{}.free_joints);
  EXPECT_EQ(s.generator.e_p, GeneratorSettings{}.e_p);
  EXPECT_EQ(s.output.rate_hz, OutputSettings{}.rate_hz);
  // And the emitted copy of the base scene (what every test below mutates) is valid too.
  EXPECT_NO_THROW(parse_scene(emit(valid_scene()), "x.yaml", ""));
}

TEST(SceneValidation, MalformedYamlReportsLineAndColumn) {
  const std::string message = error_of_text("format: tandem-scene/1\nname: x\nrobots: [unclosed\n");
  EXPECT_EQ(message.rfind("x.yaml: line ", 0), 0u) << message;
  EXPECT_NE(message.find("column"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed YAML"), std::string::npos) << message;
  const std::string tab = error_of_text("format: tandem-scene/1\nname: x\n  robots: 1\n");
  EXPECT_NE(tab.find("x.yaml: line 3, column"), std::string::npos) << tab;
}

TEST(SceneValidation, DocumentShape) {
  expect_message(error_of_text(""), "(top level)", "one YAML document", "0");
  expect_message(error_of_text("a: 1\n---\nb: 2\n"), "(top level)", "one YAML document", "2");
  expect_message(error_of_text("[1, 2]"), "(top level)", "a mapping", "[1, 2]");
}

TEST(SceneValidation, UnknownKeysAreNamedWithTheAllowedOnes) {
  YAML::Node s = valid_scene();
  s["robots"][1]["platform"]["wheel_radius"] = 0.08;
  const std::string message = error_of(s);
  expect_message(message, "robots[1].platform.wheel_radius", "one of the keys wheel_radius_m, half_axle_m, mass_kg",
                 "an unknown key 'wheel_radius'");
  EXPECT_NE(message.find("geometry"), std::string::npos) << message;  // optional keys are listed too

  s = valid_scene();
  s["colision"]["enabled"] = false;
  expect_message(error_of(s), "colision", "one of the keys format, name, robots", "'colision'");
  s = valid_scene();
  s["robots"][0]["arm"]["links"][2]["limit_rad"] = plain("[0, 1]");
  expect_message(error_of(s), "robots[0].arm.links[2].limit_rad", "limits_rad", "'limit_rad'");
}

TEST(SceneValidation, RepeatedKeys) {
  std::string text = kValidScene;
  text += "object: {mass_kg: 3, inertia_zz_kgm2: 0.5}\n";
  expect_message(error_of_text(text), "object", "each key at most once", "'object'");
}

TEST(SceneValidation, MissingRequiredKeys) {
  YAML::Node s = valid_scene();
  s["robots"][0]["platform"].remove("mass_kg");
  expect_message(error_of(s), "robots[0].platform.mass_kg", "a mass in", "nothing (the key is missing)");
  s = valid_scene();
  s.remove("task");
  expect_message(error_of(s), "task", "a mapping", "nothing");
  s = valid_scene();
  s["robots"][1]["initial"].remove("joints_rad");
  expect_message(error_of(s), "robots[1].initial.joints_rad", "a list", "nothing");
  s = valid_scene();
  s.remove("format");
  expect_message(error_of(s), "format", "tandem-scene/1", "nothing");
}

TEST(SceneValidation, WrongTypes) {
  YAML::Node s = valid_scene();
  s["robots"][1]["arm"]["links"][0]["length_m"] = "abc";
  expect_message(error_of(s), "robots[1].arm.links[0].length_m", "a size in", "got abc");
  s = valid_scene();
  s["robots"][0]["platform"] = 5;
  expect_message(error_of(s), "robots[0].platform", "a mapping", "got 5");
  s = valid_scene();
  s["robots"] = plain("{leader: 1}");
  expect_message(error_of(s), "robots", "a list", "{leader: 1}");
  s = valid_scene();
  s["task"]["goal"] = 4;
  expect_message(error_of(s), "task.goal", "a list of 3", "got 4");
  s = valid_scene();
  s["collision"]["enabled"] = plain("yes");
  expect_message(error_of(s), "collision.enabled", "true or false", "got yes");
  s = valid_scene();
  s["robots"][0]["grasp"]["x_m"] = plain("[1]");
  expect_message(error_of(s), "robots[0].grasp.x_m", "an offset in [-1000, 1000] m", "[1]");
  s = valid_scene();
  s["robots"][0]["grasp"]["y_m"] = plain("~");
  expect_message(error_of(s), "robots[0].grasp.y_m", "an offset in", "an empty value");
  // A quoted number is a string.
  std::string text = kValidScene;
  text.replace(text.find("x_m: 0.845"), 10, "x_m: \"0.845\"");
  expect_message(error_of_text(text), "robots[0].grasp.x_m", "an offset in", "\"0.845\"");
  // A general expression is not a number.
  s = valid_scene();
  s["robots"][0]["initial"]["theta_rad"] = plain("pi+1");
  expect_message(error_of(s), "robots[0].initial.theta_rad", "a finite number", "got pi+1");
}

TEST(SceneValidation, NonFiniteNumbers) {
  for (const std::string value : {".nan", ".inf", "-.inf", "1e999"}) {
    YAML::Node s = valid_scene();
    s["robots"][1]["grasp"]["x_m"] = plain(value);
    expect_message(error_of(s), "robots[1].grasp.x_m", "an offset in", "got " + value + " (not a finite number)");
  }
  YAML::Node s = valid_scene();
  s["task"]["goal"][2] = plain(".nan");
  expect_message(error_of(s), "task.goal[2]", "a finite number", ".nan");
}

TEST(SceneValidation, NegativeMassesLengthsInertiasAndZeroRadii) {
  YAML::Node s = valid_scene();
  s["robots"][1]["arm"]["links"][0]["length_m"] = -0.5;
  EXPECT_EQ(error_of(s), "x.yaml: robots[1].arm.links[0].length_m: expected a size in [0.0001, 1000] m, got -0.5");
  s = valid_scene();
  s["robots"][0]["arm"]["links"][1]["mass_kg"] = -2;
  expect_message(error_of(s), "robots[0].arm.links[1].mass_kg", "a mass in", "got -2");
  s = valid_scene();
  s["robots"][0]["platform"]["wheel"]["yaw_inertia_kgm2"] = -1e-3;
  expect_message(error_of(s), "robots[0].platform.wheel.yaw_inertia_kgm2", "an inertia in", "got -0.001");
  s = valid_scene();
  s["object"]["inertia_zz_kgm2"] = -0.1;
  expect_message(error_of(s), "object.inertia_zz_kgm2", "an inertia in", "got -0.1");
  s = valid_scene();
  s["robots"][1]["platform"]["wheel_radius_m"] = 0;
  expect_message(error_of(s), "robots[1].platform.wheel_radius_m", "a size in", "got 0");
  s = valid_scene();
  s["robots"][0]["platform"]["geometry"]["sphere"]["radius_m"] = 0;
  expect_message(error_of(s), "robots[0].platform.geometry.sphere.radius_m", "a size in", "got 0");
  s = valid_scene();
  s["robots"][0]["arm"]["base_offset_m"] = -0.1;
  expect_message(error_of(s), "robots[0].arm.base_offset_m", "a size in [0, 1000]", "got -0.1");
  s = valid_scene();
  s["object"]["geometry"]["box"]["size_m"] = plain("[1.69, 0, 0.08]");
  expect_message(error_of(s), "object.geometry.box.size_m[1]", "a size in", "got 0");
}

TEST(SceneValidation, JointLimits) {
  YAML::Node s = valid_scene();
  s["robots"][1]["arm"]["links"][2]["limits_rad"] = plain("[pi/3, -pi/3]");
  expect_message(error_of(s), "robots[1].arm.links[2].limits_rad", "lower < upper", "[pi/3, -pi/3]");
  s = valid_scene();
  s["robots"][1]["arm"]["links"][2]["limits_rad"] = plain("[0.5, 0.5]");
  expect_message(error_of(s), "robots[1].arm.links[2].limits_rad", "lower < upper", "[0.5, 0.5]");
  s = valid_scene();
  s["robots"][0]["arm"]["links"][0]["limits_rad"] = plain("[-1, 0, 1]");
  expect_message(error_of(s), "robots[0].arm.links[0].limits_rad", "a list of 2", "[-1, 0, 1] (3 entries)");
  s = valid_scene();
  s["robots"][0]["arm"]["links"][0]["limits_rad"] = plain("[-1]");
  expect_message(error_of(s), "robots[0].arm.links[0].limits_rad", "a list of 2", "(1 entry)");
}

TEST(SceneValidation, ListLengths) {
  YAML::Node s = valid_scene();
  s["robots"][1]["initial"]["joints_rad"] = plain("[0, -pi/4]");
  expect_message(error_of(s), "robots[1].initial.joints_rad", "a list of 3 joint angles", "(2 entries)");
  s = valid_scene();
  s["robots"][0]["initial"]["wheels_rad"] = plain("[0]");
  expect_message(error_of(s), "robots[0].initial.wheels_rad", "a list of 2", "[0] (1 entry)");
  s = valid_scene();
  s["robots"][1]["torque_limits_Nm"] = plain("[5, 5, 1, 1]");
  expect_message(error_of(s), "robots[1].torque_limits_Nm", "a list of 5 positive torque limits", "(4 entries)");
  s = valid_scene();
  s["robots"][1]["torque_limits_Nm"] = plain("[5, 5, 1, 0, 1]");
  expect_message(error_of(s), "robots[1].torque_limits_Nm[3]", "a positive number", "got 0");
  s = valid_scene();
  s["robots"] = plain("[]");
  expect_message(error_of(s), "robots", "a list of 1 to 16 entries", "[] (0 entries)");
  s = valid_scene();
  s["robots"][0]["arm"]["links"] = plain("[]");
  expect_message(error_of(s), "robots[0].arm.links", "a list of 1 to 8 entries", "(0 entries)");
  s = valid_scene();
  for (int k = 0; k < 6; ++k) s["robots"][0]["arm"]["links"].push_back(YAML::Clone(s["robots"][0]["arm"]["links"][0]));
  expect_message(error_of(s), "robots[0].arm.links", "a list of 1 to 8 entries", "(9 entries)");
  s = valid_scene();
  s["robots"][1]["arm"]["links"].push_back(YAML::Clone(s["robots"][1]["arm"]["links"][0]));
  s["robots"][1]["initial"]["joints_rad"].push_back(0);
  expect_message(error_of(s), "robots[1].arm.links", "as many links as robots[0] (3)", "got 4 links");
}

TEST(SceneValidation, Names) {
  YAML::Node s = valid_scene();
  s["robots"][1]["name"] = "leader";
  expect_message(error_of(s), "robots[1].name", "a name not used by another robot", "got leader");
  s = valid_scene();
  s["robots"][0]["name"] = "my robot";
  expect_message(error_of(s), "robots[0].name", "letters, digits", "got my robot");
  s = valid_scene();
  s["robots"][0]["name"] = "robots";
  expect_message(error_of(s), "robots[0].name", "other than the collision-pair groups", "got robots");
  s = valid_scene();
  s["format"] = "tandem-scene/2";
  expect_message(error_of(s), "format", "exactly tandem-scene/1", "got tandem-scene/2");
  s = valid_scene();
  s["obstacles"] = plain("[{name: a, sphere: {radius_m: 1}}, {name: a, sphere: {radius_m: 1}}]");
  expect_message(error_of(s), "obstacles[1].name", "a name not used by another obstacle", "got a");
}

TEST(SceneValidation, FreeJoints) {
  YAML::Node s = valid_scene();
  s["generator"]["free_joints"] = plain("[1]");
  expect_message(error_of(s), "generator.free_joints", "exactly 2 distinct arm joint indices", "[1] (1 entry)");
  s = valid_scene();
  s["generator"]["free_joints"] = plain("[1, 3]");
  expect_message(error_of(s), "generator.free_joints[1]", "an arm joint index from 0 to 2", "got 3");
  s = valid_scene();
  s["generator"]["free_joints"] = plain("[-1, 2]");
  expect_message(error_of(s), "generator.free_joints[0]", "an arm joint index from 0 to 2", "got -1");
  s = valid_scene();
  s["generator"]["free_joints"] = plain("[2, 2]");
  expect_message(error_of(s), "generator.free_joints[1]", "not listed before", "got 2");
  s = valid_scene();
  s["generator"]["free_joints"] = plain("[1.0, 2]");
  expect_message(error_of(s), "generator.free_joints[0]", "an integer", "got 1.0");
  s = valid_scene();
  s["generator"]["free_joints"] = plain("[0, 2]");
  EXPECT_EQ(parse_scene(emit(s), "x.yaml", "").generator.free_joints, (std::vector<int>{0, 2}));
}

TEST(SceneValidation, EnumStringsListTheAllowedOnes) {
  struct Case {
    const char* section;
    const char* key;
    const char* allowed;
  };
  const Case cases[] = {{"generator", "method", "one of leader-follower, centralized"},
                        {"generator", "manipulability", "one of full, arm"},
                        {"collision", "penalty", "one of quadratic, cubic, barrier, cubic-barrier, cubic-c3"},
                        {"collision", "tracking", "one of gauss-newton, exact"},
                        {"collision", "static_distance", "one of exact, field"},
                        {"collision", "moving_distance", "one of exact, spheres, refined"}};
  for (const Case& c : cases) {
    YAML::Node s = valid_scene();
    s[c.section][c.key] = "bogus";
    expect_message(error_of(s), std::string(c.section) + "." + c.key, c.allowed, "got bogus");
  }
  // The distance-field settings (docs/scene-format.md, `collision`).
  const struct {
    const char* key;
    const char* value;
    const char* expected;
  } numbers[] = {{"field_resolution_m", "0", "a number from 0.005 to 1 (m)"},
                 {"field_resolution_m", "2", "a number from 0.005 to 1 (m)"},
                 {"field_max_distance_m", "-1", "a number > 0 and <= 10 (m)"},
                 {"sphere_cell_m", "0.001", "a number from 0.005 to 1 (m)"},
                 {"cover_softness", "-0.1", "a number from 0 to 1"},
                 {"cover_softness", "1.5", "a number from 0 to 1"},
                 {"fade_in_s", "-0.5", "a number from 0 to 60 (s)"},
                 {"fade_in_s", "90", "a number from 0 to 60 (s)"}};
  for (const auto& n : numbers) {
    YAML::Node s = valid_scene();
    s["collision"][n.key] = plain(n.value);
    expect_message(error_of(s), std::string("collision.") + n.key, n.expected, std::string("got ") + n.value);
  }
  YAML::Node s = valid_scene();
  s["generator"]["gains"]["reading"] = "time_scaling";
  expect_message(error_of(s), "generator.gains.reading", "one of literal, time-scaling", "got time_scaling");
  s = valid_scene();
  s["generator"]["gains"]["mode"] = "Auto";
  expect_message(error_of(s), "generator.gains.mode", "one of constant, auto", "got Auto");
  s = valid_scene();
  s["generator"]["integrator"]["method"] = "rk4";
  expect_message(error_of(s), "generator.integrator.method", "one of dopri5, rkf78", "got rk4");
  s = valid_scene();
  s["generator"]["integrator"]["method"] = "rkf78";
  EXPECT_EQ(parse_scene(emit(s), "x.yaml", "").generator.integrator, IntegratorMethod::kFehlberg78);
}

TEST(SceneValidation, RatesStopCriteriaAndTolerances) {
  struct Case {
    std::vector<std::string> keys;
    const char* value;
  };
  const Case cases[] = {{{"output", "rate_hz"}, "0"},
                        {{"output", "rate_hz"}, "-100"},
                        {{"generator", "stop", "e_p"}, "0"},
                        {{"generator", "stop", "e_v"}, "-0.01"},
                        {{"generator", "integrator", "rel_tol"}, "0"},
                        {{"generator", "integrator", "abs_tol"}, "-1e-10"},
                        {{"generator", "integrator", "max_step_s"}, "0"},
                        {{"generator", "sigma"}, "0"},
                        {{"generator", "gains", "lambda_L"}, "0"},
                        {{"task", "start_tolerance_m"}, "0"},
                        {{"collision", "epsilon_m"}, "0"}};
  for (const Case& c : cases) {
    YAML::Node s = valid_scene();
    YAML::Node at = s;
    std::string path;
    for (size_t i = 0; i + 1 < c.keys.size(); ++i) {
      at.reset(at[c.keys[i]]);
      path += c.keys[i] + ".";
    }
    at[c.keys.back()] = plain(c.value);
    expect_message(error_of(s), path + c.keys.back(), "a positive number", std::string("got ") + c.value);
  }
  YAML::Node s = valid_scene();
  s["generator"]["integrator"]["singular_condition"] = 1;
  expect_message(error_of(s), "generator.integrator.singular_condition", "greater than 1", "got 1");
  s = valid_scene();
  s["generator"]["hessian_floor"] = plain("{absolute: -0.1}");
  expect_message(error_of(s), "generator.hessian_floor.absolute", "a non-negative number", "got -0.1");
  s = valid_scene();
  s["generator"]["hessian_floor"] = plain("{relative: 0.1}");
  expect_message(error_of(s), "generator.hessian_floor.relative", "one of the keys absolute, penalty_relative, saddle_relative",
                 "an unknown key 'relative'");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: -1}");
  expect_message(error_of(s), "generator.steering.heading", "a non-negative number", "got -1");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, backing_length_m: 0}");
  expect_message(error_of(s), "generator.steering.backing_length_m", "a positive number", "got 0");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, speed_scale_m_s: -0.1}");
  expect_message(error_of(s), "generator.steering.speed_scale_m_s", "a positive number", "got -0.1");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, retry: maybe}");
  expect_message(error_of(s), "generator.steering.retry", "true or false", "maybe");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, fade_in_s: -1}");
  expect_message(error_of(s), "generator.steering.fade_in_s", "a non-negative number", "got -1");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, reach_rad: -0.5}");
  expect_message(error_of(s), "generator.steering.reach_rad", "a non-negative number", "got -0.5");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, lateral_scale_m: -0.03}");
  expect_message(error_of(s), "generator.steering.lateral_scale_m", "a non-negative number", "got -0.03");
  s = valid_scene();
  s["generator"]["steering"] = plain("{heading: 1, backing_only: 2}");
  expect_message(error_of(s), "generator.steering.backing_only", "true or false", "got 2");
}

TEST(SceneValidation, Geometry) {
  YAML::Node s = valid_scene();
  s["robots"][0]["platform"]["geometry"] = plain("{box: {size_m: [1, 1, 1]}, sphere: {radius_m: 1}}");
  expect_message(error_of(s), "robots[0].platform.geometry", "exactly one of the keys box, cylinder", "box and sphere");
  s = valid_scene();
  s["object"]["geometry"] = plain("{origin: {xyz_m: [0, 0, 0]}}");
  expect_message(error_of(s), "object.geometry", "exactly one of the keys", "none of them");
  s = valid_scene();
  s["object"]["geometry"] = plain("{box: {size_m: [1, 1, 1]}, origin: {xyz_m: [0, 0]}}");
  expect_message(error_of(s), "object.geometry.origin.xyz_m", "a list of 3", "(2 entries)");
  s = valid_scene();
  s["object"]["geometry"] = plain("{cylinder: {radius_m: 0.1, length_m: 0}}");
  expect_message(error_of(s), "object.geometry.cylinder.length_m", "a size in", "got 0");
  s = valid_scene();
  s["object"]["geometry"] = plain("{mesh: {file: cube.ply, scale: [1, -1, 1]}}");
  expect_message(error_of(s), "object.geometry.mesh.scale[1]", "a scale in", "got -1");
  s = valid_scene();
  s["obstacles"] = plain("[{name: lab, octomap: {file: cube.ply}}]");
  expect_message(error_of(s), "obstacles[0].octomap.file", "ending in .bt or .ot", "cube.ply");
  s = valid_scene();
  s["obstacles"] = plain("[{name: lab, octomap: {file: ../../meshes/maps/geb079.bt, occupancy_threshold: 1}}]");
  expect_message(error_of(s), "obstacles[0].octomap.occupancy_threshold", "strictly between 0 and 1", "got 1");
}

TEST(SceneValidation, MissingFilesAreNamed) {
  YAML::Node s = valid_scene();
  s["robots"][1]["arm"]["links"][1]["geometry"] = plain("{mesh: {file: no_such_mesh.stl}}");
  const std::string message = error_of(s);
  expect_message(message, "robots[1].arm.links[1].geometry.mesh.file", "an existing file", "'no_such_mesh.stl'");
  EXPECT_NE(message.find(kSourceDir + "/tests/data/no_such_mesh.stl"), std::string::npos) << message;
  s = valid_scene();
  s["obstacles"] = plain("[{name: lab, octomap: {file: maps/missing.bt}}]");
  expect_message(error_of(s), "obstacles[0].octomap.file", "an existing file", "'maps/missing.bt'");
  try {
    load_scene(kSourceDir + "/scenes/no-such-scene.yaml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), kSourceDir + "/scenes/no-such-scene.yaml: cannot read the scene file: no such file");
  }
}

TEST(SceneValidation, CollisionPairsNameBodiesOfTheScene) {
  YAML::Node s = valid_scene();
  s["obstacles"] = plain("[{name: shelf, box: {size_m: [1, 0.4, 1.8]}}]");
  s["collision"]["extra_pairs"] = plain("[[leader/link1, follower/link3], [object, obstacle:shelf]]");
  s["collision"]["skip_pairs"] = plain("[[robots, obstacles], [leader, follower/platform]]");
  const SceneModel ok = parse_scene(emit(s), "x.yaml", "");
  ASSERT_EQ(ok.collision.extra_pairs.size(), 2u);
  EXPECT_EQ(ok.collision.extra_pairs[1].b, "obstacle:shelf");
  EXPECT_EQ(ok.collision.skip_pairs[1].a, "leader");
  s["collision"]["skip_pairs"] = plain("[[leader/link4, object]]");
  expect_message(error_of(s), "collision.skip_pairs[0][0]", "a body name", "got leader/link4");
  s["collision"]["skip_pairs"] = plain("[[object]]");
  expect_message(error_of(s), "collision.skip_pairs[0]", "a list of 2 entries", "(1 entry)");
  s["collision"]["skip_pairs"] = plain("[[object, map:shelf]]");
  expect_message(error_of(s), "collision.skip_pairs[0][1]", "a body name", "got map:shelf");
}

}  // namespace
}  // namespace tandem
