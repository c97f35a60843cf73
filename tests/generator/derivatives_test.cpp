// Finite-difference checks of every derivative the generators use (docs/design.md, "Derivatives").
// Central differences with step h have truncation error O(h^2 f''') and round-off O(e/h) (first
// differences) or O(e/h^2) (second differences), e the absolute round-off of the differenced
// quantity. Kinematic quantities have e ~ 1e-15; the index gradient, computed through a 3x3
// determinant whose entries reach 15 m^2 (cancellation ~ 400x), has e ~ 1e-11. Steps and
// tolerances are chosen per quantity so that both error terms stay 10x below the tolerance.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>

#include "support/paper_system.hpp"
#include "dynamics/robot_dynamics.hpp"
#include "generator/index_terms.hpp"
#include "generator/robot_taylor.hpp"
#include "generator/transversality.hpp"
#include "generator/block.hpp"
#include "generator/generator.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem {
namespace {

constexpr double kStep1 = 1e-6;   // kinematics: error ~ 1e-12 h-term + 1e-9 round-off
constexpr double kStep2 = 1e-4;   // kinematic second differences: ~1e-8 + 1e-7
constexpr double kTol1 = 1e-6;
constexpr double kTol2 = 2e-4;
constexpr double kIndexStep0 = 1e-5;  // index gradient from value differences: 1e-8 + 1e-7
constexpr double kIndexStep1 = 1e-4;  // index Hessian from gradient differences: 1e-8 + 1e-7
constexpr double kIndexTol1 = 1e-5;
constexpr double kIndexStep2 = 1e-3;  // index third derivative, second differences: 1e-5 + 1e-5
constexpr double kIndexTol2 = 2e-4;

struct State {
  Eigen::VectorXd q, qd;
};
State random_state_unchecked(const RobotModel& robot, std::mt19937& rng);

/// Seeded random states near the paper's start: joints within 70% of their limits and arm-only
/// manipulability above 0.1 (near an arm singularity 1/(sigma + w) and its derivatives grow
/// without bound and a fixed difference step says nothing).
State random_state(const RobotModel& robot, std::mt19937& rng) {
  for (;;) {
    State s = random_state_unchecked(robot, rng);
    if (gen::single_manipulability(robot, s.q.data(), ManipulabilityMeasure::kArmOnly) > 0.1) return s;
  }
}

State random_state_unchecked(const RobotModel& robot, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s{robot.initial_q, Eigen::VectorXd(robot.coordinate_count())};
  for (int i = 0; i < s.q.size(); ++i) {
    s.q[i] += 0.3 * u(rng);
    s.qd[i] = u(rng);
  }
  for (int k = 0; k < robot.joint_count(); ++k) s.q[5 + k] = 0.7 * robot.arm.links[k].upper_limit_rad * u(rng);
  return s;
}

/// The two robots' random states (random_state, robot 0 drawn first) stacked into one q and qd.
State random_pair_state(const SceneModel& scene, std::mt19937& rng) {
  const State a = random_state(scene.robots[0], rng), b = random_state(scene.robots[1], rng);
  State s{Eigen::VectorXd(a.q.size() + b.q.size()), Eigen::VectorXd(a.qd.size() + b.qd.size())};
  s.q << a.q, b.q;
  s.qd << a.qd, b.qd;
  return s;
}

gen::IndexJet single_index(const SceneModel& scene, int robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  gen::IndexJet jet;
  jet.reset(static_cast<int>(q.size()));
  gen::add_single_manipulability(scene.robots[robot], 0, q, qd, scene.generator, jet);
  gen::add_joint_limit_penalties(scene.robots[robot], 0, q, qd, scene.generator.rho_m, jet);
  return jet;
}

Eigen::VectorXd stacked(const SceneModel& s) {
  Eigen::VectorXd q(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  return q;
}

gen::IndexJet cooperative_index(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  gen::IndexJet jet;
  jet.reset(static_cast<int>(q.size()));
  gen::add_cooperative_manipulability(scene, {0, 8}, q, qd, jet);
  for (int i = 0; i < 2; ++i) gen::add_joint_limit_penalties(scene.robots[i], 8 * i, q, qd, scene.generator.rho_m, jet);
  return jet;
}

/// Checks grad, Hessian and D^3[qd,qd,.] of an index against differences of the jet itself.
template <class IndexAt>
void check_index_jet(IndexAt index_at, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const gen::IndexJet jet = index_at(q, qd);
  const int n = static_cast<int>(q.size());
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
    dq[j] = kIndexStep0;
    const gen::IndexJet p1 = index_at(q + dq, qd), m1 = index_at(q - dq, qd);
    EXPECT_NEAR(jet.grad[j], (p1.value - m1.value) / (2 * kIndexStep0), kIndexTol1 * (1 + std::abs(jet.grad[j])))
        << "grad " << j;
    dq[j] = kIndexStep1;
    const gen::IndexJet p = index_at(q + dq, qd), m = index_at(q - dq, qd);
    const Eigen::VectorXd hess_fd = (p.grad - m.grad) / (2 * kIndexStep1);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(jet.hess(i, j), hess_fd[i], kIndexTol1 * (1 + std::abs(hess_fd[i]))) << "hess " << i << "," << j;
  }
  const gen::IndexJet p = index_at(q + kIndexStep2 * qd, qd), m = index_at(q - kIndexStep2 * qd, qd);
  const Eigen::VectorXd third_fd = (p.grad - 2 * jet.grad + m.grad) / (kIndexStep2 * kIndexStep2);
  for (int i = 0; i < n; ++i)
    EXPECT_NEAR(jet.third[i], third_fd[i], kIndexTol2 * (1 + std::abs(third_fd[i]))) << "third " << i;
}

TEST(Derivatives, SingleRobotIndexGradientHessianThird) {
  for (auto measure : {ManipulabilityMeasure::kFull, ManipulabilityMeasure::kArmOnly}) {
    SceneModel scene = test::paper_scene();
    scene.generator.manipulability = measure;
    std::mt19937 rng(7);
    for (int trial = 0; trial < 5; ++trial)
      for (int r = 0; r < 2; ++r) {
        const State s = random_state(scene.robots[r], rng);
        check_index_jet([&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) { return single_index(scene, r, q, qd); },
                        s.q, s.qd);
      }
  }
}

// kin::manipulability takes det(J J^T) in the arm frame about the arm base (rotation and reference
// point invariance); it must be the world-frame determinant, for 1 to 5 joints, random poses far
// from the start (headings all round), both measures (the arm-only one from 3 joints: with fewer J J^T
// is singular and both sides are round-off). Compared as determinants: their terms reach ~500 (entries
// up to ~10 m^2, f up to 6), round-off ~1e-13 absolute; 1e-11 leaves 100x, while any wrong column
// moves det by O(1).
TEST(Derivatives, ManipulabilityInTheArmFrameIsTheWorldFramesDeterminant) {
  const SceneModel scene = test::paper_scene();
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int joints = 1; joints <= 5; ++joints) {
    RobotModel robot = scene.robots[0];
    robot.arm.links.resize(joints, robot.arm.links[0]);
    for (int k = 0; k < joints; ++k) robot.arm.links[k].length_m = 0.3 + 0.1 * k;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(robot.coordinate_count());
      for (int i = 0; i < q.size(); ++i) q[i] = 3.0 * u(rng);
      for (auto measure : {ManipulabilityMeasure::kFull, ManipulabilityMeasure::kArmOnly}) {
        if (measure == ManipulabilityMeasure::kArmOnly && joints < 3) continue;
        const double w = kin::manipulability(robot, q.data(), measure);
        const double world = kin::determinant3(kin::manipulability_matrix(robot, q.data(), measure));
        EXPECT_NEAR(w * w, world, 1e-11) << joints << " joints, trial " << trial;
      }
    }
  }
}

TEST(Derivatives, CooperativeIndexGradientHessianThird) {
  for (auto measure : {ManipulabilityMeasure::kFull, ManipulabilityMeasure::kArmOnly}) {
    SceneModel scene = test::paper_scene(Method::kCentralized);
    scene.generator.manipulability = measure;
    std::mt19937 rng(11);
    for (int trial = 0; trial < 3; ++trial) {
      const auto [q, qd] = random_pair_state(scene, rng);
      check_index_jet([&](const Eigen::VectorXd& x, const Eigen::VectorXd& xd) { return cooperative_index(scene, x, xd); },
                      q, qd);
    }
  }
}

// Two robots take w^2 = det P_1 det P_2 / det(P_1 + P_2) on separable products (index_terms.cpp,
// add_cooperative_pair); its value must be the general sum's, 1/sqrt(det(sum of P_i^-1)) in double
// (cooperative_manipulability). Both are ~1, their round-off ~1e-15 relative; 1e-12 leaves 1000x, while a
// wrong cross term moves w by O(1).
TEST(Derivatives, CooperativePairIsTheGeneralSum) {
  for (auto measure : {ManipulabilityMeasure::kFull, ManipulabilityMeasure::kArmOnly}) {
    SceneModel scene = test::paper_scene(Method::kCentralized);
    scene.generator.manipulability = measure;
    std::mt19937 rng(13);
    for (int trial = 0; trial < 10; ++trial) {
      const auto [q, qd] = random_pair_state(scene, rng);
      gen::IndexJet jet;
      jet.reset(16);
      gen::add_cooperative_manipulability(scene, {0, 8}, q, qd, jet);
      const double w = gen::cooperative_manipulability(scene, q);
      EXPECT_NEAR(jet.value, 1.0 / (scene.generator.sigma + w), 1e-12 * jet.value) << "trial " << trial;
    }
  }
}

// Three robots keep the general sum (shares adj(P_i)/det(P_i) embedded into Jet3<12>): its derivatives too.
TEST(Derivatives, CooperativeIndexOfThreeRobotsGradientHessianThird) {
  SceneModel scene = test::paper_scene(Method::kCentralized);
  scene.robots.push_back(scene.robots[1]);
  std::mt19937 rng(17);
  for (int trial = 0; trial < 2; ++trial) {
    Eigen::VectorXd q(24), qd(24);
    for (int i = 0; i < 3; ++i) {
      const State s = random_state(scene.robots[i], rng);
      q.segment(8 * i, 8) = s.q;
      qd.segment(8 * i, 8) = s.qd;
    }
    check_index_jet(
        [&](const Eigen::VectorXd& x, const Eigen::VectorXd& xd) {
          gen::IndexJet jet;
          jet.reset(24);
          gen::add_cooperative_manipulability(scene, {0, 8, 16}, x, xd, jet);
          return jet;
        },
        q, qd);
  }
}

/// Robot r's index with the steering term at a fixed object velocity, as check_index_jet takes it
/// (the scene by reference: a test may change its steering settings between checks).
auto steering_index(const SceneModel& scene, int r, const Eigen::Vector3d& object_velocity) {
  return [&scene, r, object_velocity](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    gen::IndexJet jet = single_index(scene, r, q, qd);
    gen::add_steering(scene.robots[r], 0, q, qd, scene.generator.steering, object_velocity, 0.0, jet);
    return jet;
  };
}

// The steering term (docs/design.md, "The pushed platform turns around") over the heading and
// the joints, with an object velocity that translates and turns (so that w depends on where the
// arm base sits), on top of the index it is added to. Its deviation D is a quotient of smooth
// functions of kinematic quantities whose denominator |w| stays near 0.5 m/s here (far above the
// speed scale), so the index tolerances above hold for it too.
TEST(Derivatives, SteeringTermGradientHessianThird) {
  SceneModel scene = test::paper_scene();
  scene.generator.steering.heading = 2.0;
  const Eigen::Vector3d object_velocity(0.3, -0.2, 0.4);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 4; ++trial)
    for (int r = 0; r < 2; ++r) {
      const State s = random_state(scene.robots[r], rng);
      check_index_jet(steering_index(scene, r, object_velocity), s.q, s.qd);
    }
}

// The reach-limited form (steering.reach_rad > 0): the target line tau = R g / sqrt(R^2 + g^2) from
// the start heading h0, weighted by c0^4. Object velocities that translate along, across and
// obliquely to the platforms and turn, so that the angle from h0 to the path takes values from
// near 0 to near pi/2 (where g = tan is large and the weight small) over the random states. The
// quotient g = d0 / c0 has its derivatives grow like 1 / c0^2 and more (measured at c0 = -0.52, a
// turn of 1.45 rad: a Hessian entry of 122.04 that central differences of step 1e-5 match to 1e-5
// but those of the index's step 1e-4 miss by 1e-3 relative, truncation); the states checked keep
// |c0| above 0.6 (the angle from h0 to the path below 53 degrees), where the index tolerances hold.
// The same with the lateral offset saturated (lateral_scale_m 0.03 m, below the states' offsets,
// so that the saturation's curvature is exercised) and the backing-only weight.
TEST(Derivatives, SteeringTermReachLimitedGradientHessianThird) {
  SceneModel scene = test::paper_scene();
  scene.generator.steering.heading = 2.0;
  scene.generator.steering.reach_rad = 0.4;
  std::mt19937 rng(17);
  int checked = 0, backed = 0;
  for (const Eigen::Vector3d object_velocity :
       {Eigen::Vector3d(0.3, -0.2, 0.4), Eigen::Vector3d(0.4, 0.05, -0.1), Eigen::Vector3d(0.1, 0.4, 0.2)})
    for (int trial = 0; trial < 3; ++trial)
      for (int r = 0; r < 2; ++r) {
        const bool variant = trial == 1;  // one draw in three with both options
        scene.generator.steering.lateral_scale_m = variant ? 0.03 : 0.0;
        scene.generator.steering.backing_only = variant;
        const State s = random_state(scene.robots[r], rng);
        const auto terms = gen::steering_terms_at(scene.robots[r], s.q.data(), scene.generator.steering, object_velocity);
        if (std::abs(terms.start_along) < 0.6) continue;
        ++checked;
        if (variant && terms.start_along < 0.0) ++backed;
        check_index_jet(steering_index(scene, r, object_velocity), s.q, s.qd);
      }
  EXPECT_GE(checked, 8);  // of 18 drawn
  EXPECT_GE(backed, 1);    // the backing-only weight was checked where it is not 0
}

// r(t) = 10 u^3 - 15 u^4 + 6 u^5 and its two derivatives against differences in t (steps 1e-6 and
// 1e-4 s on a ramp of 0.8 s, as steering.fade_in_s and collision.fade_in_s use it: truncation ~ r3 h^2 ~ 1e-10 and 1e-6, round-off 1e-10 and 1e-8).
TEST(Derivatives, QuinticRampRateAndSecond) {
  const double duration = 0.8;
  for (double t : {0.05, 0.2, 0.4, 0.61, 0.79}) {
    const auto r = gen::quintic_ramp(duration, t);
    const auto p = gen::quintic_ramp(duration, t + 1e-6), m = gen::quintic_ramp(duration, t - 1e-6);
    EXPECT_NEAR(r.rate, (p.value - m.value) / 2e-6, 1e-7) << t;
    const auto p2 = gen::quintic_ramp(duration, t + 1e-4), m2 = gen::quintic_ramp(duration, t - 1e-4);
    EXPECT_NEAR(r.second, (p2.rate - m2.rate) / 2e-4, 1e-5) << t;
  }
  EXPECT_EQ(gen::quintic_ramp(duration, 0.0).value, 0.0);
  EXPECT_EQ(gen::quintic_ramp(duration, 0.8).value, 1.0);
  EXPECT_EQ(gen::quintic_ramp(duration, 3.0).rate, 0.0);
  EXPECT_EQ(gen::quintic_ramp(0.0, 0.0).value, 1.0);  // no ramp
}

// The term faded in over time, r(t) I_s(q): its gradient and Hessian at fixed t against value and
// gradient differences, and along the motion (q + h qd, t + h) the gradient's first difference
// against H qd + grad_rate and its second difference against `third` (which carries 2 r' H qd +
// r'' g). Both forms, times inside the ramp; steps and tolerances as for the index above.
TEST(Derivatives, SteeringTermFadedInTime) {
  SceneModel scene = test::paper_scene();
  scene.generator.steering.heading = 2.0;
  scene.generator.steering.fade_in_s = 1.0;
  const Eigen::Vector3d object_velocity(0.3, -0.2, 0.4);
  std::mt19937 rng(19);
  for (double reach : {0.0, 0.5})
    for (double t : {0.15, 0.5, 0.85}) {
      scene.generator.steering.reach_rad = reach;
      const int r = t < 0.4 ? 0 : 1;
      const State s = random_state(scene.robots[r], rng);
      auto index_at = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double time) {
        gen::IndexJet jet = single_index(scene, r, q, qd);
        gen::add_steering(scene.robots[r], 0, q, qd, scene.generator.steering, object_velocity, time, jet);
        return jet;
      };
      const gen::IndexJet jet = index_at(s.q, s.qd, t);
      ASSERT_TRUE(jet.has_rate);
      const int n = static_cast<int>(s.q.size());
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
        dq[j] = kIndexStep0;
        EXPECT_NEAR(jet.grad[j], (index_at(s.q + dq, s.qd, t).value - index_at(s.q - dq, s.qd, t).value) / (2 * kIndexStep0),
                    kIndexTol1 * (1 + std::abs(jet.grad[j])))
            << "grad " << j;
        dq[j] = kIndexStep1;
        const Eigen::VectorXd hess_fd = (index_at(s.q + dq, s.qd, t).grad - index_at(s.q - dq, s.qd, t).grad) / (2 * kIndexStep1);
        for (int i = 0; i < n; ++i)
          EXPECT_NEAR(jet.hess(i, j), hess_fd[i], kIndexTol1 * (1 + std::abs(hess_fd[i]))) << "hess " << i << "," << j;
      }
      const double h1 = kIndexStep1, h2 = kIndexStep2;
      const Eigen::VectorXd rate_fd =
          (index_at(s.q + h1 * s.qd, s.qd, t + h1).grad - index_at(s.q - h1 * s.qd, s.qd, t - h1).grad) / (2 * h1);
      const Eigen::VectorXd rate = jet.hess * s.qd + jet.grad_rate;
      const gen::IndexJet p = index_at(s.q + h2 * s.qd, s.qd, t + h2), m = index_at(s.q - h2 * s.qd, s.qd, t - h2);
      const Eigen::VectorXd third_fd = (p.grad - 2 * jet.grad + m.grad) / (h2 * h2);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(rate[i], rate_fd[i], kIndexTol1 * (1 + std::abs(rate_fd[i]))) << "rate " << i << " t " << t;
        EXPECT_NEAR(jet.third[i], third_fd[i], kIndexTol2 * (1 + std::abs(third_fd[i]))) << "third " << i << " t " << t;
      }
      EXPECT_GT(jet.grad_rate.norm(), 1e-3);  // the ramp is active
    }
}

TEST(Derivatives, KinematicTaylorMatchesDifferences) {
  const SceneModel scene = test::paper_scene();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const RobotModel& robot = scene.robots[trial % 2];
    const State s = random_state(robot, rng);
    gen::RobotTaylor t, p, m;
    gen::evaluate_robot_taylor(robot, s.q.data(), s.qd.data(), t);
    for (int j = 0; j < 8; ++j) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(8);
      dq[j] = kStep1;
      const Eigen::VectorXd qp = s.q + dq, qm = s.q - dq;
      gen::evaluate_robot_taylor(robot, qp.data(), s.qd.data(), p);
      gen::evaluate_robot_taylor(robot, qm.data(), s.qd.data(), m);
      const Eigen::Vector3d J_fd = (p.pose() - m.pose()) / (2 * kStep1);
      EXPECT_LT((t.J.v.col(j) - J_fd).norm(), kTol1) << "J column " << j;     // closed form vs f
      EXPECT_LT((t.f.e(j) - t.J.v.col(j)).norm(), 1e-12) << "AD vs closed form " << j;
      EXPECT_LT((t.A.e(j) - (p.A.v - m.A.v) / (2 * kStep1)).norm(), kTol1) << "dA/dq " << j;
    }
    const Eigen::VectorXd qp = s.q + kStep2 * s.qd, qm = s.q - kStep2 * s.qd;
    gen::evaluate_robot_taylor(robot, qp.data(), s.qd.data(), p);
    gen::evaluate_robot_taylor(robot, qm.data(), s.qd.data(), m);
    const Eigen::Vector3d d2f = (p.pose() - 2 * t.pose() + m.pose()) / (kStep2 * kStep2);
    EXPECT_LT((t.second_directional() - d2f).norm(), kTol2);
    const Eigen::Vector3d adot_qd = (p.A.v - m.A.v) / (2 * kStep2) * s.qd;
    EXPECT_LT((t.A.s1 * s.qd - adot_qd).norm(), kTol2);
  }
}

/// T(q) of the leader's block with its derivatives (T_q lifted by `floor`, off by default).
/// T(q) of the leader's block for a given index jet over its coordinates.
/// The leader's column split (generator.free_joints) over its own 8 coordinates.
gen::ColumnSplit leader_split(const SceneModel& scene) {
  gen::ColumnSplit split;
  gen::append_split(scene.robots[0], scene.generator, 0, split);
  return split;
}

gen::Transversality leader_transversality_of(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                             const gen::IndexJet& index, const HessianFloor& floor = {}) {
  gen::RobotTaylor rt;
  gen::evaluate_robot_taylor(scene.robots[0], q.data(), qd.data(), rt);
  gen::TaylorMatrix JJ;
  JJ.resize(6, 8, 8);
  JJ.set_block(0, 0, rt.J, 0);
  JJ.set_block(3, 0, rt.A, 0);
  gen::Transversality tr;
  gen::evaluate_transversality(JJ, index, qd, leader_split(scene), tr, floor);
  return tr;
}

gen::Transversality leader_transversality(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                          const HessianFloor& floor = {}, const Eigen::MatrixXd& penalty_curvature = {}) {
  gen::IndexJet index = single_index(scene, 0, q, qd);
  if (penalty_curvature.size() > 0) {
    index.begin_penalty_curvature();
    index.hess_penalty_curvature = penalty_curvature;
  }
  return leader_transversality_of(scene, q, qd, index, floor);
}

/// Smallest eigenvalue of the symmetric part of the reduced Hessian T_q Z (Z = [-X; I]).
double smallest_reduced_eigenvalue(const gen::Transversality& t) {
  const Eigen::MatrixXd Hr = t.T_q * t.Z;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (Hr + Hr.transpose())).eigenvalues()[0];
}

// The floor (docs/design.md, "The reduced Hessian's floor") changes T_q alone, and only its free
// columns, by exactly the lift that brings the reduced Hessian's smallest eigenvalue to the floor;
// above the floor T_q is the exact Jacobian bit for bit. Seeded states of the paper's leader
// (smallest eigenvalue 0.1 to a few units); tolerance 1e-9: a 2 x 2 symmetric eigenvalue
// problem with entries below 1e3, round-off ~1e-12.
TEST(Derivatives, TheReducedHessianFloorLiftsTheFreeColumnsOnly) {
  const SceneModel scene = test::paper_scene();
  const gen::ColumnSplit split = leader_split(scene);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const State s = random_state(scene.robots[0], rng);
    const gen::Transversality exact = leader_transversality(scene, s.q, s.qd, HessianFloor{1e-300, 0.0});
    ASSERT_EQ(exact.floor_lift, 0.0);
    const double smallest = smallest_reduced_eigenvalue(exact);
    ASSERT_GT(smallest, 0.0);

    const gen::Transversality below = leader_transversality(scene, s.q, s.qd, HessianFloor{0.5 * smallest, 0.0});
    EXPECT_EQ(below.floor_lift, 0.0);
    EXPECT_EQ(below.T_q, exact.T_q);

    const double level = smallest + 2.0;
    const gen::Transversality lifted = leader_transversality(scene, s.q, s.qd, HessianFloor{level, 0.0});
    EXPECT_NEAR(lifted.floor_lift, 2.0, 1e-9);
    EXPECT_NEAR(smallest_reduced_eigenvalue(lifted), level, 1e-9);
    EXPECT_EQ(lifted.T, exact.T);
    EXPECT_EQ(lifted.T_dot, exact.T_dot);
    EXPECT_EQ(lifted.T_ddot, exact.T_ddot);
    for (int c : split.related) EXPECT_EQ(lifted.T_q.col(c), exact.T_q.col(c)) << "related column " << c;
  }
}

// penalty_relative scales the floor by the penalties' reduced curvature |Z^T H_pen Z| (Frobenius):
// a made-up H_pen = k g g^T, g along the first free joint, gives |Z^T H_pen Z| = k |Z^T g|^2 = k.
TEST(Derivatives, TheReducedHessianFloorFollowsThePenaltyCurvature) {
  const SceneModel scene = test::paper_scene();
  const gen::ColumnSplit split = leader_split(scene);
  std::mt19937 rng(12);
  const State s = random_state(scene.robots[0], rng);
  const double smallest = smallest_reduced_eigenvalue(leader_transversality(scene, s.q, s.qd, HessianFloor{1e-300, 0.0}));
  Eigen::VectorXd g = Eigen::VectorXd::Zero(8);
  g[split.free[0]] = 1.0;
  const double k = 100.0 * smallest, relative = 0.05;  // floor 5 * smallest
  const Eigen::MatrixXd curvature = k * g * g.transpose();
  const gen::Transversality t = leader_transversality(scene, s.q, s.qd, HessianFloor{0.0, relative}, curvature);
  EXPECT_NEAR(smallest_reduced_eigenvalue(t), relative * k, 1e-9 * k);
  const gen::Transversality none = leader_transversality(scene, s.q, s.qd, HessianFloor{0.0, relative});
  EXPECT_EQ(none.floor_lift, 0.0);  // no penalty in the band: penalty_relative alone leaves T_q exact
}

// saddle_relative scales the floor by the depth of the exact reduced Hessian's negative eigenvalue,
// which Gauss-Newton tracking leaves out of T_q. A made-up untracked share (Hessian U = W - k g g^T,
// W random symmetric, g on the first free joint; gradient g_u on the related coordinates, whose
// share enters through the constraints' curvature) is added to the index; the exact reduced
// Hessian is taken independently from the same index with nothing untracked (exact tracking).
// Tolerance 1e-9 relative: 2 x 2 symmetric eigenvalue problems, entries below 1e3.
TEST(Derivatives, TheReducedHessianFloorFollowsTheExactSaddle) {
  const SceneModel scene = test::paper_scene();
  const gen::ColumnSplit split = leader_split(scene);
  std::mt19937 rng(13);
  const State s = random_state(scene.robots[0], rng);
  const gen::IndexJet plain = single_index(scene, 0, s.q, s.qd);
  const double gauss_newton_smallest =
      smallest_reduced_eigenvalue(leader_transversality_of(scene, s.q, s.qd, plain, HessianFloor{1e-300, 0.0, 0.0}));

  Eigen::VectorXd g = Eigen::VectorXd::Zero(8), g_u = Eigen::VectorXd::Zero(8);
  g[split.free[0]] = 1.0;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c : split.related) g_u[c] = unit(rng);
  Eigen::MatrixXd W(8, 8);  // a symmetric share on every coordinate, so the related rows count too
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j <= i; ++j) W(i, j) = W(j, i) = unit(rng);
  const Eigen::MatrixXd U = W - (10.0 + 20.0 * gauss_newton_smallest) * g * g.transpose();
  gen::IndexJet exact = plain, tracked = plain;
  exact.grad += g_u;
  exact.hess += U;
  tracked.grad += g_u;
  tracked.hess += U;
  tracked.begin_untracked();
  tracked.grad_untracked = g_u;
  tracked.hess_untracked = U;

  const gen::Transversality exact_t = leader_transversality_of(scene, s.q, s.qd, exact);  // no floor: unlifted
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(8, static_cast<int>(split.free.size()));
  for (int a = 0; a < static_cast<int>(split.related.size()); ++a) Z.row(split.related[a]) = -exact_t.X.v.row(a);
  for (int a = 0; a < static_cast<int>(split.free.size()); ++a) Z(split.free[a], a) = 1.0;
  const Eigen::MatrixXd exact_reduced = exact_t.T_q * Z;
  const double exact_smallest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (exact_reduced + exact_reduced.transpose())).eigenvalues()[0];
  ASSERT_LT(exact_smallest, -1.0);  // the made-up share makes a saddle of the exact index
  const gen::Transversality off = leader_transversality_of(scene, s.q, s.qd, tracked, HessianFloor{1e-300, 0.0, 0.0});
  EXPECT_NEAR(smallest_reduced_eigenvalue(off), gauss_newton_smallest, 1e-9);  // Gauss-Newton omits it
  EXPECT_EQ(off.floor_lift, 0.0);
  const double relative = 2.0;
  const gen::Transversality lifted = leader_transversality_of(scene, s.q, s.qd, tracked, HessianFloor{0.0, 0.0, relative});
  EXPECT_NEAR(smallest_reduced_eigenvalue(lifted), -relative * exact_smallest, 1e-9 * std::abs(exact_smallest));
  EXPECT_EQ(lifted.T, off.T);
  for (int c : split.related) EXPECT_EQ(lifted.T_q.col(c), off.T_q.col(c)) << "related column " << c;
  const gen::Transversality none = leader_transversality_of(scene, s.q, s.qd, plain, HessianFloor{0.0, 0.0, relative});
  EXPECT_EQ(none.floor_lift, 0.0);  // nothing untracked: saddle_relative alone leaves T_q exact
}

// The floor skips the eigenvalue solver for the exact reduced Hessian where its symmetric part is
// certainly positive definite (only a negative eigenvalue is read): the bound must then be below
// Eigen's smallest eigenvalue (it is det / (a + c) < det / lambda_max; 1e-6 relative for rounding:
// where the bound is given, det's relative rounding is below 2 eps (ac + b^2) / det < 4.4e-7, and
// the solver's error, a few eps of the size, is below 1e-6 of a bound above 1e-9 of it), never given for an indefinite or semidefinite matrix, and given for
// most well-conditioned positive definite ones (else the skip would never act). Seeded draws of
// non-symmetric 2 x 2 matrices M = S + K (S symmetric with eigenvalues of both signs, near zero
// and equal, K antisymmetric, which the symmetric part drops).
TEST(Derivatives, TheFloorsPositiveBoundIsBelowTheSmallestEigenvalue) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> angle(0.0, M_PI), skew(-5.0, 5.0), exponent(-12.0, 3.0);
  const std::array<double, 6> signs{1.0, 1.0, 1.0, -1.0, 0.0, 1e-14};  // second eigenvalue's sign or size
  int positive_definite = 0, bounded = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double l1 = std::pow(10.0, exponent(rng) * 0.2), l2 = signs[trial % 6] * std::pow(10.0, exponent(rng) * 0.2);
    const double t = angle(rng), c = std::cos(t), s = std::sin(t), k = skew(rng);
    Eigen::MatrixXd M(2, 2);
    M << c * c * l1 + s * s * l2, c * s * (l1 - l2) + k, c * s * (l1 - l2) - k, s * s * l1 + c * c * l2;
    const double smallest =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly).eigenvalues()[0];
    const double bound = gen::certain_positive_lower_bound_2x2(M);
    if (bound > 0.0) {
      ++bounded;
      EXPECT_GT(smallest, 0.0) << M;
      EXPECT_LE(bound, smallest * (1.0 + 1e-6)) << M;
    }
    if (l2 > 1e-3 * l1 && l1 > 1e-3 * l2 && l2 > 0.0) ++positive_definite;
    if (l2 <= 0.0) EXPECT_EQ(bound, 0.0) << M;
  }
  EXPECT_GT(positive_definite, 100);
  EXPECT_GE(bounded, positive_definite);  // every well-conditioned one, and some others
}

TEST(Derivatives, TransversalityJacobianAndDirectionalTerm) {
  const SceneModel scene = test::paper_scene();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const State s = random_state(scene.robots[0], rng);
    const gen::Transversality t = leader_transversality(scene, s.q, s.qd);
    ASSERT_EQ(t.T.size(), 2);
    for (int j = 0; j < 8; ++j) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(8);
      dq[j] = kStep1;
      const Eigen::VectorXd fd =
          (leader_transversality(scene, s.q + dq, s.qd).T - leader_transversality(scene, s.q - dq, s.qd).T) / (2 * kStep1);
      EXPECT_LT((t.T_q.col(j) - fd).norm(), kTol1 * (1 + fd.norm())) << "T_q column " << j;
    }
    EXPECT_LT((t.T_dot - t.T_q * s.qd).norm(), 1e-10 * (1 + t.T_dot.norm()));
    const Eigen::VectorXd d2 = (leader_transversality(scene, s.q + kStep2 * s.qd, s.qd).T - 2 * t.T +
                                leader_transversality(scene, s.q - kStep2 * s.qd, s.qd).T) /
                               (kStep2 * kStep2);
    EXPECT_LT((t.T_ddot - d2).norm(), kTol2 * (1 + d2.norm()));
  }
}

TEST(Derivatives, CoriolisTermsMatchChristoffelSymbolsOfM) {
  // F_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k for a frictionless robot.
  const SceneModel scene = test::paper_scene();
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const RobotModel& robot = scene.robots[trial % 2];
    const State s = random_state(robot, rng);
    dyn::RobotDynamics d, p, m;
    dyn::robot_dynamics(robot, scene.object, 0.5, s.q.data(), s.qd.data(), d);
    EXPECT_LT((d.M - d.M.transpose()).norm(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d.M).eigenvalues().minCoeff(), 0.0);
    std::vector<Eigen::MatrixXd> dM(8);
    for (int k = 0; k < 8; ++k) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(8);
      dq[k] = kStep1;
      const Eigen::VectorXd qp = s.q + dq, qm = s.q - dq;
      dyn::robot_dynamics(robot, scene.object, 0.5, qp.data(), s.qd.data(), p);
      dyn::robot_dynamics(robot, scene.object, 0.5, qm.data(), s.qd.data(), m);
      dM[k] = (p.M - m.M) / (2 * kStep1);
    }
    Eigen::VectorXd F = Eigen::VectorXd::Zero(8);
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        for (int k = 0; k < 8; ++k) F[i] += (dM[k](i, j) - 0.5 * dM[i](j, k)) * s.qd[j] * s.qd[k];
    EXPECT_LT((d.F - F).norm(), 1e-6 * (1 + F.norm()));
  }
}

}  // namespace
}  // namespace tandem
