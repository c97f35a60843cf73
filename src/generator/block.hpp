#pragma once
// One generator block, the assembly both generators share (Sec. 4: a block is one robot; Sec. 5:
// all robots). At a state it evaluates, in this order:
//   the robots' Taylor data f_i, J_i, A_i;  JJ = [task Jacobian; A] (as its columns JJ_R, JJ_F);  the block's index
//   (manipulability, joint limits, collision penalties);  the transversality T (eq. 30, 39, 63);
//   the task rows;  E = [task; T; A qd] (eq. 31, 40, 64);  the factorisation of EE.
// The generators differ only in the robots a block holds, its task-row groups and its
// manipulability; the moving reference p_d(t) enters as the target of the task rows.

#include <span>
#include <vector>

#include "generator/collision_penalty.hpp"
#include "generator/error_measure.hpp"
#include "generator/generator.hpp"
#include "generator/robot_taylor.hpp"
#include "generator/transversality.hpp"
#include <tandem/planning/reference.hpp>

namespace tandem::gen {

/// Where a group of task rows must bring the object: pose, rate and acceleration of the target.
using TaskTarget = ReferenceSample;

/// m = 3 task rows: e = f_a - target (robot_b < 0) or e = f_a - f_b (both robots in the block).
struct TaskRowGroup {
  int robot_a = 0;
  int robot_b = -1;
};

/// The task rows of E^I with what the acceleration-level generator needs of them.
struct TaskRows {
  Eigen::VectorXd value;     // e
  Eigen::MatrixXd jacobian;  // de/dq
  Eigen::VectorXd rate;      // de/dt = de/dq qd - target rate
  Eigen::VectorXd bias;      // d^2e/dt^2 - de/dq qdd = D^2 f[qd, qd] - target acceleration
};

enum class BlockManipulability { kSingle, kCooperative };  // eq. (22) per robot, or eq. (55)

/// The constant description of a block: robots first..first+count-1 (contiguous in the stacked
/// coordinates), their task-row groups, the manipulability of the index and the gains.
struct BlockSpec {
  int first_robot = 0;
  int robot_count = 1;
  std::vector<TaskRowGroup> groups;
  BlockManipulability manipulability = BlockManipulability::kSingle;
  double lambda_L = 1.0;
  GainReading reading = GainReading::kLiteral;
};

class GeneratorBlock {
 public:
  GeneratorBlock(const SceneModel& scene, const BlockSpec& spec);

  /// Evaluates the block at the stacked state (q_all, qd_all) with `target` for the groups
  /// that have one, and factorises EE, at motion time `t` (s; index terms that depend on time read
  /// it). `penalty` was updated at q_all (or is disabled).
  /// @throws PlanStop (singular EE, joint limit).
  void evaluate(double t, const Eigen::VectorXd& q_all, const Eigen::VectorXd& qd_all, const TaskTarget& target,
                const CollisionPenalty& penalty);

  /// qdd of the block's coordinates with its own gains (eq. 35, 42, 66).
  Eigen::VectorXd acceleration() const { return solver_.acceleration(e_, gains_); }
  /// The same into `qdd` (the block's size).
  void acceleration(Eigen::Ref<Eigen::VectorXd> qdd) const { solver_.acceleration(e_, gains_, qdd); }
  /// Its gain-linear form qdd = Acal Lambda + b (eq. 43, 67).
  void linear_form(Eigen::MatrixXd& Acal, Eigen::VectorXd& b) const { solver_.linear_form(e_, gains_, Acal, b); }
  /// -EE^-1 rhs for any right-hand side of the block's size.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const { return solver_.solve(rhs); }

  int offset() const { return offset_; }        // first stacked coordinate of the block
  int size() const { return n_; }               // coordinates of the block
  int task_rows() const { return kTaskDimension * static_cast<int>(spec_.groups.size()); }  // E^I's first rows
  const Gains& gains() const { return gains_; }
  const ErrorMeasure& error() const { return e_; }
  /// Taylor data of the block's k-th robot (k from 0) at the last evaluation.
  const RobotTaylor& robot_taylor(int k) const { return robot_taylor_[k]; }
  double condition_E() const { return solver_.condition(); }
  double condition_JR() const { return tr_.condition_JR(); }
  double floor_lift() const { return tr_.floor_lift; }

 private:
  void evaluate_index(double t, const Eigen::VectorXd& q_all, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                      const TaskTarget& target, const CollisionPenalty& penalty);
  Eigen::Vector3d steering_object_velocity(const TaskTarget& target) const;
  void fill_constraint_matrix();
  void plan_constraint_copies();
  void fill_task_rows(const Eigen::VectorXd& qd, const TaskTarget& target);
  void assemble(const Eigen::VectorXd& qd);

  const SceneModel& scene_;
  BlockSpec spec_;
  int offset_ = 0, n_ = 0;
  std::vector<int> robot_offset_;  // per robot of the block, in block coordinates
  BlockLayout layout_;             // per robot of the scene: its offset in the block, or -1
  Eigen::VectorXd q_, qd_;         // the block's coordinates at the last evaluation
  ColumnSplit split_;
  std::vector<int> column_slot_;   // per block coordinate: its column in JJ_R (a), or in JJ_F (-a - 1)
  // One three-row copy of fill_constraint_matrix: from coefficient array `source` (robot * 8 +
  // (A ? 4 : 0) + part, part 0 .. 3 for v, s1, s2, E of its J or A) at offset `from`, times `sign`,
  // into array `destination` ((JJ_F ? 4 : 0) + part) at offset `to`.
  struct ConstraintCopy {
    int source, destination;
    int from, to;
    double sign;
  };
  std::vector<const double*> copy_sources_;  // fill_constraint_matrix's workspace
  std::vector<ConstraintCopy> copy_plan_;  // planned at the first evaluation (the sizes and active sets are fixed)
  Gains gains_;
  std::vector<RobotTaylor> robot_taylor_;
  IndexJet index_;
  Transversality tr_;
  TaskRows task_;
  ErrorMeasure e_;
  BlockSolver solver_;
};

/// The target of the leader's task rows at motion time t: the reference, or the goal at rest.
TaskTarget leader_target(const SceneModel& scene, const ObjectReference* reference, double t);

/// Conditioning over the blocks and the pairs the penalty saw at the last evaluation.
GeneratorDiagnostics block_diagnostics(std::span<const GeneratorBlock> blocks, const CollisionPenalty& penalty);

/// Appends robot `robot`'s columns, offset by `offset`, to the split (eq. 27, 60): F = its free
/// joints (generator.free_joints), R = all its other coordinates.
void append_split(const RobotModel& robot, const GeneratorSettings& settings, int offset, ColumnSplit& split);

/// Gains of a block with `task_and_transversality` rows in E^I and `nonholonomic` rows in E^II:
/// Lambda_L^I, Lambda_V^I from lambda_L in `reading` (docs/design.md, "Choices where the paper is silent or wrong"), Lambda_L^II.
Gains block_gains(const GeneratorSettings& settings, double lambda_L, GainReading reading, int task_and_transversality,
                  int nonholonomic);

}  // namespace tandem::gen
