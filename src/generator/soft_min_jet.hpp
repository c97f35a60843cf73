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

#include "generator/index_jet.hpp"
#include "generator/limits.hpp"

namespace tandem::gen {

/// Writes the jet (value, grad, hess, third) of the soft minimum of `terms` at temperature k > 0
/// into `out` (reset to the terms' size). `qd`: the rate of the third derivative's direction.
/// `mixing`, when given, receives Hess D's mixing part -(1/k) sum w_i delta_i delta_i^T (negative
/// semi-definite: a decreasing penalty kappa(D) turns it into a positive semi-definite curvature,
/// which Gauss-Newton tracking keeps; docs/design.md).
inline void soft_min_jet(std::span<const IndexJet> terms, double k, const Eigen::VectorXd& qd, IndexJet& out,
                         Eigen::MatrixXd* mixing = nullptr) {
  const int n = static_cast<int>(qd.size());
  out.reset(n);
  if (mixing) mixing->setZero(n, n);
  double lowest = terms[0].value;
  for (const IndexJet& t : terms) lowest = std::min(lowest, t.value);
  double sum = 0.0;
  for (const IndexJet& t : terms) sum += std::exp(-(t.value - lowest) / k);
  out.value = lowest - k * std::log(sum);
  const auto weight = [&](const IndexJet& t) { return std::exp(-(t.value - lowest) / k) / sum; };
  for (const IndexJet& t : terms) out.grad += weight(t) * t.grad;
  using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBlockCoordinates, 1>;  // no allocation
  Small delta(n), u(n);
  for (const IndexJet& t : terms) {
    const double w = weight(t);
    delta = t.grad - out.grad;
    u.noalias() = t.hess * qd;
    const double s = delta.dot(qd);
    out.hess += w * t.hess;
    out.hess.noalias() -= (w / k) * delta * delta.transpose();
    if (mixing) mixing->noalias() -= (w / k) * delta * delta.transpose();
    out.third += w * t.third - (2.0 * w / k * s) * u + (w / k * (s * s / k - qd.dot(u))) * delta;
  }
}

}  // namespace tandem::gen
