#include "generator/collision_penalty.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "kinematics/planar_kinematics.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::gen {
namespace {

Eigen::Isometry3d planar_pose(double x, double y, double heading, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() << x, y, z;
  return X;
}

/// The index of a moving body's frame in its robot's chain (PenaltyPairTerm::frame).
int frame_index(const BodyId& body) {
  switch (body.kind) {
    case BodyId::Kind::kPlatform: return 0;
    case BodyId::Kind::kLink: return 1 + body.index;
    default: return PenaltyPairTerm::kObjectFrame;
  }
}

PenaltyDerivatives cubic_penalty(double rho, double eps, double psi) {
  const double u = eps - psi;
  return {rho * u * u * u / eps, -3.0 * rho * u * u / eps, 6.0 * rho * u / eps, -6.0 * rho / eps};
}

/// rho (eps - psi)^3 / psi; below psi_c its C2 continuation (the second-order Taylor polynomial
/// at psi_c) keeps it finite for the integrator's trial stages.
PenaltyDerivatives barrier_penalty(double rho, double eps, double psi) {
  const double psi_c = kBarrierContinuation * eps, p = std::max(psi, psi_c), e3 = eps * eps * eps;
  const double u = eps - p;
  PenaltyDerivatives k{rho * u * u * u / p, rho * (3.0 * eps - 2.0 * p - e3 / (p * p)),
                       2.0 * rho * (e3 / (p * p * p) - 1.0), -6.0 * rho * e3 / (p * p * p * p)};
  if (psi < psi_c) {
    const double h = psi - psi_c;
    k = {k.value + k.d1 * h + 0.5 * k.d2 * h * h, k.d1 + k.d2 * h, k.d2, 0.0};
  }
  return k;
}

}  // namespace

PenaltyDerivatives penalty_derivatives(const CollisionSettings& c, double psi) {
  const double eps = c.epsilon_m, rho = c.rho_c;
  if (psi > eps) return {};
  switch (c.shape) {
    case CollisionSettings::Shape::kQuadratic:
      return {rho * (psi - eps) * (psi - eps), 2.0 * rho * (psi - eps), 2.0 * rho, 0.0};
    case CollisionSettings::Shape::kCubic: return cubic_penalty(rho, eps, psi);
    case CollisionSettings::Shape::kBarrier: return barrier_penalty(rho, eps, psi);
    case CollisionSettings::Shape::kCubicBarrier: {
      PenaltyDerivatives k = cubic_penalty(rho, eps, psi);
      const double tail = kBarrierTail * eps;
      if (psi <= tail) {
        const PenaltyDerivatives b = barrier_penalty(rho, tail, psi);
        k = {k.value + b.value, k.d1 + b.d1, k.d2 + b.d2, k.d3 + b.d3};
      }
      return k;
    }
  }
  return {};
}

namespace {

/// Adds kappa(d(q) - delta) to `out` from the jet of d (chain rule); under Gauss-Newton tracking
/// the kappa' terms (kappa' grad d in the constraint curvature, kappa' Hess d) are marked untracked.
void add_composed_penalty(const CollisionSettings& c, const IndexJet& d, const Eigen::VectorXd& qd, IndexJet& out) {
  const PenaltyDerivatives k = penalty_derivatives(c, d.value);
  const double g_qd = d.grad.dot(qd);
  const Eigen::VectorXd H_qd = d.hess * qd;
  out.value += k.value;
  out.grad += k.d1 * d.grad;
  out.hess += k.d2 * d.grad * d.grad.transpose() + k.d1 * d.hess;
  out.begin_penalty_curvature();
  // The floor's scale counts kappa'' up to the cubic's largest, 6 rho_c (docs/design.md, "The
  // reduced Hessian's floor"): a barrier's unbounded curvature near contact would lift Hr without
  // bound and stall the posture.
  out.hess_penalty_curvature +=
      std::min(k.d2, kFloorCurvatureCap * c.rho_c) * d.grad * d.grad.transpose();
  out.third += (k.d3 * g_qd * g_qd + k.d2 * qd.dot(H_qd)) * d.grad + 2.0 * k.d2 * g_qd * H_qd + k.d1 * d.third;
  if (c.tracking != CollisionSettings::Tracking::kGaussNewton) return;
  out.begin_untracked();
  out.grad_untracked += k.d1 * d.grad;
  out.hess_untracked += k.d1 * d.hess;
}

}  // namespace

BodyPoses compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot) {
  BodyPoses poses;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const auto f = kin::chain_frames(robot, q_all.data() + scene.coordinate_offset(i));
    poses.X_WP.push_back(planar_pose(f.platform.origin.x, f.platform.origin.y, f.platform.heading, 0.0));
    poses.X_WL.emplace_back();
    for (int k = 0; k < robot.joint_count(); ++k)
      poses.X_WL.back().push_back(
          planar_pose(f.link[k].origin.x, f.link[k].origin.y, f.link[k].heading, robot.arm.plane_height_m));
    if (i == object_robot)
      poses.X_WO = planar_pose(f.object.origin.x, f.object.origin.y, f.object.heading, scene.object.plane_height_m);
  }
  return poses;
}

CollisionPenalty::CollisionPenalty(const SceneModel& scene, CollisionWorld* world)
    : scene_(scene), settings_(scene.collision), world_(world) {}

void CollisionPenalty::update(const Eigen::VectorXd& q_all) {
  DistanceRequest request;
  request.activation_distance_m = settings_.delta_m + settings_.epsilon_m;
  world_->distances(compute_body_poses(scene_, q_all, 0), request, result_);
  for (const auto& p : result_.pairs)
    if (!(p.distance_m > 0.0))
      throw PlanStop(PlanStatus::kContact, body_name(scene_, p.a) + " touched " + body_name(scene_, p.b));
}

int CollisionPenalty::collect_terms(const BlockLayout& layout, int object_robot, int block_size,
                                    const Eigen::VectorXd& q_all) const {
  const BodyPoses poses = compute_body_poses(scene_, q_all, object_robot);
  auto mover = [&](const BodyId& b) {  // the block's robot that moves b, or -1
    const int r = b.is_static() ? -1 : b.kind == BodyId::Kind::kObject ? object_robot : b.robot;
    return r >= 0 && layout[r] >= 0 ? r : -1;
  };
  auto own = [&](const BodyId& b) {  // a platform or link of a robot in the block
    return b.kind != BodyId::Kind::kObject && mover(b) >= 0;
  };
  int count = 0;
  for (const PairDistance& pair : result_.pairs) {
    if (!own(pair.a) && !own(pair.b)) continue;
    if (pair.distance_m - settings_.delta_m > settings_.epsilon_m) continue;
    if (count == static_cast<int>(terms_.size())) terms_.emplace_back();
    PenaltyPairTerm& term = terms_[count++];
    term.psi.reset(block_size);
    term.psi.value = -(pair.round_a_m + pair.round_b_m + settings_.delta_m);  // psi = d - delta
    // Witness points in their body frames (fixed during this evaluation); on a rounded body its
    // core point under the witness, so that turning a sphere about its centre leaves d unchanged.
    const BodyId bodies[2] = {pair.a, pair.b};
    const Eigen::Vector3d points_W[2] = {pair.p_WA - pair.round_a_m * pair.nhat_AB_W,
                                         pair.p_WB + pair.round_b_m * pair.nhat_AB_W};
    const Eigen::Vector3d& n = pair.nhat_AB_W;
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? -1.0 : 1.0;  // d = nhat . (core_B - core_A) - r_a - r_b
      term.robot[s] = mover(bodies[s]);
      if (term.robot[s] < 0) {
        term.psi.value += sign * n.dot(points_W[s]);
        continue;
      }
      // The bodies move in horizontal planes: the witness's height is constant.
      term.psi.value += sign * n.z() * points_W[s].z();
      const Eigen::Vector3d p_local = poses.pose(bodies[s]).inverse() * points_W[s];
      const double x = p_local.x(), y = p_local.y();
      // nhat . (t + R(h) p_local) = n_x t_x + n_y t_y + (n_x x + n_y y) cos h + (n_y x - n_x y) sin h
      term.coeff[s] = {sign * n.x(), sign * n.y(), sign * (n.x() * x + n.y() * y), sign * (n.y() * x - n.x() * y)};
      term.frame[s] = frame_index(bodies[s]);
    }
  }
  return count;
}

namespace {

/// Adds to each term's psi the jet of its sides on robot `r`: the robot's chain is evaluated once
/// on Jet3<N> numbers over its first `n_vars` moving coordinates (x, y, theta, then the joints),
/// each frame's cos h and sin h once, and every side is a linear combination of them.
template <int N>
void add_robot_sides(const RobotModel& robot, int r, int offset, int n_vars, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& qd, std::span<PenaltyPairTerm> terms) {
  using J = ad::Jet3<N>;
  std::array<J, kin::kMaxCoordinates> q_r;
  for (int c = 0; c < robot.coordinate_count(); ++c) q_r[c] = J(q[offset + c]);
  std::array<int, N> vars;
  for (int a = 0; a < n_vars; ++a) {
    const int c = a < 3 ? a : kin::kFirstJoint + a - 3;
    vars[a] = offset + c;
    q_r[c] = ad::jet3_variable<N>(q[vars[a]], qd[vars[a]], a);
  }
  const kin::ChainFrames<J> chain = kin::chain_frames(robot, q_r.data());
  const std::span<const int> slots(vars.data(), n_vars);
  auto uses = [&](const PenaltyPairTerm& t, int s, int frame) { return t.robot[s] == r && t.frame[s] == frame; };
  for (int frame = 0; frame <= PenaltyPairTerm::kObjectFrame; ++frame) {
    if (frame > robot.joint_count() && frame != PenaltyPairTerm::kObjectFrame) continue;
    if (std::none_of(terms.begin(), terms.end(), [&](const auto& t) { return uses(t, 0, frame) || uses(t, 1, frame); }))
      continue;
    const kin::Frame2<J>& X = frame == 0 ? chain.platform : frame == PenaltyPairTerm::kObjectFrame ? chain.object
                                                                                                  : chain.link[frame - 1];
    const J c = cos(X.heading), s = sin(X.heading);
    for (PenaltyPairTerm& t : terms)
      for (int side = 0; side < 2; ++side) {
        if (!uses(t, side, frame)) continue;
        const std::array<double, 4>& k = t.coeff[side];
        scatter_jet(slots, k[0] * X.origin.x + k[1] * X.origin.y + k[2] * c + k[3] * s, t.psi);
      }
  }
}

}  // namespace

void CollisionPenalty::add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all,
                                    IndexJet& out) const {
  const int count = collect_terms(layout, object_robot, static_cast<int>(q_block.size()), q_all);
  const std::span<PenaltyPairTerm> terms(terms_.data(), count);
  for (int r = 0; r < scene_.robot_count(); ++r) {
    // The moving coordinates the robot's sides need: x, y, theta for a platform, and the joints
    // for a link or the object.
    int n_vars = 0;
    for (const PenaltyPairTerm& t : terms)
      for (int s = 0; s < 2; ++s)
        if (t.robot[s] == r) n_vars = std::max(n_vars, t.frame[s] == 0 ? 3 : 3 + scene_.robots[r].joint_count());
    if (n_vars == 0) continue;
    with_jet_size(n_vars, [&](auto N) {
      add_robot_sides<decltype(N)::value>(scene_.robots[r], r, layout[r], n_vars, q_block, qd_block, terms);
    });
  }
  for (const PenaltyPairTerm& t : terms) add_composed_penalty(settings_, t.psi, qd_block, out);
}

}  // namespace tandem::gen
