#include "planning/integrator.hpp"

#include <boost/numeric/odeint.hpp>
#include <vector>

namespace tandem::planning {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Dense = odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>>;

struct Integrator::Impl {
  int n;
  Acceleration acceleration;
  IntegratorSettings settings;
  Dense stepper;
  Eigen::VectorXd q, qd, qdd;
  long* counter;

  Impl(int n, Acceleration a, const IntegratorSettings& s, long* counter)
      : n(n), acceleration(std::move(a)), settings(s),
        stepper(odeint::make_dense_output(s.abs_tol, s.rel_tol, s.max_step, odeint::runge_kutta_dopri5<State>())),
        q(n), qd(n), qdd(n), counter(counter) {}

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

Integrator::Integrator(int n, Acceleration acceleration, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>(n, std::move(acceleration), settings, &rhs_evaluations_)) {}

Integrator::~Integrator() = default;

void Integrator::initialize(double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0) {
  State x(2 * impl_->n);
  for (int i = 0; i < impl_->n; ++i) {
    x[i] = q0[i];
    x[impl_->n + i] = qd0[i];
  }
  impl_->stepper.initialize(x, t0, impl_->settings.initial_step);
}

std::pair<double, double> Integrator::step() {
  Impl& impl = *impl_;
  return impl.stepper.do_step(std::ref(impl));
}

void Integrator::state_at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  State x(2 * impl_->n);
  impl_->stepper.calc_state(t, x);
  q.resize(impl_->n);
  qd.resize(impl_->n);
  for (int i = 0; i < impl_->n; ++i) {
    q[i] = x[i];
    qd[i] = x[impl_->n + i];
  }
}

}  // namespace tandem::planning
