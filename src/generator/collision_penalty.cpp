#include "generator/collision_penalty.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "generator/chain_linear_form.hpp"
#include "generator/soft_min_jet.hpp"
#include "kinematics/planar_kinematics.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::gen {
namespace {

/// The pose turned by `heading` about the vertical, at (x, y, z): the same bits as
/// Eigen::AngleAxisd(heading, UnitZ).toRotationMatrix() (whose formula leaves 0.0 + c on the
/// diagonal and (1 - c) + c at (2, 2)), without its products with the axis' zeros.
Eigen::Isometry3d planar_pose(double x, double y, double heading, double z) {
  const double s = std::sin(heading), c = std::cos(heading);
  Eigen::Isometry3d X;
  X.matrix() << 0.0 + c, 0.0 - s, 0.0, x,  //
      0.0 + s, 0.0 + c, 0.0, y,            //
      0.0, 0.0, (1.0 - c) + c, z,          //
      0.0, 0.0, 0.0, 1.0;
  return X;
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

/// The cubic made C3 at eps: rho g(u) / eps with u = eps - psi, g(u) = u^3 for u >= w and
/// w^3 G(u / w) below, G(t) = 4 t^4 - 6 t^5 + 4 t^6 - t^7, w = kC3Blend eps. G'''(t) = 6 p(t) with
/// p(t) = 16 t - 60 t^2 + 80 t^3 - 35 t^4: p(0) = 0 (kappa''' = 0 at eps), p(1) = 1 and p has the
/// moments of 1 of orders 0 to 2 over [0, 1], so G and its first three derivatives meet u^3's at
/// t = 1 and the penalty is the cubic itself for psi <= eps - w (docs/design.md).
PenaltyDerivatives cubic_c3_penalty(double rho, double eps, double psi) {
  const double w = kC3Blend * eps, u = eps - psi;
  if (u >= w) return cubic_penalty(rho, eps, psi);
  const double t = u / w, r = rho / eps;
  const double G = t * t * t * t * (4.0 + t * (-6.0 + t * (4.0 - t)));
  const double G1 = t * t * t * (16.0 + t * (-30.0 + t * (24.0 - 7.0 * t)));
  const double G2 = t * t * (48.0 + t * (-120.0 + t * (120.0 - 42.0 * t)));
  const double G3 = t * (96.0 + t * (-360.0 + t * (480.0 - 210.0 * t)));
  return {r * w * w * w * G, -r * w * w * G1, r * w * G2, -r * G3};  // d/dpsi = -d/du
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
    case CollisionSettings::Shape::kCubicC3: return cubic_c3_penalty(rho, eps, psi);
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
/// the kappa' terms (kappa' grad d in the constraint curvature, kappa' Hess d) are marked untracked,
/// except kappa' times `tracked_hess` (a soft minimum's mixing part: positive semi-definite then).
/// `active`: the coordinates where d's gradient, Hessian, third derivative (and the tracked part)
/// can have entries; the others would add zeros (the pair's robots' wheel angles, the block's
/// other robots). Entry by entry, the arithmetic is that of the dense expressions it replaced
/// (out.hess.col(j) += k'' g_j g + k' H.col(j), out.third += (2 k'' g.qd) H qd as Eigen's
/// matrix-vector kernel sums it: column by column from zero, then scaled), so the sums are
/// bit for bit those of the dense code; the dot products g.qd and H.col(j).qd stay Eigen's.
void add_composed_penalty(const CollisionSettings& c, const IndexJet& d, const ActiveColumns& active,
                          const Eigen::VectorXd& qd, IndexJet& out, const Eigen::MatrixXd* tracked_hess = nullptr) {
  const PenaltyDerivatives k = penalty_derivatives(c, d.value);
  const double g_qd = d.grad.dot(qd);
  const int n = static_cast<int>(qd.size()), m = active.count;
  const int* S = active.index.data();
  const double *g = d.grad.data(), *Hd = d.hess.data(), *t = d.third.data(), *v = qd.data();
  out.value += k.value;
  for (int a = 0; a < m; ++a) out.grad[S[a]] += k.d1 * g[S[a]];
  out.begin_penalty_curvature();
  // The floor's scale counts kappa'' up to the cubic's largest, 6 rho_c (docs/design.md, "The
  // reduced Hessian's floor"): a barrier's unbounded curvature near contact would lift Hr without
  // bound and stall the posture.
  const double floor_curvature = std::min(k.d2, kFloorCurvatureCap * c.rho_c);
  double* H = out.hess.data();
  double* P = out.hess_penalty_curvature.data();
  double qd_H_qd = 0.0;
  for (int b = 0; b < m; ++b) {  // column by column
    const int j = S[b];
    const double kg = k.d2 * g[j], fg = floor_curvature * g[j];
    const double* Hj = Hd + j * n;
    double *Oj = H + j * n, *Pj = P + j * n;
    for (int a = 0; a < m; ++a) {
      const int i = S[a];
      Oj[i] += kg * g[i] + k.d1 * Hj[i];
      Pj[i] += fg * g[i];
    }
    qd_H_qd += v[j] * d.hess.col(j).dot(qd);
  }
  const double c_grad = k.d3 * g_qd * g_qd + k.d2 * qd_H_qd, alpha = 2.0 * k.d2 * g_qd;
  double* third = out.third.data();
  for (int a = 0; a < m; ++a) third[S[a]] += c_grad * g[S[a]] + k.d1 * t[S[a]];
  for (int a = 0; a < m; ++a) {
    const int i = S[a];
    double Hqd = 0.0;
    for (int b = 0; b < m; ++b) Hqd += Hd[i + S[b] * n] * v[S[b]];
    third[i] += Hqd * alpha;
  }
  if (c.tracking != CollisionSettings::Tracking::kGaussNewton) return;
  out.begin_untracked();
  for (int a = 0; a < m; ++a) out.grad_untracked[S[a]] += k.d1 * g[S[a]];
  double* U = out.hess_untracked.data();
  const double* T = tracked_hess ? tracked_hess->data() : nullptr;
  for (int b = 0; b < m; ++b) {
    const int j = S[b];
    for (int a = 0; a < m; ++a) {
      const int i = S[a];
      U[i + j * n] += k.d1 * Hd[i + j * n];
      if (T) U[i + j * n] -= k.d1 * T[i + j * n];
    }
  }
}

/// The world pose of a moving body from the chain frames `f` of robot `robot` (the robot that
/// carries it; for the object, the robot that places it).
Eigen::Isometry3d pose_in_chain(const SceneModel& scene, int robot, const kin::ChainFrames<double>& f,
                                const BodyId& body) {
  switch (body.kind) {
    case BodyId::Kind::kPlatform:
      return planar_pose(f.platform.origin.x, f.platform.origin.y, f.platform.heading, 0.0);
    case BodyId::Kind::kLink: {
      const auto& l = f.link[body.index];
      return planar_pose(l.origin.x, l.origin.y, l.heading, scene.robots[robot].arm.plane_height_m);
    }
    case BodyId::Kind::kObject:
      return planar_pose(f.object.origin.x, f.object.origin.y, f.object.heading, scene.object.plane_height_m);
    default: break;
  }
  TANDEM_CHECK(false, "a static body has no pose");
  return Eigen::Isometry3d::Identity();
}

}  // namespace

namespace {

/// compute_body_poses, keeping the robots' chain frames in `frames` when given.
void compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot, BodyPoses& poses,
                        std::vector<kin::ChainFrames<double>>* frames) {
  const int robots = scene.robot_count();
  poses.X_WP.resize(robots);
  poses.X_WL.resize(robots);
  if (frames) frames->resize(robots);
  for (int i = 0; i < robots; ++i) {
    const RobotModel& robot = scene.robots[i];
    const auto f = kin::chain_frames(robot, q_all.data() + scene.coordinate_offset(i));
    if (frames) (*frames)[i] = f;
    poses.X_WP[i] = pose_in_chain(scene, i, f, {BodyId::Kind::kPlatform, i, -1});
    poses.X_WL[i].resize(robot.joint_count());
    for (int k = 0; k < robot.joint_count(); ++k)
      poses.X_WL[i][k] = pose_in_chain(scene, i, f, {BodyId::Kind::kLink, i, k});
    if (i == object_robot) poses.X_WO = pose_in_chain(scene, i, f, {BodyId::Kind::kObject, -1, -1});
  }
}

}  // namespace

void compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot, BodyPoses& poses) {
  compute_body_poses(scene, q_all, object_robot, poses, nullptr);
}

BodyPoses compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot) {
  BodyPoses poses;
  compute_body_poses(scene, q_all, object_robot, poses);
  return poses;
}

CollisionPenalty::CollisionPenalty(const SceneModel& scene, CollisionWorld* world)
    : scene_(scene), settings_(scene.collision), world_(world) {
  for (const RobotModel& robot : scene.robots) grasp_turns_.emplace_back(robot.grasp.phi_rad);
}

void CollisionPenalty::update(const Eigen::VectorXd& q_all) {
  DistanceRequest request;
  request.activation_distance_m = settings_.delta_m + settings_.epsilon_m;
  compute_body_poses(scene_, q_all, 0, poses_, &update_frames_);
  update_q_ = q_all;
  world_->distances(poses_, request, result_);
  for (const auto& p : result_.pairs)
    if (!(p.distance_m > 0.0))
      throw PlanStop(PlanStatus::kContact, body_name(scene_, p.a) + " touched " + body_name(scene_, p.b));
}

void CollisionPenalty::add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all, double time_s,
                                    IndexJet& out) const {
  const TimeRamp ramp = quintic_ramp(settings_.fade_in_s, time_s);
  if (ramp.value == 1.0) return add_to_index(layout, object_robot, q_block, qd_block, q_all, out);
  if (ramp.value == 0.0) return;
  const int n = static_cast<int>(q_block.size());
  ramped_.reset(n);
  add_to_index(layout, object_robot, q_block, qd_block, q_all, ramped_);
  if (static_cast<int>(block_coordinates_.size()) != n) {
    block_coordinates_.resize(n);
    for (int i = 0; i < n; ++i) block_coordinates_[i] = i;
  }
  add_ramped_jet(ramped_, block_coordinates_, ramp, qd_block, out);
}

void CollisionPenalty::add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all,
                                    IndexJet& out) const {
  // The chain frames of the block's robots (only their bodies' poses are needed), each computed once.
  if (frames_.size() != layout.size()) frames_.resize(layout.size());
  // And the cos, sin and rates of their headings at (q_block, qd_block), shared by the pairs.
  if (headings_.size() != layout.size()) headings_.resize(layout.size());
  if (inverse_poses_.size() != layout.size()) inverse_poses_.resize(layout.size());
  // At update's configuration (as the generators call it), update's frames and poses: the same
  // function of the same numbers.
  const bool at_update = q_all.size() == update_q_.size() && update_frames_.size() == layout.size() &&
                         std::equal(q_all.begin(), q_all.end(), update_q_.begin());
  for (std::size_t r = 0; r < layout.size(); ++r)
    if (layout[r] >= 0) {
      if (at_update)
        frames_[r] = update_frames_[r];
      else
        frames_[r] = kin::chain_frames(scene_.robots[r], q_all.data() + scene_.coordinate_offset(static_cast<int>(r)));
      headings_[r] = ChainHeadings(q_block.data() + layout[r], qd_block.data() + layout[r],
                                   scene_.robots[r].joint_count() + 1);
    }
  auto mover = [&](const BodyId& b) {  // the block's robot that moves b, or -1
    const int r = b.is_static() ? -1 : b.kind == BodyId::Kind::kObject ? object_robot : b.robot;
    return r >= 0 && layout[r] >= 0 ? r : -1;
  };
  auto own = [&](const BodyId& b) { return b.kind != BodyId::Kind::kObject && mover(b) >= 0; };
  // d(q) of one witness pair (docs/design.md, "Collision penalties"): the witness points in their
  // body frames, fixed during this evaluation; on a rounded body its core point under the
  // witness, so that turning a sphere about its centre leaves d unchanged.
  // One side of a witness's d = nhat . (core_B - core_A) - r_a - r_b (sign -1 for A, +1 for B):
  // returns what it adds to d's constant and, for a body that `robot` moves (X_BW its inverse
  // pose), sets `form` to the linear form of its core point. The bodies move in horizontal planes.
  const auto witness_side = [&](const BodyId& body, int robot, const Eigen::Isometry3d& X_BW,
                                const Eigen::Vector3d& point_W, const Eigen::Vector3d& n, double sign,
                                ChainLinearForm& form) {
    if (robot < 0) return sign * n.dot(point_W);
    form = chain_linear_form(scene_.robots[robot], body, X_BW * point_W, sign * n.x(), sign * n.y(), grasp_turns_[robot]);
    return sign * n.z() * point_W.z();
  };
  // X_BW of a body that the block's robot `robot` moves (as compute_body_poses places it), once
  // per body and evaluation (a body's pairs share it).
  for (std::size_t r = 0; r < layout.size(); ++r) inverse_poses_[r].known = 0;
  const auto inverse_pose = [&](const BodyId& body, int robot) -> Eigen::Isometry3d {
    if (robot < 0) return Eigen::Isometry3d::Identity();
    const int slot = body.kind == BodyId::Kind::kPlatform ? 0
                     : body.kind == BodyId::Kind::kLink  ? 1 + body.index
                                                         : kin::kMaxJoints + 1;
    InversePoses& cache = inverse_poses_[robot];
    if (!(cache.known >> slot & 1u)) {
      const Eigen::Isometry3d* X_WB = nullptr;  // update's pose of the body, at its configuration
      if (at_update) {
        if (body.kind == BodyId::Kind::kPlatform) X_WB = &poses_.X_WP[robot];
        if (body.kind == BodyId::Kind::kLink) X_WB = &poses_.X_WL[robot][body.index];
        if (body.kind == BodyId::Kind::kObject && robot == 0) X_WB = &poses_.X_WO;  // (update places it by robot 0)
      }
      cache.X_BW[slot] = X_WB ? X_WB->inverse() : pose_in_chain(scene_, robot, frames_[robot], body).inverse();
      cache.known |= 1u << slot;
    }
    return cache.X_BW[slot];
  };
  // Returns the block coordinates the pair's jet touches.
  const auto witness_jet = [&](const BodyId& a, const BodyId& b, const Eigen::Vector3d& p_WA,
                               const Eigen::Vector3d& p_WB, const Eigen::Vector3d& n, double round_a, double round_b,
                               double shift, IndexJet& d) {
    d.reset(static_cast<int>(q_block.size()));
    d.value = -(round_a + round_b + shift);  // d - shift
    const BodyId bodies[2] = {a, b};
    const Eigen::Vector3d points_W[2] = {p_WA - round_a * n, p_WB + round_b * n};
    std::array<int, 2> offsets{-1, -1}, headings{0, 0};
    for (int s = 0; s < 2; ++s) {
      const int r = mover(bodies[s]);
      ChainLinearForm form;
      d.value += witness_side(bodies[s], r, inverse_pose(bodies[s], r), points_W[s], n, s == 0 ? -1.0 : 1.0, form);
      if (r < 0) continue;
      add_chain_form_jet(form, layout[r], q_block.data() + layout[r], headings_[r], d);
      offsets[s] = layout[r];
      headings[s] = form.headings;
    }
    return ActiveColumns(offsets, headings);
  };
  for (const PairDistance& pair : result_.pairs) {
    if (!own(pair.a) && !own(pair.b)) continue;
    if (pair.distance_m - settings_.delta_m > settings_.epsilon_m) continue;
    IndexJet& psi = psi_;
    if (pair.term_count > 0) {  // a soft minimum over cover spheres, in closed form
      if (static_cast<int>(soft_terms_.size()) < pair.term_count) soft_terms_.resize(pair.term_count);
      const BodyId bodies[2] = {pair.a, pair.b};
      const int robots[2] = {mover(pair.a), mover(pair.b)};
      const std::array<int, 2> offsets = {robots[0] >= 0 ? layout[robots[0]] : -1,
                                          robots[1] >= 0 ? layout[robots[1]] : -1};
      const Eigen::Isometry3d X_BW[2] = {inverse_pose(pair.a, robots[0]), inverse_pose(pair.b, robots[1])};
      for (int i = 0; i < pair.term_count; ++i) {
        const WitnessTerm& t = result_.terms[pair.first_term + i];
        SoftMinTerm& term = soft_terms_[i];
        term.constant = -(t.round_a_m + t.round_b_m);
        const Eigen::Vector3d& n = t.nhat_AB_W;
        const Eigen::Vector3d points_W[2] = {t.p_WA - t.round_a_m * n, t.p_WB + t.round_b_m * n};
        for (int side = 0; side < 2; ++side)
          term.constant += witness_side(bodies[side], robots[side], X_BW[side], points_W[side], n,
                                        side == 0 ? -1.0 : 1.0, term.forms[side]);
      }
      const ActiveColumns active =
          add_soft_min_chain_jet(std::span<const SoftMinTerm>(soft_terms_.data(), pair.term_count), offsets,
                                 pair.soft_min_temperature_m, q_block, qd_block, psi, soft_min_,
                                 {robots[0] >= 0 ? &headings_[robots[0]] : nullptr,
                                  robots[1] >= 0 ? &headings_[robots[1]] : nullptr});
      psi.value -= settings_.delta_m;  // psi = D - delta
      add_composed_penalty(settings_, psi, active, qd_block, out, &soft_min_.mixing);
      continue;
    }
    const ActiveColumns active = witness_jet(pair.a, pair.b, pair.p_WA, pair.p_WB, pair.nhat_AB_W, pair.round_a_m,
                                             pair.round_b_m, settings_.delta_m, psi);  // psi = d - delta
    add_composed_penalty(settings_, psi, active, qd_block, out);
  }
}

}  // namespace tandem::gen
