// Leader-follower generator (Sec. 4): the leader drives its virtual end-effector along the
// reference (the goal at rest in the paper, eq. 31-35), every follower tracks the leader's
// virtual end-effector d(t) = f_1(q_1(t)) (eq. 36-42). Each robot is a block of its own whose
// index sees the other robots as obstacles frozen at the instant.

#include "generator/block.hpp"
#include "generator/generator.hpp"

namespace tandem::gen {
namespace {

class LeaderFollower final : public Generator {
 public:
  LeaderFollower(const SceneModel& scene, CollisionWorld* world, const ObjectReference* reference)
      : scene_(scene), penalty_(scene, world), reference_(reference) {
    for (int i = 0; i < scene.robot_count(); ++i) {
      BlockSpec spec;
      spec.first_robot = i;
      spec.groups = {TaskRowGroup{0, -1}};
      spec.manipulability = BlockManipulability::kSingle;
      // The followers keep the literal reading: only the leader's gains are scaled (Sec. 4.4).
      spec.lambda_L = i == 0 ? scene.generator.lambda_L : scene.generator.follower_lambda_L;
      spec.reading = i == 0 ? scene.generator.reading : GainReading::kLiteral;
      blocks_.emplace_back(scene, spec);
    }
    n_ = scene.coordinate_count();
  }

  void acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                    GeneratorDiagnostics* diag) override {
    if (penalty_.enabled()) penalty_.update(q);
    qdd.resize(n_);
    TaskTarget target = leader_target(scene_, reference_, t);
    for (int i = 0; i < static_cast<int>(blocks_.size()); ++i) {
      GeneratorBlock& b = blocks_[i];
      if (i > 0) target = leader_end_effector(qd, &qdd);
      b.evaluate(t, q, qd, target, penalty_);
      b.acceleration(qdd.segment(b.offset(), b.size()));
    }
    if (diag) *diag = block_diagnostics(blocks_, penalty_);
  }

  GeneratorDiagnostics last_diagnostics() const override { return block_diagnostics(blocks_, penalty_); }

  void linear_form(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& Acal,
                   Eigen::VectorXd& b_out) override {
    if (penalty_.enabled()) penalty_.update(q);
    GeneratorBlock& leader = blocks_[0];
    const int gains = static_cast<int>(leader.gains().stacked().size());
    Acal.setZero(n_, gains);
    b_out.setZero(n_);
    const TaskTarget reference = leader_target(scene_, reference_, t);
    leader.evaluate(t, q, qd, reference, penalty_);
    Eigen::MatrixXd A0;
    Eigen::VectorXd b0;
    leader.linear_form(A0, b0);
    Acal.topRows(leader.size()) = A0;
    b_out.head(leader.size()) = b0;
    // dd = D^2 f_1 + J_1 qdd_1 = p_d'' - Lambda_V e_1' - Lambda_L e_1 on the leader's task rows,
    // so dd = Acal_0 Lambda_1 + p_d'' with Acal_0 = -[diag(e_1'), diag(e_1)] (eq. 46-47).
    const Eigen::VectorXd leader_e1 = leader.error().E1, leader_e1_dot = leader.error().E1_dot;
    for (int i = 1; i < static_cast<int>(blocks_.size()); ++i) {
      GeneratorBlock& b = blocks_[i];
      TaskTarget target = leader_end_effector(qd, nullptr);
      target.acceleration = reference.acceleration;
      b.evaluate(t, q, qd, target, penalty_);
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(b.size(), gains);
      const int half = gains / 2;
      for (int r = 0; r < kTaskDimension; ++r) {
        rhs(r, r) = -leader_e1_dot[r];
        rhs(r, half + r) = -leader_e1[r];
      }
      for (int c = 0; c < gains; ++c) Acal.col(c).segment(b.offset(), b.size()) = b.solve(rhs.col(c));
      b_out.segment(b.offset(), b.size()) = -b.solve(stack_rhs(b));
    }
  }

  Eigen::VectorXd scaled_gains() const override { return blocks_[0].gains().stacked(); }
  std::span<const GeneratorBlock> blocks() const override { return blocks_; }

 private:
  /// d, d' and d'' of the leader's virtual end-effector; d'' with the leader's acceleration when
  /// `qdd` is given.
  TaskTarget leader_end_effector(const Eigen::VectorXd& qd, const Eigen::VectorXd* qdd) const {
    const GeneratorBlock& l = blocks_[0];
    const RobotTaylor& rt = l.robot_taylor(0);
    TaskTarget t;
    t.pose = rt.pose();
    t.velocity = rt.J.v * qd.segment(l.offset(), l.size());
    t.acceleration = rt.second_directional();
    if (qdd) t.acceleration += rt.J.v * qdd->segment(l.offset(), l.size());
    return t;
  }

  /// The right-hand side of eq. (42) with the block's gains.
  static Eigen::VectorXd stack_rhs(const GeneratorBlock& b) {
    const ErrorMeasure& e = b.error();
    const Gains& g = b.gains();
    Eigen::VectorXd rhs(b.size());
    rhs << e.E1_bias + g.V.cwiseProduct(e.E1_dot) + g.L.cwiseProduct(e.E1), e.E2_bias + g.II.cwiseProduct(e.E2);
    return rhs;
  }

  const SceneModel& scene_;
  CollisionPenalty penalty_;
  const ObjectReference* reference_;
  std::vector<GeneratorBlock> blocks_;
};

}  // namespace

std::unique_ptr<Generator> make_leader_follower(const SceneModel& scene, CollisionWorld* world,
                                                const ObjectReference* reference) {
  return std::make_unique<LeaderFollower>(scene, world, reference);
}

}  // namespace tandem::gen
