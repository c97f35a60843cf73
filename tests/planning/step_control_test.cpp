// The Dormand-Prince step control (integrator.cpp, StepAdjuster): without hold_after_rejection the
// steps are odeint's own (make_dense_output) bit for bit; with it, the step accepted right after
// a rejected one does not grow, every step still meets the tolerance, and a right-hand side with
// kinks takes fewer attempts; with shrink_by_observed_order a jump takes fewer still.

#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <vector>

#include "planning/integrator.hpp"

namespace tandem {
namespace {

/// qdd = -q - 50 |sin(5 t)|: kinks of the forcing every pi / 5 s make the error control reject.
void kinked_oscillator(double t, const Eigen::VectorXd& q, const Eigen::VectorXd&, Eigen::VectorXd& qdd) {
  qdd = -q - Eigen::VectorXd::Constant(1, 50.0 * std::abs(std::sin(5.0 * t)));
}

planning::IntegratorSettings kinked_settings(bool hold) {
  planning::IntegratorSettings s;
  s.rel_tol = 1e-8;
  s.abs_tol = 1e-10;
  s.max_step = 0.2;
  s.hold_after_rejection = hold;
  return s;
}

struct SteppedRun {
  std::vector<double> t;  // the step ends, t[0] the start
  std::vector<long> attempts;  // per step: 1 + its rejected attempts (6 right-hand sides each)
  long rhs = 0;
};

SteppedRun step_kinked(bool hold, double t_end) {
  planning::Integrator integrator(1, kinked_oscillator, kinked_settings(hold));
  integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  SteppedRun run;
  run.t.push_back(0.0);
  long before = 1;  // the first step's k1
  while (run.t.back() < t_end) {
    run.t.push_back(integrator.step().second);
    run.attempts.push_back((integrator.rhs_evaluations() - before) / 6);
    before = integrator.rhs_evaluations();
  }
  run.rhs = integrator.rhs_evaluations();
  return run;
}

TEST(StepControl, WithoutTheHoldTheStepsAreOdeintsOwn) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  auto dense = odeint::make_dense_output(1e-10, 1e-8, 0.2, odeint::runge_kutta_dopri5<State>());
  const auto system = [](const State& x, State& dxdt, double t) {
    Eigen::VectorXd q(1), qd(1), qdd;
    q << x[0];
    qd << x[1];
    kinked_oscillator(t, q, qd, qdd);
    dxdt = {x[1], qdd[0]};
  };
  dense.initialize(State{1.0, 0.0}, 0.0, 1e-4);
  const SteppedRun run = step_kinked(false, 3.0);
  for (std::size_t k = 1; k < run.t.size(); ++k) ASSERT_EQ(dense.do_step(system).second, run.t[k]) << "step " << k;
}

TEST(StepControl, AStepAfterARejectionDoesNotGrow) {
  const SteppedRun held = step_kinked(true, 3.0), free = step_kinked(false, 3.0);
  int after_rejection = 0, grew_without_hold = 0;
  for (std::size_t k = 0; k + 2 < held.t.size(); ++k) {
    if (held.attempts[k] < 2 || held.attempts[k + 1] != 1) continue;  // a rejection, then a clean step
    ++after_rejection;
    // The clean step has the size the rejected-then-accepted one ended with (bit for bit: the
    // adjuster returns it unchanged; the times are sums, hence the rounding bound).
    EXPECT_NEAR(held.t[k + 2] - held.t[k + 1], held.t[k + 1] - held.t[k], 1e-15 * held.t[k + 2]) << "step " << k;
  }
  for (std::size_t k = 0; k + 2 < free.t.size(); ++k)
    if (free.attempts[k] >= 2 && free.t[k + 2] - free.t[k + 1] > 1.01 * (free.t[k + 1] - free.t[k])) ++grew_without_hold;
  EXPECT_GT(after_rejection, 0) << "the kinks must cause rejections for the test to mean anything";
  EXPECT_GT(grew_without_hold, 0) << "odeint grows such steps (what the hold changes)";
  // Fewer attempts over 3 s of kinks (measured: 775 right-hand sides against 925).
  EXPECT_LT(held.rhs, free.rhs);
  std::printf("kinked oscillator: %ld right-hand sides with the hold, %ld without\n", held.rhs, free.rhs);
}

/// q and qd at t_end of the kinked oscillator at rel_tol (abs_tol 1e-2 rel_tol).
Eigen::Vector2d kinked_state_at(double t_end, bool hold, double rel_tol) {
  planning::IntegratorSettings s = kinked_settings(hold);
  s.rel_tol = rel_tol;
  s.abs_tol = 1e-2 * rel_tol;
  planning::Integrator integrator(1, kinked_oscillator, s);
  integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  while (integrator.step_end() < t_end) integrator.step();
  Eigen::VectorXd q, qd;
  integrator.state_at(t_end, q, qd);
  return Eigen::Vector2d(q[0], qd[0]);
}

TEST(StepControl, TheHoldKeepsTheAccuracy) {
  // Errors in q and qd against a run at rel_tol 1e-13, the maximum over 15 instants in [0.5, 5.7]
  // s, at four tolerances: with the kinks the error is set by how the steps meet them, not by the
  // tolerance alone, so the rule is the one of docs/PERFORMANCE.md's integrator comparisons: with
  // the hold not worse than 2x without (measured: 6.8e-4 / 4.2e-3 at 1e-6, 2.9e-4 / 4.8e-4 at
  // 1e-7, 2.8e-5 / 2.4e-5 at 1e-8, 1.8e-6 / 3.1e-6 at 1e-9).
  std::vector<Eigen::Vector2d> reference;
  for (int i = 0; i < 15; ++i) reference.push_back(kinked_state_at(0.5 + 0.37 * i, false, 1e-13));
  for (const double rel_tol : {1e-6, 1e-7, 1e-8, 1e-9}) {
    double held = 0.0, free = 0.0;
    for (int i = 0; i < 15; ++i) {
      const double t = 0.5 + 0.37 * i;
      held = std::max(held, (kinked_state_at(t, true, rel_tol) - reference[i]).cwiseAbs().maxCoeff());
      free = std::max(free, (kinked_state_at(t, false, rel_tol) - reference[i]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(held, 2.0 * free) << "rel_tol " << rel_tol;
    EXPECT_LT(held, 1e4 * rel_tol) << "rel_tol " << rel_tol;  // the kinks cost up to ~5e3 rel_tol (without: 4.2e3)
    std::printf("kinked oscillator, rel_tol %g: error %.2g with the hold, %.2g without\n", rel_tol, held, free);
  }
}

/// qdd = -q - 50 sign(sin(5 t)): jumps of the forcing every pi / 5 s, where a step's error falls
/// like its size (the case shrink_by_observed_order is for).
void jumping_oscillator(double t, const Eigen::VectorXd& q, const Eigen::VectorXd&, Eigen::VectorXd& qdd) {
  qdd = -q - Eigen::VectorXd::Constant(1, std::sin(5.0 * t) >= 0.0 ? 50.0 : -50.0);
}

struct JumpingRun {
  long rhs = 0;
  double error = 0.0;  // the largest |q - q_ref|, |qd - qd_ref| at 15 instants
};

JumpingRun run_jumping(bool shrink, double rel_tol, const std::vector<Eigen::Vector2d>* reference) {
  planning::IntegratorSettings s = kinked_settings(true);
  s.rel_tol = rel_tol;
  s.abs_tol = 1e-2 * rel_tol;
  s.shrink_by_observed_order = shrink;
  JumpingRun run;
  for (int i = 0; i < 15; ++i) {
    const double t = 0.5 + 0.37 * i;
    planning::Integrator integrator(1, jumping_oscillator, s);
    integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
    while (integrator.step_end() < t) integrator.step();
    Eigen::VectorXd q, qd;
    integrator.state_at(t, q, qd);
    if (reference) run.error = std::max(run.error, (Eigen::Vector2d(q[0], qd[0]) - (*reference)[i]).cwiseAbs().maxCoeff());
    run.rhs = std::max(run.rhs, integrator.rhs_evaluations());  // the longest run, to 5.68 s
  }
  return run;
}

TEST(StepControl, TheObservedOrderCrossesJumpsInFewerAttemptsAndKeepsTheAccuracy) {
  // Reference: rel_tol 1e-13 with odeint's own shrinking. The accuracy rule is that of
  // TheHoldKeepsTheAccuracy: not worse than 2x without it. Fewer right-hand sides over the four
  // tolerances together, not at each: measured 1495 / 1903 at 1e-6, 2203 / 2095 at 1e-7 (more: the
  // step sequence between the jumps differs), 2803 / 2917 at 1e-8, 3289 / 3307 at 1e-9; errors
  // 0.0017 / 0.0024, 2.2e-4 / 3.0e-4, 5.0e-5 / 7.2e-5, 2.6e-6 / 3.5e-6.
  std::vector<Eigen::Vector2d> reference;
  for (int i = 0; i < 15; ++i) {
    planning::IntegratorSettings s = kinked_settings(false);
    s.rel_tol = 1e-13;
    s.abs_tol = 1e-15;
    planning::Integrator integrator(1, jumping_oscillator, s);
    integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
    const double t = 0.5 + 0.37 * i;
    while (integrator.step_end() < t) integrator.step();
    Eigen::VectorXd q, qd;
    integrator.state_at(t, q, qd);
    reference.emplace_back(q[0], qd[0]);
  }
  long shrunk_rhs = 0, odeint_rhs = 0;
  for (const double rel_tol : {1e-6, 1e-7, 1e-8, 1e-9}) {
    const JumpingRun shrunk = run_jumping(true, rel_tol, &reference), odeint = run_jumping(false, rel_tol, &reference);
    shrunk_rhs += shrunk.rhs;
    odeint_rhs += odeint.rhs;
    EXPECT_LT(shrunk.error, 2.0 * odeint.error) << "rel_tol " << rel_tol;
    std::printf("jumping oscillator, rel_tol %g: %ld / %ld right-hand sides, error %.2g / %.2g (observed order / odeint's)\n",
                rel_tol, shrunk.rhs, odeint.rhs, shrunk.error, odeint.error);
  }
  EXPECT_LT(shrunk_rhs, odeint_rhs);  // measured 9790 against 10222
}

}  // namespace
}  // namespace tandem
