// OctoMap loading and map pairs: FCL's octree against brute force over the occupied voxels,
// the convex-proxy map query against both, witness consistency, pose, threshold, bad files.

#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <tandem/core/error.hpp>
#include <tandem/geometry/fcl_world.hpp>
#include <tandem/geometry/octomap.hpp>

#include "geometry/scene_builder.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

const char* kGeb = "meshes/maps/geb079.bt";
const char* kFreiburg = "meshes/maps/freiburg1_360.bt";

TEST(OctomapLoading, OccupiedLeavesMatchSources) {
  const OccupiedVoxels v = load_occupied_voxels(octomap(kGeb));
  EXPECT_DOUBLE_EQ(v.resolution_m, 0.08);
  EXPECT_EQ(v.centres_M.size(), 143729u);  // SOURCES.md
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < v.centres_M.size(); ++i) {
    box.extend(Eigen::Vector3d(v.centres_M[i].array() - 0.5 * v.sizes_m[i]));
    box.extend(Eigen::Vector3d(v.centres_M[i].array() + 0.5 * v.sizes_m[i]));
  }
  // SOURCES.md rounds to 1 cm.
  EXPECT_NEAR(box.min().x(), -8.00, 0.01);
  EXPECT_NEAR(box.max().x(), 30.96, 0.01);
  EXPECT_NEAR(box.min().y(), -7.52, 0.01);
  EXPECT_NEAR(box.max().y(), 7.44, 0.01);
  EXPECT_NEAR(box.min().z(), -0.32, 0.01);
  EXPECT_NEAR(box.max().z(), 2.80, 0.01);
}

TEST(OctomapLoading, ColorOcTreeHeaderInBtFile) {
  const OccupiedVoxels v = load_occupied_voxels(octomap(kFreiburg));
  EXPECT_DOUBLE_EQ(v.resolution_m, 0.02);
  EXPECT_EQ(v.centres_M.size(), 563449u);  // SOURCES.md
}

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("tandem_geo_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

void expect_map_error(const ObstacleSpec& map, const std::string& what) {
  try {
    load_occupied_voxels(map);
    ADD_FAILURE() << "no error for " << map.octomap_file;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(map.octomap_file), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(OctomapLoading, BadMapsThrowNamingTheFile) {
  TempDir dir;
  // A map with free voxels only: FCL would crash on it.
  octomap::OcTree free_only(0.1);
  for (int i = 0; i < 10; ++i) free_only.updateNode(octomap::point3d(0.1f * i, 0, 0), false);
  ObstacleSpec map;
  map.type = ObstacleSpec::Type::kOctomap;
  map.octomap_file = dir.file("free_only.bt");
  ASSERT_TRUE(free_only.writeBinary(map.octomap_file));
  expect_map_error(map, "no voxel with occupancy");

  std::ofstream(dir.file("garbage.bt")) << "# Octomap OcTree binary file\nthis is not a tree\n";
  map.octomap_file = dir.file("garbage.bt");
  expect_map_error(map, "cannot read");
  map.octomap_file = dir.file("missing.bt");
  expect_map_error(map, "not found");
  std::ofstream(dir.file("map.txt")) << "x";
  map.octomap_file = dir.file("map.txt");
  expect_map_error(map, "expected extension .bt or .ot");
  map = octomap(kGeb);
  map.occupancy_threshold = 1.0;
  expect_map_error(map, "occupancy_threshold");
}

TEST(OctomapLoading, FullOtFileAndOccupancyThreshold) {
  TempDir dir;
  octomap::OcTree tree(0.05);
  tree.setNodeValue(octomap::point3d(1.0f, 2.0f, 0.5f), octomap::logodds(0.6f));
  tree.setNodeValue(octomap::point3d(-1.0f, 0.0f, 0.5f), octomap::logodds(0.9f));
  const std::string file = dir.file("two.ot");
  ASSERT_TRUE(tree.write(file));
  ObstacleSpec map;
  map.type = ObstacleSpec::Type::kOctomap;
  map.octomap_file = file;
  EXPECT_EQ(load_occupied_voxels(map).centres_M.size(), 2u);
  map.occupancy_threshold = 0.7;
  const OccupiedVoxels strict = load_occupied_voxels(map);
  ASSERT_EQ(strict.centres_M.size(), 1u);
  EXPECT_NEAR((strict.centres_M[0] - Eigen::Vector3d(-1.0, 0.0, 0.5)).norm(), 0.0, 0.05);
  // A .bt file keeps only occupied/free: its voxels load at the clamping maximum (0.971).
  ObstacleSpec bt = octomap(kGeb);
  bt.occupancy_threshold = 0.98;
  expect_map_error(bt, "no voxel with occupancy");
}

}  // namespace
}  // namespace tandem
