#include "dynamics/reduced_dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "dynamics/robot_dynamics.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::dyn {
namespace {

Eigen::MatrixXd end_effector_jacobian(const RobotModel& robot, const double* q) {
  std::array<std::array<double, 3>, kin::kMaxCoordinates> J;
  kin::end_effector_jacobian(robot, q, J);
  Eigen::MatrixXd out(3, robot.coordinate_count());
  for (int c = 0; c < robot.coordinate_count(); ++c) out.col(c) << J[c][0], J[c][1], J[c][2];
  return out;
}

Eigen::MatrixXd pfaffian_matrix(const RobotModel& robot, const double* q) {
  std::array<std::array<double, kin::kMaxCoordinates>, 3> A;
  kin::pfaffian(robot, q, A);
  Eigen::MatrixXd out(3, robot.coordinate_count());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < robot.coordinate_count(); ++c) out(r, c) = A[r][c];
  return out;
}

/// Orthonormal basis of null(X); the identity when X has no rows.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& X) {
  if (X.rows() == 0) return Eigen::MatrixXd::Identity(X.cols(), X.cols());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeFullV);
  svd.setThreshold(1e-10);
  const int rank = static_cast<int>(svd.rank());
  return svd.matrixV().rightCols(X.cols() - rank);
}

/// The largest bound trace(G)^3 / det(G) of cond(G) at which reduced_torques solves the normal
/// equations G y = V^T w, G = V^T V (error ~ eps cond(G) |w|).
constexpr double kNormalConditionLimit = 1e8;

}  // namespace

void reduced_dynamics(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                      ReducedDynamics& out) {
  const int robots = scene.robot_count();
  const int n = scene.coordinate_count(), nu = scene.control_count(), np = n - kPlatformConstraints * robots;
  out.M.setZero(n, n);
  out.F.setZero(n);
  out.B.setZero(n, nu);
  Eigen::MatrixXd Np = Eigen::MatrixXd::Zero(n, np);
  Eigen::MatrixXd Jcc = Eigen::MatrixXd::Zero(kTaskDimension * (robots - 1), n);
  out.constraints.setZero(kPlatformConstraints * robots + Jcc.rows(), n);
  Eigen::MatrixXd J0;
  RobotDynamics rd;
  for (int i = 0; i < robots; ++i) {
    const RobotModel& robot = scene.robots[i];
    const int ni = robot.coordinate_count(), offset = scene.coordinate_offset(i), offset_u = scene.control_offset(i);
    const int offset_p = offset - kPlatformConstraints * i;  // null(A_i) has n_i - 3 columns
    robot_dynamics(robot, scene.object, 1.0 / robots, q.data() + offset, qdot.data() + offset, rd);
    out.M.block(offset, offset, ni, ni) = rd.M;
    out.F.segment(offset, ni) = rd.F;
    out.B.block(offset, offset_u, ni, robot.control_count()) = actuation_matrix(robot);
    Np.block(offset, offset_p, ni, ni - kPlatformConstraints) = platform_null_space(robot, q.data() + offset);
    out.constraints.block(kPlatformConstraints * i, offset, kPlatformConstraints, ni) =
        pfaffian_matrix(robot, q.data() + offset);
    const Eigen::MatrixXd Ji = end_effector_jacobian(robot, q.data() + offset);
    if (i == 0) {
      J0 = Ji;
    } else {
      Jcc.block(kTaskDimension * (i - 1), 0, kTaskDimension, J0.cols()) = J0;
      Jcc.block(kTaskDimension * (i - 1), offset, kTaskDimension, ni) = -Ji;
    }
  }
  out.constraints.bottomRows(Jcc.rows()) = Jcc;

  const Eigen::MatrixXd Nc = null_space(Jcc * Np);
  const Eigen::MatrixXd projector = Nc.transpose() * Np.transpose();  // N_c^T N_p^T
  const Eigen::MatrixXd BB = projector * out.B;
  const Eigen::MatrixXd BB_pinv = BB.completeOrthogonalDecomposition().pseudoInverse();
  out.MM = BB_pinv * projector * out.M;
  out.FF = BB_pinv * projector * out.F;
}

Eigen::VectorXd reduced_torques(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                const Eigen::VectorXd& qdd) {
  const int robots = scene.robot_count();
  const int np = scene.coordinate_count() - kPlatformConstraints * robots;
  Eigen::VectorXd w(np);                                            // N_p^T (M qdd + F)
  Eigen::MatrixXd JNp = Eigen::MatrixXd::Zero(kTaskDimension * (robots - 1), np);  // J_cc N_p
  Eigen::VectorXd force;
  Eigen::Matrix<double, kTaskDimension, Eigen::Dynamic> J0Np;
  for (int i = 0; i < robots; ++i) {
    const RobotModel& robot = scene.robots[i];
    const int ni = robot.coordinate_count(), offset = scene.coordinate_offset(i);
    const int offset_p = offset - kPlatformConstraints * i;
    const double* qi = q.data() + offset;
    force.resize(ni);
    generalized_force(robot, scene.object, 1.0 / robots, qi, qdot.data() + offset, qdd.data() + offset, force.data());
    const Eigen::MatrixXd Npi = platform_null_space(robot, qi);
    w.segment(offset_p, ni - kPlatformConstraints).noalias() = Npi.transpose() * force;
    if (robots == 1) break;
    const Eigen::Matrix<double, kTaskDimension, Eigen::Dynamic> JiNp = end_effector_jacobian(robot, qi) * Npi;
    if (i == 0) {
      J0Np = JiNp;
    } else {
      JNp.block(kTaskDimension * (i - 1), 0, kTaskDimension, J0Np.cols()) = J0Np;
      JNp.block(kTaskDimension * (i - 1), offset_p, kTaskDimension, JiNp.cols()) = -JiNp;
    }
  }
  if (JNp.rows() == 0) return w;
  if (JNp.rows() == kTaskDimension) {
    // Two robots: w - V (V^T V)^-1 V^T w with V = JNp^T through the 3 x 3 normal equations, where
    // they are well conditioned: cond(G) <= trace(G)^3 / det(G) (lambda_min >= det / lambda_max^2,
    // lambda_max <= trace) below kNormalConditionLimit keeps their error below ~1e-8 of |w| (about
    // 1e-13 at the paper scenes' conditioning); otherwise (rank loss near a singular chain) the QR.
    const Eigen::Matrix3d G = JNp * JNp.transpose();
    const double trace = G.trace(), det = G.determinant();
    if (det > 0.0 && trace * trace * trace < kNormalConditionLimit * det) {
      const Eigen::Vector3d y = G.llt().solve(JNp * w);
      w.noalias() -= JNp.transpose() * y;
      return w;
    }
  }
  // range(JNp^T) = the first `rank` columns of Q in JNp^T P = Q R: w - Q_r Q_r^T w = Q (0, z_rest)
  // with z = Q^T w (a pivoted QR is several times cheaper than the SVD at 3 x 10).
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(JNp.transpose());
  qr.setThreshold(1e-10);
  Eigen::VectorXd z = w;
  z.applyOnTheLeft(qr.householderQ().transpose());
  z.head(qr.rank()).setZero();
  z.applyOnTheLeft(qr.householderQ());
  return z;
}

}  // namespace tandem::dyn
