#pragma once
// Derivatives of a performance index I(q) over the coordinates of one generator block (one robot
// in leader-follower mode, all robots in centralized mode): value, gradient I_q, Hessian I_qq and
// the directional third derivative D^3 I[qdot, qdot, .] that (d/dt E_q) qdot needs.
//
// Terms depend on few coordinates each; accumulate_jet evaluates a term on Jet3<N> numbers over
// just those and scatters the result, so the cost follows the term, not the block.

#include <Eigen/Core>
#include <span>
#include <utility>
#include <vector>

#include "autodiff/dual.hpp"
#include "core/check.hpp"
#include "generator/limits.hpp"

namespace tandem::gen {

struct IndexJet {
  double value = 0.0;
  Eigen::VectorXd grad;   // I_q
  Eigen::MatrixXd hess;   // I_qq
  Eigen::VectorXd third;  // D^3 I[qdot, qdot, .]
  // The parts of grad and hess that the Jacobian of the transversality rows leaves out (the
  // penalties' kappa' terms under Tracking::kGaussNewton, docs/design.md): T_q is evaluated as if
  // the Hessian were hess - hess_untracked and grad_untracked did not bend the constraints.
  // T and its rate keep the whole index. Only read when has_untracked.
  bool has_untracked = false;
  Eigen::VectorXd grad_untracked;
  Eigen::MatrixXd hess_untracked;
  // The penalties' Gauss-Newton share of hess, sum over pairs of kappa'' grad d grad d^T with kappa''
  // counted up to kFloorCurvatureCap rho_c: the scale of the reduced Hessian's floor
  // (HessianFloor::penalty_relative). Only read when has_penalty_curvature.
  bool has_penalty_curvature = false;
  Eigen::MatrixXd hess_penalty_curvature;
  // The explicit time derivative of the gradient, d/dt I_q at fixed q, of terms that depend on time
  // (the steering term's fade-in): it adds to the gradient's rate along the motion (T', eq. 40).
  // Its share of the second directional derivative is in `third`. Only read when has_rate.
  bool has_rate = false;
  Eigen::VectorXd grad_rate;

  void reset(int n) {
    value = 0.0;
    grad.setZero(n);
    hess.setZero(n, n);
    third.setZero(n);
    has_untracked = false;
    has_penalty_curvature = false;
    has_rate = false;
  }
  /// Sizes and zeroes the gradient's time derivative on first use in an evaluation.
  void begin_rate() {
    if (has_rate) return;
    has_rate = true;
    grad_rate.setZero(grad.size());
  }
  /// Sizes and zeroes the untracked parts on first use in an evaluation.
  void begin_untracked() {
    if (has_untracked) return;
    has_untracked = true;
    grad_untracked.setZero(grad.size());
    hess_untracked.setZero(grad.size(), grad.size());
  }
  /// Sizes and zeroes the penalties' curvature on first use in an evaluation.
  void begin_penalty_curvature() {
    if (has_penalty_curvature) return;
    has_penalty_curvature = true;
    hess_penalty_curvature.setZero(grad.size(), grad.size());
  }
};

/// r(t) of a quintic fade-in over `duration_s` and its first two time derivatives.
struct TimeRamp {
  double value, rate, second;
};

/// r = 10 u^3 - 15 u^4 + 6 u^5 with u = t / duration: r, r', r'' vanish at u = 0 and r', r'' at
/// u = 1 (C2 at both ends); r = 1 for t >= duration and without a ramp (duration 0).
inline TimeRamp quintic_ramp(double duration_s, double time_s) {
  const double T = duration_s;
  if (!(T > 0.0) || time_s >= T) return {1.0, 0.0, 0.0};
  if (time_s <= 0.0) return {0.0, 0.0, 0.0};
  const double u = time_s / T;
  return {u * u * u * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u * u * (1.0 - u) * (1.0 - u) / T,
          60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T * T)};
}

/// Adds r(t) h(q) to `out`, from the jet `own` of h over the coordinates `vars` (own holds nothing
/// elsewhere): gradient r g and Hessian r H; along the motion the gradient also changes at r' g at
/// fixed q (grad_rate, T' of eq. 40) and its second directional derivative gains 2 r' H qd + r'' g
/// (docs/design.md, "Steering the pushed platform"). Gauss-Newton's untracked parts and the
/// penalties' curvature scale with r.
void add_ramped_jet(const IndexJet& own, std::span<const int> vars, const TimeRamp& ramp,
                    const Eigen::VectorXd& qdot, IndexJet& out);

/// Adds a term's jet r over `vars` (slot a = coordinate vars[a]) to `out`.
template <int N>
void scatter_jet(std::span<const int> vars, const ad::Jet3<N>& r, IndexJet& out) {
  out.value += r.v.v;
  for (int a = 0; a < static_cast<int>(vars.size()); ++a) {
    const int ia = vars[a];
    out.grad[ia] += r.d[a].v;
    out.third[ia] += 2.0 * r.d[a].s2;
    for (int b = 0; b < static_cast<int>(vars.size()); ++b) out.hess(ia, vars[b]) += r.d[a].e[b];
  }
}

/// The stacked jet array of accumulate_jet_fixed<N>, one per thread, grown on first use. Between
/// calls every entry is a constant (all derivative coefficients zero), so that a call only
/// writes the values and seeds its variables, instead of constructing kMaxBlockCoordinates jets.
template <int N>
ad::Jet3<N>* jet_workspace(int n) {
  thread_local std::vector<ad::Jet3<N>> workspace;
  if (static_cast<int>(workspace.size()) < n) workspace.resize(n);
  return workspace.data();
}

/// Adds h(q) to `out`, where h depends only on the coordinates `vars` (indices into q). `h` is a
/// generic callable receiving a pointer to all block coordinates as Jet3<N> numbers (the
/// coordinates not in `vars` are constants) and returning the term as a Jet3<N>.
template <int N, class Term>
void accumulate_jet_fixed(std::span<const int> vars, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& qdot, Term&& h, IndexJet& out) {
  using J = ad::Jet3<N>;
  TANDEM_CHECK(q.size() <= kMaxBlockCoordinates, "a generator block of " + std::to_string(q.size()) +
                                                     " coordinates (check_generator_limits lets none through)");
  J* x = jet_workspace<N>(static_cast<int>(q.size()));
  for (int i = 0; i < q.size(); ++i) x[i].v.v = q[i];
  for (int a = 0; a < static_cast<int>(vars.size()); ++a)
    x[vars[a]] = ad::jet3_variable<N>(q[vars[a]], qdot[vars[a]], a);
  struct Restore {  // the variables back to constants, also when h throws
    J* x;
    std::span<const int> vars;
    ~Restore() {
      for (int v : vars) x[v] = J(x[v].v.v);
    }
  } restore{x, vars};
  scatter_jet(vars, h(static_cast<const J*>(x)), out);
}

/// Runtime dispatch of accumulate_jet_fixed on the smallest supported N >= vars.size().
template <class Term>
void accumulate_jet(std::span<const int> vars, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                    Term&& h, IndexJet& out);

}  // namespace tandem::gen

#include "generator/index_jet_dispatch.hpp"
