#include "generator/collision_penalty.hpp"

#include <algorithm>
#include <cmath>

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

/// The planar frame of a moving body as a function of the coordinates (any scalar type).
template <class S>
kin::Frame2<S> body_frame(const SceneModel& scene, const BodyId& body, const kin::ChainFrames<S>& f) {
  switch (body.kind) {
    case BodyId::Kind::kPlatform: return f.platform;
    case BodyId::Kind::kLink: return f.link[body.index];
    default: return f.object;
  }
  (void)scene;
}

double body_height(const SceneModel& scene, const BodyId& body) {
  switch (body.kind) {
    case BodyId::Kind::kPlatform: return 0.0;
    case BodyId::Kind::kLink: return scene.robots[body.robot].arm.plane_height_m;
    default: return scene.object.plane_height_m;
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

void CollisionPenalty::add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all,
                                    IndexJet& out) const {
  const BodyPoses poses = compute_body_poses(scene_, q_all, object_robot);
  auto owner = [&](const BodyId& b) {
    if (b.is_static()) return -1;
    return b.kind == BodyId::Kind::kObject ? object_robot : b.robot;
  };
  auto moves = [&](const BodyId& b) {  // a platform or link of a robot in the block
    return !b.is_static() && b.kind != BodyId::Kind::kObject && layout[b.robot] >= 0;
  };
  for (const PairDistance& pair : result_.pairs) {
    if (!moves(pair.a) && !moves(pair.b)) continue;
    if (pair.distance_m - settings_.delta_m > settings_.epsilon_m) continue;
    // Witness points in their body frames (fixed during this evaluation); on a rounded body its
    // core point under the witness, so that turning a sphere about its centre leaves d unchanged.
    const BodyId bodies[2] = {pair.a, pair.b};
    const Eigen::Vector3d points_W[2] = {pair.p_WA - pair.round_a_m * pair.nhat_AB_W,
                                         pair.p_WB + pair.round_b_m * pair.nhat_AB_W};
    const double rounding = pair.round_a_m + pair.round_b_m;
    Eigen::Vector3d local[2];
    for (int s = 0; s < 2; ++s)
      local[s] = bodies[s].is_static() ? points_W[s] : Eigen::Vector3d(poses.pose(bodies[s]).inverse() * points_W[s]);
    std::vector<int>& vars = vars_;
    vars.clear();
    for (int s = 0; s < 2; ++s) {
      const int r = owner(bodies[s]);
      if (r < 0 || layout[r] < 0) continue;
      const int n_moving = bodies[s].kind == BodyId::Kind::kPlatform ? 3 : 3 + scene_.robots[r].joint_count();
      for (int c = 0; c < n_moving; ++c) {
        const int v = layout[r] + (c < 3 ? c : kin::kFirstJoint + c - 3);
        if (std::find(vars.begin(), vars.end(), v) == vars.end()) vars.push_back(v);
      }
    }
    const Eigen::Vector3d nhat = pair.nhat_AB_W;
    auto term = [&](const auto* x) {
      using S = std::remove_cv_t<std::remove_reference_t<decltype(x[0])>>;
      S d(0.0);
      for (int s = 0; s < 2; ++s) {
        const double sign = s == 0 ? -1.0 : 1.0;  // d = nhat . (p_B - p_A)
        const int r = owner(bodies[s]);
        if (r < 0) {
          d += sign * nhat.dot(local[s]);
          continue;
        }
        std::array<S, kin::kMaxCoordinates> qr;
        const int nr = scene_.robots[r].coordinate_count();
        for (int c = 0; c < nr; ++c) qr[c] = layout[r] >= 0 ? x[layout[r] + c] : S(q_all[scene_.coordinate_offset(r) + c]);
        const auto frames = kin::chain_frames(scene_.robots[r], qr.data());
        const auto p = body_frame(scene_, bodies[s], frames).transform(local[s].x(), local[s].y());
        d += sign * (nhat.x() * p.x + nhat.y() * p.y + nhat.z() * (body_height(scene_, bodies[s]) + local[s].z()));
      }
      return d - (rounding + settings_.delta_m);  // d = nhat . (core_B - core_A) - r_a - r_b
    };
    IndexJet& psi = psi_;
    psi.reset(static_cast<int>(q_block.size()));
    accumulate_jet(vars, q_block, qd_block, term, psi);
    add_composed_penalty(settings_, psi, qd_block, out);
  }
}

}  // namespace tandem::gen
