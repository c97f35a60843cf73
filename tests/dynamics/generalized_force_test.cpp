// generalized_force (M qdd + F in closed form on the planar chain, double) against robot_dynamics
// (M and F from the Taylor2 chain through every body) at seeded random states: robots of one to
// three joints, with and without an object share, with the wheels' and joints' friction and a
// platform centre of mass off the axle.

#include <gtest/gtest.h>

#include <random>

#include "dynamics/robot_dynamics.hpp"
#include "support/paper_system.hpp"

namespace tandem {
namespace {

TEST(GeneralizedForce, EqualsTheTaylorChainsMassMatrixAndForces) {
  // Both sum the same ~1e1-1e2 N m terms in other orders: round-off apart. 1e-12 relative leaves
  // 1e4 ulps; a wrong segment rate, a missing body or a Jacobian column on the wrong pivot moves
  // the force by 1e-3 relative or more.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const SceneModel paper = test::paper_scene(Method::kLeaderFollower);
  for (int joints = 1; joints <= 3; ++joints) {
    RobotModel robot = paper.robots[0];
    robot.arm.links.resize(joints);
    robot.platform.com_x_m = 0.05;
    robot.platform.wheel_viscous_friction_Nms = 0.3;
    for (auto& link : robot.arm.links) link.viscous_friction_Nms = 0.2;
    const int n = robot.coordinate_count();
    for (double share : {0.0, 0.5}) {
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> q(n), qd(n), qdd(n), force(n);
        for (int c = 0; c < n; ++c) {
          q[c] = 2.0 * uniform(rng);
          qd[c] = uniform(rng);
          qdd[c] = 2.0 * uniform(rng);
        }
        dyn::RobotDynamics d;
        dyn::robot_dynamics(robot, paper.object, share, q.data(), qd.data(), d);
        const Eigen::VectorXd expected = d.M * Eigen::Map<const Eigen::VectorXd>(qdd.data(), n) + d.F;
        dyn::generalized_force(robot, paper.object, share, q.data(), qd.data(), qdd.data(), force.data());
        const Eigen::Map<const Eigen::VectorXd> y(force.data(), n);
        EXPECT_LT((y - expected).norm(), 1e-12 * (1.0 + expected.norm()))
            << joints << " joints, share " << share << ", trial " << trial << ": " << y.transpose() << " against "
            << expected.transpose();
      }
    }
  }
}

}  // namespace
}  // namespace tandem
