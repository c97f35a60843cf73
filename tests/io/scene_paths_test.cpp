// File references in scenes: resolution against the scene's folder (or base_dir), geometry
// placement, obstacles.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include "support/source_dir.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using test::kSourceDir;

/// A valid one-robot scene whose object geometry and obstacles are `object_geometry` and
/// `obstacles` (YAML flow text).
std::string scene_with(const std::string& object_geometry, const std::string& obstacles = "[]") {
  return R"(
format: tandem-scene/1
name: paths
robots:
  - name: solo
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      inertia_zz_kgm2: 0.8
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.00064, yaw_inertia_kgm2: 0.00032}
    arm:
      base_offset_m: 0.3
      links:
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 0.05, limits_rad: [-1, 1]}
    grasp: {x_m: 0.845, y_m: 0, phi_rad: 0}
    initial: {x_m: 0, y_m: 0, theta_rad: 0, joints_rad: [0]}
object: {mass_kg: 2, inertia_zz_kgm2: 0.476, geometry: )" +
         object_geometry + R"(}
obstacles: )" + obstacles + R"(
task: {goal: [1, 0, 0]}
)";
}

TEST(ScenePaths, RelativeToBaseDir) {
  const SceneModel s = parse_scene(
      scene_with("{mesh: {file: cube.ply, scale: 0.01}}",
                 "[{name: lab, octomap: {file: ../../meshes/maps/geb079.bt}, origin: {xyz_m: [1, 2, 0]}}]"),
      "inline", kSourceDir + "/tests/data");
  EXPECT_EQ(s.source_file, "inline");
  EXPECT_EQ(s.object.geometry.type, GeometrySpec::Type::kMesh);
  EXPECT_EQ(s.object.geometry.mesh_file, kSourceDir + "/tests/data/cube.ply");
  EXPECT_EQ(s.object.geometry.mesh_scale, Eigen::Vector3d::Constant(0.01));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].type, ObstacleSpec::Type::kOctomap);
  EXPECT_EQ(s.obstacles[0].octomap_file, kSourceDir + "/meshes/maps/geb079.bt");  // normalised
  EXPECT_EQ(s.obstacles[0].occupancy_threshold, ObstacleSpec{}.occupancy_threshold);
  EXPECT_EQ(s.obstacles[0].X_WM.translation(), Eigen::Vector3d(1, 2, 0));
  // The same relative name does not exist relative to another folder.
  EXPECT_THROW(parse_scene(scene_with("{mesh: {file: cube.ply}}"), "inline", kSourceDir), Error);
}

TEST(ScenePaths, AbsolutePathsAreKept) {
  const std::string file = kSourceDir + "/tests/data/quad.obj";
  const SceneModel s = parse_scene(scene_with("{mesh: {file: " + file + ", scale: [1, 2, 3]}}"), "inline", "/nowhere");
  EXPECT_EQ(s.object.geometry.mesh_file, file);
  EXPECT_EQ(s.object.geometry.mesh_scale, Eigen::Vector3d(1, 2, 3));
}

class SceneFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("tandem_scene_paths_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "scene_dir" / "meshes");
    // The loader reads the mesh (it must have triangles): a real one.
    fs::copy_file(kSourceDir + "/tests/data/tetra_ascii.stl", root_ / "scene_dir" / "meshes" / "body.stl");
    std::ofstream(root_ / "scene_dir" / "s.yaml") << scene_with("{mesh: {file: meshes/body.stl}}");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(SceneFileTest, MeshPathsResolveAgainstTheSceneFolder) {
  const std::string file = (root_ / "scene_dir" / "s.yaml").string();
  const SceneModel s = load_scene(file);
  EXPECT_EQ(s.source_file, file);
  EXPECT_EQ(s.object.geometry.mesh_file, (root_ / "scene_dir" / "meshes" / "body.stl").string());
}

TEST_F(SceneFileTest, RelativeSceneFileFromAnotherWorkingDirectory) {
  const fs::path previous = fs::current_path();
  fs::current_path(root_);
  SceneModel s;
  EXPECT_NO_THROW(s = load_scene("scene_dir/s.yaml"));
  fs::current_path(previous);
  EXPECT_EQ(s.source_file, "scene_dir/s.yaml");
  EXPECT_EQ(s.object.geometry.mesh_file, "scene_dir/meshes/body.stl");
}

TEST_F(SceneFileTest, ErrorsNameTheFileAsGiven) {
  const std::string file = (root_ / "scene_dir" / "bad.yaml").string();
  std::ofstream(file) << scene_with("{mesh: {file: meshes/missing.stl}}");
  try {
    load_scene(file);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file + ": object.geometry.mesh.file: expected an existing file, got 'meshes/missing.stl'", 0),
              0u)
        << message;
    EXPECT_NE(message.find((root_ / "scene_dir" / "meshes" / "missing.stl").string()), std::string::npos) << message;
  }
  EXPECT_THROW(load_scene((root_ / "scene_dir").string()), Error);  // a folder is not a scene file
}

TEST(SceneGeometry, OriginIsUrdfRollPitchYaw) {
  const SceneModel s = parse_scene(
      scene_with("{capsule: {radius_m: 0.04, length_m: 1.6}, origin: {xyz_m: [0.1, 0.2, 0.3], rpy_rad: [pi/2, 0, pi/2]}}",
                 "[{name: shelf, box: {size_m: [1, 0.4, 1.8]}, origin: {xyz_m: [3, 1, 0.9], rpy_rad: [0, 0, pi/2]}}]"),
      "inline", "");
  const GeometrySpec& g = s.object.geometry;
  EXPECT_EQ(g.type, GeometrySpec::Type::kCapsule);
  EXPECT_EQ(g.radius_m, 0.04);
  EXPECT_EQ(g.length_m, 1.6);
  EXPECT_EQ(g.X_BG.translation(), Eigen::Vector3d(0.1, 0.2, 0.3));
  // R = Rz(yaw) Ry(pitch) Rx(roll): roll first about the fixed x axis, then yaw about z.
  EXPECT_TRUE((g.X_BG.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE((g.X_BG.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  ASSERT_EQ(s.obstacles.size(), 1u);
  const ObstacleSpec& o = s.obstacles[0];
  EXPECT_EQ(o.type, ObstacleSpec::Type::kGeometry);
  EXPECT_EQ(o.name, "shelf");
  EXPECT_EQ(o.geometry.type, GeometrySpec::Type::kBox);
  EXPECT_EQ(o.geometry.size_m, Eigen::Vector3d(1, 0.4, 1.8));
  EXPECT_EQ(o.geometry.X_BG.translation(), Eigen::Vector3d(3, 1, 0.9));  // X_WG
  EXPECT_TRUE((o.geometry.X_BG.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  // With one link, free_joints defaults to the empty set (K - 1 = 0 free joints).
  EXPECT_TRUE(s.generator.free_joints.empty());
}

TEST(SceneValidationHints, MisspeltRequiredKeyIsPointedAt) {
  std::string text = scene_with("{sphere: {radius_m: 0.1}}");
  text.replace(text.find("half_axle_m"), 11, "half_axle");
  try {
    parse_scene(text, "x.yaml", "");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.yaml: robots[0].platform.half_axle_m: expected a size in [0.0001, 1000] m, got nothing (the key is missing; "
              "is the key 'half_axle' a misspelling?)");
  }
}

// The example at the end of docs/scene-format.md is a valid scene.
TEST(SceneDocs, TheDocumentedExampleLoads) {
  std::ifstream in(kSourceDir + "/docs/scene-format.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t begin = doc.rfind("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const size_t end = doc.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const SceneModel s = parse_scene(doc.substr(begin + 8, end - begin - 8), "docs/scene-format.md", kSourceDir + "/docs");
  EXPECT_EQ(s.name, "shelf-demo");
  EXPECT_EQ(s.robots[0].platform.geometry.mesh_file, kSourceDir + "/meshes/husky/base_link.stl");
  EXPECT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.collision.shape, CollisionSettings::Shape::kCubic);
  EXPECT_EQ(s.generator.method, Method::kCentralized);
  EXPECT_EQ(s.generator.gain_mode, GainMode::kAutoScale);
}

}  // namespace
}  // namespace tandem
