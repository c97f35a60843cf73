// The steering term of a pushed platform (docs/design.md, "The pushed platform turns around"): what
// its heading deviation D measures, that it is off by default, and that it keeps the backed
// platform of the 1 m east test bed from turning round.

#include <gtest/gtest.h>

#include <cmath>

#include "generator/index_terms.hpp"
#include "kinematics/planar_kinematics.hpp"
#include "support/paper_system.hpp"
#include "support/source_dir.hpp"
#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

// D = sin of the angle between the heading and the line along which the object carries the arm
// base: for a translating object the angle of v from the heading, for a turning one w = phi' k x r.
TEST(Steering, TheDeviationIsTheSineOfTheAngleFromTheBasesPath) {
  const SceneModel scene = test::paper_scene();
  const RobotModel& robot = scene.robots[0];
  SteeringSettings st;
  st.heading = 1.0;
  Eigen::VectorXd q = robot.initial_q;
  for (double angle : {0.0, 0.3, -1.2, 2.5, M_PI}) {
    const Eigen::Vector3d v(0.2 * std::cos(q[kin::kTheta] + angle), 0.2 * std::sin(q[kin::kTheta] + angle), 0.0);
    // 2e-7: the speed scale 1e-4 m/s against 0.2 m/s changes D by (1e-4 / 0.2)^2 / 2 = 1.25e-7 relative.
    const auto t = gen::steering_terms_at(robot, q.data(), st, v);
    EXPECT_NEAR(t.deviation, std::sin(angle), 2e-7) << angle;
    EXPECT_NEAR(t.direction, std::cos(angle), 2e-7) << angle;  // +1 driven forward, -1 backward
    EXPECT_NEAR(t.lateral, 0.0, 1e-15);                         // the start posture is the reference of y
  }
  // y is the arm base's place on the object: turning the first joint turns the arm and the object
  // rigidly about the base, so y stays 0; turning the second moves the base on the object.
  {
    Eigen::VectorXd turned = q;
    turned[kin::kFirstJoint] += 0.1;
    const Eigen::Vector3d v(0.2, 0.0, 0.0);
    EXPECT_NEAR(gen::steering_terms_at(robot, turned.data(), st, v).lateral, 0.0, 1e-12);
    turned[kin::kFirstJoint + 1] += 0.1;
    EXPECT_GT(std::abs(gen::steering_terms_at(robot, turned.data(), st, v).lateral), 0.01);
  }
  // Turning on the spot: the base's path is the circle about the object's origin.
  const auto f = kin::chain_frames(robot, q.data());
  const double rx = f.link[0].origin.x - f.object.origin.x, ry = f.link[0].origin.y - f.object.origin.y;
  const double path = std::atan2(rx, -ry);  // direction of k x r
  EXPECT_NEAR(gen::steering_terms_at(robot, q.data(), st, Eigen::Vector3d(0, 0, 0.5)).deviation,
              std::sin(path - q[kin::kTheta]), 2e-7);
  // At rest the term has no direction and no value.
  EXPECT_EQ(gen::steering_terms_at(robot, q.data(), st, Eigen::Vector3d::Zero()).deviation, 0.0);
}

TEST(Steering, OffByDefault) {
  EXPECT_FALSE(GeneratorSettings{}.steering.enabled());
  EXPECT_FALSE(test::paper_scene().generator.steering.enabled());
}

/// The compact train of the doorway scene as it was (b = 0.05 m; tests/data), penalties and map
/// off, carried 1 m east on the straight line: the leader (east end, facing west) is driven
/// backward all the way.
SceneModel backed_test_bed(double steering) {
  SceneModel scene = load_scene(test::kSourceDir + "/tests/data/compact-train-doorway.yaml");
  scene.obstacles.clear();
  scene.collision.enabled = false;
  scene.task.route = RouteSettings{};
  scene.task.goal << 15.5, 0.3, M_PI;
  scene.generator.steering.heading = steering;
  return scene;
}

double largest_leader_heading_change(const PlanResult& r) {
  double largest = 0.0;
  for (const TrajectorySample& s : r.samples) largest = std::max(largest, std::abs(s.q[kin::kTheta] - M_PI));
  return largest;
}

// Without the term the leader turns from pi to 0.007 rad (measured: a change of 3.13 rad, its arm
// wound to 0.96 of a joint's range); with heading 1 it stays within 0.43 rad of pi (measured;
// within 0.01 rad while the object moves, the rest is the posture's final settling at the goal).
// The bounds: 2.5 rad (turned round) and 0.6 rad (not turned; 0.43 plus margin).
TEST(Steering, TheBackedPlatformNoLongerTurnsRound) {
  const PlanResult without = plan(backed_test_bed(0.0));
  ASSERT_TRUE(without.converged) << without.message;
  EXPECT_GT(largest_leader_heading_change(without), 2.5);
  const PlanResult with = plan(backed_test_bed(1.0));
  ASSERT_TRUE(with.converged) << with.message;
  EXPECT_LT(largest_leader_heading_change(with), 0.6);
  EXPECT_LT(with.metrics.joint_limit_use_max, 0.9);
}

}  // namespace
}  // namespace tandem
