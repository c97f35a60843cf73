// Centralized generator (Sec. 5): all robots form one block with the error measure (64)
// E = [f_1 - p_d; f_1 - f_i (i = 2..R); T; A_i qd_i] and the cooperative manipulability (55).

#include "generator/block.hpp"
#include "generator/generator.hpp"

namespace tandem::gen {
namespace {

BlockSpec centralized_block(const SceneModel& scene) {
  BlockSpec spec;
  spec.first_robot = 0;
  spec.robot_count = scene.robot_count();
  spec.groups.push_back({0, -1});
  for (int i = 1; i < scene.robot_count(); ++i) spec.groups.push_back({0, i});
  spec.manipulability = BlockManipulability::kCooperative;
  spec.lambda_L = scene.generator.lambda_L;
  spec.reading = scene.generator.reading;
  return spec;
}

class Centralized final : public Generator {
 public:
  Centralized(const SceneModel& scene, CollisionWorld* world, const ObjectReference* reference)
      : scene_(scene), penalty_(scene, world), reference_(reference), block_(scene, centralized_block(scene)) {
    n_ = scene.coordinate_count();
  }

  void acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                    GeneratorDiagnostics* diag) override {
    evaluate(t, q, qd);
    qdd.resize(n_);
    block_.acceleration(qdd);
    if (diag) *diag = block_diagnostics(blocks(), penalty_);
  }

  GeneratorDiagnostics last_diagnostics() const override { return block_diagnostics(blocks(), penalty_); }

  void linear_form(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& Acal,
                   Eigen::VectorXd& b) override {
    evaluate(t, q, qd);
    block_.linear_form(Acal, b);
  }

  Eigen::VectorXd scaled_gains() const override { return block_.gains().stacked(); }
  std::span<const GeneratorBlock> blocks() const override { return std::span(&block_, 1); }

 private:
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    if (penalty_.enabled()) penalty_.update(q);
    block_.evaluate(t, q, qd, leader_target(scene_, reference_, t), penalty_);
  }

  const SceneModel& scene_;
  CollisionPenalty penalty_;
  const ObjectReference* reference_;
  GeneratorBlock block_;
};

}  // namespace

std::unique_ptr<Generator> make_centralized(const SceneModel& scene, CollisionWorld* world,
                                            const ObjectReference* reference) {
  return std::make_unique<Centralized>(scene, world, reference);
}

}  // namespace tandem::gen
