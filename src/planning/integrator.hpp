#pragma once
// Adaptive integration of qdd = g(q, qd) with error control (Boost.Odeint): Dormand-Prince 5(4)
// with its own dense output (the default), or Fehlberg 7(8) with the quintic Hermite dense output
// of quintic_hermite.hpp. Knows nothing of robots: it steps a second-order system, hands every
// accepted step to the caller and lets it read the state anywhere inside that step.

#include <Eigen/Core>
#include <functional>
#include <memory>

#include <tandem/model/system_model.hpp>

namespace tandem::planning {

struct IntegratorSettings {
  /// kDormandPrince54: runge_kutta_dopri5, FSAL, 6 right-hand sides a step, its own dense output;
  /// kFehlberg78: runge_kutta_fehlberg78, 13 a step (12 + the end's for the Hermite output).
  IntegratorMethod scheme = IntegratorMethod::kDormandPrince54;
  double rel_tol = 1e-8;
  double abs_tol = 1e-10;
  double max_step = 0.05;
  double initial_step = 1e-4;
  /// Dormand-Prince 5(4): the step accepted right after a rejection keeps its size (Hairer's
  /// DOPRI5; odeint may grow it). On for the scenes with penalties (planner.cpp).
  bool hold_after_rejection = false;
  /// acceleration_at also refuses where the quartic's next Newton term with the previous step's
  /// start as a sixth node exceeds its bound (a kink inside the step that the step's own nodes do
  /// not show). On for the scenes with penalties (planner.cpp).
  bool check_with_previous_end = false;
  /// Dormand-Prince 5(4): a second rejected attempt from the same start shrinks the step by the
  /// error's order in the step size seen over the two attempts (at least 1, at most odeint's 3)
  /// instead of odeint's fixed order, when that shrinks it more: the error across a kink falls like
  /// the step. On for the scenes with penalties (planner.cpp).
  bool shrink_by_observed_order = false;
};

class Integrator {
 public:
  using Acceleration =
      std::function<void(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd)>;

  Integrator(int n, Acceleration acceleration, const IntegratorSettings& settings);
  ~Integrator();
  void initialize(double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0);
  /// One accepted step; returns (t_begin, t_end).
  std::pair<double, double> step();
  /// State at t inside the last step (dense output).
  void state_at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const;
  /// qdd at t inside the last step, interpolated from exact values: the quartic through qdd at the
  /// step's ends (the right-hand sides the step evaluated there, k1 and k7) and at its interior
  /// nodes t0 + h k / 4 (k = 1..3), which `evaluate` gives at the dense output's states there,
  /// called once per step on its first use. False (the caller then evaluates the right-hand side
  /// itself) where the interpolant's error estimate exceeds its bound (integrator.cpp,
  /// kInterpolationTolerance), for Fehlberg 7(8) and before the first step. The derivative of the
  /// dense output itself is ~50x less accurate (docs/PERFORMANCE.md, "The 100 Hz samples").
  bool acceleration_at(double t, Eigen::VectorXd& qdd, const Acceleration& evaluate);
  /// qdd at t inside the last step without an evaluation: the quartic through qdd at the last
  /// kEndNodes - 1 step ends (the steps' last right-hand sides, k7, at the accepted states), the
  /// last step's two included. False where its error estimate, the next Newton term (the fifth
  /// divided difference over the last kEndNodes ends times the quartic's node polynomial at t),
  /// exceeds acceleration_at's bound, for Fehlberg 7(8) and before kEndNodes - 1 steps.
  bool acceleration_from_ends(double t, Eigen::VectorXd& qdd);
  /// The step ends acceleration_from_ends keeps: the quartic's five and one more for its estimate.
  static constexpr int kEndNodes = 6;
  /// The evaluations acceleration_at asks of `evaluate` per step.
  static constexpr int kInteriorEvaluations = 3;
  /// The end of the last accepted step (the initial time before the first).
  double step_end() const;
  long rhs_evaluations() const { return rhs_evaluations_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long rhs_evaluations_ = 0;
};

}  // namespace tandem::planning
