// Leader-follower generator (Sec. 4): the leader drives its virtual end-effector to p_f
// (eq. 31-35), every follower tracks the leader's virtual end-effector d(t) = f_1(q_1(t))
// (eq. 36-42). Each robot's index sees the other robots as obstacles frozen at the instant.

#include "generator/block_terms.hpp"
#include "generator/generator.hpp"

namespace tandem::gen {
namespace {

struct Target {
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

class LeaderFollower final : public Generator {
 public:
  LeaderFollower(const SceneModel& scene, CollisionWorld* world) : scene_(scene), penalty_(scene, world) {
    int offset = 0;
    for (int i = 0; i < scene.robot_count(); ++i) {
      const RobotModel& robot = scene.robots[i];
      Block b;
      b.offset = offset;
      b.n = robot.coordinate_count();
      append_split(robot, scene.generator, 0, b.split.related, b.split.free);
      const int rows = b.n - kPlatformConstraints;
      const double lambda = i == 0 ? scene.generator.lambda_L : scene.generator.follower_lambda_L;
      GeneratorSettings follower_reading = scene.generator;
      if (i > 0) follower_reading.reading = GainReading::kLiteral;
      scaled_gain_vectors(follower_reading, lambda, rows, b.gains.V, b.gains.L);
      b.gains.II = Eigen::VectorXd::Constant(kPlatformConstraints, scene.generator.lambda_II);
      blocks_.push_back(std::move(b));
      offset += robot.coordinate_count();
    }
    n_ = offset;
  }

  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                    GeneratorDiagnostics* diag) override {
    prepare(q);
    qdd.resize(n_);
    Target target;
    target.pose = scene_.task.goal;
    for (int i = 0; i < static_cast<int>(blocks_.size()); ++i) {
      Block& b = blocks_[i];
      if (i > 0) target = leader_target(q, qd, qdd);
      evaluate_block(i, q, qd, target);
      qdd.segment(b.offset, b.n) = b.solver.acceleration(b.e, b.gains);
    }
    if (diag) fill_diagnostics(*diag);
  }

  void linear_form(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& Acal,
                   Eigen::VectorXd& b_out) override {
    prepare(q);
    const Block& leader = blocks_[0];
    const int gains = 2 * static_cast<int>(leader.gains.V.size());
    Acal.setZero(n_, gains);
    b_out.setZero(n_);
    Target target;
    target.pose = scene_.task.goal;
    evaluate_block(0, q, qd, target);
    Eigen::MatrixXd A0;
    Eigen::VectorXd b0;
    blocks_[0].solver.linear_form(blocks_[0].e, blocks_[0].gains, A0, b0);
    Acal.topRows(leader.n) = A0;
    b_out.head(leader.n) = b0;
    // dd = Acal_0 Lambda_1 with Acal_0 = -[diag(ddot), diag(d - p_f)] on the first m rows (eq. 46-47).
    const Eigen::VectorXd leader_e1 = blocks_[0].e.E1, leader_e1_dot = blocks_[0].e.E1_dot;
    for (int i = 1; i < static_cast<int>(blocks_.size()); ++i) {
      Block& b = blocks_[i];
      Target t = leader_target(q, qd, Eigen::VectorXd());
      t.acceleration.setZero();
      evaluate_block(i, q, qd, t);
      Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(b.n, gains);
      const int half = gains / 2;
      for (int r = 0; r < kTaskDimension; ++r) {
        Ad(r, r) = -leader_e1_dot[r];
        Ad(r, half + r) = -leader_e1[r];
      }
      Acal.middleRows(b.offset, b.n) = solve_columns(b, Ad);
      b_out.segment(b.offset, b.n) = -b.solver.solve(stack_rhs(b));
    }
  }

  Eigen::VectorXd scaled_gains() const override { return blocks_[0].gains.stacked(); }

 private:
  struct Block {
    int offset = 0, n = 0;
    ColumnSplit split;
    Gains gains;
    RobotTaylor rt;
    TaylorMatrix JJ;
    IndexJet index;
    Transversality tr;
    ErrorMeasure e;
    BlockSolver solver;
  };

  void prepare(const Eigen::VectorXd& q) {
    if (penalty_.enabled()) penalty_.update(q);
  }

  /// d, ddot and dd of the leader's virtual end-effector; dd from the leader's acceleration.
  Target leader_target(const Eigen::VectorXd&, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
    const Block& l = blocks_[0];
    Target t;
    t.pose = l.rt.pose();
    t.rate = l.rt.J.v * qd.segment(l.offset, l.n);
    t.acceleration = l.rt.second_directional();
    if (qdd.size()) t.acceleration += l.rt.J.v * qdd.segment(l.offset, l.n);
    return t;
  }

  void evaluate_block(int i, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Target& target) {
    Block& b = blocks_[i];
    const RobotModel& robot = scene_.robots[i];
    const Eigen::VectorXd qi = q.segment(b.offset, b.n), qdi = qd.segment(b.offset, b.n);
    evaluate_robot_taylor(robot, qi.data(), qdi.data(), b.rt);

    TaylorMatrix& JJ = b.JJ;
    JJ.resize(kTaskDimension + kPlatformConstraints, b.n, b.n);
    JJ.set_block(0, 0, b.rt.J, 0);
    JJ.set_block(kTaskDimension, 0, b.rt.A, 0);

    b.index.reset(b.n);
    add_single_manipulability(robot, 0, qi, qdi, scene_.generator, b.index);
    add_joint_limit_penalties(robot, i, 0, qi, qdi, scene_.generator.rho_m, b.index);
    if (penalty_.enabled()) {
      BlockLayout layout(scene_.robot_count(), -1);
      layout[i] = 0;
      penalty_.add_to_index(layout, i, qi, qdi, q, b.index);
    }
    evaluate_transversality(JJ, b.index, qdi, b.split, b.tr);

    const int m = kTaskDimension, t = static_cast<int>(b.tr.T.size());
    ErrorMeasure& e = b.e;
    e.E1.resize(m + t);
    e.E1 << b.rt.pose() - target.pose, b.tr.T;
    e.E1_q.resize(m + t, b.n);
    e.E1_q << b.rt.J.v, b.tr.T_q;
    e.E1_dot.resize(m + t);
    e.E1_dot << b.rt.J.v * qdi - target.rate, b.tr.T_dot;
    e.E1_bias.resize(m + t);
    e.E1_bias << b.rt.second_directional() - target.acceleration, b.tr.T_ddot;
    e.A.resize(kPlatformConstraints, b.n);
    e.E2.resize(kPlatformConstraints);
    e.E2_bias.resize(kPlatformConstraints);
    place_nonholonomic_rows(b.rt, qdi, 0, 0, e);
    b.solver.factorize(e, scene_.generator.singular_condition);
  }

  Eigen::MatrixXd solve_columns(const Block& b, const Eigen::MatrixXd& Ad) const {
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(b.n, Ad.cols());
    rhs.topRows(kTaskDimension) = Ad.topRows(kTaskDimension);
    Eigen::MatrixXd out(b.n, Ad.cols());
    for (int c = 0; c < Ad.cols(); ++c) out.col(c) = b.solver.solve(rhs.col(c));
    return out;
  }

  Eigen::VectorXd stack_rhs(const Block& b) const {
    Eigen::VectorXd rhs(b.n);
    rhs << b.e.E1_bias + b.gains.V.cwiseProduct(b.e.E1_dot) + b.gains.L.cwiseProduct(b.e.E1),
        b.e.E2_bias + b.gains.II.cwiseProduct(b.e.E2);
    return rhs;
  }

  void fill_diagnostics(GeneratorDiagnostics& d) const {
    d = GeneratorDiagnostics{};
    for (const Block& b : blocks_) {
      d.condition_E = std::max(d.condition_E, b.solver.condition());
      d.condition_JR = std::max(d.condition_JR, b.tr.condition_JR);
    }
    d.collision_pairs_active = static_cast<long>(penalty_.active_pairs().size());
    for (const auto& p : penalty_.active_pairs()) d.min_distance_m = std::min(d.min_distance_m, p.distance_m);
  }

  const SceneModel& scene_;
  CollisionPenalty penalty_;
  std::vector<Block> blocks_;
};

}  // namespace

std::unique_ptr<Generator> make_leader_follower(const SceneModel& scene, CollisionWorld* world) {
  return std::make_unique<LeaderFollower>(scene, world);
}

}  // namespace tandem::gen
