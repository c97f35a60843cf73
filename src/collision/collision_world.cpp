#include <tandem/collision/collision_world.hpp>

#include <algorithm>

#include <tandem/core/error.hpp>
#include <tandem/model/system_model.hpp>

namespace tandem {

std::string body_name(const SceneModel& scene, const BodyId& body) {
  switch (body.kind) {
    case BodyId::Kind::kPlatform: return scene.robots.at(body.robot).name + "/platform";
    case BodyId::Kind::kLink: return scene.robots.at(body.robot).name + "/link" + std::to_string(body.index + 1);
    case BodyId::Kind::kObject: return "object";
    case BodyId::Kind::kObstacle: return "obstacle:" + scene.obstacles.at(body.index).name;
    case BodyId::Kind::kMap: return "map:" + scene.obstacles.at(body.index).name;
  }
  return "?";
}

PairClass classify_pair(const BodyId& a, const BodyId& b) {
  const bool a_robot = a.robot >= 0, b_robot = b.robot >= 0;
  const bool a_object = a.kind == BodyId::Kind::kObject, b_object = b.kind == BodyId::Kind::kObject;
  if (a_robot && b_robot) return a.robot == b.robot ? PairClass::kRobotSelf : PairClass::kRobotRobot;
  if ((a_robot && b_object) || (b_robot && a_object)) return PairClass::kRobotObject;
  if (a_robot || b_robot) return PairClass::kRobotMap;
  return PairClass::kObjectMap;
}

const char* pair_class_name(PairClass c) {
  switch (c) {
    case PairClass::kRobotRobot: return "robot-robot";
    case PairClass::kRobotObject: return "robot-object";
    case PairClass::kRobotMap: return "robot-map";
    case PairClass::kObjectMap: return "object-map";
    case PairClass::kRobotSelf: return "robot-self";
  }
  return "?";
}

const Eigen::Isometry3d& BodyPoses::pose(const BodyId& body) const {
  switch (body.kind) {
    case BodyId::Kind::kPlatform: return X_WP.at(body.robot);
    case BodyId::Kind::kLink: return X_WL.at(body.robot).at(body.index);
    case BodyId::Kind::kObject: return X_WO;
    default: throw Error("BodyPoses::pose: a static body has no moving pose");
  }
}

namespace {

/// Does a pair-spec name (exact body name or wildcard) cover `body`?
bool name_matches(const SceneModel& scene, const std::string& spec, const BodyId& body) {
  if (spec == body_name(scene, body)) return true;
  if (spec == "robots") return body.robot >= 0;
  if (spec == "obstacles") return body.is_static();
  return body.robot >= 0 && spec == scene.robots[body.robot].name;
}

bool known_name(const SceneModel& scene, const std::vector<BodyId>& bodies, const std::string& spec) {
  return std::any_of(bodies.begin(), bodies.end(), [&](const BodyId& b) { return name_matches(scene, spec, b); });
}

bool checked_by_default(const SceneModel& scene, const BodyId& a, const BodyId& b) {
  using K = BodyId::Kind;
  if (a.is_static() && b.is_static()) return false;
  const auto is_gripper_link = [&](const BodyId& x) {
    return x.kind == K::kLink && x.index == scene.robots[x.robot].joint_count() - 1;
  };
  if (a.kind == K::kObject || b.kind == K::kObject) {
    const BodyId& other = a.kind == K::kObject ? b : a;
    return !is_gripper_link(other);  // the gripper holds the object
  }
  if (a.robot >= 0 && a.robot == b.robot) {  // self pairs: skip adjacent bodies
    if (a.kind == K::kPlatform || b.kind == K::kPlatform) {
      const BodyId& link = a.kind == K::kPlatform ? b : a;
      return link.index >= 1;
    }
    return std::abs(a.index - b.index) >= 2;
  }
  return true;
}

}  // namespace

std::vector<std::pair<BodyId, BodyId>> default_checked_pairs(const SceneModel& scene,
                                                             const std::vector<BodyId>& bodies) {
  for (const auto* list : {&scene.collision.extra_pairs, &scene.collision.skip_pairs})
    for (const BodyPairSpec& p : *list)
      for (const std::string& name : {p.a, p.b})
        throw_unless(known_name(scene, bodies, name),
                     scene.source_file + ": collision pairs: unknown body '" + name +
                         "' (bodies are '<robot>/platform', '<robot>/link<k>', 'object', 'obstacle:<name>', "
                         "'map:<name>', or '<robot>', 'robots', 'obstacles')");
  auto listed = [&](const std::vector<BodyPairSpec>& specs, const BodyId& a, const BodyId& b) {
    return std::any_of(specs.begin(), specs.end(), [&](const BodyPairSpec& s) {
      return (name_matches(scene, s.a, a) && name_matches(scene, s.b, b)) ||
             (name_matches(scene, s.a, b) && name_matches(scene, s.b, a));
    });
  };
  std::vector<std::pair<BodyId, BodyId>> pairs;
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      const BodyId &a = bodies[i], &b = bodies[j];
      if (a.is_static() && b.is_static()) continue;
      const bool keep = (checked_by_default(scene, a, b) || listed(scene.collision.extra_pairs, a, b)) &&
                        !listed(scene.collision.skip_pairs, a, b);
      if (keep) pairs.emplace_back(a, b);
    }
  return pairs;
}

}  // namespace tandem
