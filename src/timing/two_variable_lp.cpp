#include "timing/two_variable_lp.hpp"

#include <cmath>

namespace tandem::timing::detail {
namespace {

/// Tightens `r` with beta x <= gamma.
void bound_x(double beta, double gamma, Range& r) {
  if (beta > 0) {
    r.hi = std::min(r.hi, gamma / beta);
  } else if (beta < 0) {
    r.lo = std::max(r.lo, gamma / beta);
  } else if (gamma < 0) {
    r.lo = std::numeric_limits<double>::infinity();  // 0 <= gamma < 0: no x at all
    r.hi = -r.lo;
  }
}

}  // namespace

Range project_onto_x(const std::vector<HalfPlane>& rows) {
  Range r;
  std::vector<HalfPlane> upper, lower;  // rows bounding u from above (alpha > 0) / below (alpha < 0)
  for (const HalfPlane& h : rows) {
    const double scale = std::abs(h.alpha) + std::abs(h.beta);
    if (scale == 0) {
      bound_x(0.0, h.gamma, r);
      continue;
    }
    const HalfPlane n{h.alpha / scale, h.beta / scale, h.gamma / scale};
    if (n.alpha > 0) upper.push_back(n);
    else if (n.alpha < 0) lower.push_back(n);
    else bound_x(n.beta, n.gamma, r);
  }
  // (-alpha_l) row_k + alpha_k row_l eliminates u from an upper row k and a lower row l.
  for (const HalfPlane& k : upper)
    for (const HalfPlane& l : lower)
      bound_x(k.alpha * l.beta - l.alpha * k.beta, k.alpha * l.gamma - l.alpha * k.gamma, r);
  return r;
}

Range u_range_at(const std::vector<HalfPlane>& rows, double x) {
  Range r;
  for (const HalfPlane& h : rows) {
    if (h.alpha > 0) r.hi = std::min(r.hi, (h.gamma - h.beta * x) / h.alpha);
    else if (h.alpha < 0) r.lo = std::max(r.lo, (h.gamma - h.beta * x) / h.alpha);
  }
  return r;
}

}  // namespace tandem::timing::detail
