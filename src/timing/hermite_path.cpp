// Quintic Hermite interpolation of path knots (s, q, q', q'').

#include <tandem/timing/path.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <tandem/core/error.hpp>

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

Eigen::VectorXd HermitePath::position(double s) const {
  double r = 0.0;
  const size_t k = piece(s, r);
  const PathKnot& p0 = knots_[k];
  const PathKnot& p1 = knots_[k + 1];
  const double h = p1.s - p0.s;
  const double r2 = r * r, r3 = r2 * r, r4 = r3 * r, r5 = r4 * r;
  return (1 - 10 * r3 + 15 * r4 - 6 * r5) * p0.q + (r - 6 * r3 + 8 * r4 - 3 * r5) * h * p0.dq +
         (0.5 * r2 - 1.5 * r3 + 1.5 * r4 - 0.5 * r5) * h * h * p0.ddq + (0.5 * r3 - r4 + 0.5 * r5) * h * h * p1.ddq +
         (-4 * r3 + 7 * r4 - 3 * r5) * h * p1.dq + (10 * r3 - 15 * r4 + 6 * r5) * p1.q;
}

void HermitePath::evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const {
  double r = 0.0;
  const size_t k = piece(s, r);
  const PathKnot& p0 = knots_[k];
  const PathKnot& p1 = knots_[k + 1];
  const double h = p1.s - p0.s;
  const double r2 = r * r, r3 = r2 * r, r4 = r3 * r, r5 = r4 * r;
  // Basis for p0, h p0', h^2 p0'', h^2 p1'', h p1', p1 and its first two derivatives in r.
  const double H[6] = {1 - 10 * r3 + 15 * r4 - 6 * r5, r - 6 * r3 + 8 * r4 - 3 * r5,
                       0.5 * r2 - 1.5 * r3 + 1.5 * r4 - 0.5 * r5, 0.5 * r3 - r4 + 0.5 * r5,
                       -4 * r3 + 7 * r4 - 3 * r5, 10 * r3 - 15 * r4 + 6 * r5};
  const double D[6] = {-30 * r2 + 60 * r3 - 30 * r4, 1 - 18 * r2 + 32 * r3 - 15 * r4,
                       r - 4.5 * r2 + 6 * r3 - 2.5 * r4, 1.5 * r2 - 4 * r3 + 2.5 * r4,
                       -12 * r2 + 28 * r3 - 15 * r4, 30 * r2 - 60 * r3 + 30 * r4};
  const double DD[6] = {-60 * r + 180 * r2 - 120 * r3, -36 * r + 96 * r2 - 60 * r3,
                        1 - 9 * r + 18 * r2 - 10 * r3, 3 * r - 12 * r2 + 10 * r3,
                        -24 * r + 84 * r2 - 60 * r3, 60 * r - 180 * r2 + 120 * r3};
  const auto combine = [&](const double* w, double scale, Eigen::VectorXd& out) {
    out = (w[0] * p0.q + w[1] * h * p0.dq + w[2] * h * h * p0.ddq + w[3] * h * h * p1.ddq + w[4] * h * p1.dq +
           w[5] * p1.q) * scale;
  };
  combine(H, 1.0, q);
  combine(D, 1.0 / h, dq);
  combine(DD, 1.0 / (h * h), ddq);
}

}  // namespace tandem::timing
