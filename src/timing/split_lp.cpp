#include "timing/split_lp.hpp"

#include <ClpSimplex.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include <tandem/core/error.hpp>
#include "core/numbers.hpp"

namespace tandem::timing::detail {
namespace {


/// A column-major dense matrix handed to Clp as a sparse one.
void load(ClpSimplex& lp, const Eigen::MatrixXd& A, const std::vector<double>& col_lo, const std::vector<double>& col_hi,
          const std::vector<double>& row_lo, const std::vector<double>& row_hi) {
  std::vector<CoinBigIndex> start(A.cols() + 1, 0);
  std::vector<int> index;
  std::vector<double> value;
  for (Eigen::Index c = 0; c < A.cols(); ++c) {
    for (Eigen::Index r = 0; r < A.rows(); ++r) {
      if (A(r, c) == 0.0) continue;
      index.push_back(static_cast<int>(r));
      value.push_back(A(r, c));
    }
    start[c + 1] = static_cast<CoinBigIndex>(index.size());
  }
  const std::vector<double> objective(A.cols(), 0.0);
  lp.loadProblem(static_cast<int>(A.cols()), static_cast<int>(A.rows()), start.data(), index.data(), value.data(),
                 col_lo.data(), col_hi.data(), objective.data(), row_lo.data(), row_hi.data());
}

double clp_bound(double v) { return std::isfinite(v) ? v : (v > 0 ? COIN_DBL_MAX : -COIN_DBL_MAX); }

}  // namespace

/// Clp for these tiny LPs: no log, and no scaling (with scaling, Clp 1.17 reported optimal
/// solutions of the scaled problem that broke rows of the unscaled one: secondary status 3).
static void quiet(ClpSimplex& lp) {
  lp.setLogLevel(0);
  lp.scaling(0);
}

/// Optimal and feasible in the unscaled problem too.
static bool solved(const ClpSimplex& lp) { return lp.isProvenOptimal() && lp.secondaryStatus() != 2 && lp.secondaryStatus() != 3; }

SplitLp::SplitLp() : lp_(std::make_unique<ClpSimplex>()) { quiet(*lp_); }
SplitLp::~SplitLp() = default;

void SplitLp::set_interval(const SplitRows& start, const SplitRows& end, double two_delta, const Range& x_bounds,
                           const Range& next) {
  const Eigen::Index r0 = start.N.cols(), r1 = end.N.cols();
  const Eigen::Index m0 = start.cu.size(), m1 = end.cu.size();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m0 + m1 + 1, 2 + r0 + r1);
  std::vector<double> row_lo, row_hi;
  A.block(0, 0, m0, 1) = start.cu;
  A.block(0, 1, m0, 1) = start.cx;
  A.block(0, 2, m0, r0) = start.N;
  A.block(m0, 0, m1, 1) = end.cu;
  A.block(m0, 1, m1, 1) = end.cx;
  A.block(m0, 2 + r0, m1, r1) = end.N;
  for (Eigen::Index j = 0; j < m0; ++j) row_lo.push_back(-start.limit[j]), row_hi.push_back(start.limit[j]);
  for (Eigen::Index j = 0; j < m1; ++j) row_lo.push_back(-end.limit[j]), row_hi.push_back(end.limit[j]);
  A(m0 + m1, 0) = two_delta;
  A(m0 + m1, 1) = 1.0;
  row_lo.push_back(clp_bound(next.lo));
  row_hi.push_back(clp_bound(next.hi));
  std::vector<double> col_lo(A.cols(), -COIN_DBL_MAX), col_hi(A.cols(), COIN_DBL_MAX);
  col_lo[1] = clp_bound(x_bounds.lo);
  col_hi[1] = clp_bound(x_bounds.hi);
  x_bounds_ = x_bounds;
  load(*lp_, A, col_lo, col_hi, row_lo, row_hi);
}

double SplitLp::solve(int column, double direction) {
  for (int c = 0; c < lp_->numberColumns(); ++c) lp_->setObjectiveCoefficient(c, c == column ? direction : 0.0);
  lp_->primal();
  if (lp_->isProvenPrimalInfeasible()) return std::numeric_limits<double>::quiet_NaN();
  if (lp_->isProvenDualInfeasible()) return direction > 0 ? -kInfinity : kInfinity;
  if (!solved(*lp_)) {
    lp_->dual();  // a second method before giving up on the LP
    if (!solved(*lp_)) return std::numeric_limits<double>::quiet_NaN();
  }
  return lp_->primalColumnSolution()[column];
}

Range SplitLp::x_range() {
  Range r;
  r.lo = solve(1, 1.0);
  if (std::isnan(r.lo)) return Range{kInfinity, -kInfinity};
  r.hi = solve(1, -1.0);
  if (std::isnan(r.hi)) return Range{kInfinity, -kInfinity};
  return r;
}

double SplitLp::max_u_at(double x_fixed) {
  lp_->setColumnBounds(1, x_fixed, x_fixed);
  const double u = solve(0, -1.0);
  lp_->setColumnBounds(1, clp_bound(x_bounds_.lo), clp_bound(x_bounds_.hi));
  return u;
}

double best_split_load(const Eigen::VectorXd& u_min, const Eigen::MatrixXd& N, const Eigen::VectorXd& limit,
                       Eigen::VectorXd* u_best) {
  const auto peak = [&](const Eigen::VectorXd& u) {
    double p = 0.0;
    for (Eigen::Index j = 0; j < u.size(); ++j)
      if (std::isfinite(limit[j])) p = std::max(p, std::abs(u[j]) / limit[j]);
    return p;
  };
  if (u_best) *u_best = u_min;
  if (N.cols() == 0) return peak(u_min);
  // Variables (z, t); rows N_j z - L_j t <= -u_j and N_j z + L_j t >= -u_j per limited actuator.
  std::vector<Eigen::Index> limited;
  for (Eigen::Index j = 0; j < u_min.size(); ++j)
    if (std::isfinite(limit[j])) limited.push_back(j);
  if (limited.empty()) return 0.0;
  const Eigen::Index r = N.cols(), m = static_cast<Eigen::Index>(limited.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, r + 1);
  std::vector<double> row_lo, row_hi;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index j = limited[k];
    A.block(2 * k, 0, 1, r) = N.row(j);
    A(2 * k, r) = -limit[j];
    row_lo.push_back(-COIN_DBL_MAX), row_hi.push_back(-u_min[j]);
    A.block(2 * k + 1, 0, 1, r) = N.row(j);
    A(2 * k + 1, r) = limit[j];
    row_lo.push_back(-u_min[j]), row_hi.push_back(COIN_DBL_MAX);
  }
  std::vector<double> col_lo(r + 1, -COIN_DBL_MAX), col_hi(r + 1, COIN_DBL_MAX);
  col_lo[r] = 0.0;
  ClpSimplex lp;
  quiet(lp);
  load(lp, A, col_lo, col_hi, row_lo, row_hi);
  lp.setObjectiveCoefficient(static_cast<int>(r), 1.0);
  lp.primal();
  if (!solved(lp)) lp.dual();
  throw_unless(solved(lp), "timing: the torque-split LP failed");
  const Eigen::Map<const Eigen::VectorXd> z(lp.primalColumnSolution(), r);
  const Eigen::VectorXd u = u_min + N * z;
  if (u_best) *u_best = u;
  return peak(u);
}

}  // namespace tandem::timing::detail
