// TOPP-RA against hand-computable cases: one degree of freedom q = s on [0, L] with constant
// inertia (bang-bang), with a velocity limit, with a drag term b s_dot^2 (closed-form
// exponential profiles), and two actuators on the same degree of freedom (the torque split).

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include <tandem/timing/topp.hpp>

namespace tandem::timing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// q(s) = s on [0, length]: a straight line, q' = 1, q'' = 0.
HermitePath line(double length, int knots = 11) {
  std::vector<PathKnot> k;
  for (int i = 0; i < knots; ++i) {
    PathKnot p;
    p.s = length * i / (knots - 1);
    p.q = Eigen::VectorXd::Constant(1, p.s);
    p.dq = Eigen::VectorXd::Ones(1);
    p.ddq = Eigen::VectorXd::Zero(1);
    k.push_back(p);
  }
  return HermitePath(k);
}

/// u_j = share_j (mass q'' + drag q'^2 ...) with torques shared among `shares.size()` actuators;
/// the minimum-norm split is u = share * f / |share|^2, the null space the rest.
class PointMass final : public PathDynamics {
 public:
  PointMass(double mass, double drag, Eigen::VectorXd shares) : mass_(mass), drag_(drag), shares_(std::move(shares)) {}
  int actuator_count() const override { return static_cast<int>(shares_.size()); }
  void coefficients(const Eigen::VectorXd&, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq, bool with_null,
                    PathCoefficients& out) const override {
    const Eigen::VectorXd pinv = shares_ / shares_.squaredNorm();  // u = pinv f solves shares . u = f
    out.a = pinv * (mass_ * dq[0]);
    out.b = pinv * (mass_ * ddq[0] + drag_ * dq[0] * dq[0]);
    out.rate = Eigen::VectorXd::Constant(shares_.size(), dq[0]);
    out.null_basis.resize(shares_.size(), 0);
    if (with_null && shares_.size() > 1) {
      Eigen::MatrixXd row = shares_.transpose();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(row, Eigen::ComputeFullV);
      out.null_basis = svd.matrixV().rightCols(shares_.size() - 1);
    }
  }

 private:
  double mass_, drag_;
  Eigen::VectorXd shares_;
};

ToppSettings fine_margin() {
  ToppSettings s;
  s.limit_margin = 1e-6;
  return s;
}

ActuatorLimits limits(std::initializer_list<double> torque, double velocity = kInf) {
  ActuatorLimits l;
  l.torque = Eigen::Map<const Eigen::VectorXd>(torque.begin(), static_cast<Eigen::Index>(torque.size()));
  l.velocity = Eigen::VectorXd::Constant(l.torque.size(), velocity);
  return l;
}

// The tests set the LPs' limit margin to 1e-6, which lengthens T by 1/sqrt(1 - 1e-6) - 1 = 5e-7;
// the grid of 32 intervals has L/2, the switching point, as a grid point, so the piecewise
// constant s_ddot is exact otherwise. 2e-6 relative holds both.
constexpr double kExactTolerance = 2e-6;

TEST(ToppReference, BangBangTimeOfConstantInertia) {
  const double L = 2.0, m = 3.0, U = 1.5;
  const ToppResult r = solve_topp(line(L), PointMass(m, 0.0, Eigen::VectorXd::Ones(1)), limits({U}), fine_margin());
  ASSERT_EQ(r.status, ToppStatus::kOk) << r.message;
  const double T = 2.0 * std::sqrt(L * m / U);  // accelerate at U/m to L/2, brake to rest
  EXPECT_NEAR(r.duration_s(), T, kExactTolerance * T);
  EXPECT_EQ(r.x.front(), 0.0);
  EXPECT_EQ(r.x.back(), 0.0);
  EXPECT_NEAR(r.s_ddot.front(), U / m, 1e-5);
  EXPECT_NEAR(r.s_ddot.back(), -U / m, 1e-5);
  for (double load : r.load) EXPECT_LE(load, 1.0);
}

TEST(ToppReference, VelocityLimitGivesTrapezoid) {
  const double L = 2.0, m = 3.0, U = 1.5, v = 0.8;  // v^2 m / U = 1.28 < L: the cruise is reached
  const ToppResult r = solve_topp(line(L), PointMass(m, 0.0, Eigen::VectorXd::Ones(1)), limits({U}, v), fine_margin());
  ASSERT_EQ(r.status, ToppStatus::kOk) << r.message;
  const double T = L / v + v * m / U;
  // The velocity bound enters the LPs shrunk by 1e-6 as well; the switching points
  // s = v^2 m / (2U) = 0.32 and L - 0.32 fall inside intervals of the 32-interval grid, where
  // the discrete x profile cuts the corner: O(h^2 / L) with h = L / 32 -> below 1e-3 relative.
  EXPECT_NEAR(r.duration_s(), T, 1e-3 * T);
  for (double x : r.x) EXPECT_LE(std::sqrt(x), v);
}

/// u = m s_ddot + c s_dot^2 with |u| <= U: x(s) = (U/c)(1 - exp(-k s)) accelerating and
/// (U/c)(exp(k (L - s)) - 1) braking, k = 2c/m; they meet where exp(-k s*) = 2 / (1 + exp(k L)).
double drag_time(double L, double m, double c, double U) {
  const double k = 2 * c / m, A = 2 / (1 + std::exp(k * L)), s_switch = -std::log(A) / k;
  const double accelerate = std::sqrt(c / U) * (2 / k) * std::atanh(std::sqrt(1 - A));
  const double brake = std::sqrt(c / U) * (2 / k) * std::atan(std::sqrt(std::exp(k * (L - s_switch)) - 1));
  return accelerate + brake;
}

TEST(ToppReference, DragTermConvergesToClosedForm) {
  const double L = 2.0, m = 3.0, c = 2.0, U = 1.5;
  const double T = drag_time(L, m, c, U);
  double previous_error = kInf;
  for (int intervals : {16, 64, 256}) {
    ToppSettings settings = fine_margin();
    settings.initial_intervals = intervals;
    const ToppResult r = solve_topp(line(L), PointMass(m, c, Eigen::VectorXd::Ones(1)), limits({U}), settings);
    ASSERT_EQ(r.status, ToppStatus::kOk) << r.message;
    const double error = std::abs(r.duration_s() - T);
    // TOPP-RA is conservative here: the discrete profile stays inside the true controllable set.
    EXPECT_GE(r.duration_s(), T * (1 - 1e-9));
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
  // 256 intervals: the error is first order in h = L/256 against T ~ 2 s; measured 1.5e-3 s.
  EXPECT_LT(previous_error, 5e-3 * T);
}

TEST(ToppReference, OptimizedSplitUsesBothActuators) {
  // Two actuators drive the same coordinate, limits 1 and 3. Minimum norm splits the force
  // equally: |f| / 2 <= 1, so f <= 2. Any split: f <= 1 + 3 = 4.
  const double L = 2.0, m = 3.0;
  const PointMass two(m, 0.0, Eigen::VectorXd::Ones(2));
  ToppSettings settings = fine_margin();
  const ToppResult min_norm = solve_topp(line(L), two, limits({1.0, 3.0}), settings);
  settings.split = Split::kOptimized;
  const ToppResult optimized = solve_topp(line(L), two, limits({1.0, 3.0}), settings);
  ASSERT_EQ(min_norm.status, ToppStatus::kOk) << min_norm.message;
  ASSERT_EQ(optimized.status, ToppStatus::kOk) << optimized.message;
  const double T_min_norm = 2 * std::sqrt(L * m / 2.0), T_optimized = 2 * std::sqrt(L * m / 4.0);
  EXPECT_NEAR(min_norm.duration_s(), T_min_norm, kExactTolerance * T_min_norm);
  // Clp's feasibility tolerance (1e-7 absolute on rows of ~1 N m) adds to the margin.
  EXPECT_NEAR(optimized.duration_s(), T_optimized, 1e-5 * T_optimized);
  // The best split of the peak force 4 = 1 + 3 loads both actuators fully.
  double peak = 0.0;
  const Eigen::VectorXd u = best_split(Eigen::Vector2d(2.0, 2.0), Eigen::Vector2d(1, -1).normalized(),
                                       Eigen::Vector2d(1.0, 3.0), &peak);
  EXPECT_NEAR(peak, 1.0, 1e-9);
  EXPECT_NEAR(u[0], 1.0, 1e-9);
  EXPECT_NEAR(u[1], 3.0, 1e-9);
}

TEST(ToppReference, OptimizedSplitWithoutNullSpaceMatchesClosedForm) {
  // One actuator: the Clp LPs and the closed-form LPs solve the same problem.
  const double L = 2.0, m = 3.0, c = 2.0, U = 1.5;
  ToppSettings settings = fine_margin();
  const PointMass dyn(m, c, Eigen::VectorXd::Ones(1));
  const ToppResult closed = solve_topp(line(L), dyn, limits({U}, 1.2), settings);
  settings.split = Split::kOptimized;
  const ToppResult clp = solve_topp(line(L), dyn, limits({U}, 1.2), settings);
  ASSERT_EQ(closed.s.size(), clp.s.size());
  for (size_t i = 0; i < closed.s.size(); ++i) EXPECT_NEAR(closed.x[i], clp.x[i], 1e-6) << i;
  EXPECT_NEAR(closed.duration_s(), clp.duration_s(), 1e-6);
}

TEST(ToppReference, PathStateFollowsTheProfile) {
  const double L = 2.0, m = 3.0, U = 1.5;
  const ToppResult r = solve_topp(line(L), PointMass(m, 0.0, Eigen::VectorXd::Ones(1)), limits({U}), fine_margin());
  const double T = r.duration_s();
  EXPECT_NEAR(path_state(r, 0.0).s, 0.0, 1e-15);
  EXPECT_NEAR(path_state(r, T).s, L, 1e-12);
  // Accelerating half: s = (U/m) t^2 / 2.
  const PathState mid = path_state(r, 0.25 * T);
  EXPECT_NEAR(mid.s, 0.5 * (U / m) * std::pow(0.25 * T, 2), 1e-5);
  EXPECT_NEAR(mid.s_dot, (U / m) * 0.25 * T, 1e-5);
}

/// q(s) = s on [0, L] except that q'' = c on [s1, s1 + w) (0 elsewhere): a C1 path whose q''
/// jumps at its breakpoints s1 and s1 + w, reported by breakpoints() when `report` is set.
class WindowPath final : public Path {
 public:
  WindowPath(double length, double s1, double w, double c, bool report)
      : length_(length), s1_(s1), w_(w), c_(c), report_(report) {}
  double s_begin() const override { return 0.0; }
  double s_end() const override { return length_; }
  int dimension() const override { return 1; }
  void evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const override {
    const double in = std::clamp(s - s1_, 0.0, w_);  // how far into the window
    q = Eigen::VectorXd::Constant(1, s + c_ * (0.5 * in * in + w_ * std::max(s - s1_ - w_, 0.0)));
    dq = Eigen::VectorXd::Constant(1, 1.0 + c_ * in);
    ddq = Eigen::VectorXd::Constant(1, s >= s1_ && s < s1_ + w_ ? c_ : 0.0);
  }
  std::vector<double> breakpoints() const override {
    return report_ ? std::vector<double>{s1_, s1_ + w_} : std::vector<double>{};
  }

 private:
  double length_, s1_, w_, c_;
  bool report_;
};

/// |u| / U at s of the profile r on `path` (x and s_ddot of the interval that holds s).
double load_at(const ToppResult& r, const Path& path, double m, double U, double s) {
  const size_t i = std::upper_bound(r.s.begin(), r.s.end(), s) - r.s.begin() - 1;
  const double x = r.x[i] + 2 * (s - r.s[i]) * r.s_ddot[i];
  Eigen::VectorXd q, dq, ddq;
  path.evaluate(s, q, dq, ddq);
  return std::abs(m * (dq[0] * r.s_ddot[i] + ddq[0] * x)) / U;
}

TEST(ToppReference, BreakpointsAreGridPoints) {
  // The window [0.7, 0.704) lies between the interval midpoints of the 32-interval grid (h =
  // 0.0625: 0.6875 and 0.75 are grid points, 0.71875 the midpoint), and it bends the path by
  // c w h / 4 ~ 1e-4, below the grid tolerance set here: only grid points at the breakpoints
  // see its torque m c s_dot^2 (3.8 U when the plain line accelerates through it); interior
  // checks alone would halve the interval around s1 forever, with the jump always inside one.
  const double L = 2.0, m = 3.0, U = 1.5, s1 = 0.7, w = 0.004, c = 2.0;
  ToppSettings settings = fine_margin();
  settings.grid_tolerance = 1e-2;
  const PointMass mass(m, 0.0, Eigen::VectorXd::Ones(1));
  const WindowPath checked(L, s1, w, c, true), unchecked(L, s1, w, c, false);
  const ToppResult with = solve_topp(checked, mass, limits({U}), settings);
  const ToppResult without = solve_topp(unchecked, mass, limits({U}), settings);
  ASSERT_EQ(with.status, ToppStatus::kOk) << with.message;
  ASSERT_EQ(without.status, ToppStatus::kOk) << without.message;
  EXPECT_GT(load_at(without, checked, m, U, s1), 2.0);  // missed: the test can fail
  EXPECT_NE(std::find(with.s.begin(), with.s.end(), s1), with.s.end());
  EXPECT_NE(std::find(with.s.begin(), with.s.end(), s1 + w), with.s.end());
  for (double s : {s1, s1 + 0.5 * w}) EXPECT_LE(load_at(with, checked, m, U, s), 1.0) << s;
  EXPECT_LE(with.max_interior_load, 1.0);
  EXPECT_GT(with.duration_s(), without.duration_s());
  EXPECT_GT(with.dynamics_evaluations, without.dynamics_evaluations);
}

TEST(ToppReference, InfeasibleWithoutLimitsAtAStartAtRest) {
  // q(s) = s^2 / 2 starts at rest (q'(0) = 0) and nothing bounds s_dot there: refused.
  std::vector<PathKnot> k(2);
  for (int i = 0; i < 2; ++i) {
    k[i].s = i;
    k[i].q = Eigen::VectorXd::Constant(1, 0.5 * i * i);
    k[i].dq = Eigen::VectorXd::Constant(1, i);
    k[i].ddq = Eigen::VectorXd::Ones(1);
  }
  const ToppResult r = solve_topp(HermitePath(k), PointMass(1.0, 0.0, Eigen::VectorXd::Ones(1)), limits({kInf}), fine_margin());
  EXPECT_EQ(r.status, ToppStatus::kInfeasible);
}

}  // namespace
}  // namespace tandem::timing
