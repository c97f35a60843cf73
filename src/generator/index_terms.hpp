#pragma once
// The terms of the performance indexes (eq. 18, 23, 37, 56) that do not involve geometry:
// 1/(sigma + w) with the single-robot manipulability (eq. 22) or the cooperative one (eq. 55),
// and the joint-limit penalties rho_m / psi (Sec. 7.1).

#include <string>
#include <vector>

#include "generator/index_jet.hpp"
#include <tandem/model/system_model.hpp>

namespace tandem::gen {

/// Where each robot's coordinates start in a block's coordinate vector (-1: not in the block).
using BlockLayout = std::vector<int>;

/// Adds 1/(sigma + w_i(q_i)) for robot `robot` whose coordinates start at `offset`.
void add_single_manipulability(const RobotModel& robot, int offset, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qdot, const GeneratorSettings& settings, IndexJet& out);

/// Adds 1/(sigma + w(q)) with w = 1/sqrt(det(sum_i (J_i J_i^T)^-1)), eq. (55) for any number of
/// robots.
void add_cooperative_manipulability(const SceneModel& scene, const BlockLayout& layout,
                                    const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                    IndexJet& out);

/// Adds sum_k rho_m/(q_k - q_min,k) + rho_m/(q_max,k - q_k) for every joint of the robot.
/// @throws PlanStop (PlanStatus::kJointLimitReached) when a joint is at or beyond a limit.
void add_joint_limit_penalties(const RobotModel& robot, int offset,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, double rho_m,
                               IndexJet& out);

/// The parts of the steering term at a state: D = (h x w) / sqrt(|w|^2 + speed_scale^2), which is
/// sin(delta) for |w| >> speed_scale, delta the angle from the heading h to w, the velocity of
/// the object-fixed point under the arm base; y, the arm base's offset in the object frame from
/// the start posture's, along the start heading's left normal (m); s = h . w / sqrt(|w|^2 +
/// speed_scale^2), +1 driven forward, -1 backward.
/// start_along, start_across: the same as s and D for h0, the start posture's heading on the object
/// carried with the object; turn: the platform's heading on the object minus the start's (rad).
template <class S>
struct SteeringTerms {
  S deviation, lateral, direction;
  S start_along, start_across, turn;
};

/// |c0| below which the reach-limited term is 0 (docs/design.md): its weight c0^4 is below 1e-24.
inline constexpr double kSteeringCrossingCosine = 1e-6;

/// C = K / (2 b + backing_length) of robot `robot` (b its arm base offset).
double steering_coupling(const RobotModel& robot, const SteeringSettings& steering);

/// Adds the steering term I_s = K/2 D^2 - C s^2 y D of robot `robot` (docs/design.md, "The pushed
/// platform turns around") for the object velocity `object_velocity` (x, y, phi rates), which the
/// term holds constant (its time derivative is left out, as leader-follower leaves out the
/// motion of the frozen robots); its variables are the heading and the joints. K = steering.heading.
/// With steering.reach_rad > 0 the target line is limited to about that turn from the start posture's
/// heading on the object, and with steering.fade_in_s > 0 the term is multiplied by the ramp r(t),
/// t = `time_s` (its explicit time derivatives go to out.grad_rate and out.third).
void add_steering(const RobotModel& robot, int offset, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                  const SteeringSettings& steering, const Eigen::Vector3d& object_velocity, double time_s,
                  IndexJet& out);

/// D, y and s at q_i in double.
SteeringTerms<double> steering_terms_at(const RobotModel& robot, const double* q, const SteeringSettings& steering,
                                        const Eigen::Vector3d& object_velocity);

/// The single-robot manipulability w_i(q_i) (eq. 22) in double.
double single_manipulability(const RobotModel& robot, const double* q, ManipulabilityMeasure measure);

/// The cooperative manipulability w (eq. 55) in double; q holds the robots' coordinates in order.
double cooperative_manipulability(const SceneModel& scene, const Eigen::VectorXd& q);

}  // namespace tandem::gen
