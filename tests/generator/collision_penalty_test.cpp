// Collision penalties through the CollisionWorld interface, with the analytic sphere world:
// - the penalty gradient of the witness-point model equals the gradient of the true penalty
//   kappa(d(q) - delta) (for spheres the witness points' motion along nhat is exactly the centres'
//   motion, so the first derivative is exact; central differences, h = 1e-6, error ~1e-9);
// - in a plan, the penalties keep a link away from an obstacle it passes close to without them.

#include <gtest/gtest.h>

#include "support/paper_system.hpp"
#include "generator/collision_penalty.hpp"
#include <tandem/collision/sphere_world.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

const BodyId kLeaderLink2{BodyId::Kind::kLink, 0, 1};
const BodyId kFollowerPlatform{BodyId::Kind::kPlatform, 1, -1};
const BodyId kPillar{BodyId::Kind::kObstacle, -1, 0};

SphereCollisionWorld make_world(const Eigen::Vector3d& pillar_W) {
  return SphereCollisionWorld({{kLeaderLink2, {{0.25, 0, 0}}, {0.05}},
                               {kFollowerPlatform, {{0, 0, 0.15}}, {0.3}},
                               {kPillar, {pillar_W}, {0.2}}},
                              {{kLeaderLink2, kPillar}, {kFollowerPlatform, kPillar}, {kLeaderLink2, kFollowerPlatform}});
}

SceneModel scene_with_pillar() {
  SceneModel s = test::paper_scene();
  s.collision.enabled = true;
  s.collision.delta_m = 0.05;
  s.collision.epsilon_m = 0.3;
  s.collision.rho_c = 10.0;
  ObstacleSpec pillar;
  pillar.name = "pillar";
  s.obstacles.push_back(pillar);
  return s;
}

double true_penalty(const SceneModel& s, SphereCollisionWorld& world, const Eigen::VectorXd& q_all, int robot) {
  DistanceRequest request;
  request.all_pairs = true;
  DistanceResult result;
  world.distances(gen::compute_body_poses(s, q_all, robot), request, result);
  double k = 0.0;
  for (const auto& p : result.pairs) {
    const bool own = (p.a.robot == robot) || (p.b.robot == robot);
    const double psi = p.distance_m - s.collision.delta_m;
    if (own && psi <= s.collision.epsilon_m) k += s.collision.rho_c * (psi - s.collision.epsilon_m) * (psi - s.collision.epsilon_m);
  }
  return k;
}

TEST(CollisionPenalty, WitnessModelGradientMatchesTheTruePenalty) {
  const SceneModel s = scene_with_pillar();
  Eigen::VectorXd q(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  // A pillar 0.1 m beside the leader's second link (robot 0), or beside the follower's platform
  // (robot 1), at the paper's start.
  const Eigen::Vector3d pillars[2] = {{1.224, -1.07, 0.5}, {0.6, 2.0, 0.5}};
  for (int robot = 0; robot < 2; ++robot) {
    SphereCollisionWorld world = make_world(pillars[robot]);
    gen::CollisionPenalty penalty(s, &world);
    penalty.update(q);
    ASSERT_FALSE(penalty.active_pairs().empty());
    const Eigen::VectorXd qi = q.segment(8 * robot, 8), qdi = Eigen::VectorXd::Zero(8);
    gen::IndexJet jet;
    jet.reset(8);
    gen::BlockLayout layout = {-1, -1};
    layout[robot] = 0;
    penalty.add_to_index(layout, robot, qi, qdi, q, jet);
    EXPECT_NEAR(jet.value, true_penalty(s, world, q, robot), 1e-12);
    for (int j = 0; j < 8; ++j) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(16);
      dq[8 * robot + j] = 1e-6;
      const double fd = (true_penalty(s, world, q + dq, robot) - true_penalty(s, world, q - dq, robot)) / 2e-6;
      EXPECT_NEAR(jet.grad[j], fd, 1e-6 * (1 + std::abs(fd))) << "robot " << robot << " coordinate " << j;
    }
  }
}

TEST(CollisionPenalty, PenaltiesKeepTheArmAwayFromAnObstacle) {
  // Without penalties the leader's second link passes a pillar closer than delta; with them the
  // plan still converges and the clearance stays above delta.
  // The C2 (cubic) penalty with a wide activation band: the quadratic one, or a stronger rho_c,
  // makes the transversality error jump when a pair activates and the follower's accelerations
  // diverge (measured: rho_c >= 60 fails within 1 s); see docs/design.md.
  SceneModel s = scene_with_pillar();
  s.collision.delta_m = 0.04;
  s.collision.epsilon_m = 0.5;
  s.collision.rho_c = 20.0;
  s.collision.shape = CollisionSettings::Shape::kCubic;
  // Without penalties the sphere of the leader's second link passes 0.27 m from the pillar's
  // centre at t = 2 s (0.02 m of clearance).
  const Eigen::Vector3d pillar(1.346, 1.786, 0.5);
  auto min_distance = [&](bool penalties) {
    SphereCollisionWorld world = make_world(pillar);
    PlanOptions o;
    o.world = penalties ? &world : nullptr;
    const PlanResult r = plan_once(s, o);
    EXPECT_TRUE(r.converged) << r.message;
    double m = std::numeric_limits<double>::infinity();
    DistanceRequest all;
    all.all_pairs = true;
    DistanceResult d;
    for (const auto& sample : r.samples) {
      world.distances(gen::compute_body_poses(s, sample.q, 0), all, d);
      for (const auto& p : d.pairs)
        if (p.a == kLeaderLink2 && p.b == kPillar) m = std::min(m, p.distance_m);
    }
    return m;
  };
  const double without = min_distance(false), with = min_distance(true);
  std::printf("leader link2 - pillar: %.4f m without penalties, %.4f m with\n", without, with);
  EXPECT_LT(without, s.collision.delta_m);
  EXPECT_GE(with, s.collision.delta_m);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

TEST(CollisionPenalty, GoalInsideAnObstacleIsAnInputError) {
  SceneModel s = scene_with_pillar();
  s.source_file = "scenes/pillar.yaml";
  const BodyId object{BodyId::Kind::kObject, -1, -1};
  // The pillar stands on the goal p_f = (4, 2): the object cannot end there.
  SphereCollisionWorld world({{object, {{0, 0, 0}}, {0.1}}, {kPillar, {{4.0, 2.0, 0.5}}, {0.2}}}, {{object, kPillar}});
  PlanOptions o;
  o.world = &world;
  try {
    plan_once(s, o);
    FAIL() << "no error for a goal inside an obstacle";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scenes/pillar.yaml: task.goal"), std::string::npos) << m;
    EXPECT_NE(m.find("obstacle:pillar"), std::string::npos) << m;
    EXPECT_NE(m.find("cannot be reached"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace tandem
