#include "generator/limits.hpp"

#include <string>

#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>

namespace tandem::gen {
namespace {

/// "leader (3 links), follower (3 links)".
std::string robot_list(const SceneModel& scene) {
  std::string text;
  for (const RobotModel& r : scene.robots)
    text += (text.empty() ? "" : ", ") + r.name + " (" + std::to_string(r.joint_count()) + " links)";
  return text;
}

void refuse(const SceneModel& scene, const std::string& what, int needed, int limit) {
  throw Error(scene.source_file + ": generator.method: " + method_name(scene.generator.method) + " supports at most " +
              std::to_string(limit) + " " + what + ", this scene needs " + std::to_string(needed) + " for robots " +
              robot_list(scene) + " (use leader-follower, or fewer robots or links)");
}

}  // namespace

void check_generator_limits(const SceneModel& scene) {
  // A single-robot block has at most 5 + 8 coordinates and its terms at most 2 (3 + 8)
  // variables (a pair of links of two robots): within both limits for every robot the loader
  // accepts. The centralized block stacks every robot.
  if (scene.generator.method != Method::kCentralized) return;
  const int coordinates = scene.coordinate_count();
  int manipulability_variables = 0;
  for (const RobotModel& r : scene.robots) manipulability_variables += 1 + r.joint_count();  // heading, joints (eq. 55)
  if (coordinates > kMaxBlockCoordinates)
    refuse(scene, "stacked coordinates (5 + links per robot)", coordinates, kMaxBlockCoordinates);
  if (manipulability_variables > kMaxJetVariables)
    refuse(scene, "cooperative-manipulability variables (1 + links per robot)", manipulability_variables,
           kMaxJetVariables);
}

}  // namespace tandem::gen
