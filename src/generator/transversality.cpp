#include "generator/transversality.hpp"

namespace tandem::gen {
namespace {

/// The index gradient g = I_q as a Taylor vector: g + s H qdot + s^2 D^3 I[qdot,qdot,.]/2 + eps H.
void gradient_taylor(const IndexJet& index, const Eigen::VectorXd& qdot, const std::vector<int>& rows, TaylorMatrix& g) {
  const int n = static_cast<int>(index.grad.size());
  g.resize(static_cast<int>(rows.size()), 1, n);
  const Eigen::VectorXd Hqdot = index.hess * qdot;
  for (int a = 0; a < static_cast<int>(rows.size()); ++a) {
    const int i = rows[a];
    g.v(a, 0) = index.grad[i];
    g.s1(a, 0) = Hqdot[i];
    g.s2(a, 0) = 0.5 * index.third[i];
    for (int j = 0; j < n; ++j) g.e(j)(a, 0) = index.hess(i, j);
    if (index.has_untracked)
      for (int j = 0; j < n; ++j) g.e(j)(a, 0) -= index.hess_untracked(i, j);
  }
}

}  // namespace

void evaluate_transversality(const TaylorMatrix& JJ, const IndexJet& index, const Eigen::VectorXd& qdot,
                             const ColumnSplit& split, Transversality& out) {
  const int n = JJ.cols(), free = static_cast<int>(split.free.size());
  JJ.columns(split.related, out.JR);
  JJ.columns(split.free, out.JF);
  out.lu.compute(out.JR.v);
  out.condition_JR = 1.0 / out.lu.rcond();

  TaylorMatrix& X = out.X;  // X = JJ_R^-1 JJ_F, r x (n - r)
  taylor_solve(out.lu, out.JR, out.JF, X, out.wide, out.nonzero);
  gradient_taylor(index, qdot, split.related, out.gR);
  gradient_taylor(index, qdot, split.free, out.gF);
  const TaylorMatrix &gR = out.gR, &gF = out.gF;

  // T = gF - X^T gR, coefficient by coefficient (Cauchy products of the s series).
  out.T = gF.v - X.v.transpose() * gR.v;
  out.T_dot = gF.s1 - X.s1.transpose() * gR.v - X.v.transpose() * gR.s1;
  out.T_ddot = 2.0 * (gF.s2 - X.s2.transpose() * gR.v - X.s1.transpose() * gR.s1 - X.v.transpose() * gR.s2);
  // T_q(:, j) = gF.e(j) - X.e(j)^T gR.v - X.v^T gR.e(j), all j at once (gR, gF have one column).
  const Eigen::VectorXd XtgR = X.E.transpose() * gR.v;  // (n - r) * n, block j = X.e(j)^T gR.v
  out.T_q = gF.E - Eigen::Map<const Eigen::MatrixXd>(XtgR.data(), free, n);
  out.T_q.noalias() -= X.v.transpose() * gR.E;
  if (index.has_untracked) {  // leave the untracked gradient's share of the constraint curvature out
    Eigen::VectorXd g_untracked(split.related.size());
    for (int a = 0; a < static_cast<int>(split.related.size()); ++a) g_untracked[a] = index.grad_untracked[split.related[a]];
    const Eigen::VectorXd Xtg = X.E.transpose() * g_untracked;
    out.T_q += Eigen::Map<const Eigen::MatrixXd>(Xtg.data(), free, n);
  }
}

}  // namespace tandem::gen
