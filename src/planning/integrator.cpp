#include "planning/integrator.hpp"

#include <boost/numeric/odeint.hpp>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "planning/quintic_hermite.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::planning {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
/// odeint's step size control (default_step_adjuster), and, with `hold_after_rejection`, the rule
/// of Hairer's DOPRI5 that odeint lacks: the step accepted right after a rejected one does not grow
/// (odeint grows it by up to 5x when its error is below half the tolerance, and with the penalties
/// on the next attempt is often rejected again; docs/PERFORMANCE.md, "Static meshes at 3x: the
/// samples"). With `shrink_by_observed_order`, a second rejection from one start shrinks by the
/// error's order seen over the two attempts (observed_order_step). Every accepted step still meets
/// the tolerance.
class StepAdjuster : public odeint::default_step_adjuster<double, double> {
 public:
  using Base = odeint::default_step_adjuster<double, double>;
  explicit StepAdjuster(double max_dt = 0.0, bool hold_after_rejection = false, bool shrink_by_observed_order = false)
      : Base(max_dt), hold_after_rejection_(hold_after_rejection), shrink_by_observed_order_(shrink_by_observed_order) {}
  double decrease_step(double dt, double error, int error_order) const {
    const bool again = rejected_;
    const double previous_dt = rejected_dt_, previous_error = rejected_error_;
    rejected_ = true;
    rejected_dt_ = dt;
    rejected_error_ = error;
    const double odeint_dt = Base::decrease_step(dt, error, error_order);
    if (!shrink_by_observed_order_ || !again || !(dt < previous_dt)) return odeint_dt;
    return std::min(odeint_dt, observed_order_step(dt, error, previous_dt, previous_error, error_order));
  }
  double increase_step(double dt, double error, int stepper_order) const {
    const bool hold = hold_after_rejection_ && rejected_;
    rejected_ = false;
    return hold ? dt : Base::increase_step(dt, error, stepper_order);
  }

 private:
  /// The step after a second rejection from one start: the error's order in dt seen over the two
  /// attempts, p = log(e1 / e2) / log(h1 / h2), clamped to [1, error_order - 1] (odeint assumes
  /// error_order - 1 = 3), in odeint's own rule h2 max(0.9 e2^(-1/p), 0.2). Across a kink of the
  /// right-hand side the error falls like h, not like h^3, and odeint's rule then takes several
  /// more rejections to get there.
  static double observed_order_step(double dt, double error, double previous_dt, double previous_error,
                                    int error_order) {
    const double order = std::log(previous_error / error) / std::log(previous_dt / dt);
    const double p = std::clamp(std::isfinite(order) ? order : 1.0, 1.0, double(error_order - 1));
    return dt * std::max(0.9 * std::pow(error, -1.0 / p), 0.2);
  }

  bool hold_after_rejection_;
  bool shrink_by_observed_order_;
  mutable bool rejected_ = false;  // odeint calls the adjuster through const members
  mutable double rejected_dt_ = 0.0, rejected_error_ = 0.0;  // the last rejected attempt's size and error
};
using ErrorChecker = odeint::default_error_checker<double, odeint::range_algebra, odeint::default_operations>;
using Controlled54 = odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>, ErrorChecker, StepAdjuster>;
using Dense = odeint::dense_output_runge_kutta<Controlled54>;
using Controlled78 = odeint::controlled_runge_kutta<odeint::runge_kutta_fehlberg78<State>>;

/// Consecutive rejected steps after which a step gives up (odeint's own dense output: 500).
constexpr int kMaxRejectedSteps = 500;
/// A plan outcome raised at a trial stage (PlanStop: a contact, a joint at its limit, a singular
/// EE) rejects the step, which is tried again with a quarter of its size, down to this; only then
/// is the outcome the plan's. A stage state is a prediction, not a point of the solution: with the
/// step at its cap (0.05 s) it can lie far beyond where the motion goes (docs/design.md,
/// "Outcomes at trial stages").
constexpr double kSmallestRetriedStep = 1e-9;
constexpr double kRetriedStepShrink = 0.25;

/// Dormand-Prince 5(4)'s continuous extension is a polynomial of degree 5 in the step's fraction
/// theta (odeint's `calc_state`), so its values at six fractions give its derivative exactly; its
/// derivative at theta = 0 and 1 is the step's first and last right-hand side (k1 and k7, FSAL).
constexpr int kExtensionNodes = 6;
/// acceleration_at's quartic: qdd at theta = k / 4, k = 0..4 (a quintic through six nodes, one
/// more evaluation per step, gives the same errors on the bundled scenes).
constexpr int kAccelerationNodes = Integrator::kInteriorEvaluations + 2;
/// acceleration_at's bound of its error estimate, in units of rel_tol max(1, |qdd|_inf): below
/// the error of an evaluation at the dense output's state (its state error is ~rel_tol, times the
/// gains). The estimate is the quartic's highest term at theta, |c_4 prod_k (theta - k / 4)| (its
/// difference to the cubic through four of the nodes); it exceeds the bound where a step holds a
/// kink of qdd's slope (long-beam LF near 6.32 s, where the interpolant without it is 20x less
/// accurate than an evaluation; docs/PERFORMANCE.md,
/// "The 100 Hz samples"), and those samples evaluate the generator.
constexpr double kInterpolationTolerance = 0.25;

/// d/dtheta at theta = 0 and 1 of the Lagrange basis on the fractions k / 5 (k = 0..5).
std::array<std::array<double, kExtensionNodes>, 2> extension_end_slopes() {
  std::array<std::array<double, kExtensionNodes>, 2> slopes{};
  std::array<double, kExtensionNodes> node;
  for (int k = 0; k < kExtensionNodes; ++k) node[k] = k / double(kExtensionNodes - 1);
  for (int e = 0; e < 2; ++e) {
    const double theta = e;
    for (int j = 0; j < kExtensionNodes; ++j) {
      double denominator = 1.0, sum = 0.0;
      for (int k = 0; k < kExtensionNodes; ++k)
        if (k != j) denominator *= node[j] - node[k];
      for (int m = 0; m < kExtensionNodes; ++m) {  // d/dtheta prod_{k != j} (theta - node k)
        if (m == j) continue;
        double product = 1.0;
        for (int k = 0; k < kExtensionNodes; ++k)
          if (k != j && k != m) product *= theta - node[k];
        sum += product;
      }
      slopes[e][j] = sum / denominator;
    }
  }
  return slopes;
}

/// The monomial coefficients c (qdd(theta) = sum_j c_j theta^j) from the values at k / 4: the
/// inverse of the nodes' Vandermonde matrix (5 x 5, condition ~2e3).
Eigen::Matrix<double, kAccelerationNodes, kAccelerationNodes> acceleration_coefficients() {
  Eigen::Matrix<double, kAccelerationNodes, kAccelerationNodes> V;
  for (int k = 0; k < kAccelerationNodes; ++k)
    for (int j = 0; j < kAccelerationNodes; ++j) V(k, j) = std::pow(k / double(kAccelerationNodes - 1), j);
  return V.inverse();
}

/// prod_k (theta - k / 4): the node polynomial of the quartic through the step's five nodes.
double quartic_node_product(double theta) {
  double product = 1.0;
  for (int k = 0; k < kAccelerationNodes; ++k) product *= theta - k / double(kAccelerationNodes - 1);
  return product;
}

/// The first-order system x = (q, qd), dx/dt = (qd, g(t, q, qd)) for Boost.Odeint.
struct System {
  int n;
  Integrator::Acceleration acceleration;
  Eigen::VectorXd q, qd, qdd;
  long* counter;

  void operator()(const State& x, State& dxdt, double t) {
    for (int i = 0; i < n; ++i) {
      q[i] = x[i];
      qd[i] = x[n + i];
    }
    acceleration(t, q, qd, qdd);
    ++*counter;
    for (int i = 0; i < n; ++i) {
      dxdt[i] = qd[i];
      dxdt[n + i] = qdd[i];
    }
  }
};

struct Integrator::Impl {
  IntegratorSettings settings;
  System system;
  Dense dense;               // kDormandPrince54
  Controlled78 controlled;   // kFehlberg78: the step, and its ends for the Hermite output
  State x, dxdt, x_new, dxdt_new;
  double t = 0.0, dt = 0.0;
  HermiteEnd begin, end;
  /// acceleration_at's quartic of the step [poly_t0, poly_t1]: row i holds coordinate i's
  /// monomial coefficients in theta.
  Eigen::Matrix<double, Eigen::Dynamic, kAccelerationNodes> poly;
  double poly_t0 = NAN, poly_t1 = NAN;
  /// Coordinate i's quartic at theta (Horner).
  double quartic(int i, double theta) const {
    double v = poly(i, kAccelerationNodes - 1);
    for (int j = kAccelerationNodes - 2; j >= 0; --j) v = v * theta + poly(i, j);
    return v;
  }
  State x_node;
  Eigen::VectorXd q_node, qd_node, qdd_node;
  /// acceleration_from_ends' step ends, oldest first (ends_count of them, at most kEndNodes), and
  /// the Newton divided differences of the last step's interpolant: column j holds
  /// qdd[e_5, ..., e_{5-j}] (e_5 the last step's end), fitted for the step ending at ends_fit_t.
  std::array<double, Integrator::kEndNodes> end_t{};
  Eigen::Matrix<double, Eigen::Dynamic, Integrator::kEndNodes> end_qdd, end_differences;
  int ends_count = 0;
  double ends_fit_t = NAN;

  Impl(int n, Acceleration a, const IntegratorSettings& s, long* counter)
      : settings(s), system{n, std::move(a), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), counter},
        dense(Controlled54(ErrorChecker(s.abs_tol, s.rel_tol),
                           StepAdjuster(s.max_step, s.hold_after_rejection, s.shrink_by_observed_order))),
        controlled(odeint::make_controlled(s.abs_tol, s.rel_tol, s.max_step, odeint::runge_kutta_fehlberg78<State>())),
        x(2 * n), dxdt(2 * n), x_new(2 * n), dxdt_new(2 * n), poly(n, kAccelerationNodes), x_node(2 * n),
        q_node(n), qd_node(n), qdd_node(n), end_qdd(n, Integrator::kEndNodes),
        end_differences(n, Integrator::kEndNodes) {}

  /// Keeps qdd at an accepted step's end (the step's last right-hand side, k7: odeint's
  /// dopri5 evaluates it last, after the new state, and its error control calls nothing after).
  void push_end(double time, const Eigen::VectorXd& qdd_end) {
    if (ends_count == Integrator::kEndNodes) {
      for (int k = 0; k + 1 < Integrator::kEndNodes; ++k) {
        end_t[k] = end_t[k + 1];
        end_qdd.col(k) = end_qdd.col(k + 1);
      }
      --ends_count;
    }
    end_t[ends_count] = time;
    end_qdd.col(ends_count) = qdd_end;
    ++ends_count;
  }

  /// The divided differences of the ends, newest first: column j is qdd[e_last, ..., e_{last-j}].
  void fit_ends() {
    constexpr int K = Integrator::kEndNodes;
    for (int j = 0; j < K; ++j) end_differences.col(j) = end_qdd.col(K - 1 - j);
    for (int order = 1; order < K; ++order)  // in place: column j (>= order) becomes order `order`
      for (int j = K - 1; j >= order; --j)
        end_differences.col(j) = (end_differences.col(j - 1) - end_differences.col(j)) /
                                 (end_t[K - j + order - 1] - end_t[K - 1 - j]);
    ends_fit_t = end_t[K - 1];
  }

  /// Fits the quartic of the step [t0, t0 + h]: the ends' qdd from the continuous extension's
  /// slopes, the interior nodes' from `evaluate`.
  void fit_acceleration(double t0, double h, const Acceleration& evaluate) {
    static const auto end_slopes = extension_end_slopes();
    static const auto coefficients = acceleration_coefficients();
    const int m = n();
    Eigen::Matrix<double, Eigen::Dynamic, kAccelerationNodes> values(m, kAccelerationNodes);
    values.col(0).setZero();
    values.col(kAccelerationNodes - 1).setZero();
    for (int k = 0; k < kExtensionNodes; ++k) {
      dense.calc_state(t0 + h * (k / double(kExtensionNodes - 1)), x_node);
      for (int i = 0; i < m; ++i) {
        values(i, 0) += end_slopes[0][k] * x_node[m + i];
        values(i, kAccelerationNodes - 1) += end_slopes[1][k] * x_node[m + i];
      }
    }
    values.col(0) /= h;
    values.col(kAccelerationNodes - 1) /= h;
    for (int k = 1; k + 1 < kAccelerationNodes; ++k) {
      const double tk = t0 + h * (k / double(kAccelerationNodes - 1));
      dense.calc_state(tk, x_node);
      for (int i = 0; i < m; ++i) {
        q_node[i] = x_node[i];
        qd_node[i] = x_node[m + i];
      }
      evaluate(tk, q_node, qd_node, qdd_node);
      values.col(k) = qdd_node;
    }
    poly.noalias() = values * coefficients.transpose();
  }

  int n() const { return system.n; }

  /// The size to try again after a PlanStop at a trial stage of a step of size `dt`; rethrows
  /// that PlanStop (the caller's current exception) when the step is already the smallest.
  static double retried_step(double dt) {
    if (dt * kRetriedStepShrink < kSmallestRetriedStep) throw;
    return dt * kRetriedStepShrink;
  }

  std::pair<double, double> step54() {
    for (;;) {
      try {
        const auto span = dense.do_step(std::ref(system));
        push_end(span.second, system.qdd);
        return span;
      } catch (const PlanStop&) {
        // Restart from the last accepted state (the failed attempt left it as it was).
        const State accepted = dense.current_state();
        dense.initialize(accepted, dense.current_time(), retried_step(dense.current_time_step()));
      }
    }
  }

  void store_end(double time, const State& state, const State& rate, HermiteEnd& e) const {
    e.t = time;
    e.q = Eigen::Map<const Eigen::VectorXd>(state.data(), n());
    e.qd = Eigen::Map<const Eigen::VectorXd>(state.data() + n(), n());
    e.qdd = Eigen::Map<const Eigen::VectorXd>(rate.data() + n(), n());
  }

  std::pair<double, double> step78() {
    for (int rejected = 0;; ++rejected) {
      if (rejected >= kMaxRejectedSteps)
        throw std::runtime_error("Fehlberg 7(8): " + std::to_string(kMaxRejectedSteps) +
                                 " rejected steps in a row (step size " + std::to_string(dt) + " s)");
      dt = std::min(dt, settings.max_step);
      const double t0 = t;
      try {
        if (controlled.try_step(std::ref(system), x, dxdt, t, x_new, dt) != odeint::success) continue;
        system(x_new, dxdt_new, t);  // the next step's first stage, and the end's qdd for the output
      } catch (const PlanStop&) {
        t = t0;
        dt = retried_step(dt);
        continue;
      }
      std::swap(x, x_new);
      std::swap(dxdt, dxdt_new);
      std::swap(begin, end);
      store_end(t, x, dxdt, end);
      return {t0, t};
    }
  }
};

Integrator::Integrator(int n, Acceleration acceleration, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>(n, std::move(acceleration), settings, &rhs_evaluations_)) {}

Integrator::~Integrator() = default;

void Integrator::initialize(double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0) {
  Impl& impl = *impl_;
  const int n = impl.n();
  for (int i = 0; i < n; ++i) {
    impl.x[i] = q0[i];
    impl.x[n + i] = qd0[i];
  }
  if (impl.settings.scheme == IntegratorMethod::kDormandPrince54) {
    impl.dense.initialize(impl.x, t0, impl.settings.initial_step);
    impl.ends_count = 0;
    impl.ends_fit_t = NAN;
    return;
  }
  impl.t = t0;
  impl.dt = impl.settings.initial_step;
  impl.system(impl.x, impl.dxdt, t0);
  impl.store_end(t0, impl.x, impl.dxdt, impl.end);
}

std::pair<double, double> Integrator::step() {
  Impl& impl = *impl_;
  if (impl.settings.scheme == IntegratorMethod::kFehlberg78) return impl.step78();
  return impl.step54();
}

void Integrator::state_at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  const Impl& impl = *impl_;
  const int n = impl.n();
  if (impl.settings.scheme == IntegratorMethod::kFehlberg78) {
    if (t >= impl.end.t || impl.begin.q.size() == 0) {  // the step's end exactly (or no step yet)
      q = impl.end.q;
      qd = impl.end.qd;
      return;
    }
    quintic_hermite(impl.begin, impl.end, t, q, qd);
    return;
  }
  State x(2 * n);
  impl_->dense.calc_state(t, x);
  q.resize(n);
  qd.resize(n);
  for (int i = 0; i < n; ++i) {
    q[i] = x[i];
    qd[i] = x[n + i];
  }
}

double Integrator::step_end() const {
  const Impl& impl = *impl_;
  return impl.settings.scheme == IntegratorMethod::kFehlberg78 ? impl.t : impl.dense.current_time();
}

bool Integrator::acceleration_at(double t, Eigen::VectorXd& qdd, const Acceleration& evaluate) {
  Impl& impl = *impl_;
  if (impl.settings.scheme != IntegratorMethod::kDormandPrince54) return false;
  const double t0 = impl.dense.previous_time(), t1 = impl.dense.current_time(), h = t1 - t0;
  if (!(h > 0.0)) return false;  // no step yet
  if (impl.poly_t0 != t0 || impl.poly_t1 != t1) {
    impl.poly_t0 = impl.poly_t1 = NAN;  // stays unfitted if `evaluate` throws
    impl.fit_acceleration(t0, h, evaluate);
    impl.poly_t0 = t0;
    impl.poly_t1 = t1;
  }
  const double theta = (t - t0) / h;
  const double node_product = quartic_node_product(theta);
  qdd.resize(impl.n());
  double estimate = 0.0, scale = 1.0;
  for (int i = 0; i < impl.n(); ++i) {
    const double v = impl.quartic(i, theta);
    qdd[i] = v;
    estimate = std::max(estimate, std::abs(impl.poly(i, kAccelerationNodes - 1) * node_product));
    scale = std::max(scale, std::abs(v));
  }
  if (!(estimate <= kInterpolationTolerance * impl.settings.rel_tol * scale)) return false;
  if (!impl.settings.check_with_previous_end || impl.ends_count < 3) return true;
  // The next Newton term with the previous step's start e as a sixth node: the quartic p matches
  // the step's five, so it is (qdd(e) - p(e)) prod_k (theta - k / 4) / prod_k (theta_e - k / 4).
  const int last = impl.ends_count - 1;
  if (impl.end_t[last] != t1 || impl.end_t[last - 1] != t0) return true;  // the ends are of other steps
  const double theta_e = (impl.end_t[last - 2] - t0) / h;
  const double node_product_e = quartic_node_product(theta_e);
  double estimate_e = 0.0;
  for (int i = 0; i < impl.n(); ++i)
    estimate_e = std::max(estimate_e,
                          std::abs((impl.end_qdd(i, last - 2) - impl.quartic(i, theta_e)) * node_product / node_product_e));
  return estimate_e <= kInterpolationTolerance * impl.settings.rel_tol * scale;
}

bool Integrator::acceleration_from_ends(double t, Eigen::VectorXd& qdd) {
  Impl& impl = *impl_;
  constexpr int K = kEndNodes;
  if (impl.settings.scheme != IntegratorMethod::kDormandPrince54 || impl.ends_count < K) return false;
  if (impl.ends_fit_t != impl.end_t[K - 1]) impl.fit_ends();
  // Newton form on the newest five ends: p(t) = sum_j d_j prod_{i < j} (t - e_{last-i}); the
  // estimate is the next term, d_5 prod_{i < 5} (t - e_{last-i}).
  std::array<double, K> basis;
  basis[0] = 1.0;
  for (int j = 1; j < K; ++j) basis[j] = basis[j - 1] * (t - impl.end_t[K - j]);
  const int n = impl.n();
  qdd.resize(n);
  double estimate = 0.0, scale = 1.0;
  for (int i = 0; i < n; ++i) {
    double v = 0.0;
    for (int j = 0; j + 1 < K; ++j) v += impl.end_differences(i, j) * basis[j];
    qdd[i] = v;
    estimate = std::max(estimate, std::abs(impl.end_differences(i, K - 1) * basis[K - 1]));
    scale = std::max(scale, std::abs(v));
  }
  return estimate <= kInterpolationTolerance * impl.settings.rel_tol * scale;
}

}  // namespace tandem::planning
