// The map and proxy options of the scene format (docs/scene-format.md): octomap.z_range_m (the
// height band kept) and geometry.proxy (box or sphere, for meshes and cylinders), read from the
// bundled scene that uses both, and their bad values rejected with file, key path and value.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <string>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include "io/scene_messages.hpp"

namespace tandem {
namespace {

using test::expect_message;

const std::string kScenes = std::string(TANDEM_SOURCE_DIR) + "/scenes";

YAML::Node corridor_scene() {
  std::ifstream in(kScenes + "/geb079-corridor.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return YAML::Load(text.str());
}

SceneModel parse(const YAML::Node& scene) {
  YAML::Emitter out;
  out << scene;
  return parse_scene(out.c_str(), "x.yaml", kScenes);
}

/// The message of the tandem::Error that parsing `scene` throws.
std::string map_scene_error(const YAML::Node& scene) {
  try {
    parse(scene);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no tandem::Error";
  return "";
}

TEST(SceneMapOptions, TheCorridorSceneReadsBandAndProxy) {
  const SceneModel s = parse(corridor_scene());
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].occupancy_min_z_m, 0.0);
  EXPECT_EQ(s.obstacles[0].occupancy_max_z_m, 3.0);
  for (const RobotModel& r : s.robots) EXPECT_EQ(r.platform.geometry.proxy, GeometrySpec::Proxy::kSphere);
  EXPECT_EQ(s.object.geometry.proxy, GeometrySpec::Proxy::kBox);  // the default
}

TEST(SceneMapOptions, BadBandsAreRejected) {
  YAML::Node s = corridor_scene();
  s["obstacles"][0]["octomap"]["z_range_m"] = YAML::Load("[1.0, 0.5]");
  expect_message(map_scene_error(s), "obstacles[0].octomap.z_range_m", "lo <= hi", "[1.0, 0.5]");
  s["obstacles"][0]["octomap"]["z_range_m"] = YAML::Load("[0.5]");
  expect_message(map_scene_error(s), "obstacles[0].octomap.z_range_m", "2", "[0.5]");
  s["obstacles"][0]["octomap"]["z_range_m"] = YAML::Load("[0, .nan]");
  expect_message(map_scene_error(s), "obstacles[0].octomap.z_range_m[1]", "finite", ".nan");
}

TEST(SceneMapOptions, BadProxiesAreRejected) {
  YAML::Node s = corridor_scene();
  s["robots"][0]["platform"]["geometry"]["proxy"] = "cube";
  expect_message(map_scene_error(s), "robots[0].platform.geometry.proxy", "box", "cube");
  s = corridor_scene();
  s["robots"][1]["arm"]["links"][0]["geometry"]["proxy"] = "sphere";  // a capsule
  expect_message(map_scene_error(s), "robots[1].arm.links[0].geometry.proxy", "only a mesh or a cylinder",
                 "sphere");
}

}  // namespace
}  // namespace tandem
