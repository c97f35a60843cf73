// SmallLU (generator/small_lu.hpp) against Eigen::PartialPivLU on seeded random matrices of the
// generator's sizes (1 to 16): the same pivots, so the solves agree to round-off of the order of
// the sums (bounded here by 1e-12 relative times the condition number, which stays below 1e4 for
// these well-scaled matrices: a wrong pivot or substitution is off by O(1)), and the same
// condition estimate (the same algorithm on the same factors: 1e-10 relative).

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "generator/small_lu.hpp"

namespace tandem::gen {
namespace {

Eigen::MatrixXd random_matrix(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r) a(r, c) = uniform(rng);
  return a + 2.0 * Eigen::MatrixXd::Identity(n, n);  // away from singular
}

TEST(SmallLU, SolvesAndConditionMatchEigen) {
  std::mt19937 rng(7);
  for (int n = 1; n <= 16; ++n) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::MatrixXd a = random_matrix(rng, n);
      const Eigen::MatrixXd b = random_matrix(rng, n).leftCols(std::min(n, 3));
      const Eigen::PartialPivLU<Eigen::MatrixXd> eigen(a);
      SmallLU lu;
      lu.compute(a);
      const double cond = 1.0 / eigen.rcond();
      ASSERT_LT(cond, 1e4);
      Eigen::MatrixXd x = b;
      lu.solve_in_place(x);
      const Eigen::MatrixXd expected = eigen.solve(b);
      EXPECT_LT((x - expected).norm(), 1e-12 * cond * (1.0 + expected.norm())) << "n " << n;
      EXPECT_LT((a * x - b).norm(), 1e-12 * cond * (1.0 + b.norm())) << "n " << n;
      Eigen::VectorXd y = b.col(0);
      lu.solve_transposed_in_place(y.data());
      EXPECT_LT((a.transpose() * y - b.col(0)).norm(), 1e-12 * cond * (1.0 + b.col(0).norm())) << "n " << n;
      EXPECT_NEAR(lu.rcond(), eigen.rcond(), 1e-10 * eigen.rcond()) << "n " << n;
      // The bound BlockSolver::factorize decides with: never below the true cond_1 (from the
      // explicit inverse, round-off 1e-12 relative here), so never below the estimate either.
      const double exact =
          a.cwiseAbs().colwise().sum().maxCoeff() * a.inverse().cwiseAbs().colwise().sum().maxCoeff();
      EXPECT_GE(lu.condition_upper_bound(), exact * (1.0 - 1e-12)) << "n " << n;
      EXPECT_GE(lu.condition_upper_bound(), 1.0 / lu.rcond() * (1.0 - 1e-12)) << "n " << n;
    }
  }
}

TEST(SmallLU, SingularMatrixIsNotReportedInvertible) {
  // An exactly zero column: a zero pivot, an infinite inverse. Eigen's estimate is NaN there (inf
  // - inf in the solves) and so is ours; BlockSolver::factorize reads "not rcond > 0" as singular.
  std::mt19937 rng(8);
  Eigen::MatrixXd a = random_matrix(rng, 6);
  a.col(2).setZero();
  SmallLU lu;
  lu.compute(a);
  const Eigen::PartialPivLU<Eigen::MatrixXd> eigen(a);
  EXPECT_FALSE(eigen.rcond() > 0.0);
  EXPECT_FALSE(lu.rcond() > 0.0);
  EXPECT_EQ(std::isnan(lu.rcond()), std::isnan(eigen.rcond()));
  EXPECT_FALSE(lu.condition_upper_bound() < 1e12);  // factorize falls back to the estimate
}

}  // namespace
}  // namespace tandem::gen
