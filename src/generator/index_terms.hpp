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

/// The single-robot manipulability w_i(q_i) (eq. 22) in double.
double single_manipulability(const RobotModel& robot, const double* q, ManipulabilityMeasure measure);

/// The cooperative manipulability w (eq. 55) in double; q holds the robots' coordinates in order.
double cooperative_manipulability(const SceneModel& scene, const Eigen::VectorXd& q);

}  // namespace tandem::gen
