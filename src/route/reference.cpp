// The route curve (Eigen's B-splines) and its time law (reference.hpp).

#include <tandem/route/reference.hpp>

#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <cmath>
#include <vector>

#include "route/route_parts.hpp"
#include <tandem/core/error.hpp>

namespace tandem {

struct RouteCurve::Spline {
  Eigen::Spline<double, 3, RouteCurve::kDegree> spline;
};

namespace {

using route_detail::TimeLaw;

/// d^k p / dtau^k, k = 1..3, of p = c(u(tau)).
std::array<Eigen::Vector3d, 3> chain_rule(const std::array<Eigen::Vector3d, 4>& c, const std::array<double, 4>& u) {
  return {c[1] * u[1], c[2] * u[1] * u[1] + c[1] * u[2],
          c[3] * u[1] * u[1] * u[1] + 3.0 * c[2] * u[1] * u[2] + c[1] * u[3]};
}

/// The six rates at one sample with T = 1: |.| of the planar part and of phi.
std::array<double, 6> rates(const std::array<Eigen::Vector3d, 3>& d) {
  return {d[0].head<2>().norm(), d[1].head<2>().norm(), d[2].head<2>().norm(),
          std::fabs(d[0].z()), std::fabs(d[1].z()), std::fabs(d[2].z())};
}

/// The shortest T for which rates with these peaks at T = 1 keep the limits (rates scale with 1/T,
/// 1/T^2, 1/T^3).
double duration_from_peaks(const std::array<double, 6>& peaks_at_1, const ReferenceLimits& lim) {
  return std::max({peaks_at_1[0] / lim.speed_mps, std::sqrt(peaks_at_1[1] / lim.acceleration_mps2),
                   std::cbrt(peaks_at_1[2] / lim.jerk_mps3), peaks_at_1[3] / lim.angular_speed_radps,
                   std::sqrt(peaks_at_1[4] / lim.angular_acceleration_radps2),
                   std::cbrt(peaks_at_1[5] / lim.angular_jerk_radps3)});
}

/// The shortest T for which `law` keeps the limits at `samples` samples, and the peaks with it.
template <class Curve>
double duration_for(const Curve& curve, const TimeLaw& law, const ReferenceLimits& lim, int samples,
                    std::array<double, 6>& peaks_at_1) {
  peaks_at_1.fill(0.0);
  for (int k = 0; k <= samples; ++k) {
    const std::array<double, 4> u = law.at(static_cast<double>(k) / samples);
    const std::array<double, 6> r = rates(chain_rule(curve.derivatives(u[0]), u));
    for (int i = 0; i < 6; ++i) peaks_at_1[i] = std::max(peaks_at_1[i], r[i]);
  }
  return duration_from_peaks(peaks_at_1, lim);
}

/// duration_for on Eigen's curve, the same peaks and duration bit for bit, with Eigen evaluated
/// only where a peak can be: the samples are first taken on the span polynomials (equal to
/// Eigen's derivatives to 1e-10 of each derivative's size, tests/route/reference_test.cpp; in
/// practice ~1e-14), and a sample whose rates all fall short of their fast peaks by more than
/// twice kPeakMargin of the rates' scale cannot hold one of Eigen's peaks.
double exact_duration_for(const RouteCurve& curve, const route_detail::SpanPolynomials& fast, const TimeLaw& law,
                          const ReferenceLimits& lim, int samples, std::array<double, 6>& peaks_at_1) {
  constexpr double kPeakMargin = 1e-8;  // of the rates' scale: 100 times the tested agreement
  std::vector<std::array<double, 6>> fast_rates(static_cast<size_t>(samples) + 1);
  std::array<double, 6> fast_peaks{};
  // The rates' scale: their chain-rule terms bounded by the largest |c^(k)| and |u^(k)| sampled.
  std::array<double, 4> c_xy{}, c_z{}, u{};
  for (int k = 0; k <= samples; ++k) {
    const std::array<double, 4> uk = law.at(static_cast<double>(k) / samples);
    const std::array<Eigen::Vector3d, 4> c = fast.derivatives(uk[0]);
    fast_rates[k] = rates(chain_rule(c, uk));
    for (int i = 0; i < 6; ++i) fast_peaks[i] = std::max(fast_peaks[i], fast_rates[k][i]);
    for (int j = 1; j < 4; ++j) {
      c_xy[j] = std::max(c_xy[j], c[j].head<2>().norm());
      c_z[j] = std::max(c_z[j], std::fabs(c[j].z()));
      u[j] = std::max(u[j], std::fabs(uk[j]));
    }
  }
  std::array<double, 6> margin{};
  for (int part = 0; part < 2; ++part) {
    const std::array<double, 4>& cc = part == 0 ? c_xy : c_z;
    margin[3 * part] = cc[1] * u[1];
    margin[3 * part + 1] = cc[2] * u[1] * u[1] + cc[1] * u[2];
    margin[3 * part + 2] = cc[3] * u[1] * u[1] * u[1] + 3.0 * cc[2] * u[1] * u[2] + cc[1] * u[3];
  }
  // A rate that is rounding noise (phi constant along the curve, or (x, y) while it turns on the
  // spot: 1e-9 of the other part's scale or less) has no margin to trust: all its samples count.
  bool every_sample = false;
  for (int i = 0; i < 6; ++i) every_sample = every_sample || fast_peaks[i] <= 1e-9 * std::max(margin[i], margin[(i + 3) % 6]);
  for (double& m : margin) m = 2.0 * kPeakMargin * m;
  peaks_at_1.fill(0.0);
  for (int k = 0; k <= samples; ++k) {
    bool candidate = every_sample;
    for (int i = 0; i < 6 && !candidate; ++i) candidate = fast_rates[k][i] >= fast_peaks[i] - margin[i];
    if (!candidate) continue;
    const std::array<double, 4> uk = law.at(static_cast<double>(k) / samples);
    const std::array<double, 6> r = rates(chain_rule(curve.derivatives(uk[0]), uk));
    for (int i = 0; i < 6; ++i) peaks_at_1[i] = std::max(peaks_at_1[i], r[i]);
  }
  return duration_from_peaks(peaks_at_1, lim);
}

}  // namespace

RouteCurve::RouteCurve(std::vector<Eigen::Vector3d> control_points) : control_points_(std::move(control_points)) {
  const int n = static_cast<int>(control_points_.size());
  throw_unless(n >= kDegree + 1, "route curve: expected at least 6 control points, got " + std::to_string(n));
  Eigen::Array<double, 1, Eigen::Dynamic> knots(n + kDegree + 1);
  const int interior = n - kDegree - 1;
  for (int i = 0; i <= kDegree; ++i) {
    knots[i] = 0.0;
    knots[n + i] = 1.0;
  }
  for (int i = 1; i <= interior; ++i) knots[kDegree + i] = static_cast<double>(i) / (interior + 1);
  Eigen::Matrix<double, 3, Eigen::Dynamic> points(3, n);
  for (int i = 0; i < n; ++i) points.col(i) = control_points_[i];
  auto spline = std::make_shared<Spline>();
  spline->spline = Eigen::Spline<double, 3, kDegree>(knots, points);
  spline_ = spline;
}

std::array<Eigen::Vector3d, RouteCurve::kDegree + 1> RouteCurve::all_derivatives(double u) const {
  const auto d = spline_->spline.derivatives<kDegree>(std::clamp(u, 0.0, 1.0));
  std::array<Eigen::Vector3d, kDegree + 1> out;
  for (int k = 0; k <= kDegree; ++k) out[k] = d.col(k).matrix();
  return out;
}

std::vector<double> RouteCurve::span_knots() const {
  const auto& knots = spline_->spline.knots();
  std::vector<double> out;
  for (Eigen::Index i = kDegree; i < knots.size() - kDegree; ++i) out.push_back(knots[i]);
  return out;
}

namespace route_detail {

SpanPolynomials::SpanPolynomials(const RouteCurve& curve) : knots_(curve.span_knots()) {
  spans_ = static_cast<int>(knots_.size()) - 1;
  uniform_ = spans_ > 0;
  for (int i = 0; i <= spans_ && uniform_; ++i)
    uniform_ = std::fabs(knots_[i] - static_cast<double>(i) / spans_) < 1e-15;
  coefficients_.reserve(spans_);
  for (int i = 0; i < spans_; ++i) {
    const auto d = curve.all_derivatives(knots_[i]);
    std::array<Eigen::Vector3d, 6> a;
    double factorial = 1.0;
    for (int k = 0; k <= RouteCurve::kDegree; ++k) {
      if (k > 0) factorial *= k;
      a[k] = d[k] / factorial;
    }
    coefficients_.push_back(a);
  }
}

std::array<Eigen::Vector3d, 4> SpanPolynomials::derivatives(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  int i = 0;
  if (uniform_) {
    i = std::min(static_cast<int>(u * spans_), spans_ - 1);
    // u * spans_ may round across a knot: the span whose knots hold u.
    if (i > 0 && u < knots_[i]) --i;
    else if (i + 1 < spans_ && u >= knots_[i + 1]) ++i;
  } else {
    i = static_cast<int>(std::upper_bound(knots_.begin(), knots_.end(), u) - knots_.begin()) - 1;
    i = std::clamp(i, 0, spans_ - 1);
  }
  const std::array<Eigen::Vector3d, 6>& a = coefficients_[i];
  const double h = u - knots_[i];
  // c = sum a_k h^k and its derivatives, by Horner.
  const Eigen::Vector3d c0 = ((((a[5] * h + a[4]) * h + a[3]) * h + a[2]) * h + a[1]) * h + a[0];
  const Eigen::Vector3d c1 = (((5.0 * a[5] * h + 4.0 * a[4]) * h + 3.0 * a[3]) * h + 2.0 * a[2]) * h + a[1];
  const Eigen::Vector3d c2 = ((20.0 * a[5] * h + 12.0 * a[4]) * h + 6.0 * a[3]) * h + 2.0 * a[2];
  const Eigen::Vector3d c3 = (60.0 * a[5] * h + 24.0 * a[4]) * h + 6.0 * a[3];
  return {c0, c1, c2, c3};
}

}  // namespace route_detail

Eigen::Vector3d RouteCurve::point(double u) const {
  // Eigen's derivatives of order 0 only: the same basis recurrence and weighted sum as column 0
  // of derivatives(u) (tests/route/reference_test.cpp checks the bits), without the derivatives'
  // tables. (Eigen's spline(u) takes another recurrence and differs in the last bits.)
  return spline_->spline.derivatives<0>(std::clamp(u, 0.0, 1.0)).col(0).matrix();
}

std::array<Eigen::Vector3d, 4> RouteCurve::derivatives(double u) const {
  const auto d = spline_->spline.derivatives<3>(std::clamp(u, 0.0, 1.0));
  return {d.col(0).matrix(), d.col(1).matrix(), d.col(2).matrix(), d.col(3).matrix()};
}

RouteReference::RouteReference(RouteCurve curve, const ReferenceLimits& limits) : curve_(std::move(curve)) {
  for (double l : {limits.speed_mps, limits.acceleration_mps2, limits.jerk_mps3, limits.angular_speed_radps,
                   limits.angular_acceleration_radps2, limits.angular_jerk_radps3})
    throw_unless(l > 0.0 && std::isfinite(l), "route reference: expected positive limits, got " + std::to_string(l));
  const int n = static_cast<int>(curve_.control_points().size());
  // The share is chosen on a coarse sampling, the duration set on a fine one. The coarse
  // sampling evaluates the curve as polynomials per span (a few times faster than Eigen's de
  // Boor evaluation, equal to ~1e-13); the shares whose durations come within
  // kShareTieRelative of the least are sampled again on Eigen's curve, which decides among
  // them as before: the share chosen is the one Eigen's curve alone gives.
  constexpr int kShares = 10;
  constexpr double kShareTieRelative = 1e-6;
  std::array<double, 6> peaks{};
  const route_detail::SpanPolynomials fast(curve_);
  std::array<double, kShares> coarse{};
  for (int k = 1; k <= kShares; ++k) coarse[k - 1] = duration_for(fast, TimeLaw{0.05 * k}, limits, 1000 + 20 * n, peaks);
  const double least = *std::min_element(coarse.begin(), coarse.end());
  double best = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= kShares; ++k) {
    if (!(coarse[k - 1] <= least * (1.0 + kShareTieRelative)) && std::isfinite(least)) continue;
    const TimeLaw law{0.05 * k};
    const double T = exact_duration_for(curve_, fast, law, limits, 1000 + 20 * n, peaks);
    if (T < best) {
      best = T;
      ramp_share_ = law.rho;
    }
  }
  duration_s_ = exact_duration_for(curve_, fast, TimeLaw{ramp_share_}, limits, 4000 + 60 * n, peaks);
  piece_duration_s_ = duration_s_;
  const double T = duration_s_;
  if (T > 0.0) peaks_ = {peaks[0] / T, peaks[1] / (T * T), peaks[2] / (T * T * T),
                         peaks[3] / T, peaks[4] / (T * T), peaks[5] / (T * T * T)};
}

RouteReference::RouteReference(std::vector<RouteCurve> pieces, const ReferenceLimits& limits) {
  throw_unless(!pieces.empty(), "route reference: expected at least one piece");
  *this = RouteReference(std::move(pieces.front()), limits);
  for (size_t i = 1; i < pieces.size(); ++i) {
    then_.emplace_back(std::move(pieces[i]), limits);
    duration_s_ += then_.back().duration_s_;
    for (int k = 0; k < 6; ++k) peaks_[k] = std::max(peaks_[k], then_.back().peaks_[k]);
  }
}

std::vector<const RouteCurve*> RouteReference::curves() const {
  std::vector<const RouteCurve*> all = {&curve_};
  for (const RouteReference& p : then_) all.push_back(&p.curve_);
  return all;
}

ReferenceState RouteReference::at(double t_s) const {
  if (!then_.empty() && t_s >= piece_duration_s_) {
    // A later piece: find it (each rests at its ends, so the pieces join C3 at rest).
    double t0 = piece_duration_s_;
    for (size_t i = 0; i < then_.size(); ++i) {
      if (i + 1 == then_.size() || t_s < t0 + then_[i].piece_duration_s_) return then_[i].at(t_s - t0);
      t0 += then_[i].piece_duration_s_;
    }
  }
  ReferenceState s;
  if (curve_.control_points().empty()) return s;
  if (piece_duration_s_ <= 0.0 || t_s >= piece_duration_s_) {
    s.p = curve_.control_points().back();
    return s;
  }
  const double T = piece_duration_s_;
  const std::array<double, 4> u = TimeLaw{ramp_share_}.at(t_s / T);
  const std::array<Eigen::Vector3d, 4> c = curve_.derivatives(u[0]);
  const std::array<Eigen::Vector3d, 3> d = chain_rule(c, u);
  s.p = c[0];
  s.v = d[0] / T;
  s.a = d[1] / (T * T);
  s.jerk = d[2] / (T * T * T);
  return s;
}

}  // namespace tandem
