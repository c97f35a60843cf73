// The scene echo is a scene: scene_to_json is the inverse of parse_scene. For every bundled
// scene and for scenes with rotated geometry, parse(emit(parse(file))) == parse(file) field by
// field, exactly (tests/support/scene_compare.hpp); the echo summary.json writes under `parameters`
// plans to the same trajectory.csv byte for byte.
//
// Tolerances: none for scenes. Numbers are written in the shortest form that reads back to the
// same double and origins as angles that rebuild the parser's rotation matrix bit for bit, so
// equality is exact. Only for full-precision angles (written by a program, not by hand) may the
// rebuilt matrix differ, by at most 4 ulp of 1 (8.9e-16), a few roundings of the quaternion
// product the parser evaluates.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/origin.hpp"
#include "support/scene_compare.hpp"
#include "io/scene_json.hpp"
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include "support/source_dir.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using test::kSourceDir;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// parse_scene of the echo of `scene`, read from a folder unrelated to the scene's (the echo's
/// paths are absolute).
SceneModel reparse(const SceneModel& scene) {
  return parse_scene(io::scene_to_json(scene).dump(2), "echo", "/");
}

void expect_round_trip(const SceneModel& scene) {
  const SceneModel again = reparse(scene);
  const std::vector<std::string> diff = testing::scene_differences(scene, again);
  EXPECT_TRUE(diff.empty()) << diff.size() << " fields differ, the first: " << diff.front();
  // And the echo of the echo is the same text (a fixed point).
  EXPECT_EQ(io::scene_to_json(again).dump(2), io::scene_to_json(scene).dump(2));
}

std::vector<fs::path> bundled_scenes() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kSourceDir + "/scenes"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SceneEcho, EveryBundledSceneSurvivesTheRoundTrip) {
  const std::vector<fs::path> files = bundled_scenes();
  ASSERT_GE(files.size(), 5u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    expect_round_trip(load_scene(file.string()));
  }
}

/// paper-case1.yaml with `obstacles` (YAML block text) inserted before its collision section.
std::string paper_case1_with_obstacles(const std::string& obstacles) {
  std::string text = read_text(kSourceDir + "/scenes/paper-case1.yaml");
  const std::size_t at = text.find("\ncollision:");
  text.insert(at + 1, obstacles);
  return text;
}

TEST(SceneEcho, RotatedObstacleSurvivesTheRoundTrip) {
  const SceneModel scene = parse_scene(paper_case1_with_obstacles(R"(obstacles:
  - name: crate
    box: {size_m: [0.6, 0.4, 1.0]}
    origin: {rpy_rad: [0, 0, pi/4]}
)"),
                                       "rotated.yaml", kSourceDir + "/scenes");
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_FALSE(scene.obstacles[0].geometry.X_BG.linear().isIdentity(1e-3));
  expect_round_trip(scene);
  // The echo writes the origin as the scene file does.
  const nlohmann::ordered_json echo = io::scene_to_json(scene);
  const auto& origin = echo.at("obstacles")[0].at("origin");
  EXPECT_EQ(origin.at("xyz_m"), nlohmann::ordered_json({0.0, 0.0, 0.0}));
  EXPECT_EQ(origin.at("rpy_rad"), nlohmann::ordered_json({0.0, 0.0, M_PI / 4}));
}

TEST(SceneEcho, EveryKindOfGeometryMapAndSettingSurvivesTheRoundTrip) {
  // Rotations about every axis, a mesh with a per-axis scale, a proxy, a map with a height band
  // and a rotated origin, pairs, a start, non-default settings.
  const std::string text = paper_case1_with_obstacles(R"(obstacles:
  - name: crate
    box: {size_m: [0.6, 0.4, 1.0]}
    origin: {xyz_m: [2.5, -0.5, 0.5], rpy_rad: [0.3, -0.7, 2.5]}
  - name: drum
    cylinder: {radius_m: 0.2, length_m: 1.5}
    origin: {xyz_m: [4.5, 0, 0.2], rpy_rad: [pi/2, 0, 0]}
  - name: ball
    sphere: {radius_m: 0.1}
    origin: {xyz_m: [6, 1, 0.5]}
  - name: bar
    capsule: {radius_m: 0.05, length_m: 0}
    origin: {xyz_m: [7, 1, 0.5], rpy_rad: [0, pi/2, 0]}
  - name: hull
    mesh: {file: ../meshes/pmb2/base_collision.stl, scale: [1, 2, 0.5]}
    origin: {xyz_m: [8, 0, 0], rpy_rad: [-pi, pi/2, -pi]}
  - name: lab
    octomap: {file: ../meshes/maps/geb079.bt, occupancy_threshold: 0.7, z_range_m: [0.05, 2.5]}
    origin: {xyz_m: [20, 1, 0], rpy_rad: [0, 0, -1.2]}
)");
  SceneModel scene = parse_scene(text, "kinds.yaml", kSourceDir + "/scenes");
  // Body geometry of every kind (as the parser fills GeometrySpec: only the type's fields set).
  GeometrySpec mesh;
  mesh.type = GeometrySpec::Type::kMesh;
  mesh.mesh_file = kSourceDir + "/meshes/pmb2/base_collision.stl";
  mesh.mesh_scale = {1.5, 1.5, 1.0};
  mesh.proxy = GeometrySpec::Proxy::kSphere;
  mesh.X_BG.translation() = Eigen::Vector3d(0, 0, 0.0735);
  scene.robots[0].platform.geometry = mesh;
  scene.robots[1].arm.links[1].geometry = {};  // no geometry
  GeometrySpec cylinder;
  cylinder.type = GeometrySpec::Type::kCylinder;
  cylinder.radius_m = 0.03;
  cylinder.length_m = 0.3;
  cylinder.X_BG.linear() = io_detail::rotation_from_rpy({0, M_PI / 2, 0});
  cylinder.X_BG.translation() = Eigen::Vector3d(0.15, 0, 0);
  scene.robots[1].arm.links[2].geometry = cylinder;
  scene.robots[1].torque_limits = Eigen::VectorXd();  // none
  scene.robots[0].torque_limits = Eigen::VectorXd::Constant(5, 1.0 / 3.0);
  scene.robots[1].velocity_limits = Eigen::VectorXd::LinSpaced(5, 0.5, 2.5);
  scene.collision.extra_pairs = {{"leader/link3", "follower/link3"}};
  scene.collision.skip_pairs = {{"leader", "obstacle:crate"}, {"robots", "map:lab"}};
  scene.collision.shape = CollisionSettings::Shape::kCubic;
  scene.collision.tracking = CollisionSettings::Tracking::kExact;
  scene.collision.static_distance = CollisionSettings::StaticDistance::kField;
  scene.collision.field_resolution_m = 0.04;
  scene.collision.field_max_distance_m = 0.75;
  scene.collision.sphere_cell_m = 0.03;
  scene.collision.cover_softness = 0.15;
  scene.collision.fade_in_s = 2.5;
  scene.collision.moving_distance = CollisionSettings::MovingDistance::kSpheres;
  scene.task.expected_start.reset();
  scene.task.route.mode = RouteSettings::Mode::kWaypoints;
  scene.task.route.waypoints = {{2.0, 1.0, M_PI / 3}, {3.0, 1.5, -0.1}};
  scene.task.route.seed = 4294967295u;
  scene.task.route.max_iterations = 123456;
  scene.task.route.unknown_is_free = true;
  scene.task.route.bounds_m = Eigen::Vector4d(-1, 9, -2.5, 4.25);
  scene.task.route.min_clearance_m = 0.0;
  scene.task.route.max_angular_jerk_radps3 = 1.0 / 7;
  scene.generator.method = Method::kCentralized;
  scene.generator.reading = GainReading::kTimeScaling;
  scene.generator.gain_mode = GainMode::kAutoScale;
  scene.generator.manipulability = ManipulabilityMeasure::kArmOnly;
  scene.generator.free_joints = {2, 0};
  scene.generator.project_follower_start = false;
  scene.generator.rel_tol = 1e-9 / 3;
  scene.timing.mode = TimingMode::kOptimal;
  scene.timing.torque_split = TorqueSplit::kOptimized;
  scene.timing.grid_tolerance = 1e-5 / 3;
  scene.timing.max_grid_points = 1234;
  scene.output.rate_hz = 1000.0 / 7;
  expect_round_trip(scene);
}

bool rebuilds_exactly(const std::array<double, 3>& a) {
  const Eigen::Matrix3d R = io_detail::rotation_from_rpy(a);
  return (io_detail::rotation_from_rpy(io_detail::rpy_from_rotation(R)).array() == R.array()).all();
}

TEST(SceneEcho, TheEchoOfTheLargestSceneWithinTheLimitsReadsBack) {
  // 16 robots of 8 links with geometry, 1000 rotated obstacles, 2 x 256 pairs (the limits of
  // docs/scene-format.md): the echo, which writes every key, stays within the parser's byte and
  // node limits (1 MiB, 100000 nodes) and reads back to the same model.
  SceneModel scene = load_scene(kSourceDir + "/scenes/close-pass.yaml");
  RobotModel robot = scene.robots[0];
  while (robot.arm.links.size() < 8) robot.arm.links.push_back(robot.arm.links.back());
  robot.initial_q.conservativeResize(13);
  robot.initial_q.tail<5>().setZero();
  robot.torque_limits = Eigen::VectorXd::Constant(10, 5.0);
  scene.robots.clear();
  for (int i = 0; i < 16; ++i) {
    robot.name = "r" + std::to_string(i);
    robot.initial_q[1] = 2.0 * i;
    scene.robots.push_back(robot);
  }
  scene.generator.free_joints = {1, 2, 3, 4, 5, 6, 7};
  ObstacleSpec box;
  box.geometry.type = GeometrySpec::Type::kBox;
  box.geometry.size_m = {0.5, 0.4, 0.3};
  scene.obstacles.clear();
  for (int o = 0; o < 1000; ++o) {
    box.name = "o" + std::to_string(o);
    box.geometry.X_BG.translation() = Eigen::Vector3d(o, 50, 0.15);
    box.geometry.X_BG.linear() = io_detail::rotation_from_rpy({0, 0, std::strtod(std::to_string(0.001 * o).c_str(), nullptr)});
    scene.obstacles.push_back(box);
  }
  scene.collision.extra_pairs.assign(256, {"r0/link8", "r15/platform"});
  scene.collision.skip_pairs.assign(256, {"robots", "obstacle:o999"});
  const std::string echo = io::scene_to_json(scene).dump(2);
  EXPECT_LT(echo.size(), 1u << 20);
  const std::vector<std::string> diff = testing::scene_differences(scene, parse_scene(echo, "echo", "/"));
  EXPECT_TRUE(diff.empty()) << diff.size() << " fields differ, the first: " << diff.front();
}

TEST(SceneEcho, WrittenAnglesRebuildTheRotationExactly) {
  // Seeded property over angles as scene files write them: decimals and m*pi/n, pitch within
  // [-pi/2, pi/2] and including +-pi/2 exactly (gimbal lock, as the bundled capsules have).
  // Every one reads back to the very same matrix, and to the very angles written when the
  // pitch is away from +-pi/2.
  std::vector<double> values, pitches;
  for (int m = -12; m <= 12; ++m) values.push_back(m * M_PI / 12);
  for (int m = -8; m <= 8; ++m) values.push_back(m * M_PI / 8);
  for (int m = -31; m <= 31; ++m) values.push_back(std::strtod(std::to_string(m / 10.0).c_str(), nullptr));
  for (double v : {0.25, -0.7, 2.5, 0.05, -1.25, 3.14}) values.push_back(v);
  for (double v : values)
    if (std::abs(v) <= M_PI / 2) pitches.push_back(v);
  pitches.push_back(M_PI / 2);
  pitches.push_back(-M_PI / 2);
  std::mt19937_64 random(20240608);
  std::uniform_int_distribution<std::size_t> value(0, values.size() - 1), pitch(0, pitches.size() - 1);
  int exact = 0, as_written = 0, tries = 3000, away = 0;
  std::string failed;
  for (int k = 0; k < tries; ++k) {
    const std::array<double, 3> a = {values[value(random)], pitches[pitch(random)], values[value(random)]};
    if (rebuilds_exactly(a)) {
      ++exact;
    } else {
      failed += std::to_string(a[0]) + " " + std::to_string(a[1]) + " " + std::to_string(a[2]) + "; ";
    }
    if (std::abs(a[1]) != M_PI / 2) {
      ++away;
      const std::array<double, 3> back = io_detail::rpy_from_rotation(io_detail::rotation_from_rpy(a));
      as_written += back[0] == a[0] && back[1] == a[1] && back[2] == a[2];
    }
  }
  EXPECT_EQ(exact, tries) << failed;
  EXPECT_EQ(as_written, away);
}

TEST(SceneEcho, AnyAnglesRebuildTheRotationToAFewUlp) {
  // Seeded property over full-precision angles, principal ranges and beyond: the echo's angles
  // rebuild R within 4 ulp of 1 (8.9e-16; measured worst 6.7e-16), and bit for bit for most
  // (92 % measured over 20000 angles in the principal ranges; the rest are angles whose R entries resolve them to less than an ulp,
  // where no search of reasonable size finds an exact preimage).
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> full(-M_PI, M_PI), half(-M_PI / 2, M_PI / 2), wide(-3 * M_PI, 3 * M_PI);
  int exact = 0;
  const int tries = 2000;
  for (int k = 0; k < tries; ++k) {
    const bool principal = k % 2 == 1;
    const std::array<double, 3> a = principal ? std::array<double, 3>{full(random), half(random), full(random)}
                                              : std::array<double, 3>{wide(random), wide(random), wide(random)};
    const Eigen::Matrix3d R = io_detail::rotation_from_rpy(a);
    const Eigen::Matrix3d back = io_detail::rotation_from_rpy(io_detail::rpy_from_rotation(R));
    EXPECT_LE((back - R).cwiseAbs().maxCoeff(), 4 * std::numeric_limits<double>::epsilon()) << a[0] << " " << a[1] << " " << a[2];
    if (principal) exact += (back.array() == R.array()).all();
  }
  EXPECT_GE(exact, 0.85 * tries / 2);
}

TEST(SceneEcho, RelativePathsBecomeAbsolute) {
  const fs::path previous = fs::current_path();
  fs::current_path(kSourceDir);
  // The resolved path is relative to the folder the scene was read from (here the current one);
  // the echo, written from the same folder, makes it absolute.
  const SceneModel scene = load_scene("scenes/paper-meshes.yaml");
  const std::string echo = io::scene_to_json(scene).dump(2);
  fs::current_path(previous);
  ASSERT_EQ(scene.robots[0].platform.geometry.mesh_file, "meshes/pmb2/base_collision.stl");
  const SceneModel again = parse_scene(echo, "echo", "/");
  EXPECT_EQ(again.robots[0].platform.geometry.mesh_file, kSourceDir + "/meshes/pmb2/base_collision.stl");
}

// ---- planning the echo ------------------------------------------------------

/// Plans `scene` as `tandem plan` does (collision penalties when the scene enables them) and
/// returns trajectory.csv as written, and summary.json.
std::pair<std::string, nlohmann::json> plan_outputs(const SceneModel& scene, const fs::path& dir) {
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  PlanOptions options;
  if (scene.collision.enabled) options.world = world.get();
  const PlanResult result = plan(scene, options);
  EXPECT_TRUE(result.converged) << result.message;
  write_trajectory_csv(scene, result, (dir / "trajectory.csv").string());
  return {read_text(dir / "trajectory.csv"), nlohmann::json::parse(summary_json(scene, result))};
}

class EchoPlan : public ::testing::TestWithParam<const char*> {};

/// Plan the scene, then plan summary.json's `parameters` written to a JSON file (which the YAML
/// scene reader reads as it is): the same trajectory.csv, byte for byte, and the same echo.
TEST_P(EchoPlan, PlanningTheEchoReproducesTrajectoryCsvByteForByte) {
  const fs::path dir = fs::temp_directory_path() / ("tandem_echo_plan_" + std::string(GetParam()) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = kSourceDir + "/scenes/" + GetParam() + ".yaml";
  const auto [csv, summary] = plan_outputs(load_scene(file), dir);
  EXPECT_EQ(summary.at("provenance").at("source_file"), file);
  std::ofstream(dir / "echo.json") << summary.at("parameters").dump(2);
  const auto [echo_csv, echo_summary] = plan_outputs(load_scene((dir / "echo.json").string()), dir);
  EXPECT_GT(csv.size(), 10000u);
  EXPECT_TRUE(csv == echo_csv) << "trajectory.csv of the echo differs from the scene's";
  EXPECT_EQ(echo_summary.at("parameters"), summary.at("parameters"));
  fs::remove_all(dir);
}

// paper-case1: the paper's run; close-pass: meshes and rotated capsules, with collision penalties.
INSTANTIATE_TEST_SUITE_P(Scenes, EchoPlan, ::testing::Values("paper-case1", "close-pass"),
                         [](const auto& info) { return std::string(info.param) == "paper-case1" ? "PaperCase1" : "ClosePass"; });

}  // namespace
}  // namespace tandem
