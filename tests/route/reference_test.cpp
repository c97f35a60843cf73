// The timed reference: rest at both ends, C3 continuity, derivatives against finite differences,
// and the limits.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "route/route_parts.hpp"

#include <tandem/core/error.hpp>
#include <tandem/route/reference.hpp>

namespace tandem {
namespace {

RouteCurve bent_curve() {
  // A corner with pinched control points, as the smoothing builds them, and a turn of 1 rad.
  return RouteCurve({{0, 0, 0}, {0.5, 0, 0.1}, {1.0, 0, 0.2}, {1.8, 0, 0.3}, {2.0, 0.0, 0.35}, {2.0, 0.2, 0.45},
                     {2.0, 0.8, 0.7}, {2.0, 1.5, 0.9}, {2.0, 2.0, 1.0}});
}

TEST(RouteReference, EndsAtRestOnTheControlPolygonsEnds) {
  const RouteReference ref(bent_curve(), ReferenceLimits{});
  ASSERT_GT(ref.duration_s(), 0.0);
  for (double t : {-1.0, 0.0}) {
    const ReferenceState s = ref.at(t);
    EXPECT_NEAR((s.p - Eigen::Vector3d(0, 0, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s.v.norm() + s.a.norm() + s.jerk.norm(), 0.0, 1e-12);
  }
  for (double t : {ref.duration_s(), ref.duration_s() + 5.0}) {
    const ReferenceState s = ref.at(t);
    EXPECT_NEAR((s.p - Eigen::Vector3d(2, 2, 1)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s.v.norm() + s.a.norm() + s.jerk.norm(), 0.0, 1e-12);
  }
  // Just inside: velocity ~ t^3, acceleration ~ t^2, jerk ~ t near the ends (the smoothstep).
  const ReferenceState early = ref.at(1e-4 * ref.duration_s());
  EXPECT_LT(early.v.norm(), 1e-8);
  EXPECT_LT(early.jerk.norm(), 1e-2);
}

// Central differences of p, v, a against v, a, jerk at 400 times, step 1e-5 s: the truncation
// error is h^2/6 times the next derivative (< 1e-8 here), rounding ~1e-16 / 1e-5; 1e-6 covers both.
TEST(RouteReference, DerivativesMatchFiniteDifferences) {
  const RouteReference ref(bent_curve(), ReferenceLimits{});
  const double h = 1e-5, T = ref.duration_s();
  for (int k = 1; k < 400; ++k) {
    const double t = T * k / 400.0;
    const ReferenceState s = ref.at(t), plus = ref.at(t + h), minus = ref.at(t - h);
    EXPECT_LT((s.v - (plus.p - minus.p) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((s.a - (plus.v - minus.v) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((s.jerk - (plus.a - minus.a) / (2 * h)).norm(), 1e-6) << t;
  }
}

// C3: p, v, a and jerk are continuous, also across the ends of the ramps (where the snap
// jumps). Steps of T / 20000: each quantity changes by at most its next derivative's bound
// times the step; 1e-3 of the limits is far above that and far below a jump.
TEST(RouteReference, ContinuousUpToJerk) {
  const ReferenceLimits lim;
  const RouteReference ref(bent_curve(), lim);
  const double T = ref.duration_s(), dt = T / 20000.0;
  ReferenceState last = ref.at(0.0);
  for (int k = 1; k <= 20000; ++k) {
    const ReferenceState s = ref.at(k * dt);
    EXPECT_LT((s.jerk - last.jerk).norm(), 1e-3 * lim.jerk_mps3 + 50 * dt) << k * dt;
    EXPECT_LT((s.a - last.a).norm(), 2 * lim.jerk_mps3 * dt + 1e-9);
    last = s;
  }
}

// The six limits hold on 50000 samples (finer than the 4000 + 60 n the timing uses), to 1%: a
// peak between the timing's samples is higher by at most (spacing)^2 times the curvature of the
// rate, well below 1% here.
TEST(RouteReference, LimitsHold) {
  ReferenceLimits lim;
  lim.speed_mps = 0.5;
  lim.angular_speed_radps = 0.2;  // the turn binds
  const RouteReference ref(bent_curve(), lim);
  const double T = ref.duration_s();
  double v = 0, a = 0, j = 0, w = 0, al = 0, jl = 0;
  for (int k = 0; k <= 50000; ++k) {
    const ReferenceState s = ref.at(T * k / 50000.0);
    v = std::max(v, s.v.head<2>().norm());
    a = std::max(a, s.a.head<2>().norm());
    j = std::max(j, s.jerk.head<2>().norm());
    w = std::max(w, std::fabs(s.v.z()));
    al = std::max(al, std::fabs(s.a.z()));
    jl = std::max(jl, std::fabs(s.jerk.z()));
  }
  EXPECT_LE(v, 1.01 * lim.speed_mps);
  EXPECT_LE(a, 1.01 * lim.acceleration_mps2);
  EXPECT_LE(j, 1.01 * lim.jerk_mps3);
  EXPECT_LE(w, 1.01 * lim.angular_speed_radps);
  EXPECT_LE(al, 1.01 * lim.angular_acceleration_radps2);
  EXPECT_LE(jl, 1.01 * lim.angular_jerk_radps3);
  // ... and one of them is reached: the duration is the shortest for the time law.
  const double used = std::max({v / lim.speed_mps, a / lim.acceleration_mps2, j / lim.jerk_mps3,
                                w / lim.angular_speed_radps, al / lim.angular_acceleration_radps2,
                                jl / lim.angular_jerk_radps3});
  EXPECT_GT(used, 0.99);
}

// Pieces (a Reeds-Shepp route's stretches between cusps): the second runs back over part of the
// first. T is the sum of the pieces' own durations, the reference rests at the join (v, a and
// jerk below 1e-12: each piece's time law rests there), and p, v, a against central differences
// as above (1e-6) over the whole reference, the join included (C3 at rest on both sides).
TEST(RouteReference, PiecesJoinAtRestAndMatchFiniteDifferences) {
  const RouteCurve out = bent_curve();
  const RouteCurve back({{2, 2, 1}, {2.0, 1.8, 0.95}, {2.0, 1.5, 0.9}, {1.9, 1.2, 0.8}, {1.7, 1.0, 0.75}, {1.5, 0.9, 0.7}});
  const ReferenceLimits lim;
  const RouteReference whole(std::vector<RouteCurve>{out, back}, lim);
  const RouteReference first(out, lim), second(back, lim);
  EXPECT_NEAR(whole.duration_s(), first.duration_s() + second.duration_s(), 1e-12);
  ASSERT_EQ(whole.curves().size(), 2u);
  const double join = first.duration_s();
  const ReferenceState at_join = whole.at(join);
  EXPECT_LT((at_join.p - Eigen::Vector3d(2, 2, 1)).norm(), 1e-12);
  EXPECT_LT(at_join.v.norm() + at_join.a.norm() + at_join.jerk.norm(), 1e-12);
  // The second piece as on its own, shifted by the first's duration.
  for (double t : {0.1, 0.5, 0.9}) {
    const double ts = t * second.duration_s();
    EXPECT_LT((whole.at(join + ts).p - second.at(ts).p).norm(), 1e-12);
    EXPECT_LT((whole.at(join + ts).v - second.at(ts).v).norm(), 1e-12);
  }
  EXPECT_LT((whole.at(whole.duration_s() + 1.0).p - Eigen::Vector3d(1.5, 0.9, 0.7)).norm(), 1e-12);
  const double h = 1e-5, T = whole.duration_s();
  for (int k = 1; k < 400; ++k) {
    const double t = T * k / 400.0;
    const ReferenceState s = whole.at(t), plus = whole.at(t + h), minus = whole.at(t - h);
    EXPECT_LT((s.v - (plus.p - minus.p) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((s.a - (plus.v - minus.v) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((s.jerk - (plus.a - minus.a) / (2 * h)).norm(), 1e-6) << t;
  }
  // Peaks are the larger of the pieces'.
  for (int i = 0; i < 6; ++i) EXPECT_EQ(whole.peaks()[i], std::max(first.peaks()[i], second.peaks()[i]));
}

TEST(RouteCurve, CollinearControlPointsGiveTheLine) {
  const RouteCurve line({{0, 0, 0}, {1, 1, 0.1}, {2, 2, 0.2}, {3, 3, 0.3}, {4, 4, 0.4}, {5, 5, 0.5}});
  for (int k = 0; k <= 100; ++k) {
    const Eigen::Vector3d p = line.point(k / 100.0);
    EXPECT_NEAR(p.x() - p.y(), 0.0, 1e-12);
    EXPECT_NEAR(p.z() - 0.1 * p.x(), 0.0, 1e-12);
  }
  EXPECT_THROW(RouteCurve({{0, 0, 0}, {1, 0, 0}}), Error);
}

}  // namespace
}  // namespace tandem

namespace tandem {

// The reference's timing samples the curve as polynomials per span (route_detail::SpanPolynomials):
// equal to Eigen's de Boor evaluation at 3000 points (every knot, both ends, seeded random u) of
// seeded random curves of 6 to 80 control points. Both are exact in exact arithmetic; the
// difference is rounding (~1e-14 of each derivative's size, as the Taylor coefficients come from
// Eigen's derivatives and Horner's rule in h <= one span), so 1e-10 of the size cannot hide a
// wrong span, coefficient or factorial (those are O(1) of the size).
TEST(SpanPolynomials, EqualEigensDerivatives) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(-0.5, 0.5);
  for (int n : {6, 7, 12, 33, 80}) {
    std::vector<Eigen::Vector3d> points = {Eigen::Vector3d::Zero()};
    for (int i = 1; i < n; ++i) points.push_back(points.back() + Eigen::Vector3d(0.3 + step(rng), step(rng), step(rng)));
    const RouteCurve curve(points);
    const route_detail::SpanPolynomials fast(curve);
    std::vector<double> us = curve.span_knots();
    ASSERT_EQ(us.size(), static_cast<size_t>(n - RouteCurve::kDegree + 1));
    std::uniform_real_distribution<double> any(0.0, 1.0);
    while (us.size() < 3000) us.push_back(any(rng));
    std::array<double, 4> size{};
    for (double u : us) {
      const auto d = curve.derivatives(u);
      for (int k = 0; k < 4; ++k) size[k] = std::max(size[k], d[k].norm());
    }
    for (double u : us) {
      const auto exact = curve.derivatives(u);
      const auto poly = fast.derivatives(u);
      for (int k = 0; k < 4; ++k)
        ASSERT_LE((poly[k] - exact[k]).norm(), 1e-10 * size[k]) << "n " << n << ", u " << u << ", derivative " << k;
    }
  }
}

// RouteCurve::point evaluates Eigen's spline value alone; it must be derivatives(u)[0] bit for bit
// (the route's clearance checks, statistics and smoothing decisions were taken on the latter):
// seeded random curves of 6 to 80 control points at every knot, both ends, just outside them
// (clamped) and 3000 seeded random u.
TEST(RouteCurve, PointIsTheDerivativesValueBitForBit) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> step(-0.5, 0.5), any(0.0, 1.0);
  for (int n : {6, 7, 12, 33, 80}) {
    std::vector<Eigen::Vector3d> points = {Eigen::Vector3d(1.0, -2.0, 0.5)};
    for (int i = 1; i < n; ++i) points.push_back(points.back() + Eigen::Vector3d(0.3 + step(rng), step(rng), step(rng)));
    const RouteCurve curve(points);
    std::vector<double> us = curve.span_knots();
    us.push_back(-0.1);
    us.push_back(1.1);
    while (us.size() < 3000) us.push_back(any(rng));
    for (double u : us) {
      const Eigen::Vector3d value = curve.point(u), column = curve.derivatives(u)[0];
      for (int i = 0; i < 3; ++i) ASSERT_EQ(value[i], column[i]) << "n " << n << ", u " << u;
    }
  }
}

// The reference's fine duration and peaks come from Eigen's curve at the samples where a peak can
// be (the span polynomials choose them): they must equal Eigen's curve sampled at every one of
// the 4000 + 60 n samples, bit for bit, at the share the reference chose. The time law is
// reference.cpp's own (route_detail::TimeLaw), the rates below its operation for operation. Seeded random curves of 6 to 80
// control points, bent ones and a straight one (its phi rates all zero).
TEST(RouteReference, DurationIsEigensAtEverySample) {
  const ReferenceLimits lim;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> step(-0.5, 0.5);
  std::vector<RouteCurve> curves = {bent_curve()};
  for (int n : {6, 12, 33, 80}) {
    std::vector<Eigen::Vector3d> points = {Eigen::Vector3d::Zero()};
    for (int i = 1; i < n; ++i) points.push_back(points.back() + Eigen::Vector3d(0.3 + step(rng), step(rng), step(rng)));
    curves.emplace_back(points);
  }
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(0.25 * i, 0.0, 0.3);
  curves.emplace_back(line);
  for (const RouteCurve& curve : curves) {
    const RouteReference ref(curve, lim);
    const int samples = 4000 + 60 * static_cast<int>(curve.control_points().size());
    const route_detail::TimeLaw law{ref.ramp_share()};
    std::array<double, 6> peaks{};
    for (int k = 0; k <= samples; ++k) {
      const std::array<double, 4> u = law.at(static_cast<double>(k) / samples);
      const std::array<Eigen::Vector3d, 4> c = curve.derivatives(u[0]);
      const std::array<Eigen::Vector3d, 3> d = {c[1] * u[1], c[2] * u[1] * u[1] + c[1] * u[2],
                                                c[3] * u[1] * u[1] * u[1] + 3.0 * c[2] * u[1] * u[2] + c[1] * u[3]};
      const std::array<double, 6> r = {d[0].head<2>().norm(), d[1].head<2>().norm(), d[2].head<2>().norm(),
                                       std::fabs(d[0].z()), std::fabs(d[1].z()), std::fabs(d[2].z())};
      for (int i = 0; i < 6; ++i) peaks[i] = std::max(peaks[i], r[i]);
    }
    const double T = std::max({peaks[0] / lim.speed_mps, std::sqrt(peaks[1] / lim.acceleration_mps2),
                               std::cbrt(peaks[2] / lim.jerk_mps3), peaks[3] / lim.angular_speed_radps,
                               std::sqrt(peaks[4] / lim.angular_acceleration_radps2),
                               std::cbrt(peaks[5] / lim.angular_jerk_radps3)});
    EXPECT_EQ(ref.duration_s(), T) << curve.control_points().size() << " control points";
    EXPECT_EQ(ref.peaks()[0], peaks[0] / T);
    EXPECT_EQ(ref.peaks()[3], peaks[3] / T);
  }
}

}  // namespace tandem
