// Invalid starts are input errors whose message names the file and what is wrong.

#include <gtest/gtest.h>

#include "support/paper_system.hpp"
#include <tandem/collision/sphere_world.hpp>
#include <tandem/core/error.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

std::string error_of(const SceneModel& s, const PlanOptions& o = {}) {
  try {
    plan_once(s, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BadStart, GraspsThatDisagreeAreAnInputError) {
  SceneModel s = test::paper_scene();
  s.source_file = "scenes/x.yaml";
  s.robots[1].initial_q[1] += 0.3;  // the follower 0.3 m away from where it holds the beam
  const std::string m = error_of(s);
  EXPECT_NE(m.find("scenes/x.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("the start grasps disagree"), std::string::npos) << m;
  EXPECT_NE(m.find("follower"), std::string::npos) << m;
}

TEST(BadStart, StartInCollisionIsAnInputError) {
  SceneModel s = test::paper_scene();
  s.source_file = "scenes/x.yaml";
  ObstacleSpec post;
  post.name = "post";
  s.collision.enabled = true;
  s.obstacles.push_back(post);
  const BodyId platform{BodyId::Kind::kPlatform, 0, -1}, obstacle{BodyId::Kind::kObstacle, -1, 0};
  // A post overlapping the leader's platform at its start (0, -1).
  SphereCollisionWorld world({{platform, {{0, 0, 0.15}}, {0.3}}, {obstacle, {{0.1, -1.0, 0.2}}, {0.1}}},
                             {{platform, obstacle}});
  PlanOptions o;
  o.world = &world;
  const std::string m = error_of(s, o);
  EXPECT_NE(m.find("start in collision"), std::string::npos) << m;
  EXPECT_NE(m.find("leader/platform"), std::string::npos) << m;
  EXPECT_NE(m.find("obstacle:post"), std::string::npos) << m;
}

}  // namespace
}  // namespace tandem
