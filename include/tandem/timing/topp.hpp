#pragma once
/// @file
/// Time-optimal timing of a fixed path under actuator torque and velocity limits by
/// reachability analysis (TOPP-RA: H. Pham, Q.-C. Pham, "A New Approach to Time-Optimal Path
/// Parameterization Based on Reachability Analysis", IEEE T-RO 34(3), 2018).
///
/// Along a path q(s) with s = s(t), qd = q' s_dot and qdd = q' s_ddot + q'' s_dot^2. For
/// dynamics without velocity-linear terms (no viscous friction) the actuator torques are then
/// u = a(s) s_ddot + b(s) s_dot^2 + N(s) z: a and b the minimum-norm torques, N a basis of the
/// torques that produce no motion (an over-actuated system), z free. With x = s_dot^2 and
/// u_i = s_ddot constant on each grid interval [s_i, s_i+1], x_i+1 = x_i + 2 (s_i+1 - s_i) u_i.
/// A backward pass computes the controllable sets K_i (the x_i from which s_end is reached at
/// rest within every limit), a forward pass takes the largest u_i that stays in K_i+1. The
/// constraints of an interval are imposed at both of its ends (the paper's interpolation
/// scheme), so the limits hold at every grid point from both sides; the solver then checks the
/// interior of every interval and refines the grid where a limit is broken.

#include <Eigen/Core>
#include <string>
#include <vector>

#include <tandem/timing/path.hpp>

namespace tandem::timing {

/// The actuators seen along the path at one point (units: N m per unit s_ddot or s_dot^2).
struct PathCoefficients {
  Eigen::VectorXd a;           ///< minimum-norm torques per unit s_ddot
  Eigen::VectorXd b;           ///< minimum-norm torques per unit s_dot^2
  Eigen::MatrixXd null_basis;  ///< actuators x r: torques that produce no motion; 0 columns: none
  Eigen::VectorXd rate;        ///< actuator velocities per unit s_dot
};

/// The dynamics of whatever moves along the path, as the timing stage needs it.
class PathDynamics {
 public:
  virtual ~PathDynamics() = default;
  virtual int actuator_count() const = 0;
  /// Coefficients at q with q' = dq, q'' = ddq; `null_basis` only when `with_null_basis`.
  virtual void coefficients(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq,
                            bool with_null_basis, PathCoefficients& out) const = 0;
};

/// Symmetric limits per actuator: |u_j| <= torque[j], |rate_j s_dot| <= velocity[j]; +inf: none.
struct ActuatorLimits {
  Eigen::VectorXd torque;
  Eigen::VectorXd velocity;
};

/// How the torques of an over-actuated system are split among its actuators.
enum class Split {
  kMinimumNorm,  ///< u = a s_ddot + b s_dot^2 (the paper's eq. 14): 2-variable LPs in closed form
  kOptimized,    ///< u + N z with z chosen inside each LP (Clp): every split that keeps the limits
};

struct ToppSettings {
  Split split = Split::kMinimumNorm;
  /// Grid from the path's curvature: intervals are halved until the path deviates from the
  /// chord of each interval by at most this (max over coordinates, path units; ~ h^2 |q''| / 8).
  /// The path's breakpoints() are grid points as well.
  double grid_tolerance = 1e-4;
  int initial_intervals = 32;     ///< uniform start of the curvature refinement
  int max_grid_points = 20000;
  int max_refinements = 12;       ///< rounds of refinement where an interval's interior breaks a limit
  /// Interior points checked per interval after each solve: fractions k/(n+1) of the interval.
  /// Their dynamics are evaluated once and kept; on a split the midpoint becomes a grid point
  /// and the others go to the halves.
  int interior_checks = 1;
  /// The LPs use the limits shrunk by this fraction, and an interior check above 1 - margin/2
  /// refines: the torques between the checked points stay inside the true limits (excursions of
  /// up to 4.4e-5 between checks were measured on the paper's case 2), and rounding and Clp's
  /// tolerance (1e-7) cannot cross them. Costs T a factor 1/sqrt(1 - margin).
  double limit_margin = 5e-4;
};

enum class ToppStatus { kOk, kInfeasible, kGridLimit };

/// The time-optimal profile on its grid. s_dot = sqrt(x); s_ddot[i] holds on [s_i, s_i+1].
struct ToppResult {
  ToppStatus status = ToppStatus::kInfeasible;
  std::string message;
  std::vector<double> s, x, s_ddot, t;  ///< t_i: time at s_i (t_0 = 0)
  std::vector<int> binding;             ///< per grid point: the most loaded constraint (see load)
  std::vector<double> load;             ///< its load: |u_j| / u_max,j (binding < actuators) or
                                        ///< |rate_j s_dot| / v_max,j (binding = actuators + j); -1: none
  int refinements = 0;                  ///< rounds of interior refinement taken
  double max_interior_load = 0.0;       ///< largest load found at the interior checks of the final grid
  long dynamics_evaluations = 0;        ///< PathDynamics::coefficients calls (the stage's main cost)
  double duration_s() const { return t.empty() ? 0.0 : t.back(); }
};

/// Solves the time-optimal rest-to-rest timing of `path`: s_dot = 0 at both ends, except at an
/// end where q' = 0 (the path itself starts or ends at rest), where s_dot is left free.
/// @throws Error when the dynamics' sizes do not match the limits.
ToppResult solve_topp(const Path& path, const PathDynamics& dynamics, const ActuatorLimits& limits,
                      const ToppSettings& settings = {});

/// s(t), s_dot(t), s_ddot(t) of a ToppResult (constant s_ddot on each interval).
struct PathState {
  double s = 0.0, s_dot = 0.0, s_ddot = 0.0;
};
PathState path_state(const ToppResult& profile, double t);

/// The split with the lowest peak load for torques u_min + N z: returns u and its peak load
/// max_j |u_j| / u_max,j (Clp). With no null space, u_min itself.
Eigen::VectorXd best_split(const Eigen::VectorXd& u_min, const Eigen::MatrixXd& null_basis,
                           const Eigen::VectorXd& torque_limits, double* peak_load = nullptr);

}  // namespace tandem::timing
