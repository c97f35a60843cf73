#include "generator/generator.hpp"

#include <cmath>

#include "generator/block_terms.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::gen {

std::unique_ptr<Generator> make_leader_follower(const SceneModel& scene, CollisionWorld* world);
std::unique_ptr<Generator> make_centralized(const SceneModel& scene, CollisionWorld* world);

std::unique_ptr<Generator> make_generator(const SceneModel& scene, CollisionWorld* world) {
  if (scene.generator.method == Method::kLeaderFollower) return make_leader_follower(scene, world);
  return make_centralized(scene, world);
}

void scaled_gain_vectors(const GeneratorSettings& settings, double lambda_L, int size, Eigen::VectorXd& V,
                         Eigen::VectorXd& L) {
  L = Eigen::VectorXd::Constant(size, lambda_L);
  const double velocity_gain = settings.reading == GainReading::kLiteral ? settings.lambda_V_ratio * lambda_L
                                                                        : settings.lambda_V_ratio * std::sqrt(lambda_L);
  V = Eigen::VectorXd::Constant(size, velocity_gain);
}

void append_split(const RobotModel& robot, const GeneratorSettings& settings, int offset,
                  std::vector<int>& related, std::vector<int>& free) {
  const int n = robot.coordinate_count();
  for (int c = 0; c < n; ++c) {
    bool is_free = false;
    for (int j : settings.free_joints) is_free = is_free || (c == kin::kFirstJoint + j);
    (is_free ? free : related).push_back(offset + c);
  }
}

void place_nonholonomic_rows(const RobotTaylor& rt, const Eigen::VectorXd& qd_robot, int row, int col,
                             ErrorMeasure& e) {
  const int n = rt.A.cols();
  e.A.block(row, col, 3, n) = rt.A.v;
  e.E2.segment(row, 3) = rt.A.v * qd_robot;
  e.E2_bias.segment(row, 3) = rt.A.s1 * qd_robot;  // Adot qd = DA[qd] qd
}

}  // namespace tandem::gen
