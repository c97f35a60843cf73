// u is exactly affine in the scaled gains at every state (eq. 49, 68): qdd = Acal Lambda + b and
// u = MM qdd + FF. Checked against generators built with other gains at the same state; the
// residual is round-off of 8x8 / 16x16 solves (cond(EE) ~ 1e3 here), hence 1e-9.

#include <gtest/gtest.h>

#include <random>

#include "support/paper_system.hpp"
#include "dynamics/reduced_dynamics.hpp"
#include "generator/generator.hpp"
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

TEST(GainLinearity, AccelerationAndTorquesAreAffineInTheGains) {
  for (Method method : {Method::kLeaderFollower, Method::kCentralized}) {
    SceneModel scene = test::paper_scene(method);
    scene.generator.time_limit_s = 1.5;  // a state in the middle of the motion
    const PlanResult run = plan_once(scene);
    const TrajectorySample& s = run.samples[100];  // t = 1 s
    Eigen::MatrixXd Acal;
    Eigen::VectorXd b;
    gen::make_generator(scene, nullptr)->linear_form(s.t, s.q, s.qd, Acal, b);
    dyn::ReducedDynamics d;
    dyn::reduced_dynamics(scene, s.q, s.qd, d);
    for (double lambda : {1.0, 0.5, 0.18, 2.0}) {
      SceneModel other = scene;
      other.generator.lambda_L = lambda;
      auto g = gen::make_generator(other, nullptr);
      Eigen::VectorXd qdd;
      g->acceleration(s.t, s.q, s.qd, qdd);
      const Eigen::VectorXd predicted = Acal * g->scaled_gains() + b;
      EXPECT_LT((qdd - predicted).norm(), 1e-9 * (1 + qdd.norm())) << "lambda " << lambda;
      const Eigen::VectorXd u = dyn::torques(d, qdd);
      const Eigen::VectorXd u_linear = (d.MM * Acal) * g->scaled_gains() + (d.MM * b + d.FF);  // checkM, checkF
      EXPECT_LT((u - u_linear).norm(), 1e-9 * (1 + u.norm()));
    }
  }
}

TEST(ReducedDynamics, MinimumNormTorquesSatisfyTheConstrainedDynamics) {
  // u solves B u = M qdd + F + A^T lambda_p + J^T lambda_c for some multipliers (eq. 9), i.e.
  // B u - (M qdd + F) lies in range(C^T), C = [A; J_cc]; and among all such u it has the least
  // norm: u is orthogonal to every z with B z in range(C^T).
  const SceneModel scene = test::paper_scene(Method::kCentralized);
  Eigen::VectorXd q(16), qd = Eigen::VectorXd::LinSpaced(16, -1.0, 1.0), qdd = Eigen::VectorXd::LinSpaced(16, 2.0, -0.5);
  q << scene.robots[0].initial_q, scene.robots[1].initial_q;
  dyn::ReducedDynamics d;
  dyn::reduced_dynamics(scene, q, qd, d);
  const Eigen::VectorXd u = dyn::torques(d, qdd);
  ASSERT_EQ(u.size(), 10);
  const Eigen::MatrixXd Ct = d.constraints.transpose();  // 16 x 9
  const Eigen::MatrixXd P = Ct * Ct.completeOrthogonalDecomposition().pseudoInverse();  // onto range(C^T)
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(16, 16) - P;
  const Eigen::VectorXd r = d.B * u - (d.M * qdd + d.F);
  EXPECT_LT((Q * r).norm(), 1e-9 * (1 + (d.M * qdd + d.F).norm()));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Q * d.B, Eigen::ComputeFullV);
  svd.setThreshold(1e-10);
  const Eigen::MatrixXd Z = svd.matrixV().rightCols(10 - svd.rank());  // B z in range(C^T)
  ASSERT_EQ(Z.cols(), 3);  // 10 actuators, 7 degrees of freedom: 3 redundant torque directions
  EXPECT_LT((Z.transpose() * u).norm(), 1e-9 * (1 + u.norm()));
}

TEST(ReducedDynamics, ReducedTorquesEqualTheFullReduction) {
  // reduced_torques (u = N_c N_c^T N_p^T (M qdd + F), no MM formed) against u = MM qdd + FF at
  // seeded random states of the paper robots (both scenes' coordinates; one robot alone: J_cc has
  // no rows, u = N_p^T (M qdd + F)). Both are round-off apart on sums of ~1e2 N m terms; 1e-10
  // relative is 1e6 ulps of headroom and far below any modelling change (a dropped body's mass
  // or a wrong projection moves u by 1e-3 relative or more).
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  // Two robots go through reduced_torques' 3 x 3 normal equations, three (J_cc N_p with 6 rows)
  // through its pivoted QR.
  SceneModel one = test::paper_scene(Method::kLeaderFollower);
  one.robots.resize(1);
  SceneModel three = test::paper_scene(Method::kLeaderFollower);
  three.robots.push_back(three.robots[1]);
  three.robots[2].name = "third";
  for (const SceneModel& scene : {test::paper_scene(Method::kLeaderFollower), one, three}) {
    const int n = scene.coordinate_count();
    Eigen::VectorXd q0(n);
    for (int i = 0; i < scene.robot_count(); ++i)
      q0.segment(scene.coordinate_offset(i), scene.robots[i].coordinate_count()) = scene.robots[i].initial_q;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q = q0, qd(n), qdd(n);
      for (int c = 0; c < n; ++c) {
        q[c] += 0.3 * uniform(rng);
        qd[c] = uniform(rng);
        qdd[c] = 2.0 * uniform(rng);
      }
      dyn::ReducedDynamics d;
      dyn::reduced_dynamics(scene, q, qd, d);
      const Eigen::VectorXd expected = dyn::torques(d, qdd);
      const Eigen::VectorXd u = dyn::reduced_torques(scene, q, qd, qdd);
      ASSERT_EQ(u.size(), expected.size());
      EXPECT_LT((u - expected).norm(), 1e-10 * (1 + expected.norm()))
          << "robots " << scene.robot_count() << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace tandem
