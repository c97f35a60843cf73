#pragma once
// The jet of a soft minimum D = -k log sum_i exp(-d_i / k) from the jets of its terms d_i
// (docs/design.md, "A soft minimum over the cover spheres"). With the weights
// w_i = exp(-(d_i - D) / k) (they sum to 1), g_i = grad d_i, g = grad D, delta_i = g_i - g,
// s_i = delta_i . qd, u_i = H_i qd:
//   grad D = sum w_i g_i,
//   Hess D = sum w_i H_i - (1/k) sum w_i delta_i delta_i^T,
//   D^3 D[qd, qd, .] = grad (qd^T Hess D qd)
//     = sum w_i T_i - (2/k) sum w_i s_i u_i + (1/k^2) sum w_i s_i^2 delta_i - (1/k) sum w_i (qd . u_i) delta_i
// (from grad w_i = -(w_i / k) delta_i, grad s_i = u_i - Hess D qd and sum w_i s_i = 0).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "generator/index_jet.hpp"
#include "generator/limits.hpp"

namespace tandem::gen {

/// Scratch space of soft_min_jet (no allocation once grown). `mixing` receives Hess D's mixing
/// part -(1/k) sum w_i delta_i delta_i^T (negative semi-definite: a decreasing penalty kappa(D)
/// turns it into a positive semi-definite curvature, which Gauss-Newton tracking keeps;
/// docs/design.md, "A soft minimum over the cover spheres").
struct SoftMinWorkspace {
  std::vector<double> weights, Q;
  Eigen::MatrixXd mixing, G, U;  // (add_soft_min_chain_jet: the terms' gradients and Hess d_i qd)
};

/// Writes the jet (value, grad, hess, third) of the soft minimum of `terms` at temperature k > 0
/// into `out` (reset to the terms' size). `qd`: the rate of the third derivative's direction.
inline void soft_min_jet(std::span<const IndexJet> terms, double k, const Eigen::VectorXd& qd, IndexJet& out,
                         SoftMinWorkspace& ws) {
  const int n = static_cast<int>(qd.size());
  out.reset(n);
  ws.mixing.setZero(n, n);
  double lowest = terms[0].value;
  for (const IndexJet& t : terms) lowest = std::min(lowest, t.value);
  ws.weights.resize(terms.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < terms.size(); ++i) sum += ws.weights[i] = std::exp(-(terms[i].value - lowest) / k);
  out.value = lowest - k * std::log(sum);
  for (double& w : ws.weights) w /= sum;
  for (std::size_t i = 0; i < terms.size(); ++i) out.grad += ws.weights[i] * terms[i].grad;
  const double g_qd = out.grad.dot(qd);
  using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBlockCoordinates, 1>;  // no allocation
  Small delta(n), u(n);
  double* M = ws.mixing.data();
  double* H = out.hess.data();
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const IndexJet& t = terms[i];
    const double w = ws.weights[i];
    const double* Hi = t.hess.data();
    for (int a = 0; a < n; ++a) delta[a] = t.grad[a] - out.grad[a];
    u.setZero();
    for (int b = 0; b < n; ++b) {  // column by column (column-major): u = H_i qd, hess += w H_i
      const double qb = qd[b];
      for (int a = 0; a < n; ++a) {
        u[a] += Hi[a + b * n] * qb;
        H[a + b * n] += w * Hi[a + b * n];
      }
    }
    const double s = t.grad.dot(qd) - g_qd, wk = w / k;
    for (int b = 0; b < n; ++b) {
      const double c = wk * delta[b];
      for (int a = 0; a < n; ++a) M[a + b * n] -= c * delta[a];
    }
    const double c_u = -2.0 * wk * s, c_delta = wk * (s * s / k - qd.dot(u));
    for (int a = 0; a < n; ++a) out.third[a] += w * t.third[a] + c_u * u[a] + c_delta * delta[a];
  }
  out.hess += ws.mixing;
}

}  // namespace tandem::gen
