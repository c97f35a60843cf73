#include "generator/index_terms.hpp"

#include <cmath>
#include <sstream>

#include "kinematics/planar_kinematics.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::gen {
namespace {

std::vector<int> joint_variables(const RobotModel& robot, int offset) {
  std::vector<int> vars;
  for (int k = 0; k < robot.joint_count(); ++k) vars.push_back(offset + kin::kFirstJoint + k);
  return vars;
}

/// w = 1/sqrt(det(sum_i adj(P_i)/det(P_i))), evaluated on any scalar type.
template <class S>
S cooperative_w(const SceneModel& scene, const BlockLayout& layout, const S* x) {
  using std::sqrt;
  std::array<S, 6> sum{};
  for (auto& s : sum) s = S(0.0);
  const ManipulabilityMeasure measure = scene.generator.manipulability;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const auto P = kin::manipulability_matrix(scene.robots[i], x + layout[i], measure);
    const auto adj = kin::adjugate3(P);
    const S inv_det = 1.0 / kin::determinant3(P);
    for (int k = 0; k < 6; ++k) sum[k] += adj[k] * inv_det;
  }
  return 1.0 / sqrt(kin::determinant3(sum));
}

[[noreturn]] void throw_joint_limit(const RobotModel& robot, int joint, double value) {
  std::ostringstream s;
  s << "joint " << joint + 1 << " of robot '" << robot.name << "' reached its limit (" << value << " rad)";
  throw PlanStop(PlanStatus::kJointLimitReached, s.str());
}

}  // namespace

void add_single_manipulability(const RobotModel& robot, int offset, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qdot, const GeneratorSettings& settings, IndexJet& out) {
  // w_i is invariant to the platform pose and the wheel angles (docs/design.md, "The Jacobian split"), so the
  // term's variables are the arm joints.
  const double sigma = settings.sigma;
  const ManipulabilityMeasure measure = settings.manipulability;
  accumulate_jet(joint_variables(robot, offset), q, qdot,
                 [&](const auto* x) { return 1.0 / (sigma + kin::manipulability(robot, x + offset, measure)); }, out);
}

void add_cooperative_manipulability(const SceneModel& scene, const BlockLayout& layout,
                                    const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                    IndexJet& out) {
  // w depends on the headings and the joints (not on x, y or the wheels).
  std::vector<int> vars;
  for (int i = 0; i < scene.robot_count(); ++i) {
    vars.push_back(layout[i] + kin::kTheta);
    for (int v : joint_variables(scene.robots[i], layout[i])) vars.push_back(v);
  }
  const double sigma = scene.generator.sigma;
  accumulate_jet(vars, q, qdot, [&](const auto* x) { return 1.0 / (sigma + cooperative_w(scene, layout, x)); },
                 out);
}

void add_joint_limit_penalties(const RobotModel& robot, int offset,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, double rho_m,
                               IndexJet& out) {
  for (int k = 0; k < robot.joint_count(); ++k) {
    const int i = offset + kin::kFirstJoint + k;
    const LinkModel& link = robot.arm.links[k];
    // psi = +(q - q_min) and psi = -(q - q_max); kappa = rho/psi and its derivatives in q.
    for (const auto& [psi, sign] : {std::pair{q[i] - link.lower_limit_rad, 1.0},
                                    std::pair{link.upper_limit_rad - q[i], -1.0}}) {
      if (!(psi > 0.0)) throw_joint_limit(robot, k, q[i]);
      const double k1 = -rho_m / (psi * psi), k2 = 2.0 * rho_m / (psi * psi * psi),
                   k3 = -6.0 * rho_m / (psi * psi * psi * psi);
      out.value += rho_m / psi;
      out.grad[i] += sign * k1;
      out.hess(i, i) += k2;
      out.third[i] += sign * k3 * qdot[i] * qdot[i];
    }
  }
}

double single_manipulability(const RobotModel& robot, const double* q, ManipulabilityMeasure measure) {
  return kin::manipulability(robot, q, measure);
}

double cooperative_manipulability(const SceneModel& scene, const Eigen::VectorXd& q) {
  BlockLayout layout;
  for (int i = 0; i < scene.robot_count(); ++i) layout.push_back(scene.coordinate_offset(i));
  return cooperative_w(scene, layout, q.data());
}

}  // namespace tandem::gen
