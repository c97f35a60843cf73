#include "generator/singularity.hpp"

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "kinematics/planar_kinematics.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::gen {
namespace {

struct PinnedJoint {
  int robot = -1;  // scene index
  int joint = -1;
  double use = 0.0;  // |q - mid| / half range
  double value_rad = 0.0, limit_rad = 0.0;
  int others = 0;  // further pinned joints of the same robot
};

/// The joint of the block nearest its limit, among those pinned; robots in `prefer` first.
PinnedJoint pinned_joint(const SceneModel& scene, const BlockLayoutRows& layout, const Eigen::VectorXd& q,
                         int prefer) {
  PinnedJoint best;
  for (int k = 0; k < static_cast<int>(layout.robot_offset.size()); ++k) {
    const RobotModel& robot = scene.robots[layout.first_robot + k];
    PinnedJoint here;
    for (int j = 0; j < robot.joint_count(); ++j) {
      const LinkModel& link = robot.arm.links[j];
      const double value = q[layout.robot_offset[k] + kin::kFirstJoint + j];
      const double mid = 0.5 * (link.lower_limit_rad + link.upper_limit_rad);
      const double half = 0.5 * (link.upper_limit_rad - link.lower_limit_rad);
      const double use = std::abs(value - mid) / half;
      if (use < kPinnedJointUse) continue;
      if (here.joint >= 0) ++here.others;
      if (use > here.use) {
        const int others = here.others;
        here = {layout.first_robot + k, j, use, value, value > mid ? link.upper_limit_rad : link.lower_limit_rad, others};
      }
    }
    const bool preferred = here.robot == prefer, best_preferred = best.robot == prefer;
    if (here.joint >= 0 && (best.joint < 0 || (preferred && !best_preferred) || (preferred == best_preferred && here.use > best.use)))
      best = here;
  }
  return best;
}

/// Shares (summing to 1) of a unit vector's squared entries over consecutive ranges.
std::vector<double> shares(const Eigen::VectorXd& v, const std::vector<std::array<int, 2>>& ranges) {
  std::vector<double> out;
  for (const auto& [first, size] : ranges) out.push_back(v.segment(first, size).squaredNorm());
  return out;
}

int largest(const std::vector<double>& values) {
  int best = 0;
  for (int k = 1; k < static_cast<int>(values.size()); ++k)
    if (values[k] > values[best]) best = k;
  return best;
}

/// "its null direction lies 93% in robot 'leader' (most in r1.q3), the dependent rows 80% in the
/// transversality rows".
std::string null_direction(const SceneModel& scene, const BlockLayoutRows& layout, const Eigen::MatrixXd& EE,
                           int& robot_out) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(EE, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(EE.cols() - 1), u = svd.matrixU().col(EE.rows() - 1);
  std::vector<std::array<int, 2>> robots;
  for (std::size_t k = 0; k < layout.robot_offset.size(); ++k) robots.push_back({layout.robot_offset[k], layout.robot_size[k]});
  const std::vector<double> by_robot = shares(v, robots);
  const int k = largest(by_robot);
  robot_out = layout.first_robot + k;
  Eigen::Index coordinate = 0;
  v.segment(robots[k][0], robots[k][1]).cwiseAbs().maxCoeff(&coordinate);
  const int transversality = static_cast<int>(EE.rows()) - layout.task_rows - kPlatformConstraints * static_cast<int>(robots.size());
  std::vector<std::array<int, 2>> rows = {{0, layout.task_rows}, {layout.task_rows, transversality}};
  std::vector<std::string> names = {"task rows", "transversality rows"};
  for (std::size_t r = 0; r < robots.size(); ++r) {
    rows.push_back({layout.task_rows + transversality + kPlatformConstraints * static_cast<int>(r), kPlatformConstraints});
    names.push_back("nonholonomic rows of robot '" + scene.robots[layout.first_robot + r].name + "'");
  }
  const std::vector<double> by_rows = shares(u, rows);
  const int g = largest(by_rows);
  std::ostringstream s;
  s.precision(3);
  s << "its null direction lies " << std::lround(100 * by_robot[k]) << "% in robot '" << scene.robots[robot_out].name
    << "' (most in " << coordinate_name(robot_out, static_cast<int>(coordinate)) << "), the dependent rows "
    << std::lround(100 * by_rows[g]) << "% in the " << names[g];
  return s.str();
}

std::string describe(const SceneModel& scene, const PinnedJoint& pinned) {
  std::ostringstream s;
  s << "joint " << pinned.joint + 1 << " of robot '" << scene.robots[pinned.robot].name << "' pinned at its limit ("
    << pinned.value_rad << " rad, limit " << pinned.limit_rad << " rad, " << std::setprecision(4) << 100 * pinned.use
    << std::setprecision(6) << "% of its half range";
  if (pinned.others > 0) s << "; " << pinned.others << " more of its joints pinned";
  s << ")";
  return s.str();
}

}  // namespace

std::string pinned_joint_description(const SceneModel& scene, const Eigen::VectorXd& q_all) {
  BlockLayoutRows layout;
  for (int i = 0; i < scene.robot_count(); ++i) {
    layout.robot_offset.push_back(scene.coordinate_offset(i));
    layout.robot_size.push_back(scene.robots[i].coordinate_count());
  }
  const PinnedJoint pinned = pinned_joint(scene, layout, q_all, -1);
  return pinned.joint >= 0 ? describe(scene, pinned) : std::string();
}

std::string coordinate_name(int robot, int coordinate) {
  static const std::array<const char*, kin::kFirstJoint> platform = {"x", "y", "theta", "phi1", "phi2"};
  const std::string prefix = "r" + std::to_string(robot + 1) + ".";
  if (coordinate < kin::kFirstJoint) return prefix + platform[coordinate];
  return prefix + "q" + std::to_string(coordinate - kin::kFirstJoint + 1);
}

void throw_singular_ee(const SceneModel& scene, const BlockLayoutRows& layout, const Eigen::VectorXd& q,
                       const ErrorMeasure& e, double condition) {
  Eigen::MatrixXd EE(e.E1_q.rows() + e.A.rows(), e.E1_q.cols());
  EE << e.E1_q, e.A;
  int robot = -1;
  const std::string direction = null_direction(scene, layout, EE, robot);
  const PinnedJoint pinned = pinned_joint(scene, layout, q, robot);
  std::ostringstream s;
  if (pinned.joint >= 0) {
    s << describe(scene, pinned) << "; EE turned singular (cond " << condition << ") as a consequence: " << direction;
    throw PlanStop(PlanStatus::kJointLimitReached, s.str());
  }
  s << "singular EE (cond " << condition << "): " << direction;
  throw PlanStop(PlanStatus::kSingular, s.str());
}

}  // namespace tandem::gen
