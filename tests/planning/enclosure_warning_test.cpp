// Issue 9, item 2: a scale that makes one body engulf the others is a warning in the clearance
// report. The check runs on the scene's start (the robots' initial coordinates), so no plan is
// needed: the warning depends on geometry only.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>

#include "support/text_file.hpp"
#include "support/source_dir.hpp"

namespace tandem {
namespace {

using test::kSourceDir;

using test::read_text;

/// scenes/paper-meshes.yaml with the leader's platform mesh scaled by `scale` (the first
/// platform mesh of the file is the leader's).
SceneModel paper_meshes_with_leader_scale(const std::string& scale) {
  std::string text = read_text(kSourceDir + "/scenes/paper-meshes.yaml");
  const std::string mesh = "mesh: {file: ../meshes/pmb2/base_collision.stl}";
  const std::size_t at = text.find(mesh);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, mesh.size(), "mesh: {file: ../meshes/pmb2/base_collision.stl, scale: " + scale + "}");
  return parse_scene(text, "paper-meshes-scaled.yaml", kSourceDir + "/scenes");
}

/// The clearance report of the scene's start alone.
ClearanceReport start_clearance(const SceneModel& scene) {
  TrajectorySample start;
  start.q.resize(scene.coordinate_count());
  for (int i = 0; i < scene.robot_count(); ++i)
    start.q.segment(scene.coordinate_offset(i), scene.robots[i].coordinate_count()) = scene.robots[i].initial_q;
  auto world = make_scene_world(scene);
  EXPECT_TRUE(world);
  return compute_clearance(scene, *world, {start});
}

TEST(EnclosureWarning, AnEngulfingPlatformMeshIsNamedWithItsKey) {
  const ClearanceReport r = start_clearance(paper_meshes_with_leader_scale("[40, 40, 40]"));
  ASSERT_FALSE(r.warnings.empty());
  bool follower_named = false;
  for (const std::string& w : r.warnings) {
    EXPECT_NE(w.find("the mesh of leader/platform surrounds the centre of"), std::string::npos) << w;
    EXPECT_NE(w.find("robots[0].platform.geometry.mesh.scale"), std::string::npos) << w;
    follower_named = follower_named || w.find("follower/platform") != std::string::npos;
  }
  EXPECT_TRUE(follower_named);
  EXPECT_NE(clearance_json(paper_meshes_with_leader_scale("[40, 40, 40]"), r).find("\"warnings\": [\n    \"the mesh of"),
            std::string::npos);
}

TEST(EnclosureWarning, TheBundledMeshSceneHasNone) {
  const ClearanceReport r = start_clearance(load_scene(kSourceDir + "/scenes/paper-meshes.yaml"));
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_NE(clearance_json(load_scene(kSourceDir + "/scenes/paper-meshes.yaml"), r).find("\"warnings\": []"),
            std::string::npos);
}

}  // namespace
}  // namespace tandem
