#include "generator/error_measure.hpp"


namespace tandem::gen {

bool BlockSolver::factorize(const ErrorMeasure& e, double singular_condition) {
  lu_.compute_stacked(e.E1_q, e.A);  // EE = [E1_q; A]
  // The estimate is a lower bound of cond(EE), so a bound below the threshold decides as the
  // estimate would; only the samples (and a singular EE's message) read the estimate itself.
  condition_known_ = false;
  if (lu_.condition_upper_bound() < singular_condition) return true;
  return condition() < singular_condition;
}

double BlockSolver::condition() const {
  if (!condition_known_) {
    const double rcond = lu_.rcond();
    condition_ = rcond > 0.0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
    condition_known_ = true;
  }
  return condition_;
}

Eigen::VectorXd BlockSolver::acceleration(const ErrorMeasure& e, const Gains& g) const {
  Eigen::VectorXd qdd(e.E1.size() + e.E2.size());
  acceleration(e, g, qdd);
  return qdd;
}

void BlockSolver::acceleration(const ErrorMeasure& e, const Gains& g, Eigen::Ref<Eigen::VectorXd> qdd) const {
  rhs_.resize(e.E1.size() + e.E2.size());
  rhs_ << e.E1_bias + g.V.cwiseProduct(e.E1_dot) + g.L.cwiseProduct(e.E1), e.E2_bias + g.II.cwiseProduct(e.E2);
  lu_.solve_in_place(rhs_.data());
  qdd = -rhs_;
}

void BlockSolver::linear_form(const ErrorMeasure& e, const Gains& g, Eigen::MatrixXd& Acal,
                              Eigen::VectorXd& b) const {
  const int n1 = static_cast<int>(e.E1.size()), n = n1 + static_cast<int>(e.E2.size());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2 * n1);
  rhs.topLeftCorner(n1, n1) = e.E1_dot.asDiagonal();
  rhs.topRightCorner(n1, n1) = e.E1.asDiagonal();
  lu_.solve_in_place(rhs);
  Acal = -rhs;
  Eigen::VectorXd r(n);
  r << e.E1_bias, e.E2_bias + g.II.cwiseProduct(e.E2);
  lu_.solve_in_place(r.data());
  b = -r;
}

}  // namespace tandem::gen
