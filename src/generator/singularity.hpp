#pragma once
// What made EE lose rank (issue 10, item 2). A block calls throw_singular_ee when cond(EE)
// passes generator.singular_condition; the PlanStop it throws names the cause:
// - an arm joint pinned at its limit (PlanStatus::kJointLimitReached): the joint-limit barrier
//   holds it there, the arm loses a degree of freedom and EE turns singular as a consequence;
// - otherwise PlanStatus::kSingular, naming the robot whose coordinates carry EE's null
//   direction and the rows (task, transversality, nonholonomic) that became dependent.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "generator/error_measure.hpp"
#include <tandem/model/system_model.hpp>

namespace tandem::gen {

/// Where a block's robots and rows sit in its EE.
struct BlockLayoutRows {
  int first_robot = 0;            ///< scene index of the block's first robot
  std::vector<int> robot_offset;  ///< first block coordinate of each of the block's robots
  std::vector<int> robot_size;    ///< coordinates of each of the block's robots
  int task_rows = 0;              ///< E^I starts with these, the transversality rows follow
};

/// A joint counts as pinned when |q - mid| reaches this share of its half range. Measured on
/// random open-field goals of the paper robots (docs/robustness.md): every run that ended with a
/// singular EE had a joint at >= 0.9919 of its half range, converged leader-follower runs at
/// most 0.9769.
inline constexpr double kPinnedJointUse = 0.99;

/// Throws the PlanStop naming the cause of a singular EE (see above) at the block state `q`.
[[noreturn]] void throw_singular_ee(const SceneModel& scene, const BlockLayoutRows& layout, const Eigen::VectorXd& q,
                                    const ErrorMeasure& e, double condition);

/// "joint 2 of robot 'leader' pinned at its limit (1.037 rad, limit 1.047 rad, 99.1% of its half
/// range)" for the joint of the scene nearest its limit among those at kPinnedJointUse or more of
/// their half range, at the stacked state `q_all`; empty when none is.
std::string pinned_joint_description(const SceneModel& scene, const Eigen::VectorXd& q_all);

/// `r{i}.x`, `r{i}.theta`, `r{i}.q2`, ...: the trajectory.csv name of a robot coordinate.
std::string coordinate_name(int robot, int coordinate);

}  // namespace tandem::gen
