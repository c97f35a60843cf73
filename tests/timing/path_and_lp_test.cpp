// The quintic Hermite path and the closed-form two-variable LPs.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <tandem/core/error.hpp>
#include <tandem/timing/path.hpp>

#include "timing/two_variable_lp.hpp"

namespace tandem::timing {
namespace {

/// A quintic per coordinate, with its derivatives.
struct Quintic {
  Eigen::Matrix<double, 6, 2> c;  // coefficients of s^0..s^5 for 2 coordinates
  void at(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const {
    q.setZero(2), dq.setZero(2), ddq.setZero(2);
    for (int k = 0; k < 6; ++k) {
      q += c.row(k).transpose() * std::pow(s, k);
      if (k >= 1) dq += c.row(k).transpose() * k * std::pow(s, k - 1);
      if (k >= 2) ddq += c.row(k).transpose() * k * (k - 1) * std::pow(s, k - 2);
    }
  }
};

TEST(HermitePath, ReproducesQuinticsExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coef(-1, 1);
  Quintic f;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 2; ++j) f.c(i, j) = coef(rng);
  std::vector<PathKnot> knots;
  for (double s : {0.0, 0.3, 0.35, 1.0, 1.7}) {  // uneven spacing
    PathKnot k;
    k.s = s;
    f.at(s, k.q, k.dq, k.ddq);
    knots.push_back(k);
  }
  const HermitePath path(knots);
  Eigen::VectorXd q, dq, ddq, q_ref, dq_ref, ddq_ref;
  for (int i = 0; i <= 100; ++i) {
    const double s = 1.7 * i / 100;
    path.evaluate(s, q, dq, ddq);
    f.at(s, q_ref, dq_ref, ddq_ref);
    // Rounding only: the coefficients are O(1) and h >= 0.05 (1/h^2 = 400 amplification in q'').
    EXPECT_LT((q - q_ref).norm(), 1e-13) << s;
    EXPECT_LT((dq - dq_ref).norm(), 1e-12) << s;
    EXPECT_LT((ddq - ddq_ref).norm(), 1e-10) << s;
    // position() is evaluate()'s q (the same basis, summed in the same order up to rounding).
    EXPECT_LT((path.position(s) - q).norm(), 1e-14) << s;
  }
  EXPECT_TRUE(path.breakpoints().empty());  // C2: q'' is continuous at the knots
}

TEST(HermitePath, ConvergesAtSixthOrderOnASine) {
  // q = sin(s): the interpolation error in q falls by ~2^6 = 64 when h halves.
  const auto error = [](int n) {
    std::vector<PathKnot> knots;
    for (int i = 0; i <= n; ++i) {
      const double s = 3.0 * i / n;
      knots.push_back({s, Eigen::VectorXd::Constant(1, std::sin(s)), Eigen::VectorXd::Constant(1, std::cos(s)),
                       Eigen::VectorXd::Constant(1, -std::sin(s))});
    }
    const HermitePath path(knots);
    double worst = 0;
    Eigen::VectorXd q, dq, ddq;
    for (int i = 0; i <= 1000; ++i) {
      const double s = 3.0 * i / 1000;
      path.evaluate(s, q, dq, ddq);
      worst = std::max(worst, std::abs(q[0] - std::sin(s)));
    }
    return worst;
  };
  const double ratio = error(8) / error(16);
  EXPECT_GT(ratio, 40.0);  // 64 asymptotically; 40 leaves room for the pre-asymptotic range
}

TEST(HermitePath, DropsAKnotTooCloseToTheLastAndRejectsBadKnots) {
  std::vector<PathKnot> knots;
  for (double s : {0.0, 0.01, 0.02, 0.02 + 1e-12}) {
    knots.push_back({s, Eigen::VectorXd::Constant(1, s), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1)});
  }
  const HermitePath path(knots);
  ASSERT_EQ(path.knots().size(), 3u);
  EXPECT_EQ(path.s_end(), 0.02 + 1e-12);
  std::vector<PathKnot> decreasing = {knots[1], knots[0]};
  EXPECT_THROW(HermitePath{decreasing}, Error);
  EXPECT_THROW(HermitePath{std::vector<PathKnot>{knots[0]}}, Error);
}

/// Brute force: every feasible intersection of two boundary lines is a vertex of the polygon.
detail::Range brute_force_x_range(const std::vector<detail::HalfPlane>& rows) {
  detail::Range r{INFINITY, -INFINITY};
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = i + 1; j < rows.size(); ++j) {
      const double det = rows[i].alpha * rows[j].beta - rows[j].alpha * rows[i].beta;
      if (std::abs(det) < 1e-12) continue;
      const double u = (rows[i].gamma * rows[j].beta - rows[j].gamma * rows[i].beta) / det;
      const double x = (rows[i].alpha * rows[j].gamma - rows[j].alpha * rows[i].gamma) / det;
      bool feasible = true;
      for (const auto& h : rows) feasible = feasible && h.alpha * u + h.beta * x <= h.gamma + 1e-9;
      if (feasible) r.lo = std::min(r.lo, x), r.hi = std::max(r.hi, x);
    }
  return r;
}

TEST(TwoVariableLp, ProjectionMatchesVertexEnumeration) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> coef(-1, 1), offset(0.1, 2);
  int feasible = 0, empty = 0;
  for (int trial = 0; trial < 500; ++trial) {
    // A box |u|, |x| <= 10 keeps the polygon bounded; random cuts, most through near the origin.
    std::vector<detail::HalfPlane> rows = {{1, 0, 10}, {-1, 0, 10}, {0, 1, 10}, {0, -1, 10}};
    const int cuts = 2 + trial % 12;
    for (int k = 0; k < cuts; ++k) rows.push_back({coef(rng), coef(rng), trial % 5 == 0 ? -offset(rng) : offset(rng)});
    const detail::Range fm = detail::project_onto_x(rows);
    const detail::Range brute = brute_force_x_range(rows);
    if (brute.empty()) {
      EXPECT_TRUE(fm.empty() || fm.hi - fm.lo < 1e-9) << trial;
      ++empty;
      continue;
    }
    ++feasible;
    // Both are exact up to rounding in O(1) data; 1e-9 also covers the brute force's slack.
    EXPECT_NEAR(fm.lo, brute.lo, 1e-9) << trial;
    EXPECT_NEAR(fm.hi, brute.hi, 1e-9) << trial;
    // At the ends of the x range a u exists: the u range there is not empty.
    for (double x : {fm.lo, 0.5 * (fm.lo + fm.hi), fm.hi}) {
      const detail::Range u = detail::u_range_at(rows, x);
      EXPECT_LE(u.lo, u.hi + 1e-9) << trial;
    }
  }
  EXPECT_GT(feasible, 100);  // the seed gives both kinds
  EXPECT_GT(empty, 10);
}

}  // namespace
}  // namespace tandem::timing
