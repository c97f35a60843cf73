#pragma once
/// @file
/// The object's reference motion p_d(t) that the generators' task rows track (e = f - p_d with
/// the feedforward of p_d' and p_d'', so e'' + Lambda_V e' + Lambda_L e = 0 still holds). The
/// paper's point-to-point task is the goal at rest for every t (no reference object); a route
/// (tandem/route) gives a moving one. Frame W, object pose (x, y, phi) in m and rad, phi
/// unwrapped (continuous along the motion).

#include <Eigen/Core>

namespace tandem {

/// p_d and its first two time derivatives at one instant.
struct ReferenceSample {
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();          ///< p_d(t)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< p_d'(t)
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< p_d''(t)
};

/// A timed reference motion of the object. Implementations must be at least C2 in t and thread
/// compatible (const queries from one plan at a time).
class ObjectReference {
 public:
  virtual ~ObjectReference() = default;
  /// p_d, p_d' and p_d'' at motion time `t_s` >= 0 (for t_s past the arrival: the goal at rest).
  virtual ReferenceSample at(double t_s) const = 0;
  /// The time from which p_d rests at its final pose; the stop criterion (eq. 78) is tested
  /// only from then on.
  virtual double arrival_time_s() const = 0;
};

}  // namespace tandem
