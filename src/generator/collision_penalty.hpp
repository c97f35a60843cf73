#pragma once
// Collision penalties (docs/design.md, "Collision penalties"): for each checked pair within the activation distance,
// psi = d - delta and, for psi <= eps, kappa(psi) = rho_c (psi - eps)^2 (paper), rho_c (eps - psi)^3 / eps
// (C2), rho_c (eps - psi)^3 / psi (C2 barrier) or the cubic plus that barrier over psi <= eps / 4. Derivatives by the witness-point model: the
// witness points are fixed in their bodies at the query, and d(q) ~ nhat . (p_B(q) - p_A(q))
// (surface curvature neglected); kappa(d(q)) by the chain rule on the jet of d.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "generator/index_terms.hpp"
#include "kinematics/planar_kinematics.hpp"
#include <tandem/collision/collision_world.hpp>
#include <tandem/model/system_model.hpp>

namespace tandem::gen {

/// kappa and its first three derivatives in psi (all zero above epsilon).
struct PenaltyDerivatives {
  double value = 0.0, d1 = 0.0, d2 = 0.0, d3 = 0.0;
};
/// The barrier follows its second-order Taylor polynomial below psi = kBarrierContinuation * epsilon.
inline constexpr double kBarrierContinuation = 0.01;
/// cubic-barrier: the cubic plus the barrier over the inner kBarrierTail of the band.
inline constexpr double kBarrierTail = 0.25;
/// The reduced Hessian's floor scales with the pairs' kappa'' counted up to this many rho_c: the
/// cubic's largest curvature (6 rho_c at contact), so the quadratic and the cubic are counted
/// whole and a barrier's unbounded tail is not.
inline constexpr double kFloorCurvatureCap = 6.0;
PenaltyDerivatives penalty_derivatives(const CollisionSettings& settings, double psi);

/// World poses of all moving bodies; the object is placed by robot `object_robot`'s kinematics.
BodyPoses compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot = 0);

/// One pair of a block's band in the witness-point model: psi(q) = d(q) - delta is a constant plus,
/// for each side on a robot of the block, coeff . (t_x, t_y, cos h, sin h) of the side's body frame
/// (origin t, heading h) with constant coefficients (the witness fixed in its body, nhat fixed).
struct PenaltyPairTerm {
  int robot[2] = {-1, -1};  ///< the block's robot that moves side a / b, or -1 (then a constant)
  int frame[2] = {0, 0};    ///< the side's frame in its chain: 0 platform, 1 + k link k, kObjectFrame
  std::array<double, 4> coeff[2];
  IndexJet psi;             ///< the jet of psi over the block's coordinates
  static constexpr int kObjectFrame = kin::kMaxJoints + 1;
};

class CollisionPenalty {
 public:
  CollisionPenalty(const SceneModel& scene, CollisionWorld* world);
  bool enabled() const { return world_ != nullptr && settings_.enabled; }

  /// Queries the world at the stacked configuration (once per right-hand side).
  /// @throws PlanStop (PlanStatus::kContact) when a pair is in contact.
  void update(const Eigen::VectorXd& q_all);
  const std::vector<PairDistance>& active_pairs() const { return result_.pairs; }

  /// Adds the penalties of the pairs that involve a body of a robot in the block.
  /// `layout[i]`: offset of robot i's coordinates in the block, or -1 when robot i is frozen
  /// (then taken from q_all). The object moves with robot `object_robot`. Each robot's chain is
  /// evaluated on jets once and shared by all the pairs that touch it.
  void add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all, IndexJet& out) const;

 private:
  const SceneModel& scene_;
  CollisionSettings settings_;
  CollisionWorld* world_;
  DistanceResult result_;
  /// Fills terms_ with the pairs in the band that involve a robot of the block; returns their count.
  int collect_terms(const BlockLayout& layout, int object_robot, int block_size, const Eigen::VectorXd& q_all) const;
  // Workspace of add_to_index, kept between evaluations (terms_[0 .. count) are this call's).
  mutable std::vector<PenaltyPairTerm> terms_;
};

}  // namespace tandem::gen
