// Collision penalties through the CollisionWorld interface, with the analytic sphere world:
// - the penalty gradient of the witness-point model equals the gradient of the true penalty
//   kappa(d(q) - delta) (for spheres the witness points' motion along nhat is exactly the centres'
//   motion, so the first derivative is exact; central differences, h = 1e-6, error ~1e-9);
// - in a plan, the penalties keep a link away from an obstacle it passes close to without them.

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "support/paper_system.hpp"
#include "generator/collision_penalty.hpp"
#include <tandem/collision/sphere_world.hpp>
#include <tandem/model/names.hpp>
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

/// The pillar scene with the map scenes' margin and weight (delta 0.04 m, rho_c 5) and the band
/// `epsilon_m`.
SceneModel scene_with_pillar_band(double epsilon_m) {
  SceneModel s = scene_with_pillar();
  s.collision.delta_m = 0.04;
  s.collision.epsilon_m = epsilon_m;
  s.collision.rho_c = 5.0;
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

using Shape = CollisionSettings::Shape;

CollisionSettings penalty_settings(Shape shape) {
  CollisionSettings c;
  c.epsilon_m = 0.2;
  c.rho_c = 5.0;
  c.shape = shape;
  return c;
}

TEST(CollisionPenalty, PenaltyShapesMatchTheirDerivatives) {
  // kappa', kappa'', kappa''' against central differences of the next lower derivative
  // (h = 1e-4 psi: truncation ~(h / psi)^2 = 1e-8 relative for the barrier's powers of 1/psi,
  // rounding ~1e-16 kappa / h; tolerance 1e-6 relative). psi from below the barrier's
  // continuation (0.002) to epsilon; above epsilon all is zero.
  for (Shape shape : {Shape::kQuadratic, Shape::kCubic, Shape::kBarrier, Shape::kCubicBarrier, Shape::kCubicC3}) {
    const CollisionSettings c = penalty_settings(shape);
    // (cubic-barrier: 0.049 and 0.051 on either side of its tail's start at eps / 4; cubic-c3:
    // 0.04 to 0.199 inside its blend over the outer 0.16, the cubic itself below.)
    for (double psi : {0.001, 0.0015, 0.02, 0.049, 0.051, 0.1, 0.15, 0.165, 0.18, 0.195, 0.199}) {
      // Relative: the barrier's derivatives scale with powers of 1/psi. cubic-c3: 1e-6, as its blend's
      // derivatives scale with powers of 1/w (kappa^(5) up to ~1e7 here: truncation ~h^2 / 6 of it).
      const double h = shape == Shape::kCubicC3 ? 1e-6 : 1e-4 * psi;
      const gen::PenaltyDerivatives k = gen::penalty_derivatives(c, psi), up = gen::penalty_derivatives(c, psi + h),
                                    down = gen::penalty_derivatives(c, psi - h);
      const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-6 * (1.0 + std::abs(b)); };
      EXPECT_TRUE(near(k.d1, (up.value - down.value) / (2 * h))) << penalty_shape_name(shape) << " psi " << psi;
      EXPECT_TRUE(near(k.d2, (up.d1 - down.d1) / (2 * h))) << penalty_shape_name(shape) << " psi " << psi;
      EXPECT_TRUE(near(k.d3, (up.d2 - down.d2) / (2 * h))) << penalty_shape_name(shape) << " psi " << psi;
      EXPECT_LT(k.d1, 0.0);
      EXPECT_GT(k.d2, 0.0) << "a convex penalty";
    }
    const gen::PenaltyDerivatives off = gen::penalty_derivatives(c, 0.2 + 1e-9);
    EXPECT_EQ(off.value, 0.0);
    EXPECT_EQ(off.d1, 0.0);
    // At epsilon: the quadratic is C1 (kappa'' jumps to 2 rho), the cubic and the barrier C2.
    const gen::PenaltyDerivatives on = gen::penalty_derivatives(c, 0.2 - 1e-9);
    EXPECT_NEAR(on.value, 0.0, 1e-12);
    EXPECT_NEAR(on.d1, 0.0, 1e-7);
    EXPECT_NEAR(on.d2, shape == Shape::kQuadratic ? 2.0 * c.rho_c : 0.0, 1e-6);
  }
  // cubic-c3: C3 at epsilon (the third derivative goes to 0 there, the cubic's is -6 rho / eps),
  // the cubic itself below eps - w (w = kC3Blend eps = 0.16 here) and C3 where the blend starts
  // (2e-9 apart: each difference ~2e-9 times the next derivative, the fourth at most
  // 16 * 6 rho / (eps w) = 1.5e4 here).
  const CollisionSettings c3 = penalty_settings(Shape::kCubicC3), cubic3 = penalty_settings(Shape::kCubic);
  EXPECT_NEAR(gen::penalty_derivatives(c3, 0.2 - 1e-9).d3, 0.0, 1e-3);
  EXPECT_NEAR(gen::penalty_derivatives(cubic3, 0.2 - 1e-9).d3, -6.0 * c3.rho_c / 0.2, 1e-6);
  const double start = 0.2 - gen::kC3Blend * 0.2;
  for (double psi : {start - 0.05, start - 1e-9}) {
    const gen::PenaltyDerivatives a = gen::penalty_derivatives(c3, psi), b = gen::penalty_derivatives(cubic3, psi);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.d3, b.d3);
  }
  const gen::PenaltyDerivatives in = gen::penalty_derivatives(c3, start + 1e-9), out = gen::penalty_derivatives(c3, start - 1e-9);
  EXPECT_NEAR(in.value, out.value, 1e-8);  // |kappa^(1)| 1.9, kappa^(2) 24, |kappa^(3)| 150 there
  EXPECT_NEAR(in.d1, out.d1, 1e-7);
  EXPECT_NEAR(in.d2, out.d2, 1e-6);
  EXPECT_NEAR(in.d3, out.d3, 1e-3);
  // The barrier's slope grows without bound towards contact (up to its continuation at
  // 0.01 epsilon); the cubic's stays below 3 rho epsilon.
  const CollisionSettings b = penalty_settings(Shape::kBarrier), cubic = penalty_settings(Shape::kCubic),
                          tail = penalty_settings(Shape::kCubicBarrier);
  EXPECT_GT(-gen::penalty_derivatives(b, 0.005).d1, 100.0 * -gen::penalty_derivatives(cubic, 0.005).d1);
  EXPECT_GT(-gen::penalty_derivatives(tail, 0.001).d1, 30.0 * -gen::penalty_derivatives(cubic, 0.001).d1);
  // cubic-barrier: the cubic itself down to eps / 4, and C2 where the tail starts.
  const gen::PenaltyDerivatives above = gen::penalty_derivatives(tail, 0.05 + 1e-9),
                                below = gen::penalty_derivatives(tail, 0.05 - 1e-9),
                                plain = gen::penalty_derivatives(cubic, 0.05 + 1e-9);
  // (2e-9 apart: each difference is ~2e-9 times the next derivative: |kappa'| 1.7, kappa'' 23,
  // |kappa'''| <= 750 there.)
  EXPECT_EQ(above.value, plain.value);
  EXPECT_NEAR(below.value, above.value, 1e-8);
  EXPECT_NEAR(below.d1, above.d1, 1e-7);
  EXPECT_NEAR(below.d2, above.d2, 1e-5);
}

/// A world that reports the pairs of one query of `inner` whatever the poses (or only its pair
/// `only_pair`): the penalty then evaluates its witness-point model d(q) (the witness fixed in the
/// bodies) at any q.
class FrozenWorld : public CollisionWorld {
 public:
  FrozenWorld(CollisionWorld& inner, const BodyPoses& poses, int only_pair = -1) : inner_(inner) {
    DistanceRequest r;
    r.all_pairs = true;
    inner.distances(poses, r, frozen_);
    if (only_pair >= 0) frozen_.pairs = {frozen_.pairs.at(only_pair)};
  }
  const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const override { return inner_.checked_pairs(); }
  void distances(const BodyPoses&, const DistanceRequest&, DistanceResult& out) override { out = frozen_; }

 private:
  CollisionWorld& inner_;
  DistanceResult frozen_;
};

TEST(CollisionPenalty, ModelHessianAndThirdDerivativeMatchFiniteDifferences) {
  // The index jet of the penalty composed by the chain rule (value, gradient, Hessian,
  // D^3[qd, qd, .]) against central differences of the model's own lower derivatives (the
  // witness fixed in its bodies: FrozenWorld; h = 1e-5, truncation ~1e-10, tolerance 1e-6
  // relative to the largest entry), for the three shapes, with the pillar beside the follower's
  // platform (a round body turning: its core point) and beside the leader's second link. Under
  // Gauss-Newton tracking the untracked parts are kappa' grad d and kappa' Hess d, so what the
  // Jacobian keeps, hess - hess_untracked = kappa'' grad d grad d^T = (kappa''/kappa'^2) g g^T,
  // is positive semi-definite of rank one.
  SceneModel s = scene_with_pillar_band(0.2);
  Eigen::VectorXd q(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  const Eigen::Vector3d pillars[2] = {{1.224, -1.07, 0.5}, {0.6, 2.0, 0.5}};
  Eigen::VectorXd qd(8);
  qd << 0.1, -0.05, 0.3, 0.2, -0.1, 0.4, -0.3, 0.2;
  for (Shape shape : {Shape::kQuadratic, Shape::kCubic, Shape::kBarrier, Shape::kCubicBarrier, Shape::kCubicC3}) {
    s.collision.shape = shape;
    for (int robot = 0; robot < 2; ++robot) {
      SphereCollisionWorld spheres = make_world(pillars[robot]);
      FrozenWorld world(spheres, gen::compute_body_poses(s, q, robot));
      gen::CollisionPenalty penalty(s, &world);
      penalty.update(q);
      gen::BlockLayout layout = {-1, -1};
      layout[robot] = 0;
      const Eigen::VectorXd qi = q.segment(8 * robot, 8);
      auto jet_at = [&](const Eigen::VectorXd& x) {
        gen::IndexJet jet;
        jet.reset(8);
        penalty.add_to_index(layout, robot, x, qd, q, jet);
        return jet;
      };
      const gen::IndexJet jet = jet_at(qi);
      ASSERT_GT(jet.value, 0.0) << "the pair is within the activation band";
      const double h = 1e-5;
      const auto near = [](double a, double b, double scale) { return std::abs(a - b) <= 1e-6 * (1.0 + scale); };
      const double hess_scale = jet.hess.cwiseAbs().maxCoeff();
      for (int j = 0; j < 8; ++j) {
        Eigen::VectorXd dq = Eigen::VectorXd::Zero(8);
        dq[j] = h;
        const gen::IndexJet up = jet_at(qi + dq), down = jet_at(qi - dq);
        EXPECT_TRUE(near(jet.grad[j], (up.value - down.value) / (2 * h), jet.grad.cwiseAbs().maxCoeff()))
            << penalty_shape_name(shape) << " robot " << robot << " coordinate " << j;
        for (int i = 0; i < 8; ++i)
          EXPECT_TRUE(near(jet.hess(i, j), (up.grad[i] - down.grad[i]) / (2 * h), hess_scale))
              << penalty_shape_name(shape) << " robot " << robot << " H(" << i << ", " << j << ")";
      }
      double closest = std::numeric_limits<double>::infinity();  // the one pair within the band
      for (const PairDistance& p : penalty.active_pairs()) closest = std::min(closest, p.distance_m);
      const gen::PenaltyDerivatives k = gen::penalty_derivatives(s.collision, closest - s.collision.delta_m);
      // D^3 against the differences of the Hessian along qd, under both trackings (Gauss-Newton
      // changes the Jacobian of T, not D^2 T).
      const gen::IndexJet ahead = jet_at(qi + h * qd), behind = jet_at(qi - h * qd);
      const Eigen::VectorXd third_fd = (ahead.hess - behind.hess) * qd / (2 * h);
      SceneModel exact_scene = s;
      exact_scene.collision.tracking = CollisionSettings::Tracking::kExact;
      gen::CollisionPenalty exact_penalty(exact_scene, &world);
      exact_penalty.update(q);
      gen::IndexJet exact_jet;
      exact_jet.reset(8);
      exact_penalty.add_to_index(layout, robot, qi, qd, q, exact_jet);
      for (int i = 0; i < 8; ++i) {
        EXPECT_TRUE(near(exact_jet.third[i], third_fd[i], third_fd.cwiseAbs().maxCoeff()))
            << penalty_shape_name(shape) << " robot " << robot << " exact third " << i;
        EXPECT_TRUE(near(jet.third[i], third_fd[i], third_fd.cwiseAbs().maxCoeff()))
            << penalty_shape_name(shape) << " robot " << robot << " Gauss-Newton third " << i;
      }
      // Gauss-Newton tracking: the whole penalty gradient is untracked, and what the Jacobian
      // keeps of the Hessian is the rank-one kappa'' grad d grad d^T.
      ASSERT_TRUE(jet.has_untracked);
      EXPECT_LT((jet.grad_untracked - jet.grad).norm(), 1e-12 * (1.0 + jet.grad.norm()));
      const Eigen::MatrixXd kept = jet.hess - jet.hess_untracked;
      const Eigen::MatrixXd rank_one = (k.d2 / (k.d1 * k.d1)) * jet.grad * jet.grad.transpose();
      EXPECT_LT((kept - rank_one).norm(), 1e-9 * (1.0 + kept.norm())) << penalty_shape_name(shape) << " robot " << robot;
    }
  }
  // Turning the follower's round platform about its centre does not change d (its core point is
  // the sphere's centre on the heading axis): the heading entries of the model's gradient and
  // Hessian vanish. With the witness on the sphere's surface instead, d'' = +r in the heading
  // (docs/design.md, "Why penalties folded the generator").
  s.collision.shape = Shape::kCubic;
  SphereCollisionWorld spheres = make_world(pillars[1]);
  gen::CollisionPenalty penalty(s, &spheres);
  penalty.update(q);
  gen::IndexJet jet;
  jet.reset(8);
  penalty.add_to_index({-1, 0}, 1, q.segment(8, 8), qd, q, jet);
  ASSERT_GT(jet.value, 0.0);
  EXPECT_NEAR(jet.grad[2], 0.0, 1e-12);
  EXPECT_NEAR(jet.hess(2, 2), 0.0, 1e-12);
}

// collision.fade_in_s: the penalties times the quintic ramp r(t) near the start. With the witness
// fixed in its bodies (FrozenWorld) the ramped jet is a smooth function of (q, t): its gradient
// and Hessian at fixed t against differences of the value and gradient (h = 1e-5, truncation
// ~1e-10), and along the motion (q + h qd, t + h) the gradient's first difference against
// H qd + grad_rate and its second difference (h = 1e-4: truncation ~1e-8, round-off ~1e-8)
// against `third`, which carries 2 r' H qd + r'' g; tolerance 1e-6 relative to the largest entry.
// The untracked parts and the floor's curvature scale with r; past the ramp the jet is the
// unramped one bit for bit.
TEST(CollisionPenalty, PenaltiesFadedInAtTheStartCarryTheRampsTimeDerivatives) {
  SceneModel s = scene_with_pillar_band(0.2);
  s.collision.shape = Shape::kCubic;
  s.collision.fade_in_s = 1.5;
  Eigen::VectorXd q(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  Eigen::VectorXd qd(8);
  qd << 0.1, -0.05, 0.3, 0.2, -0.1, 0.4, -0.3, 0.2;
  SphereCollisionWorld spheres = make_world({1.224, -1.07, 0.5});
  FrozenWorld world(spheres, gen::compute_body_poses(s, q, 0));
  gen::CollisionPenalty penalty(s, &world);
  penalty.update(q);
  const gen::BlockLayout layout = {0, -1};
  const Eigen::VectorXd qi = q.segment(0, 8);
  auto jet_at = [&](const Eigen::VectorXd& x, double t) {
    gen::IndexJet jet;
    jet.reset(8);
    penalty.add_to_index(layout, 0, x, qd, q, t, jet);
    return jet;
  };
  gen::IndexJet full;
  full.reset(8);
  penalty.add_to_index(layout, 0, qi, qd, q, full);
  ASSERT_GT(full.value, 0.0) << "the pair is within the activation band";
  const auto near = [](double a, double b, double scale) { return std::abs(a - b) <= 1e-6 * (1.0 + scale); };
  for (double t : {0.2, 0.75, 1.3}) {
    const gen::IndexJet jet = jet_at(qi, t);
    const gen::TimeRamp r = gen::quintic_ramp(1.5, t);
    ASSERT_TRUE(jet.has_rate && jet.has_untracked && jet.has_penalty_curvature);
    EXPECT_NEAR(jet.value, r.value * full.value, 1e-15);
    EXPECT_LT((jet.hess_untracked - r.value * full.hess_untracked).norm(), 1e-14 * (1.0 + full.hess_untracked.norm()));
    EXPECT_LT((jet.hess_penalty_curvature - r.value * full.hess_penalty_curvature).norm(),
              1e-14 * (1.0 + full.hess_penalty_curvature.norm()));
    const double h = 1e-5, h2 = 1e-4;
    const double hess_scale = jet.hess.cwiseAbs().maxCoeff();
    for (int j = 0; j < 8; ++j) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(8);
      dq[j] = h;
      const gen::IndexJet up = jet_at(qi + dq, t), down = jet_at(qi - dq, t);
      EXPECT_TRUE(near(jet.grad[j], (up.value - down.value) / (2 * h), jet.grad.cwiseAbs().maxCoeff())) << t << " " << j;
      for (int i = 0; i < 8; ++i)
        EXPECT_TRUE(near(jet.hess(i, j), (up.grad[i] - down.grad[i]) / (2 * h), hess_scale)) << t << " H " << i << j;
    }
    const Eigen::VectorXd rate_fd = (jet_at(qi + h * qd, t + h).grad - jet_at(qi - h * qd, t - h).grad) / (2 * h);
    const Eigen::VectorXd rate = jet.hess * qd + jet.grad_rate;
    const Eigen::VectorXd third_fd =
        (jet_at(qi + h2 * qd, t + h2).grad - 2 * jet.grad + jet_at(qi - h2 * qd, t - h2).grad) / (h2 * h2);
    for (int i = 0; i < 8; ++i) {
      EXPECT_TRUE(near(rate[i], rate_fd[i], rate_fd.cwiseAbs().maxCoeff())) << t << " rate " << i;
      EXPECT_TRUE(near(jet.third[i], third_fd[i], third_fd.cwiseAbs().maxCoeff())) << t << " third " << i;
    }
    EXPECT_GT(jet.grad_rate.norm(), 1e-3 * full.grad.norm()) << "the ramp is active at " << t;
  }
  const gen::IndexJet past = jet_at(qi, 1.5);
  EXPECT_EQ(past.value, full.value);
  EXPECT_EQ(past.grad, full.grad);
  EXPECT_FALSE(past.has_rate);
  EXPECT_EQ(jet_at(qi, 0.0).value, 0.0);  // nothing at the start
}

TEST(CollisionPenalty, ExactTrackingLeavesNothingUntracked) {
  SceneModel s = scene_with_pillar();
  s.collision.tracking = CollisionSettings::Tracking::kExact;
  Eigen::VectorXd q(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  SphereCollisionWorld world = make_world({0.6, 2.0, 0.5});
  gen::CollisionPenalty penalty(s, &world);
  penalty.update(q);
  gen::IndexJet jet;
  jet.reset(8);
  penalty.add_to_index({-1, 0}, 1, q.segment(8, 8), Eigen::VectorXd::Zero(8), q, jet);
  EXPECT_GT(jet.value, 0.0);
  EXPECT_FALSE(jet.has_untracked);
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

namespace tandem {
namespace {

TEST(CollisionPenalty, TheFloorScaleCountsCurvatureUpToTheCubicsLargest) {
  // The scale of the reduced Hessian's floor (IndexJet::hess_penalty_curvature) is
  // min(kappa'', kFloorCurvatureCap rho_c) grad d grad d^T (docs/design.md, "The reduced Hessian's
  // floor"): the whole Gauss-Newton curvature for the cubic at psi >= 0 (its kappa'' <= 6 rho_c
  // there), capped inside cubic-barrier's tail, where kappa'' grows without bound. The pillar
  // beside the follower's round platform is placed so that psi = 0.01 m (tail: 0.05 m).
  // Tolerance 1e-9 relative: both sides are the same rank-one product, rounded differently.
  SceneModel s = scene_with_pillar_band(0.2);
  Eigen::VectorXd q(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  Eigen::Vector3d pillar{0.6, 2.0, 0.5};
  {  // move the pillar along the pair's normal to psi = 0.01 m
    SphereCollisionWorld spheres = make_world(pillar);
    gen::CollisionPenalty penalty(s, &spheres);
    penalty.update(q);
    for (const PairDistance& p : penalty.active_pairs())
      if (p.a == kFollowerPlatform || p.b == kFollowerPlatform) {
        const double sign = p.a == kFollowerPlatform ? 1.0 : -1.0;  // nhat points from a to b
        pillar -= sign * (p.distance_m - s.collision.delta_m - 0.01) * p.nhat_AB_W;
      }
  }
  SphereCollisionWorld spheres = make_world(pillar);
  for (Shape shape : {Shape::kCubic, Shape::kCubicBarrier}) {
    s.collision.shape = shape;
    gen::CollisionPenalty penalty(s, &spheres);
    penalty.update(q);
    double psi = std::numeric_limits<double>::infinity();
    for (const PairDistance& p : penalty.active_pairs())
      if (p.a == kFollowerPlatform || p.b == kFollowerPlatform) psi = p.distance_m - s.collision.delta_m;
    ASSERT_NEAR(psi, 0.01, 1e-9);
    gen::IndexJet jet;
    jet.reset(8);
    penalty.add_to_index({-1, 0}, 1, q.segment(8, 8), Eigen::VectorXd::Zero(8), q, jet);
    ASSERT_TRUE(jet.has_penalty_curvature);
    const gen::PenaltyDerivatives k = gen::penalty_derivatives(s.collision, psi);
    const Eigen::MatrixXd g_gT = jet.grad * jet.grad.transpose() / (k.d1 * k.d1);  // grad d grad d^T
    const double counted = std::min(k.d2, gen::kFloorCurvatureCap * s.collision.rho_c);
    EXPECT_LT((jet.hess_penalty_curvature - counted * g_gT).norm(), 1e-9 * jet.hess_penalty_curvature.norm())
        << penalty_shape_name(shape);
    if (shape == Shape::kCubic) {
      EXPECT_EQ(counted, k.d2);  // the cubic is counted whole
    } else {
      EXPECT_GT(k.d2, 10.0 * counted);  // the barrier's tail is not
    }
  }
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

TEST(CollisionPenalty, ClosedFormPairJetsMatchTheTruePenaltyAndFiniteDifferences) {
  // add_to_index writes each pair's jet in closed form (generator/chain_linear_form.hpp). Six pairs, all in the band (epsilon 4 m): two on the leader alone (its second
  // link and its platform against a pillar), a link against the object, two between the robots
  // and the follower's platform against the pillar. In the centralized block (both robots move)
  // and in the follower's block (the leader frozen, the object moving with the follower):
  // - its value is the true penalty of the block's pairs and its gradient that penalty's central
  //   differences (h = 1e-6; the witness model's first derivative is exact for spheres);
  // - the jet equals the sum of the jets of the pairs taken one at a time (1e-12 relative: the
  //   same sums, rounded in another order);
  // - gradient, Hessian and D^3[qd, qd, .] against central differences of the model's lower
  //   derivatives (FrozenWorld; h = 1e-5, truncation ~1e-10; 1e-6 relative to the largest entry).
  SceneModel s = scene_with_pillar_band(4.0);
  s.collision.shape = Shape::kCubic;
  // A grasp turned off the paper's 0 and pi and off the beam's axis, so that every term of the
  // object's placement counts (the penalty does not need the closed chain).
  s.robots[1].grasp.phi_rad = 2.8;
  s.robots[1].grasp.y_m = 0.05;
  const BodyId leader_platform{BodyId::Kind::kPlatform, 0, -1}, leader_link1{BodyId::Kind::kLink, 0, 0},
      follower_link2{BodyId::Kind::kLink, 1, 1}, object{BodyId::Kind::kObject, -1, -1};
  SphereCollisionWorld spheres({{kLeaderLink2, {{0.25, 0, 0}}, {0.05}},
                                {leader_link1, {{0.2, 0.02, 0}}, {0.04}},
                                {leader_platform, {{0.1, 0, 0.15}}, {0.3}},
                                {kFollowerPlatform, {{0, 0, 0.15}}, {0.3}},
                                {follower_link2, {{0.2, -0.03, 0}}, {0.05}},
                                {object, {{0.3, 0.1, 0}}, {0.1}},
                                {kPillar, {{1.224, -1.07, 0.5}}, {0.2}}},
                               {{kLeaderLink2, kPillar}, {leader_platform, kPillar}, {leader_link1, object},
                                {kLeaderLink2, kFollowerPlatform}, {follower_link2, object}, {kFollowerPlatform, kPillar}});
  Eigen::VectorXd q(16), qd(16);
  q << s.robots[0].initial_q, s.robots[1].initial_q;
  qd << 0.1, -0.05, 0.3, 0.2, -0.1, 0.4, -0.3, 0.2, -0.2, 0.15, -0.25, 0.1, 0.3, -0.2, 0.35, -0.1;
  struct Block {
    gen::BlockLayout layout;
    int object_robot, offset, size;
  };
  for (const Block& block : {Block{{0, 8}, 0, 0, 16}, Block{{-1, 0}, 1, 8, 8}}) {
    const int n = block.size;
    const Eigen::VectorXd q_block = q.segment(block.offset, n), qd_block = qd.segment(block.offset, n);
    const BodyPoses poses = gen::compute_body_poses(s, q, block.object_robot);
    auto jet_at = [&](CollisionWorld& world, const Eigen::VectorXd& x) {
      gen::CollisionPenalty penalty(s, &world);
      penalty.update(q);
      gen::IndexJet jet;
      jet.reset(n);
      penalty.add_to_index(block.layout, block.object_robot, x, qd_block, q, jet);
      return jet;
    };
    FrozenWorld world(spheres, poses);
    {
      gen::CollisionPenalty penalty(s, &world);
      penalty.update(q);
      ASSERT_EQ(penalty.active_pairs().size(), 6u);
      for (const PairDistance& p : penalty.active_pairs())
        ASSERT_LT(p.distance_m - s.collision.delta_m, s.collision.epsilon_m) << body_name(s, p.a) << " - " << body_name(s, p.b);
    }
    const gen::IndexJet jet = jet_at(world, q_block);
    auto true_block_penalty = [&](const Eigen::VectorXd& x_block) {  // the pairs with a platform or link of the block
      Eigen::VectorXd x = q;
      x.segment(block.offset, n) = x_block;
      DistanceRequest all;
      all.all_pairs = true;
      DistanceResult d;
      spheres.distances(gen::compute_body_poses(s, x, block.object_robot), all, d);
      double k = 0.0;
      for (const PairDistance& p : d.pairs)
        for (const BodyId& b : {p.a, p.b})
          if (b.kind != BodyId::Kind::kObject && !b.is_static() && block.layout[b.robot] >= 0) {
            k += gen::penalty_derivatives(s.collision, p.distance_m - s.collision.delta_m).value;
            break;
          }
      return k;
    };
    EXPECT_NEAR(jet.value, true_block_penalty(q_block), 1e-12 * jet.value) << "block of " << n;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
      dq[j] = 1e-6;
      const double fd = (true_block_penalty(q_block + dq) - true_block_penalty(q_block - dq)) / 2e-6;
      EXPECT_NEAR(jet.grad[j], fd, 1e-6 * (1.0 + jet.grad.cwiseAbs().maxCoeff())) << "block of " << n << ", " << j;
    }
    gen::IndexJet sum;
    sum.reset(n);
    for (int i = 0; i < 6; ++i) {
      FrozenWorld one(spheres, poses, i);
      const gen::IndexJet part = jet_at(one, q_block);
      sum.value += part.value;
      sum.grad += part.grad;
      sum.hess += part.hess;
      sum.third += part.third;
    }
    EXPECT_NEAR(jet.value, sum.value, 1e-12 * std::abs(sum.value)) << "block of " << n;
    EXPECT_LT((jet.grad - sum.grad).norm(), 1e-12 * sum.grad.norm()) << "block of " << n;
    EXPECT_LT((jet.hess - sum.hess).norm(), 1e-12 * sum.hess.norm()) << "block of " << n;
    EXPECT_LT((jet.third - sum.third).norm(), 1e-12 * sum.third.norm()) << "block of " << n;

    const double h = 1e-5;
    const auto near = [](double a, double b, double scale) { return std::abs(a - b) <= 1e-6 * (1.0 + scale); };
    const double grad_scale = jet.grad.cwiseAbs().maxCoeff(), hess_scale = jet.hess.cwiseAbs().maxCoeff();
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
      dq[j] = h;
      const gen::IndexJet up = jet_at(world, q_block + dq), down = jet_at(world, q_block - dq);
      EXPECT_TRUE(near(jet.grad[j], (up.value - down.value) / (2 * h), grad_scale)) << "block of " << n << ", " << j;
      for (int i = 0; i < n; ++i)
        EXPECT_TRUE(near(jet.hess(i, j), (up.grad[i] - down.grad[i]) / (2 * h), hess_scale))
            << "block of " << n << ", H(" << i << ", " << j << ")";
    }
    const Eigen::VectorXd third_fd =
        (jet_at(world, q_block + h * qd_block).hess - jet_at(world, q_block - h * qd_block).hess) * qd_block / (2 * h);
    for (int k = 0; k < n; ++k)
      EXPECT_TRUE(near(jet.third[k], third_fd[k], third_fd.cwiseAbs().maxCoeff())) << "block of " << n << ", third " << k;
    // Both robots' coordinates couple in the centralized block (the pairs between them).
    if (n == 16) EXPECT_GT(jet.hess.block(0, 8, 8, 8).cwiseAbs().maxCoeff(), 1e-3 * hess_scale);
  }
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

// compute_body_poses writes each planar rotation directly (the penalties' jets and the world's
// queries take these poses): the same bits as Eigen::AngleAxisd(heading, UnitZ).toRotationMatrix(),
// which it replaced, over seeded headings of every magnitude (a pose that moved by one bit would
// move the plans), and the pose's bottom row and the heights exact.
TEST(CollisionPenalty, BodyPosesHaveTheBitsOfTheAngleAxisRotation) {
  const SceneModel s = scene_with_pillar();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto bits_equal = [](const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * 16) == 0;
  };
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(16);
    q << s.robots[0].initial_q, s.robots[1].initial_q;
    const double scale = trial % 4 == 0 ? 1e-9 : trial % 4 == 1 ? 1.0 : trial % 4 == 2 ? 4.0 : 1e3;
    for (int i = 0; i < 16; ++i) q[i] += scale * u(rng);
    if (trial == 0) q[kin::kTheta] = 0.0;
    if (trial == 1) q[kin::kTheta] = -0.0;
    const BodyPoses poses = gen::compute_body_poses(s, q, trial % 2);
    for (int r = 0; r < 2; ++r) {
      const auto f = kin::chain_frames(s.robots[r], q.data() + s.coordinate_offset(r));
      const auto reference = [](double x, double y, double heading, double z) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        X.translation() << x, y, z;
        return X;
      };
      EXPECT_TRUE(bits_equal(poses.X_WP[r].matrix(),
                             reference(f.platform.origin.x, f.platform.origin.y, f.platform.heading, 0.0).matrix()))
          << "trial " << trial << " robot " << r;
      for (int k = 0; k < s.robots[r].joint_count(); ++k)
        EXPECT_TRUE(bits_equal(poses.X_WL[r][k].matrix(),
                               reference(f.link[k].origin.x, f.link[k].origin.y, f.link[k].heading,
                                         s.robots[r].arm.plane_height_m)
                                   .matrix()))
            << "trial " << trial << " robot " << r << " link " << k;
      if (r == trial % 2)
        EXPECT_TRUE(bits_equal(poses.X_WO.matrix(), reference(f.object.origin.x, f.object.origin.y, f.object.heading,
                                                              s.object.plane_height_m)
                                                        .matrix()))
            << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace tandem
