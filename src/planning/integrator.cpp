#include "planning/integrator.hpp"

#include <boost/numeric/odeint.hpp>
#include <stdexcept>
#include <vector>

#include "planning/quintic_hermite.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::planning {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Dense = odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>>;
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

  Impl(int n, Acceleration a, const IntegratorSettings& s, long* counter)
      : settings(s), system{n, std::move(a), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), counter},
        dense(odeint::make_dense_output(s.abs_tol, s.rel_tol, s.max_step, odeint::runge_kutta_dopri5<State>())),
        controlled(odeint::make_controlled(s.abs_tol, s.rel_tol, s.max_step, odeint::runge_kutta_fehlberg78<State>())),
        x(2 * n), dxdt(2 * n), x_new(2 * n), dxdt_new(2 * n) {}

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
        return dense.do_step(std::ref(system));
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

}  // namespace tandem::planning
