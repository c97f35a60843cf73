// The timing stage of a plan: the generator's samples as a path, the scene's reduced dynamics
// as PathDynamics, TOPP-RA, and the re-timed samples with their measures.

#include <tandem/timing/plan_timing.hpp>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <sstream>

#include <tandem/core/error.hpp>
#include <tandem/timing/topp.hpp>

#include "dynamics/reduced_dynamics.hpp"
#include "generator/index_terms.hpp"
#include "kinematics/planar_kinematics.hpp"
#include "planning/sampling.hpp"
#include "core/numbers.hpp"

namespace tandem::timing {
namespace {


/// Orthonormal basis of null(X) (columns); X has full row rank or less.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& X) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeFullV);
  svd.setThreshold(1e-10);
  return svd.matrixV().rightCols(X.cols() - svd.rank());
}

/// Actuator torques that produce no motion: null(N^T B), N a basis of the admissible velocities
/// (null of the Pfaffian and closed-chain rows): BB = N_c^T N_p^T B up to the basis.
Eigen::MatrixXd torque_null_space(const dyn::ReducedDynamics& d) {
  const Eigen::MatrixXd N = null_space(d.constraints);
  return null_space(N.transpose() * d.B);
}

/// The scene's reduced dynamics along a path: u = MM (q' s_ddot + q'' s_dot^2) + FF(q, q' s_dot)
/// with FF quadratic in the velocity (no friction, checked): a = MM q', b = MM q'' + FF(q, q').
class SceneDynamics final : public PathDynamics {
 public:
  explicit SceneDynamics(const SceneModel& scene) : scene_(scene) {
    for (const auto& r : scene.robots) actuators_ += r.control_count();
  }
  int actuator_count() const override { return actuators_; }
  void coefficients(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq,
                    bool with_null_basis, PathCoefficients& out) const override {
    dyn::reduced_dynamics(scene_, q, dq, d_);
    out.a = d_.MM * dq;
    out.b = d_.MM * ddq + d_.FF;
    out.rate = d_.B.transpose() * dq;
    if (with_null_basis) out.null_basis = torque_null_space(d_);
  }

 private:
  const SceneModel& scene_;
  int actuators_ = 0;
  mutable dyn::ReducedDynamics d_;
};

ActuatorLimits stacked_limits(const SceneModel& scene) {
  std::vector<double> torque, velocity;
  for (const RobotModel& r : scene.robots)
    for (int k = 0; k < r.control_count(); ++k) {
      torque.push_back(r.torque_limits.size() ? r.torque_limits[k] : kInfinity);
      velocity.push_back(r.velocity_limits.size() ? r.velocity_limits[k] : kInfinity);
    }
  ActuatorLimits l;
  l.torque = Eigen::Map<Eigen::VectorXd>(torque.data(), static_cast<Eigen::Index>(torque.size()));
  l.velocity = Eigen::Map<Eigen::VectorXd>(velocity.data(), static_cast<Eigen::Index>(velocity.size()));
  return l;
}

/// "<robot>/u<k>" of the stacked actuator j (k from 1, wheels first, as in trajectory.csv).
std::string actuator_name(const SceneModel& scene, int j) {
  for (const RobotModel& r : scene.robots) {
    if (j < r.control_count()) return r.name + "/u" + std::to_string(j + 1);
    j -= r.control_count();
  }
  return "?";
}

HermitePath generator_path(const PlanResult& generated) {
  std::vector<PathKnot> knots;
  for (const TrajectorySample& s : generated.samples) knots.push_back({s.t, s.q, s.qd, s.qdd});
  return HermitePath(std::move(knots));
}

/// The velocity constraints at q, stacked as dyn::ReducedDynamics::constraints: A_i(q_i) per
/// robot (3 rows each), then J_1 q_1' - J_i q_i' = 0 for i > 1 (the closed chain, 3 rows each).
void constraint_rows(const SceneModel& scene, const Eigen::VectorXd& q, Eigen::MatrixXd& C) {
  const int robots = scene.robot_count();
  C.setZero(kPlatformConstraints * robots + kTaskDimension * (robots - 1), scene.coordinate_count());
  std::array<std::array<double, kin::kMaxCoordinates>, 3> A;
  std::array<std::array<double, 3>, kin::kMaxCoordinates> J;
  for (int i = 0; i < robots; ++i) {
    const RobotModel& robot = scene.robots[i];
    const int offset = scene.coordinate_offset(i), n = robot.coordinate_count();
    kin::pfaffian(robot, q.data() + offset, A);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < n; ++c) C(kPlatformConstraints * i + r, offset + c) = A[r][c];
    kin::end_effector_jacobian(robot, q.data() + offset, J);
    for (int pair = 1; pair < robots; ++pair) {
      const int row = kPlatformConstraints * robots + kTaskDimension * (pair - 1);
      if (i != 0 && i != pair) continue;
      const double sign = i == 0 ? 1.0 : -1.0;
      for (int r = 0; r < kTaskDimension; ++r)
        for (int c = 0; c < n; ++c) C(row + r, offset + c) = sign * J[c][r];
    }
  }
}

/// The generator's path with q'(s) projected onto the admissible velocities at q(s). The
/// Hermite interpolant's q' keeps A(q) q' = 0 and the closed chain's J q' = 0 only up to the
/// generator's residual at the knots and the interpolation error between them, both of which
/// the re-timing multiplies by s_dot (up to ~30 on the paper's case 2); the projection
/// q' - C^T (C C^T)^-1 C q' makes them hold to rounding at every s. It moves q' by the size of
/// those residuals (1e-9 relative), far below what the torques can show. q and q'' are the
/// interpolant's.
class AdmissiblePath final : public Path {
 public:
  AdmissiblePath(const SceneModel& scene, HermitePath path) : scene_(scene), path_(std::move(path)) {}
  double s_begin() const override { return path_.s_begin(); }
  double s_end() const override { return path_.s_end(); }
  int dimension() const override { return path_.dimension(); }
  std::vector<double> breakpoints() const override { return path_.breakpoints(); }
  Eigen::VectorXd position(double s) const override { return path_.position(s); }
  void evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const override {
    path_.evaluate(s, q, dq, ddq);
    constraint_rows(scene_, q, C_);
    gram_matrix_.noalias() = C_ * C_.transpose();
    gram_.compute(gram_matrix_);
    residual_.noalias() = C_ * dq;
    dq.noalias() -= C_.transpose() * gram_.solve(residual_);
  }

 private:
  const SceneModel& scene_;
  HermitePath path_;
  mutable Eigen::MatrixXd C_, gram_matrix_;
  mutable Eigen::VectorXd residual_;
  mutable Eigen::LLT<Eigen::MatrixXd> gram_;
};

struct Sampler {
  const SceneModel& scene;
  const Path& path;
  const ToppResult& profile;
  const ActuatorLimits& limits;
  bool split;
  double max_velocity_ratio = 0.0;

  TrajectorySample at(double t) {
    const PathState st = path_state(profile, t);
    Eigen::VectorXd q, dq, ddq;
    path.evaluate(st.s, q, dq, ddq);
    TrajectorySample s;
    s.t = t;
    s.q = q;
    s.qd = dq * st.s_dot;
    s.qdd = dq * st.s_ddot + ddq * (st.s_dot * st.s_dot);
    dyn::ReducedDynamics d;
    dyn::reduced_dynamics(scene, s.q, s.qd, d);
    s.u = dyn::torques(d, s.qdd);
    if (split) s.u = best_split(s.u, torque_null_space(d), limits.torque);
    const Eigen::VectorXd rate = d.B.transpose() * s.qd;
    for (Eigen::Index j = 0; j < rate.size(); ++j)
      if (std::isfinite(limits.velocity[j]))
        max_velocity_ratio = std::max(max_velocity_ratio, std::abs(rate[j]) / limits.velocity[j]);
    s.w.resize(scene.robot_count());
    int offset = 0;
    for (int i = 0; i < scene.robot_count(); ++i) {
      s.w[i] = gen::single_manipulability(scene.robots[i], s.q.data() + offset, scene.generator.manipulability);
      offset += scene.robots[i].coordinate_count();
    }
    s.w_total = gen::cooperative_manipulability(scene, s.q);
    s.object_pose = kin::object_pose(scene.robots[0], s.q.data());
    return s;
  }

  /// Samples at rate_hz from t = 0, and the final instant.
  std::vector<TrajectorySample> all(double rate_hz) {
    const double T = profile.duration_s(), dt = 1.0 / rate_hz;
    std::vector<TrajectorySample> out;
    for (long k = 0; k * dt < T - 1e-9; ++k) out.push_back(at(k * dt));
    out.push_back(at(T));
    return out;
  }
};

/// The profile of a report (the grid arrays back as a ToppResult).
ToppResult profile_of(const TimingReport& report) {
  ToppResult p;
  p.status = ToppStatus::kOk;
  p.s = report.s;
  p.t = report.t_s;
  for (double v : report.s_dot) p.x.push_back(v * v);
  p.s_ddot.assign(report.s_ddot.begin(), report.s_ddot.end() - 1);
  return p;
}

std::shared_ptr<TimingReport> make_report(const SceneModel& scene, const ToppResult& p, const PlanResult& generated) {
  auto r = std::make_shared<TimingReport>();
  r->torque_split = torque_split_name(scene.timing.torque_split);
  r->path_time_s = generated.final_time_s;
  r->duration_s = p.duration_s();
  r->refinements = p.refinements;
  r->max_interior_load = p.max_interior_load;
  const int actuators = static_cast<int>(stacked_limits(scene).torque.size());
  for (size_t i = 0; i < p.s.size(); ++i) {
    r->s.push_back(p.s[i]);
    r->t_s.push_back(p.t[i]);
    r->s_dot.push_back(std::sqrt(p.x[i]));
    r->s_ddot.push_back(p.s_ddot.empty() ? 0.0 : p.s_ddot[std::min(i, p.s_ddot.size() - 1)]);
    const int b = p.binding[i];
    r->binding.push_back(b < 0 ? "" : actuator_name(scene, b % actuators));
    r->binding_limit.push_back(b < 0 ? "" : (b < actuators ? "torque" : "velocity"));
    r->load.push_back(p.load[i]);
  }
  return r;
}

}  // namespace

PlanResult retime_plan(const SceneModel& scene, const PlanResult& generated) {
  check_timing_input(scene);
  if (!generated.converged || generated.samples.size() < 2) {
    PlanResult r = generated;
    r.message += "; timing: optimal not applied (" +
                 std::string(generated.converged ? "no samples" : "the generator did not converge") + ")";
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  const AdmissiblePath path(scene, generator_path(generated));
  const SceneDynamics dynamics(scene);
  const ActuatorLimits limits = stacked_limits(scene);
  ToppSettings settings;
  settings.split = scene.timing.torque_split == TorqueSplit::kOptimized ? Split::kOptimized : Split::kMinimumNorm;
  settings.grid_tolerance = scene.timing.grid_tolerance;
  settings.max_grid_points = scene.timing.max_grid_points;
  const ToppResult profile = solve_topp(path, dynamics, limits, settings);
  PlanResult r = generated;
  if (profile.status != ToppStatus::kOk) {
    r.limits_satisfied = false;
    r.message += "; timing: optimal found no timing: " + profile.message;
    return r;
  }
  Sampler sampler{scene, path, profile, limits, settings.split == Split::kOptimized};
  const double T = profile.duration_s();
  r.samples = sampler.all(scene.output.rate_hz);
  r.metrics = PlanMetrics{};
  const gen::GeneratorDiagnostics none;
  for (const TrajectorySample& s : r.samples) planning::accumulate_metrics(scene, s, none, r.metrics);
  r.metrics.cond_E_max = generated.metrics.cond_E_max;
  r.metrics.cond_JR_max = generated.metrics.cond_JR_max;
  r.metrics.hessian_floor_lift_max = generated.metrics.hessian_floor_lift_max;
  r.metrics.min_distance_m = generated.metrics.min_distance_m;
  r.metrics.initial_closed_chain_residual_m = generated.metrics.initial_closed_chain_residual_m;
  r.final_time_s = T;
  auto report = make_report(scene, profile, generated);
  report->max_velocity_ratio = sampler.max_velocity_ratio;
  // The interior checks too: after ToppSettings::max_refinements rounds an interval may still
  // break a limit between the output samples.
  r.limits_satisfied = r.metrics.max_torque_ratio <= 1.0 + 1e-9 && sampler.max_velocity_ratio <= 1.0 + 1e-9 &&
                       profile.max_interior_load <= 1.0 + 1e-9;
  std::ostringstream note;
  note << "; re-timed by TOPP-RA (timing: optimal, " << report->torque_split << " split): T = " << T
       << " s on the generator's path of " << generated.final_time_s << " s, " << profile.s.size() << " grid points";
  r.message += note.str();
  report->compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.compute_time_s += report->compute_time_s;
  r.timing = std::move(report);
  return r;
}

std::vector<TrajectorySample> resample_retimed(const SceneModel& scene, const PlanResult& generated,
                                               const TimingReport& report, double rate_hz) {
  const AdmissiblePath path(scene, generator_path(generated));
  const ToppResult profile = profile_of(report);
  const ActuatorLimits limits = stacked_limits(scene);
  Sampler sampler{scene, path, profile, limits, report.torque_split == "optimized"};
  return sampler.all(rate_hz);
}

}  // namespace tandem::timing
