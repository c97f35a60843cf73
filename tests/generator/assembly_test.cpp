// The one block assembly of both generators, checked from the outside: at a seeded state
// (q, qd) the computed acceleration qdd must satisfy every row of E, and the bias terms the
// assembly computes must be what E does along the motion. Along the path
//   q(tau) = q + tau qd + tau^2/2 qdd,  qd(tau) = qd + tau qdd,  t(tau) = t + tau
// (whose first two derivatives at tau = 0 are those of the trajectory) the error measure of
// every block, re-evaluated by the generator, gives by central differences (step h):
//   dE^I/dtau            = E1_dot                           (the rate rows)
//   d2E^I/dtau2          = E1_q qdd + E1_bias               (the bias = D^2 E^I[qd, qd] - targets)
//   d2E^I/dtau2          = -(Lambda_V E1_dot + Lambda_L E1)  (task and transversality rows hold)
//   d(A qd)/dtau         = A qdd + E2_bias,  = -Lambda_II E2 (nonholonomic rows hold)
// over {leader-follower, centralized} x {no world, the analytic sphere world} x {2, 3 robots}
// x {the goal at rest, a moving reference}.
//
// Collision penalties use the witness-point model (witness points fixed in their bodies at the
// query), so the sphere world is wrapped in FrozenWitnessWorld, which keeps the first query's
// witness points and normals: along tau the penalty is then exactly the model the assembly
// differentiates. The pairs are robot-obstacle only: leader-follower neglects by design how a
// robot's index moves with the other (frozen) robots (docs/design.md, "Choices").
//
// Tolerance: the central differences err by h^2/6 |E'''| and h^2/12 |E''''| plus rounding
// eps |E| / h^2. Measured: 6.6e-4 at h = 1e-3 and 1.4e-5 at h = 1e-4 (the h^2 law: truncation;
// rounding is ~1e-7), on terms of size 1 to 6. With h = 1e-4 the checks allow 1e-4 relative to
// the size of the terms compared (1 + their largest magnitude): 7x the worst case measured,
// while a wrong or missing bias term errs by the term itself (order 1).

#include <gtest/gtest.h>

#include <random>

#include "support/paper_system.hpp"
#include "generator/block.hpp"
#include "generator/generator.hpp"
#include "kinematics/planar_kinematics.hpp"
#include <tandem/collision/sphere_world.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

/// Keeps the witness points (in their bodies) and normals of the first query of every pair and
/// reports d = nhat . (p_WB - p_WA) for them afterwards: the penalty's local model, exactly.
class FrozenWitnessWorld final : public CollisionWorld {
 public:
  explicit FrozenWitnessWorld(CollisionWorld& inner) : inner_(inner) {}
  const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const override { return inner_.checked_pairs(); }
  void distances(const BodyPoses& poses, const DistanceRequest& request, DistanceResult& result) override {
    if (frozen_.empty()) {
      inner_.distances(poses, request, result);
      // The core points under the witnesses (a sphere's centre) are what the penalty fixes.
      for (const PairDistance& p : result.pairs)
        frozen_.push_back({p, local(poses, p.a, p.p_WA - p.round_a_m * p.nhat_AB_W),
                           local(poses, p.b, p.p_WB + p.round_b_m * p.nhat_AB_W)});
      return;
    }
    result.pairs.clear();
    for (const Frozen& f : frozen_) {
      PairDistance p = f.pair;
      p.p_WA = world(poses, p.a, f.p_A) + p.round_a_m * p.nhat_AB_W;
      p.p_WB = world(poses, p.b, f.p_B) - p.round_b_m * p.nhat_AB_W;
      p.distance_m = p.nhat_AB_W.dot(p.p_WB - p.p_WA);
      result.pairs.push_back(p);
    }
  }

 private:
  struct Frozen {
    PairDistance pair;
    Eigen::Vector3d p_A, p_B;  // in the bodies' frames (static bodies: world)
  };
  static Eigen::Vector3d local(const BodyPoses& poses, const BodyId& b, const Eigen::Vector3d& p_W) {
    return b.is_static() ? p_W : Eigen::Vector3d(poses.pose(b).inverse() * p_W);
  }
  static Eigen::Vector3d world(const BodyPoses& poses, const BodyId& b, const Eigen::Vector3d& p) {
    return b.is_static() ? p : Eigen::Vector3d(poses.pose(b) * p);
  }
  CollisionWorld& inner_;
  std::vector<Frozen> frozen_;
};

/// p_d(t): the straight line from the start pose to the goal with the quintic time law
/// s(t/T) = 10 u^3 - 15 u^4 + 6 u^5 (at rest at both ends), T = 10 s.
class QuinticLine final : public ObjectReference {
 public:
  QuinticLine(const Eigen::Vector3d& from, const Eigen::Vector3d& to) : from_(from), to_(to) {}
  ReferenceSample at(double t) const override {
    const double u = std::clamp(t / kT, 0.0, 1.0);
    const double s = u * u * u * (10 - 15 * u + 6 * u * u), ds = 30 * u * u * (1 - u) * (1 - u) / kT,
                 dds = 60 * u * (1 - u) * (1 - 2 * u) / (kT * kT);
    return {from_ + s * (to_ - from_), ds * (to_ - from_), dds * (to_ - from_)};
  }
  double arrival_time_s() const override { return kT; }

 private:
  static constexpr double kT = 10.0;
  Eigen::Vector3d from_, to_;
};

/// A third robot holding the paper's beam at its start pose, from the side (grasp turned by
/// pi/2), its platform placed so that its virtual end-effector is the object's start pose.
RobotModel side_robot(const SceneModel& s, const Eigen::Vector3d& p0) {
  RobotModel r = s.robots[1];
  r.name = "helper";
  r.grasp = {0.6, 0.0, M_PI / 2};
  r.initial_q.setZero(8);
  r.initial_q.tail(3) << 0, M_PI / 4, M_PI / 4;
  r.initial_q[kin::kTheta] = p0[2] - M_PI / 2 - r.grasp.phi_rad;
  const Eigen::Vector3d at_origin = kin::object_pose(r, r.initial_q.data());
  r.initial_q[kin::kX] = p0[0] - at_origin[0];
  r.initial_q[kin::kY] = p0[1] - at_origin[1];
  return r;
}

struct Case {
  Method method;
  bool sphere_world;
  int robots;
  bool moving_reference;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  return std::string(c.method == Method::kLeaderFollower ? "LeaderFollower" : "Centralized") +
         (c.sphere_world ? "_Spheres" : "_NoWorld") + "_" + std::to_string(c.robots) + "Robots" +
         (c.moving_reference ? "_MovingReference" : "_GoalAtRest");
}

/// Every block's E^I and E^II = A qd at one evaluation.
struct BlockErrors {
  std::vector<Eigen::VectorXd> E1, E2;
};

BlockErrors errors_at(gen::Generator& g, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Eigen::VectorXd qdd;
  g.acceleration(t, q, qd, qdd);
  BlockErrors e;
  for (const gen::GeneratorBlock& b : g.blocks()) {
    e.E1.push_back(b.error().E1);
    e.E2.push_back(b.error().E2);
  }
  return e;
}

double scale(std::initializer_list<Eigen::VectorXd> terms) {
  double s = 1.0;
  for (const auto& v : terms) s = std::max(s, v.cwiseAbs().maxCoeff());
  return s;
}

class Assembly : public testing::TestWithParam<Case> {};

TEST_P(Assembly, AccelerationSatisfiesEveryRowAndBiasesMatchSecondDifferences) {
  const Case c = GetParam();
  SceneModel scene = test::paper_scene(c.method);
  const Eigen::Vector3d p0 = *scene.task.expected_start;
  if (c.robots == 3) scene.robots.push_back(side_robot(scene, p0));
  // Spheres: a pillar 0.1 m beside the leader's second link and one beside the follower's
  // platform at the start, both within the activation band (delta 0.05, epsilon 0.3).
  const BodyId link2{BodyId::Kind::kLink, 0, 1}, platform{BodyId::Kind::kPlatform, 1, -1};
  const BodyId pillar_a{BodyId::Kind::kObstacle, -1, 0}, pillar_b{BodyId::Kind::kObstacle, -1, 1};
  SphereCollisionWorld spheres({{link2, {{0.25, 0, 0}}, {0.05}},
                                {platform, {{0, 0, 0.15}}, {0.3}},
                                {pillar_a, {{1.224, -1.07, 0.5}}, {0.2}},
                                {pillar_b, {{0.6, 2.0, 0.5}}, {0.2}}},
                               {{link2, pillar_a}, {platform, pillar_b}});
  FrozenWitnessWorld world(spheres);
  if (c.sphere_world) {
    scene.collision = {true, 0.05, 0.3, 10.0, CollisionSettings::Shape::kCubic, {}, {}};
    // Every row of E^I holds exactly with the penalties' whole second derivative in EE; the
    // default Gauss-Newton tracking perturbs the transversality rows on purpose (docs/design.md,
    // "Why penalties folded the generator").
    scene.collision.tracking = CollisionSettings::Tracking::kExact;
    scene.obstacles.resize(2);
    scene.obstacles[0].name = "pillar_a";
    scene.obstacles[1].name = "pillar_b";
  }
  const QuinticLine reference(p0, scene.task.goal);
  auto g = gen::make_generator(scene, c.sphere_world ? &world : nullptr, c.moving_reference ? &reference : nullptr);

  std::mt19937 rng(20261216);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::VectorXd q = consistent_start(scene), qd(q.size());
  for (int i = 0; i < q.size(); ++i) qd[i] = noise(rng);
  const double t = 2.0, h = 1e-4;
  Eigen::VectorXd qdd;
  gen::GeneratorDiagnostics diag;
  g->acceleration(t, q, qd, qdd, &diag);
  if (c.sphere_world) ASSERT_EQ(world.checked_pairs().size(), 2u);
  // last_diagnostics reads what the evaluation filled, without evaluating again (the 100 Hz
  // samples take the step ends' diagnostics so, closest pair included): equal, not close.
  const gen::GeneratorDiagnostics last = g->last_diagnostics();
  EXPECT_EQ(last.condition_E, diag.condition_E);
  EXPECT_EQ(last.condition_JR, diag.condition_JR);
  EXPECT_EQ(last.floor_lift, diag.floor_lift);
  EXPECT_EQ(last.collision_pairs_active, diag.collision_pairs_active);
  EXPECT_EQ(last.min_distance_m, diag.min_distance_m);
  EXPECT_EQ(diag.collision_pairs_active, c.sphere_world ? 2 : 0);
  std::vector<gen::ErrorMeasure> e;
  std::vector<gen::Gains> gains;
  std::vector<int> offset, size;
  for (const gen::GeneratorBlock& b : g->blocks()) {
    e.push_back(b.error());
    gains.push_back(b.gains());
    offset.push_back(b.offset());
    size.push_back(b.size());
  }
  const auto path = [&](double tau, Eigen::VectorXd& qt, Eigen::VectorXd& qdt) {
    qt = q + tau * qd + 0.5 * tau * tau * qdd;
    qdt = qd + tau * qdd;
  };
  Eigen::VectorXd qp, qdp, qm, qdm;
  path(h, qp, qdp);
  path(-h, qm, qdm);
  const BlockErrors plus = errors_at(*g, t + h, qp, qdp), minus = errors_at(*g, t - h, qm, qdm);
  for (size_t k = 0; k < e.size(); ++k) {
    SCOPED_TRACE("block " + std::to_string(k));
    const Eigen::VectorXd qdd_k = qdd.segment(offset[k], size[k]);
    const Eigen::VectorXd d1 = (plus.E1[k] - minus.E1[k]) / (2 * h);
    const Eigen::VectorXd d2 = (plus.E1[k] - 2 * e[k].E1 + minus.E1[k]) / (h * h);
    const Eigen::VectorXd Eq_qdd = e[k].E1_q * qdd_k;
    const Eigen::VectorXd held = gains[k].V.cwiseProduct(e[k].E1_dot) + gains[k].L.cwiseProduct(e[k].E1);
    EXPECT_LT((d1 - e[k].E1_dot).cwiseAbs().maxCoeff(), 1e-4 * scale({d1, e[k].E1_dot})) << "rate rows";
    EXPECT_LT((d2 - Eq_qdd - e[k].E1_bias).cwiseAbs().maxCoeff(), 1e-4 * scale({d2, Eq_qdd, e[k].E1_bias}))
        << "bias of E^I";
    EXPECT_LT((d2 + held).cwiseAbs().maxCoeff(), 1e-4 * scale({d2, held})) << "rows of E^I";
    const Eigen::VectorXd e2_rate = (plus.E2[k] - minus.E2[k]) / (2 * h);
    const Eigen::VectorXd A_qdd = e[k].A * qdd_k, held2 = gains[k].II.cwiseProduct(e[k].E2);
    EXPECT_LT((e2_rate - A_qdd - e[k].E2_bias).cwiseAbs().maxCoeff(), 1e-4 * scale({e2_rate, A_qdd, e[k].E2_bias}))
        << "bias of E^II";
    EXPECT_LT((e2_rate + held2).cwiseAbs().maxCoeff(), 1e-4 * scale({e2_rate, held2})) << "rows of E^II";
  }
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (Method m : {Method::kLeaderFollower, Method::kCentralized})
    for (bool spheres : {false, true})
      for (int robots : {2, 3})
        for (bool moving : {false, true}) cases.push_back({m, spheres, robots, moving});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Generators, Assembly, testing::ValuesIn(all_cases()), case_name);

}  // namespace
}  // namespace tandem
