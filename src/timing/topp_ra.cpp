// TOPP-RA (Pham and Pham, IEEE T-RO 2018): grid from the path's curvature, backward pass of
// controllable sets, greedy forward pass, interior checks and refinement (topp.hpp).

#include <tandem/timing/topp.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <tandem/core/error.hpp>

#include "timing/split_lp.hpp"
#include "timing/two_variable_lp.hpp"
#include "core/numbers.hpp"

namespace tandem::timing {
namespace {

using detail::HalfPlane;
using detail::Range;
/// Two bounds of a controllable set that cross by less than this (relative) are rounding.
constexpr double kCrossingTolerance = 1e-9;

struct Point {
  double s = 0.0;
  Eigen::VectorXd a, b, rate;
  Eigen::MatrixXd N;
  double x_velocity = kInfinity;  // s_dot^2 allowed by the velocity limits (with the margin)
  double tangent = 0.0;      // max |q'|
};

class Solver {
 public:
  Solver(const Path& path, const PathDynamics& dynamics, const ActuatorLimits& limits, const ToppSettings& settings)
      : path_(path), dynamics_(dynamics), limits_(limits), settings_(settings) {}

  ToppResult run() {
    const std::vector<double> grid = with_breakpoints(curvature_grid());
    for (double s : grid) points_.push_back(evaluate(s));
    for (size_t i = 0; i + 1 < points_.size(); ++i) inner_.push_back(interior_points(points_[i].s, points_[i + 1].s));
    ToppResult out;
    for (;;) {
      out = solve_once();
      if (out.status != ToppStatus::kOk) return out;
      const std::vector<int> broken = check_interiors(out);
      if (broken.empty() || out.refinements >= settings_.max_refinements) break;
      if (points_.size() + broken.size() > static_cast<size_t>(settings_.max_grid_points)) {
        out.status = ToppStatus::kGridLimit;
        out.message = "the grid would exceed " + std::to_string(settings_.max_grid_points) + " points";
        return out;
      }
      const int rounds = out.refinements + 1;
      for (auto it = broken.rbegin(); it != broken.rend(); ++it) split_interval(*it);
      refinements_ = rounds;
    }
    return out;
  }

 private:
  int actuators() const { return dynamics_.actuator_count(); }
  bool split() const { return settings_.split == Split::kOptimized; }

  Point evaluate(double s) const {
    Eigen::VectorXd q, dq, ddq;
    path_.evaluate(s, q, dq, ddq);
    PathCoefficients c;
    dynamics_.coefficients(q, dq, ddq, split(), c);
    ++evaluations_;
    throw_unless(c.a.size() == actuators() && c.b.size() == actuators() && c.rate.size() == actuators(),
                 "timing: the dynamics returned coefficients of the wrong size");
    Point p;
    p.s = s;
    p.a = std::move(c.a);
    p.b = std::move(c.b);
    p.rate = std::move(c.rate);
    p.N = split() ? std::move(c.null_basis) : Eigen::MatrixXd(actuators(), 0);
    for (int j = 0; j < actuators(); ++j) {
      const double v = limits_.velocity[j] * (1 - settings_.limit_margin);
      if (std::isfinite(v) && p.rate[j] != 0.0) p.x_velocity = std::min(p.x_velocity, (v / p.rate[j]) * (v / p.rate[j]));
    }
    p.tangent = dq.cwiseAbs().maxCoeff();
    return p;
  }

  /// Halves intervals (from a uniform start) until the path leaves no chord by more than the
  /// tolerance at the interval's midpoint.
  std::vector<double> curvature_grid() const {
    const double s0 = path_.s_begin(), s1 = path_.s_end();
    const int n0 = std::max(1, settings_.initial_intervals);
    struct Span {
      double a, b;
      Eigen::VectorXd qa, qb;  // q at both ends: each test evaluates the midpoint only
    };
    std::vector<double> grid = {s0};
    for (int k = 0; k < n0; ++k) {
      // Depth-first from the left, so that the grid comes out sorted.
      const double a0 = s0 + (s1 - s0) * k / n0, b0 = s0 + (s1 - s0) * (k + 1) / n0;
      std::vector<Span> todo = {{a0, b0, path_.position(a0), path_.position(b0)}};
      while (!todo.empty()) {
        Span span = std::move(todo.back());
        todo.pop_back();
        const double m = 0.5 * (span.a + span.b);
        Eigen::VectorXd qm = path_.position(m);
        const double deviation = (qm - 0.5 * (span.qa + span.qb)).cwiseAbs().maxCoeff();
        const bool room = static_cast<int>(grid.size() + todo.size()) < settings_.max_grid_points / 2;
        if (deviation > settings_.grid_tolerance && room && span.b - span.a > 1e-9 * (s1 - s0)) {
          todo.push_back({m, span.b, qm, std::move(span.qb)});
          todo.push_back({span.a, m, std::move(span.qa), std::move(qm)});
        } else {
          grid.push_back(span.b);
        }
      }
    }
    return grid;
  }

  /// The grid with the path's breakpoints added (where q'' and the torques jump, no interior
  /// check converges: the jump stays inside some interval); those within 1e-9 of the path's
  /// length of a grid point are that point.
  std::vector<double> with_breakpoints(std::vector<double> grid) const {
    const double tolerance = 1e-9 * (path_.s_end() - path_.s_begin());
    for (double b : path_.breakpoints()) {
      const auto next = std::lower_bound(grid.begin(), grid.end(), b);
      const bool near = (next != grid.end() && *next - b <= tolerance) || (next != grid.begin() && b - *(next - 1) <= tolerance);
      if (!near && next != grid.begin() && next != grid.end()) grid.insert(next, b);
    }
    return grid;
  }

  /// The points checked inside (s0, s1): the fractions k / (checks + 1), sorted; points of
  /// `known` inside the interval are reused.
  std::vector<Point> interior_points(double s0, double s1, const std::vector<Point>& known = {}) const {
    std::vector<Point> inner;
    for (const Point& p : known)
      if (p.s > s0 && p.s < s1) inner.push_back(p);
    const int checks = std::max(0, settings_.interior_checks);
    for (int k = 1; k <= checks; ++k) {
      const double s = s0 + (s1 - s0) * k / (checks + 1);
      const bool have = std::any_of(inner.begin(), inner.end(), [&](const Point& p) { return p.s == s; });
      if (!have) inner.push_back(evaluate(s));
    }
    std::sort(inner.begin(), inner.end(), [](const Point& a, const Point& b) { return a.s < b.s; });
    return inner;
  }

  /// Halves interval i; its interior points are shared out to the halves (the midpoint, when
  /// it is one of them, becomes the new grid point).
  void split_interval(int i) {
    const double s0 = points_[i].s, s1 = points_[i + 1].s, mid = 0.5 * (s0 + s1);
    const std::vector<Point> inner = std::move(inner_[i]);
    const auto same = std::find_if(inner.begin(), inner.end(), [&](const Point& p) { return p.s == mid; });
    Point middle = same != inner.end() ? *same : evaluate(mid);
    inner_[i] = interior_points(s0, mid, inner);
    inner_.insert(inner_.begin() + i + 1, interior_points(mid, s1, inner));
    points_.insert(points_.begin() + i + 1, std::move(middle));
  }

  /// Torque limit of actuator j in the LPs (shrunk by the margin).
  double lp_limit(int j) const { return limits_.torque[j] * (1 - settings_.limit_margin); }

  void add_torque_rows(const Eigen::VectorXd& cu, const Eigen::VectorXd& cx, std::vector<HalfPlane>& rows) const {
    for (int j = 0; j < actuators(); ++j) {
      if (!std::isfinite(limits_.torque[j])) continue;
      rows.push_back({cu[j], cx[j], lp_limit(j)});
      rows.push_back({-cu[j], -cx[j], lp_limit(j)});
    }
  }

  /// The half-planes of an interval from p0 to p1 (two_delta = 2 (s1 - s0)), x1 = x + two_delta u
  /// within `next`.
  std::vector<HalfPlane> interval_rows(const Point& p0, const Point& p1, double two_delta, const Range& next) const {
    std::vector<HalfPlane> rows;
    add_torque_rows(p0.a, p0.b, rows);
    add_torque_rows(p1.a + two_delta * p1.b, p1.b, rows);
    rows.push_back({0.0, 1.0, p0.x_velocity});
    rows.push_back({0.0, -1.0, 0.0});
    rows.push_back({two_delta, 1.0, std::min(next.hi, p1.x_velocity)});
    rows.push_back({-two_delta, -1.0, -std::max(next.lo, 0.0)});
    return rows;
  }

  detail::SplitRows split_rows(const Point& p, const Eigen::VectorXd& cu) const {
    detail::SplitRows r;
    std::vector<int> limited;
    for (int j = 0; j < actuators(); ++j)
      if (std::isfinite(limits_.torque[j])) limited.push_back(j);
    const int m = static_cast<int>(limited.size());
    r.cu.resize(m), r.cx.resize(m), r.limit.resize(m), r.N.resize(m, p.N.cols());
    for (int k = 0; k < m; ++k) {
      r.cu[k] = cu[limited[k]];
      r.cx[k] = p.b[limited[k]];
      r.limit[k] = lp_limit(limited[k]);
      r.N.row(k) = p.N.row(limited[k]);
    }
    return r;
  }

  void set_split_lp(const Point& p0, const Point& p1, double two_delta, const Range& next) {
    const Range x_bounds{0.0, p0.x_velocity};
    const Range x1{std::max(next.lo, 0.0), std::min(next.hi, p1.x_velocity)};
    lp_.set_interval(split_rows(p0, p0.a), split_rows(p1, p1.a + two_delta * p1.b), two_delta, x_bounds, x1);
  }

  Range controllable(const Point& p0, const Point& p1, double two_delta, const Range& next) {
    if (!split()) return detail::project_onto_x(interval_rows(p0, p1, two_delta, next));
    set_split_lp(p0, p1, two_delta, next);
    return lp_.x_range();
  }

  double max_u(const Point& p0, const Point& p1, double two_delta, const Range& next, double x) {
    if (!split()) return detail::u_range_at(interval_rows(p0, p1, two_delta, next), x).hi;
    set_split_lp(p0, p1, two_delta, next);
    return lp_.max_u_at(x);
  }

  static bool repair(Range& r) {
    if (r.lo > r.hi && r.lo - r.hi <= kCrossingTolerance * (1.0 + std::abs(r.hi))) r.lo = r.hi;
    r.lo = std::max(r.lo, 0.0);
    return !r.empty();
  }

  std::string at_s(double s) const {
    std::ostringstream o;
    o << "s = " << s;
    return o.str();
  }

  ToppResult solve_once() {
    ToppResult out;
    out.refinements = refinements_;
    const int n = static_cast<int>(points_.size()) - 1;
    double tangent_scale = 0.0;
    for (const Point& p : points_) tangent_scale = std::max(tangent_scale, p.tangent);
    const bool free_start = points_.front().tangent <= 1e-12 * tangent_scale;
    const bool free_end = points_.back().tangent <= 1e-12 * tangent_scale;
    std::vector<Range> K(n + 1);
    K[n] = free_end ? controllable(points_[n], points_[n], 0.0, Range{0.0, kInfinity}) : Range{0.0, 0.0};
    if (!repair(K[n])) return fail(out, "the end of the path cannot be reached at rest");
    for (int i = n - 1; i >= 0; --i) {
      K[i] = controllable(points_[i], points_[i + 1], 2 * (points_[i + 1].s - points_[i].s), K[i + 1]);
      if (!repair(K[i])) return fail(out, "no timing reaches the end within the limits from " + at_s(points_[i].s));
    }
    double x = free_start ? K[0].hi : 0.0;
    if (!std::isfinite(x)) return fail(out, "the path starts at rest and nothing bounds s_dot there");
    if (!free_start && K[0].lo > 0) return fail(out, "the path cannot start at rest");
    out.s.push_back(points_[0].s);
    out.x.push_back(x);
    for (int i = 0; i < n; ++i) {
      const double two_delta = 2 * (points_[i + 1].s - points_[i].s);
      double u = max_u(points_[i], points_[i + 1], two_delta, K[i + 1], x);
      if (!std::isfinite(u)) u = (K[i + 1].lo - x) / two_delta;  // LP tolerance: stay in K
      const double x1 = std::clamp(x + two_delta * u, K[i + 1].lo, K[i + 1].hi);
      out.s_ddot.push_back((x1 - x) / two_delta);
      out.s.push_back(points_[i + 1].s);
      out.x.push_back(x1);
      x = x1;
    }
    out.t.push_back(0.0);
    for (int i = 0; i < n; ++i) {
      const double speed = std::sqrt(out.x[i]) + std::sqrt(out.x[i + 1]);
      if (!(speed > 0)) return fail(out, "the timing stops on the path at " + at_s(points_[i].s));
      out.t.push_back(out.t.back() + 2 * (out.s[i + 1] - out.s[i]) / speed);
    }
    record_loads(out);
    out.dynamics_evaluations = evaluations_;
    out.status = ToppStatus::kOk;
    return out;
  }

  static ToppResult& fail(ToppResult& out, const std::string& message) {
    out.status = ToppStatus::kInfeasible;
    out.message = message;
    return out;
  }

  /// Largest load at point p for s_ddot = u, s_dot^2 = x; `index` gets its constraint.
  double load(const Point& p, double u, double x, int* index) {
    const Eigen::VectorXd torque = p.a * u + p.b * x;
    Eigen::VectorXd used = torque;
    if (split()) detail::best_split_load(torque, p.N, limits_.torque, &used);
    double worst = -1.0;
    for (int j = 0; j < actuators(); ++j) {
      const double tl = std::abs(used[j]) / limits_.torque[j];
      const double vl = std::abs(p.rate[j]) * std::sqrt(std::max(x, 0.0)) / limits_.velocity[j];
      if (std::isfinite(limits_.torque[j]) && tl > worst) worst = tl, *index = j;
      if (std::isfinite(limits_.velocity[j]) && vl > worst) worst = vl, *index = actuators() + j;
    }
    return worst;
  }

  void record_loads(ToppResult& out) {
    const int n = static_cast<int>(points_.size()) - 1;
    for (int i = 0; i <= n; ++i) {
      int index = -1;
      const double u = out.s_ddot.empty() ? 0.0 : out.s_ddot[std::min(i, n - 1)];
      out.load.push_back(load(points_[i], u, out.x[i], &index));
      out.binding.push_back(index);
    }
  }

  /// Intervals whose interior breaks a limit at one of the checked fractions.
  std::vector<int> check_interiors(ToppResult& out) {
    std::vector<int> broken;
    out.max_interior_load = 0.0;
    for (size_t i = 0; i + 1 < points_.size(); ++i) {
      bool bad = false;
      for (const Point& p : inner_[i]) {
        int index = -1;
        const double x = out.x[i] + 2 * (p.s - points_[i].s) * out.s_ddot[i];
        const double l = load(p, out.s_ddot[i], x, &index);
        out.max_interior_load = std::max(out.max_interior_load, l);
        bad = bad || l > 1.0 - 0.5 * settings_.limit_margin;  // keeps room for the excursions between checks
      }
      if (bad) broken.push_back(static_cast<int>(i));
    }
    return broken;
  }

  const Path& path_;
  const PathDynamics& dynamics_;
  const ActuatorLimits& limits_;
  const ToppSettings& settings_;
  std::vector<Point> points_;
  std::vector<std::vector<Point>> inner_;  // per interval: the points its interior is checked at
  detail::SplitLp lp_;
  int refinements_ = 0;
  mutable long evaluations_ = 0;
};

}  // namespace

ToppResult solve_topp(const Path& path, const PathDynamics& dynamics, const ActuatorLimits& limits,
                      const ToppSettings& settings) {
  const int m = dynamics.actuator_count();
  throw_unless(limits.torque.size() == m && limits.velocity.size() == m,
               "timing: " + std::to_string(m) + " actuators but " + std::to_string(limits.torque.size()) +
                   " torque and " + std::to_string(limits.velocity.size()) + " velocity limits");
  throw_unless((limits.torque.array() > 0).all() && (limits.velocity.array() > 0).all(),
               "timing: limits must be positive (+inf: none)");
  Solver solver(path, dynamics, limits, settings);
  return solver.run();
}

PathState path_state(const ToppResult& p, double t) {
  PathState st;
  if (p.s.empty()) return st;
  const size_t n = p.s.size() - 1;
  if (t >= p.t.back() || n == 0) {
    st.s = p.s.back();
    st.s_dot = std::sqrt(p.x.back());
    st.s_ddot = n ? p.s_ddot.back() : 0.0;
    return st;
  }
  const size_t i = std::min<size_t>(std::upper_bound(p.t.begin(), p.t.end(), std::max(t, 0.0)) - p.t.begin() - 1, n - 1);
  const double tau = std::max(t, 0.0) - p.t[i];
  const double v0 = std::sqrt(p.x[i]);
  st.s_ddot = p.s_ddot[i];
  st.s_dot = std::max(v0 + st.s_ddot * tau, 0.0);
  st.s = std::clamp(p.s[i] + v0 * tau + 0.5 * st.s_ddot * tau * tau, p.s[i], p.s[i + 1]);
  return st;
}

Eigen::VectorXd best_split(const Eigen::VectorXd& u_min, const Eigen::MatrixXd& null_basis,
                           const Eigen::VectorXd& torque_limits, double* peak_load) {
  Eigen::VectorXd u;
  const double peak = detail::best_split_load(u_min, null_basis, torque_limits, &u);
  if (peak_load) *peak_load = peak;
  return u;
}

}  // namespace tandem::timing
