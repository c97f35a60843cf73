#pragma once
// Collision penalties (docs/design.md, "Collision penalties"): for each checked pair within the activation distance,
// psi = d - delta and, for psi <= eps, kappa(psi) = rho_c (psi - eps)^2 (paper), rho_c (eps - psi)^3 / eps
// (C2), rho_c (eps - psi)^3 / psi (C2 barrier), the cubic plus that barrier over psi <= eps / 4,
// or the cubic made C3 at eps. Derivatives by the witness-point model: the
// witness points are fixed in their bodies at the query, and d(q) ~ nhat . (p_B(q) - p_A(q))
// (surface curvature neglected); kappa(d(q)) by the chain rule on the jet of d.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "generator/index_terms.hpp"
#include "generator/chain_linear_form.hpp"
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
/// cubic-c3: the outer fraction of the band over which the cubic's third derivative ramps in (0.2
/// until 2026-12-24: the blend's fourth derivative then jumped at both of its ends, 4x more at eps,
/// and the integrator rejected its steps there; the whole band, 1, turned a route sweep's task
/// from converged to diverged; docs/PERFORMANCE.md, "Static meshes at 3x: the kinks").
inline constexpr double kC3Blend = 0.8;
/// The reduced Hessian's floor scales with the pairs' kappa'' counted up to this many rho_c: the
/// cubic's largest curvature (6 rho_c at contact), so the quadratic and the cubic are counted
/// whole and a barrier's unbounded tail is not.
inline constexpr double kFloorCurvatureCap = 6.0;
PenaltyDerivatives penalty_derivatives(const CollisionSettings& settings, double psi);

/// World poses of all moving bodies; the object is placed by robot `object_robot`'s kinematics.
BodyPoses compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot = 0);
/// The same into `poses`, reusing its storage.
void compute_body_poses(const SceneModel& scene, const Eigen::VectorXd& q_all, int object_robot, BodyPoses& poses);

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
  /// (then taken from q_all). The object moves with robot `object_robot`. Each pair's jet is in
  /// closed form (generator/chain_linear_form.hpp).
  void add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all, IndexJet& out) const;
  /// The same at time `time_s` of the plan: within collision.fade_in_s of the start the penalties
  /// are multiplied by the quintic ramp r(t), with its explicit time derivatives (add_ramped_jet).
  void add_to_index(const BlockLayout& layout, int object_robot, const Eigen::VectorXd& q_block,
                    const Eigen::VectorXd& qd_block, const Eigen::VectorXd& q_all, double time_s,
                    IndexJet& out) const;

 private:
  const SceneModel& scene_;
  CollisionSettings settings_;
  CollisionWorld* world_;
  DistanceResult result_;
  BodyPoses poses_;  // update's, kept between evaluations
  std::vector<kin::ChainFrames<double>> update_frames_;  // and its robots' chain frames
  Eigen::VectorXd update_q_;                             // at this configuration
  // Workspace of add_to_index (one pair at a time), kept between evaluations.
  mutable IndexJet psi_;
  mutable std::vector<kin::ChainFrames<double>> frames_;  // the block's robots' chains (others unset)
  mutable std::vector<ChainHeadings> headings_;           // and their headings in the block
  mutable IndexJet ramped_;               // the penalties at full strength, while they fade in
  mutable std::vector<int> block_coordinates_;  // 0 .. n - 1 of the block
  mutable std::vector<SoftMinTerm> soft_terms_;  // a soft-minimum pair's terms
  mutable SoftMinWorkspace soft_min_;    // and the soft minimum's scratch
  struct InversePoses {  // X_BW of a robot's platform, links and the object, as computed
    unsigned known = 0;  // bit slot: X_BW[slot] holds this evaluation's
    std::array<Eigen::Isometry3d, kin::kMaxJoints + 2> X_BW;
  };
  mutable std::vector<InversePoses> inverse_poses_;  // per robot of the block
  std::vector<GraspTurn> grasp_turns_;               // per robot
};

}  // namespace tandem::gen
