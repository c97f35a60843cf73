// Quintic Hermite interpolation of path knots (s, q, q', q'').

#include <tandem/timing/path.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <tandem/core/error.hpp>

#include "core/quintic_hermite_basis.hpp"

namespace tandem::timing {
namespace {

/// Drops knots closer than 1e-6 of the median spacing to their successor (the last one stays).
std::vector<PathKnot> drop_close_knots(std::vector<PathKnot> knots) {
  std::vector<double> gaps;
  for (size_t k = 1; k < knots.size(); ++k) gaps.push_back(knots[k].s - knots[k - 1].s);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double min_gap = 1e-6 * gaps[gaps.size() / 2];
  std::vector<PathKnot> kept;
  for (size_t k = 0; k < knots.size(); ++k) {
    const bool last = k + 1 == knots.size();
    if (!last && knots[k + 1].s - knots[k].s < min_gap && k > 0) continue;
    if (last && kept.size() > 1 && knots[k].s - kept.back().s < min_gap) kept.pop_back();
    kept.push_back(std::move(knots[k]));
  }
  return kept;
}

}  // namespace

HermitePath::HermitePath(std::vector<PathKnot> knots) {
  throw_unless(knots.size() >= 2, "timing: a path needs at least 2 knots, got " + std::to_string(knots.size()));
  const Eigen::Index n = knots.front().q.size();
  for (size_t k = 0; k < knots.size(); ++k) {
    const PathKnot& p = knots[k];
    throw_unless(p.q.size() == n && p.dq.size() == n && p.ddq.size() == n,
                 "timing: path knot " + std::to_string(k) + " has the wrong dimension");
    throw_unless(p.q.allFinite() && p.dq.allFinite() && p.ddq.allFinite() && std::isfinite(p.s),
                 "timing: path knot " + std::to_string(k) + " is not finite");
    throw_unless(k == 0 || p.s > knots[k - 1].s, "timing: path knots must have increasing s (knot " +
                                                     std::to_string(k) + ")");
  }
  knots_ = drop_close_knots(std::move(knots));
}

size_t HermitePath::piece(double& s, double& r) const {
  s = std::clamp(s, s_begin(), s_end());
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s, [](double v, const PathKnot& k) { return v < k.s; });
  const size_t k = std::min<size_t>(std::max<std::ptrdiff_t>(it - knots_.begin(), 1) - 1, knots_.size() - 2);
  r = (s - knots_[k].s) / (knots_[k + 1].s - knots_[k].s);
  return k;
}

namespace {

/// sum_i w[i] * (p0, h p0', h^2 p0'', h^2 p1'', h p1', p1)[i], in that order.
Eigen::VectorXd combine(const std::array<double, 6>& w, const PathKnot& p0, const PathKnot& p1, double h) {
  return w[0] * p0.q + w[1] * h * p0.dq + w[2] * h * h * p0.ddq + w[3] * h * h * p1.ddq + w[4] * h * p1.dq +
         w[5] * p1.q;
}

}  // namespace

Eigen::VectorXd HermitePath::position(double s) const {
  double r = 0.0;
  const size_t k = piece(s, r);
  const PathKnot& p0 = knots_[k];
  const PathKnot& p1 = knots_[k + 1];
  return combine(quintic_hermite_basis(r), p0, p1, p1.s - p0.s);
}

void HermitePath::evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const {
  double r = 0.0;
  const size_t k = piece(s, r);
  const PathKnot& p0 = knots_[k];
  const PathKnot& p1 = knots_[k + 1];
  const double h = p1.s - p0.s;
  q = combine(quintic_hermite_basis(r), p0, p1, h);
  dq = combine(quintic_hermite_basis_slope(r), p0, p1, h) * (1.0 / h);
  ddq = combine(quintic_hermite_basis_curvature(r), p0, p1, h) * (1.0 / (h * h));
}

}  // namespace tandem::timing
