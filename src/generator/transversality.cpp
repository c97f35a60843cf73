#include "generator/transversality.hpp"

namespace tandem::gen {
namespace {

/// The index gradient g = I_q as a Taylor vector: g + s H qdot + s^2 D^3 I[qdot,qdot,.]/2 + eps H.
TaylorMatrix gradient_taylor(const IndexJet& index, const Eigen::VectorXd& qdot, const std::vector<int>& rows) {
  const int n = static_cast<int>(index.grad.size());
  TaylorMatrix g;
  g.resize(static_cast<int>(rows.size()), 1, n);
  const Eigen::VectorXd Hqdot = index.hess * qdot;
  for (int a = 0; a < static_cast<int>(rows.size()); ++a) {
    const int i = rows[a];
    g.v(a, 0) = index.grad[i];
    g.s1(a, 0) = Hqdot[i];
    g.s2(a, 0) = 0.5 * index.third[i];
    for (int j = 0; j < n; ++j) g.e[j](a, 0) = index.hess(i, j);
  }
  return g;
}

}  // namespace

void evaluate_transversality(const TaylorMatrix& JJ, const IndexJet& index, const Eigen::VectorXd& qdot,
                             const ColumnSplit& split, Transversality& out) {
  const int n = JJ.cols();
  const TaylorMatrix JR = JJ.columns(split.related);
  const TaylorMatrix JF = JJ.columns(split.free);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(JR.v);
  out.condition_JR = 1.0 / lu.rcond();

  TaylorMatrix X;  // X = JJ_R^-1 JJ_F, r x (n - r)
  taylor_solve(lu, JR, JF, X);
  const TaylorMatrix gR = gradient_taylor(index, qdot, split.related);
  const TaylorMatrix gF = gradient_taylor(index, qdot, split.free);

  // T = gF - X^T gR, coefficient by coefficient (Cauchy products of the s series).
  out.T = gF.v - X.v.transpose() * gR.v;
  out.T_dot = gF.s1 - X.s1.transpose() * gR.v - X.v.transpose() * gR.s1;
  const Eigen::VectorXd T2 =
      gF.s2 - X.s2.transpose() * gR.v - X.s1.transpose() * gR.s1 - X.v.transpose() * gR.s2;
  out.T_ddot = 2.0 * T2;
  out.T_q.resize(out.T.size(), n);
  for (int j = 0; j < n; ++j)
    out.T_q.col(j) = gF.e[j] - X.e[j].transpose() * gR.v - X.v.transpose() * gR.e[j];
}

}  // namespace tandem::gen
