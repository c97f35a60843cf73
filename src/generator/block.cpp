#include "generator/block.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "generator/index_terms.hpp"
#include "generator/singularity.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::gen {
namespace {

/// Fills E^II = A qd, its qd-Jacobian A and Adot qd for a robot placed at (row, col) of the block.
void place_nonholonomic_rows(const RobotTaylor& rt, const Eigen::VectorXd& qd_robot, int row, int col,
                             ErrorMeasure& e) {
  const int n = rt.A.cols();
  e.A.block(row, col, 3, n) = rt.A.v;
  e.E2.segment(row, 3).noalias() = rt.A.v * qd_robot;
  e.E2_bias.segment(row, 3).noalias() = rt.A.s1 * qd_robot;  // Adot qd = DA[qd] qd
}

}  // namespace

void append_split(const RobotModel& robot, const GeneratorSettings& settings, int offset, ColumnSplit& split) {
  for (int c = 0; c < robot.coordinate_count(); ++c) {
    bool is_free = false;
    for (int j : settings.free_joints) is_free = is_free || (c == kin::kFirstJoint + j);
    (is_free ? split.free : split.related).push_back(offset + c);
  }
}

TaskTarget leader_target(const SceneModel& scene, const ObjectReference* reference, double t) {
  if (reference) return reference->at(t);
  TaskTarget goal;
  goal.pose = scene.task.goal;
  return goal;
}

GeneratorDiagnostics block_diagnostics(std::span<const GeneratorBlock> blocks, const CollisionPenalty& penalty) {
  GeneratorDiagnostics d;
  for (const GeneratorBlock& b : blocks) {
    d.condition_E = std::max(d.condition_E, b.condition_E());
    d.condition_JR = std::max(d.condition_JR, b.condition_JR());
    d.floor_lift = std::max(d.floor_lift, b.floor_lift());
  }
  d.collision_pairs_active = static_cast<long>(penalty.active_pairs().size());
  for (const auto& p : penalty.active_pairs()) d.min_distance_m = std::min(d.min_distance_m, p.distance_m);
  return d;
}

Gains block_gains(const GeneratorSettings& settings, double lambda_L, GainReading reading, int task_and_transversality,
                  int nonholonomic) {
  Gains g;
  g.L = Eigen::VectorXd::Constant(task_and_transversality, lambda_L);
  const double velocity_gain = reading == GainReading::kLiteral ? settings.lambda_V_ratio * lambda_L
                                                                : settings.lambda_V_ratio * std::sqrt(lambda_L);
  g.V = Eigen::VectorXd::Constant(task_and_transversality, velocity_gain);
  g.II = Eigen::VectorXd::Constant(nonholonomic, settings.lambda_II);
  return g;
}

GeneratorBlock::GeneratorBlock(const SceneModel& scene, const BlockSpec& spec)
    : scene_(scene), spec_(spec), offset_(scene.coordinate_offset(spec.first_robot)),
      robot_taylor_(spec.robot_count) {
  for (int k = 0; k < spec.robot_count; ++k) {
    const RobotModel& robot = scene.robots[spec.first_robot + k];
    robot_offset_.push_back(n_);
    append_split(robot, scene.generator, n_, split_);
    n_ += robot.coordinate_count();
  }
  column_slot_.assign(n_, 0);
  for (int a = 0; a < static_cast<int>(split_.related.size()); ++a) column_slot_[split_.related[a]] = a;
  for (int a = 0; a < static_cast<int>(split_.free.size()); ++a) column_slot_[split_.free[a]] = -a - 1;
  layout_.assign(scene.robot_count(), -1);
  for (int k = 0; k < spec.robot_count; ++k) layout_[spec.first_robot + k] = robot_offset_[k];
  const int nonholonomic = kPlatformConstraints * spec.robot_count;
  gains_ = block_gains(scene.generator, spec.lambda_L, spec.reading, n_ - nonholonomic, nonholonomic);
}

void GeneratorBlock::evaluate(double t, const Eigen::VectorXd& q_all, const Eigen::VectorXd& qd_all,
                              const TaskTarget& target, const CollisionPenalty& penalty) {
  q_ = q_all.segment(offset_, n_);
  qd_ = qd_all.segment(offset_, n_);
  const Eigen::VectorXd &q = q_, &qd = qd_;
  for (int k = 0; k < spec_.robot_count; ++k)
    evaluate_robot_taylor(scene_.robots[spec_.first_robot + k], q.data() + robot_offset_[k],
                          qd.data() + robot_offset_[k], robot_taylor_[k]);
  fill_constraint_matrix();
  evaluate_index(t, q_all, q, qd, target, penalty);
  evaluate_transversality_split(index_, qd, split_, tr_, scene_.generator.hessian_floor);
  fill_task_rows(qd, target);
  assemble(qd);
  if (!solver_.factorize(e_, scene_.generator.singular_condition)) {
    BlockLayoutRows rows{spec_.first_robot, robot_offset_, {}, static_cast<int>(task_.value.size())};
    for (int k = 0; k < spec_.robot_count; ++k) rows.robot_size.push_back(robot_taylor_[k].A.cols());
    throw_singular_ee(scene_, rows, q, e_, solver_.condition());
  }
}

void GeneratorBlock::fill_constraint_matrix() {
  // JJ = [task Jacobian; A] written straight into its related and free columns, the
  // transversality's JJ_R and JJ_F (column_slot_), without JJ itself: the same three-row copies at
  // every evaluation, listed once (copy_plan_, offsets into the coefficient arrays).
  TaylorMatrix &R = tr_.JR, &F = tr_.JF;
  if (copy_plan_.empty()) plan_constraint_copies();
  // The coefficient arrays' storage at this evaluation: sources robot * 8 + pfaffian * 4 + part,
  // destinations free * 4 + part (part: v, s1, s2, E).
  std::vector<const double*>& from_base = copy_sources_;
  from_base.resize(8 * static_cast<std::size_t>(spec_.robot_count));  // (no allocation after the first)
  for (int k = 0; k < spec_.robot_count; ++k) {
    const TaylorMatrix* m[2] = {&robot_taylor_[k].J, &robot_taylor_[k].A};
    for (int pf = 0; pf < 2; ++pf) {
      from_base[8 * k + 4 * pf + 0] = m[pf]->v.data();
      from_base[8 * k + 4 * pf + 1] = m[pf]->s1.data();
      from_base[8 * k + 4 * pf + 2] = m[pf]->s2.data();
      from_base[8 * k + 4 * pf + 3] = m[pf]->E.data();
    }
  }
  const std::array<double*, 8> to_base{R.v.data(), R.s1.data(), R.s2.data(), R.E.data(),
                                       F.v.data(), F.s1.data(), F.s2.data(), F.E.data()};
  for (const ConstraintCopy& c : copy_plan_) {
    const double* from = from_base[c.source] + c.from;
    double* to = to_base[c.destination] + c.to;
    to[0] = c.sign * from[0];  // (times 1.0 is exact: the numbers of a plain copy)
    to[1] = c.sign * from[1];
    to[2] = c.sign * from[2];
  }
}

void GeneratorBlock::plan_constraint_copies() {
  const int task_rows = kTaskDimension * static_cast<int>(spec_.groups.size());
  const int rows = task_rows + kPlatformConstraints * spec_.robot_count;
  TaylorMatrix &R = tr_.JR, &F = tr_.JF;
  R.resize(rows, static_cast<int>(split_.related.size()), n_);
  F.resize(rows, static_cast<int>(split_.free.size()), n_);
  // The coordinates JJ depends on: the union of its robots' J and A (TaylorMatrix::active).
  R.active.clear();
  for (int k = 0; k < spec_.robot_count; ++k) {
    const RobotTaylor& rt = robot_taylor_[k];
    if (rt.J.active.empty() || rt.A.active.empty()) {  // a writer that sets every coordinate
      R.active.clear();
      break;
    }
    for (int j = 0; j < rt.J.coordinates(); ++j)
      if (std::find(rt.J.active.begin(), rt.J.active.end(), j) != rt.J.active.end() ||
          std::find(rt.A.active.begin(), rt.A.active.end(), j) != rt.A.active.end())
        R.active.push_back(robot_offset_[k] + j);
  }
  F.active = R.active;
  // Block (3 rows, robot k's J or A) at (row, col): every coefficient of each of its columns into
  // JJ_R's or JJ_F's column (TaylorMatrix::set_block_column's entries).
  const auto place = [&](int row, int col, int robot, bool pfaffian, double sign) {
    const TaylorMatrix& block = pfaffian ? robot_taylor_[robot].A : robot_taylor_[robot].J;
    const int k = block.cols();
    for (int a = 0; a < k; ++a) {
      const int slot = column_slot_[col + a];
      const bool free = slot < 0;
      const int dst_col = free ? -slot - 1 : slot, dst_cols = free ? F.cols() : R.cols();
      const int source = 8 * robot + 4 * (pfaffian ? 1 : 0), destination = free ? 4 : 0;
      for (int p = 0; p < 3; ++p)
        copy_plan_.push_back({source + p, destination + p, 3 * a, dst_col * rows + row, sign});
      const auto entry = [&](int j) {
        copy_plan_.push_back({source + 3, destination + 3, 3 * (j * k + a), ((col + j) * dst_cols + dst_col) * rows + row, sign});
      };
      if (block.active.empty()) {
        for (int j = 0; j < block.coordinates(); ++j) entry(j);
      } else {
        for (int j : block.active) entry(j);
      }
    }
  };
  for (int k = 0; k < spec_.robot_count; ++k) place(task_rows + kPlatformConstraints * k, robot_offset_[k], k, true, 1.0);
  for (int g = 0; g < static_cast<int>(spec_.groups.size()); ++g) {
    const TaskRowGroup& group = spec_.groups[g];
    const int a = group.robot_a, b = group.robot_b;
    place(kTaskDimension * g, robot_offset_[a], a, false, 1.0);
    if (b >= 0) place(kTaskDimension * g, robot_offset_[b], b, false, -1.0);
  }
}

Eigen::Vector3d GeneratorBlock::steering_object_velocity(const TaskTarget& target) const {
  // The target's rate (the reference's, or the leader's end-effector's for a follower), which does
  // not depend on this block's velocities; at rest (a goal without a reference) the direction of
  // the task error, scaled by sqrt(lambda_L): the object moves along the straight line back to it.
  if (!target.velocity.isZero(0.0)) return target.velocity;
  const Eigen::Vector3d error = robot_taylor_[spec_.groups[0].robot_a].pose() - target.pose;
  return -std::sqrt(spec_.lambda_L) * error;
}

void GeneratorBlock::evaluate_index(double t, const Eigen::VectorXd& q_all, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd, const TaskTarget& target,
                                    const CollisionPenalty& penalty) {
  index_.reset(n_);
  const BlockLayout& layout = layout_;
  if (spec_.manipulability == BlockManipulability::kCooperative) {
    add_cooperative_manipulability(scene_, layout, q, qd, index_);
  } else {
    for (int k = 0; k < spec_.robot_count; ++k)
      add_single_manipulability(scene_.robots[spec_.first_robot + k], robot_offset_[k], q, qd, scene_.generator,
                                index_);
  }
  for (int k = 0; k < spec_.robot_count; ++k)
    add_joint_limit_penalties(scene_.robots[spec_.first_robot + k], robot_offset_[k], q, qd, scene_.generator.rho_m,
                              index_);
  if (scene_.generator.steering.enabled()) {
    const Eigen::Vector3d object_velocity = steering_object_velocity(target);
    for (int k = 0; k < spec_.robot_count; ++k)
      add_steering(scene_.robots[spec_.first_robot + k], robot_offset_[k], q, qd, scene_.generator.steering,
                   object_velocity, t, index_);
  }
  if (penalty.enabled()) penalty.add_to_index(layout, spec_.first_robot, q, qd, q_all, t, index_);
}

void GeneratorBlock::fill_task_rows(const Eigen::VectorXd& qd, const TaskTarget& target) {
  const int rows = kTaskDimension * static_cast<int>(spec_.groups.size());
  task_.value.resize(rows);
  task_.bias.resize(rows);
  task_.jacobian.resize(rows, n_);  // JJ's task rows, from its related and free columns
  for (int a = 0; a < static_cast<int>(split_.related.size()); ++a)
    task_.jacobian.col(split_.related[a]) = tr_.JR.v.col(a).head(rows);
  for (int a = 0; a < static_cast<int>(split_.free.size()); ++a)
    task_.jacobian.col(split_.free[a]) = tr_.JF.v.col(a).head(rows);
  task_.rate.noalias() = task_.jacobian * qd;
  for (int g = 0; g < static_cast<int>(spec_.groups.size()); ++g) {
    const RobotTaylor& a = robot_taylor_[spec_.groups[g].robot_a];
    const int b = spec_.groups[g].robot_b;
    if (b >= 0) {
      task_.value.segment<kTaskDimension>(kTaskDimension * g) = a.pose() - robot_taylor_[b].pose();
      task_.bias.segment<kTaskDimension>(kTaskDimension * g) =
          a.second_directional() - robot_taylor_[b].second_directional();
    } else {
      task_.value.segment<kTaskDimension>(kTaskDimension * g) = a.pose() - target.pose;
      task_.rate.segment<kTaskDimension>(kTaskDimension * g) -= target.velocity;
      task_.bias.segment<kTaskDimension>(kTaskDimension * g) = a.second_directional() - target.acceleration;
    }
  }
}

void GeneratorBlock::assemble(const Eigen::VectorXd& qd) {
  const int task_rows = static_cast<int>(task_.value.size()), t = static_cast<int>(tr_.T.size());
  e_.E1.resize(task_rows + t);
  e_.E1 << task_.value, tr_.T;
  e_.E1_q.resize(task_rows + t, n_);
  e_.E1_q << task_.jacobian, tr_.T_q;
  e_.E1_dot.resize(task_rows + t);
  e_.E1_dot << task_.rate, tr_.T_dot;
  e_.E1_bias.resize(task_rows + t);
  e_.E1_bias << task_.bias, tr_.T_ddot;
  const int constraints = kPlatformConstraints * spec_.robot_count;
  e_.A.setZero(constraints, n_);
  e_.E2.resize(constraints);
  e_.E2_bias.resize(constraints);
  for (int k = 0; k < spec_.robot_count; ++k)
    place_nonholonomic_rows(robot_taylor_[k], qd.segment(robot_offset_[k], robot_taylor_[k].A.cols()),
                            kPlatformConstraints * k, robot_offset_[k], e_);
}

}  // namespace tandem::gen
