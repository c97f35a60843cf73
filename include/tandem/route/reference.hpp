#pragma once
/// @file
/// The route's smooth timed reference p_d(t) of the object pose (x, y, phi) in W (design.md,
/// "Routes"): a curve c(u) through the route, a clamped quintic B-spline (C4), traversed by a
/// time law u(t) that rests at both ends (C3), so p_d(t) = c(u(t)) is C3 with p_d', p_d'' and
/// p_d''' zero at t = 0 and at t = T, and constant (the goal, at rest) after T.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace tandem {

/// c(u), u in [0, 1]: a clamped quintic B-spline with uniform interior knots over control points
/// in (x, y, phi). It starts at the first control point and ends at the last; it lies in the
/// convex hull of every six consecutive control points (a span never leaves its corner).
class RouteCurve {
 public:
  static constexpr int kDegree = 5;
  RouteCurve() = default;
  /// @param control_points at least kDegree + 1 points (x, y, phi) in W.
  /// @throws Error when there are fewer.
  explicit RouteCurve(std::vector<Eigen::Vector3d> control_points);

  /// c(u) and its first three derivatives in u (u clamped to [0, 1]).
  std::array<Eigen::Vector3d, 4> derivatives(double u) const;
  /// c(u) alone (u clamped to [0, 1]): derivatives(u)[0] bit for bit, without the derivatives.
  Eigen::Vector3d point(double u) const;
  /// c(u) and its derivatives in u up to the fifth (the degree), u clamped to [0, 1]; on a knot,
  /// those of the span that starts there.
  std::array<Eigen::Vector3d, kDegree + 1> all_derivatives(double u) const;
  /// The knots that bound the curve's polynomial spans, 0 = u_0 < u_1 < ... < u_m = 1.
  std::vector<double> span_knots() const;
  const std::vector<Eigen::Vector3d>& control_points() const { return control_points_; }

 private:
  struct Spline;
  std::vector<Eigen::Vector3d> control_points_;
  std::shared_ptr<const Spline> spline_;
};

/// Limits on the object's motion along the reference: (x, y) speed, acceleration and jerk as the
/// norm of the planar vector, and the same for phi.
struct ReferenceLimits {
  double speed_mps = 0.3;
  double acceleration_mps2 = 0.3;
  double jerk_mps3 = 1.0;
  double angular_speed_radps = 0.4;
  double angular_acceleration_radps2 = 0.4;
  double angular_jerk_radps3 = 1.5;
};

/// p_d and its first three time derivatives, W.
struct ReferenceState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();     ///< (x, y, phi): m, m, rad
  Eigen::Vector3d v = Eigen::Vector3d::Zero();     ///< d/dt: m/s, m/s, rad/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();     ///< d2/dt2
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();  ///< d3/dt3
};

/// The timed reference: c(u(t)) with the time law
///   u'(t) = U h(t / T_r) while speeding up (h(x) = 10x^3 - 15x^4 + 6x^5, the quintic smoothstep),
///   U while cruising, and the mirror image while slowing down,
/// whose duration T and ramp share T_r / T are the shortest (over a grid of shares) for which the
/// six limits hold at 4000 + 60 n_control samples of the curve. Speed drops where the curve's
/// control points are dense (its corners).
class RouteReference {
 public:
  RouteReference() = default;
  /// @throws Error when a limit is not positive.
  RouteReference(RouteCurve curve, const ReferenceLimits& limits);
  /// Pieces traversed one after the other, each timed as above from rest to rest (a Reeds-Shepp
  /// route's stretches between its cusps, where the object reverses). Each piece must start where
  /// the one before it ends.
  /// @throws Error when there is no piece or a limit is not positive.
  RouteReference(std::vector<RouteCurve> pieces, const ReferenceLimits& limits);

  /// The reference at time t (s): the start at rest for t <= 0, the goal at rest for t >= T.
  ReferenceState at(double t_s) const;
  /// T: the whole reference (every piece).
  double duration_s() const { return duration_s_; }
  /// The first piece's curve (the only one unless built from pieces).
  const RouteCurve& curve() const { return curve_; }
  /// Every piece's curve, in order.
  std::vector<const RouteCurve*> curves() const;
  /// Share of the first piece's time spent speeding up (and as much slowing down).
  double ramp_share() const { return ramp_share_; }
  /// Largest (x, y) speed, acceleration, jerk and phi rate, acceleration, jerk at the samples
  /// (over every piece).
  const std::array<double, 6>& peaks() const { return peaks_; }

 private:
  RouteCurve curve_;
  double duration_s_ = 0.0;        ///< all pieces
  double piece_duration_s_ = 0.0;  ///< this piece
  double ramp_share_ = 0.25;
  std::array<double, 6> peaks_{};
  std::vector<RouteReference> then_;  ///< the pieces after this one
};

}  // namespace tandem
