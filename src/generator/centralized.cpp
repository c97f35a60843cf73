// Centralized generator (Sec. 5): all robots form one block with the error measure (64)
// E = [f_1 - p_f; f_1 - f_i (i = 2..R); T; A_i qd_i] and the cooperative manipulability (55).

#include "generator/block_terms.hpp"
#include "generator/generator.hpp"

namespace tandem::gen {
namespace {

class Centralized final : public Generator {
 public:
  Centralized(const SceneModel& scene, CollisionWorld* world)
      : scene_(scene), penalty_(scene, world), robot_taylor_(scene.robot_count()) {
    int offset = 0;
    for (const RobotModel& robot : scene.robots) {
      layout_.push_back(offset);
      append_split(robot, scene.generator, offset, split_.related, split_.free);
      offset += robot.coordinate_count();
    }
    n_ = offset;
    const int rows = n_ - kPlatformConstraints * scene.robot_count();
    scaled_gain_vectors(scene.generator, scene.generator.lambda_L, rows, gains_.V, gains_.L);
    gains_.II = Eigen::VectorXd::Constant(kPlatformConstraints * scene.robot_count(), scene.generator.lambda_II);
  }

  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                    GeneratorDiagnostics* diag) override {
    evaluate(q, qd);
    qdd = solver_.acceleration(e_, gains_);
    if (diag) {
      *diag = GeneratorDiagnostics{};
      diag->condition_E = solver_.condition();
      diag->condition_JR = tr_.condition_JR;
      diag->collision_pairs_active = static_cast<long>(penalty_.active_pairs().size());
      for (const auto& p : penalty_.active_pairs()) diag->min_distance_m = std::min(diag->min_distance_m, p.distance_m);
    }
  }

  void linear_form(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& Acal,
                   Eigen::VectorXd& b) override {
    evaluate(q, qd);
    solver_.linear_form(e_, gains_, Acal, b);
  }

  Eigen::VectorXd scaled_gains() const override { return gains_.stacked(); }

 private:
  void evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    if (penalty_.enabled()) penalty_.update(q);
    const int R = scene_.robot_count(), m = kTaskDimension;
    const int chain_rows = m * R;  // f_1 - p_f and f_1 - f_i
    TaylorMatrix& JJ = JJ_;
    JJ.resize(chain_rows + kPlatformConstraints * R, n_, n_);
    for (int i = 0; i < R; ++i) {
      const RobotModel& robot = scene_.robots[i];
      const int off = layout_[i];
      evaluate_robot_taylor(robot, q.data() + off, qd.data() + off, robot_taylor_[i]);
      JJ.set_block(chain_rows + kPlatformConstraints * i, off, robot_taylor_[i].A, off);
    }
    const RobotTaylor& lead = robot_taylor_[0];
    JJ.set_block(0, 0, lead.J, 0);
    for (int i = 1; i < R; ++i) {
      JJ.set_block(m * i, 0, lead.J, 0);
      JJ.set_block(m * i, layout_[i], robot_taylor_[i].J, layout_[i], -1.0);
    }

    index_.reset(n_);
    add_cooperative_manipulability(scene_, layout_, q, qd, index_);
    for (int i = 0; i < R; ++i)
      add_joint_limit_penalties(scene_.robots[i], i, layout_[i], q, qd, scene_.generator.rho_m, index_);
    if (penalty_.enabled()) penalty_.add_to_index(layout_, 0, q, qd, q, index_);
    evaluate_transversality(JJ, index_, qd, split_, tr_);

    const int t = static_cast<int>(tr_.T.size());
    Eigen::VectorXd chain(chain_rows), chain_bias(chain_rows);
    chain.head(m) = lead.pose() - scene_.task.goal;
    chain_bias.head(m) = lead.second_directional();
    for (int i = 1; i < R; ++i) {
      chain.segment(m * i, m) = lead.pose() - robot_taylor_[i].pose();
      chain_bias.segment(m * i, m) = lead.second_directional() - robot_taylor_[i].second_directional();
    }
    e_.E1.resize(chain_rows + t);
    e_.E1 << chain, tr_.T;
    e_.E1_q.resize(chain_rows + t, n_);
    e_.E1_q << JJ.v.topRows(chain_rows), tr_.T_q;
    e_.E1_dot.resize(chain_rows + t);
    e_.E1_dot << JJ.v.topRows(chain_rows) * qd, tr_.T_dot;
    e_.E1_bias.resize(chain_rows + t);
    e_.E1_bias << chain_bias, tr_.T_ddot;
    e_.A.setZero(kPlatformConstraints * R, n_);
    e_.E2.resize(kPlatformConstraints * R);
    e_.E2_bias.resize(kPlatformConstraints * R);
    for (int i = 0; i < R; ++i)
      place_nonholonomic_rows(robot_taylor_[i], qd.segment(layout_[i], scene_.robots[i].coordinate_count()),
                              kPlatformConstraints * i, layout_[i], e_);
    solver_.factorize(e_, scene_.generator.singular_condition);
  }

  const SceneModel& scene_;
  CollisionPenalty penalty_;
  BlockLayout layout_;
  ColumnSplit split_;
  Gains gains_;
  std::vector<RobotTaylor> robot_taylor_;
  TaylorMatrix JJ_;
  IndexJet index_;
  Transversality tr_;
  ErrorMeasure e_;
  BlockSolver solver_;
};

}  // namespace

std::unique_ptr<Generator> make_centralized(const SceneModel& scene, CollisionWorld* world) {
  return std::make_unique<Centralized>(scene, world);
}

}  // namespace tandem::gen
