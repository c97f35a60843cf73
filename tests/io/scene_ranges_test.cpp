// Physically meaningful ranges (docs/scene-format.md, "Ranges") and the file-content checks of the
// loader (issue 9, D1 and D10): absurd sizes, scales, masses, inertias, coordinates and map
// resolutions are input errors at their key; a mesh or map file the geometry backend could not
// use is refused at its key with the scene file named; a start outside the joint limits names
// the key the file has.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>

#include "support/text_file.hpp"
#include "support/source_dir.hpp"
#include "io/scene_messages.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using test::expect_refusal;
using test::kSourceDir;

using test::read_text;

/// `text` with the first `from` replaced by `to` (the test fails if `from` is absent).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The message of the Error parsing `text` (as scenes/x.yaml, files relative to scenes/) throws.
std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "x.yaml", kSourceDir + "/scenes");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kMeshes = read_text(kSourceDir + "/scenes/paper-meshes.yaml");
const std::string kCase1 = read_text(kSourceDir + "/scenes/paper-case1.yaml");
const std::string kLeaderMesh = "mesh: {file: ../meshes/pmb2/base_collision.stl}";

TEST(SceneRanges, TheBundledScenesAreWithinEveryRange) {
  for (const auto& entry : fs::directory_iterator(kSourceDir + "/scenes"))
    if (entry.path().extension() == ".yaml") EXPECT_NO_THROW(load_scene(entry.path().string())) << entry.path();
}

TEST(SceneRanges, AHugeMeshScaleIsAnInputErrorAtItsKey) {
  // D1: this scale passed as "positive" and aborted the process inside FCL's GJK.
  expect_refusal(error_of(edited(kMeshes, kLeaderMesh, "mesh: {file: ../meshes/pmb2/base_collision.stl, scale: 1e300}")),
                 "robots[0].platform.geometry.mesh.scale", "a scale in [0.0001, 10000]", "got 1e300");
  expect_refusal(
      error_of(edited(kMeshes, kLeaderMesh, "mesh: {file: ../meshes/pmb2/base_collision.stl, scale: [1, 1e-300, 1]}")),
      "robots[0].platform.geometry.mesh.scale[1]", "a scale in [0.0001, 10000]", "got 1e-300");
}

TEST(SceneRanges, AScaleThatMakesTheMeshAbsurdlyLargeIsRefusedAtTheScale) {
  // Each scale is in range, but the 0.5 m hull times 5000 is 2.5 km across.
  expect_refusal(error_of(edited(kMeshes, kLeaderMesh, "mesh: {file: ../meshes/pmb2/base_collision.stl, scale: 5000}")),
                 "robots[0].platform.geometry.mesh.scale", "a mesh (scaled) whose largest extent is in [0.0001, 1000] m",
                 "got 5000 (extents [");
  // A mesh far from its own frame (no scale given): the message names the file.
  const fs::path dir = fs::temp_directory_path() / ("tandem_ranges_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "far.obj") << "v 1e6 0 0\nv 1e6 1 0\nv 1e6 0 1\nf 1 2 3\n";
  std::string far = edited(kMeshes, kLeaderMesh, "mesh: {file: " + (dir / "far.obj").string() + "}");
  expect_refusal(error_of(far), "robots[0].platform.geometry.mesh.file", "a mesh (scaled)", "far.obj");
  fs::remove_all(dir);
}

TEST(SceneRanges, SizesMassesInertiasAndCoordinates) {
  expect_refusal(error_of(edited(kCase1, "size_m: [1.69, 0.08, 0.08]", "size_m: [1.69, 1e-9, 0.08]")),
                 "object.geometry.box.size_m[1]", "a size in [0.0001, 1000] m", "got 1e-9");
  expect_refusal(error_of(edited(kCase1, "length_m: 0.5", "length_m: 1e6")), "robots[0].arm.links[0].length_m",
                 "a size in [0.0001, 1000] m", "got 1e6");
  expect_refusal(error_of(edited(kCase1, "mass_kg: 20", "mass_kg: 1e300")), "robots[0].platform.mass_kg",
                 "a mass in [0.0001, 100000] kg", "got 1e300");
  expect_refusal(error_of(edited(kCase1, "  mass_kg: 2\n", "  mass_kg: 1e-9\n")), "object.mass_kg",
                 "a mass in [0.0001, 100000] kg", "got 1e-9");
  expect_refusal(error_of(edited(kCase1, "inertia_zz_kgm2: 20*0.5/12", "inertia_zz_kgm2: 1e12")),
                 "robots[0].platform.inertia_zz_kgm2", "an inertia in [0, 1000000] kg m^2", "got 1e12");
  expect_refusal(error_of(edited(kCase1, "x_m: 0\n      y_m: -1", "x_m: 1e300\n      y_m: -1")), "robots[0].initial.x_m",
                 "a coordinate in [-100000, 100000] m", "got 1e300");
  expect_refusal(error_of(edited(kCase1, "goal: [4.0, 2.0", "goal: [4.0, -1e9")), "task.goal[1]",
                 "a coordinate in [-100000, 100000] m", "got -1e9");
  expect_refusal(error_of(edited(kMeshes, "origin: {xyz_m: [0, 0, 0.0735]}", "origin: {xyz_m: [0, 0, 1e200]}")),
                 "robots[0].platform.geometry.origin.xyz_m[2]", "a coordinate in [-100000, 100000] m", "got 1e200");
}

TEST(SceneRanges, MeshContentErrorsNameTheSceneFileAndTheKey) {
  // D10: the mesh loader's message alone named only the mesh file.
  for (const char* file : {"corrupt_binary.stl", "empty.stl", "garbage_ascii.stl", "lines_only.obj"}) {
    const std::string path = kSourceDir + "/tests/data/" + file;
    const std::string message = error_of(edited(kMeshes, kLeaderMesh, "mesh: {file: " + path + "}"));
    expect_refusal(message, "robots[0].platform.geometry.mesh.file", "a mesh file with triangles", "'" + path + "'");
  }
}

TEST(SceneRanges, MapContentErrorsNameTheSceneFileAndTheKey) {
  const fs::path dir = fs::temp_directory_path() / ("tandem_ranges_map_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "garbage.bt") << "# Octomap OcTree binary file\nthis is not a tree\n";
  const std::string obstacle = "obstacles:\n  - {name: lab, octomap: {file: " + (dir / "garbage.bt").string() + "}}\n";
  const std::string message = error_of(edited(kCase1, "\ncollision:", "\n" + obstacle + "collision:"));
  expect_refusal(message, "obstacles[0].octomap.file", "an OctoMap file with occupied voxels", "garbage.bt");
  // A height band that keeps no voxel of a real map.
  const std::string empty_band = "obstacles:\n  - {name: lab, octomap: {file: ../meshes/maps/geb079.bt, z_range_m: [100, 101]}}\n";
  expect_refusal(error_of(edited(kCase1, "\ncollision:", "\n" + empty_band + "collision:")), "obstacles[0].octomap.file",
                 "an OctoMap file with occupied voxels", "no voxel");
  fs::remove_all(dir);
}

TEST(SceneRanges, AStartOutsideTheJointLimitsNamesTheKeyOfTheFile) {
  // D10: reported as robots[leader].initial.q[1] before, a key no scene file has.
  expect_refusal(error_of(edited(kCase1, "joints_rad: [0, pi/4, pi/4]", "joints_rad: [0, 1.2, pi/4]")),
                 "robots[0].initial.joints_rad[1]",
                 "an angle strictly inside the joint limits (-1.0472, 1.0472) of arm.links[1].limits_rad", "1.2");
}

}  // namespace
}  // namespace tandem
