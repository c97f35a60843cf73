// The continuous footprint check of a straight motion in (x, y, phi) (route_parts.hpp).

#include <algorithm>
#include <cmath>

#include "route/route_parts.hpp"

namespace tandem::route_detail {

Eigen::Vector3d nearest_turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector3d c = b;
  c.z() = a.z() + std::remainder(b.z() - a.z(), 2.0 * M_PI);
  return c;
}

bool motion_clear(const StateChecker& checker, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double* last_valid,
                  double* blocked_at) {
  const Footprint& fp = checker.field.footprint();
  const double length = footprint_displacement(fp, a, b);
  // The finest step: a feature of radius r cannot pass a wall between two poses 2 r apart;
  // half of that keeps the poses overlapping.
  const double floor_m = std::max(1e-3, fp.smallest_feature_m);
  if (last_valid) *last_valid = 0.0;
  double s = 0.0;
  while (true) {
    const Eigen::Vector3d p = length > 0.0 ? Eigen::Vector3d(a + (s / length) * (b - a)) : a;
    const double spare = checker.clearance(p, checker.min_clearance_m + (length - s)) - checker.min_clearance_m;
    if (spare < 0.0) {
      if (blocked_at) *blocked_at = length > 0.0 ? s / length : 0.0;
      return false;
    }
    if (last_valid) *last_valid = length > 0.0 ? s / length : 1.0;
    if (spare >= length - s) {  // every later pose is within reach of this one
      if (last_valid) *last_valid = 1.0;
      return true;
    }
    s += std::max(spare, floor_m);
    if (s >= length) {
      const bool end_clear = checker.valid(b);
      if (end_clear && last_valid) *last_valid = 1.0;
      if (!end_clear && blocked_at) *blocked_at = 1.0;
      return end_clear;
    }
  }
}

}  // namespace tandem::route_detail
