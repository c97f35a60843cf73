#include "generator/transversality.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace tandem::gen {

double certain_positive_lower_bound_2x2(const Eigen::MatrixXd& M) {
  const double a = M(0, 0), c = M(1, 1), b = 0.5 * (M(1, 0) + M(0, 1));
  if (!(a > 0.0 && c > 0.0)) return 0.0;
  const double det = a * c - b * b, size = a + c + 2.0 * std::abs(b);
  if (!(det > 1e-9 * (a * c + b * b))) return 0.0;
  const double bound = det / (a + c);  // det / lambda_max, lambda_max < a + c
  return bound > 1e-9 * size ? bound : 0.0;
}

namespace {

/// The index gradient g = I_q as a Taylor vector: g + s (H qdot + dg/dt) + s^2 D^3 I[qdot,qdot,.]/2 + eps H
/// (dg/dt: the explicit time derivative of time-dependent terms, whose second one is in D^3 I).
/// (Hqdot = H qdot, computed once for both splits.)
void gradient_taylor(const IndexJet& index, const Eigen::VectorXd& Hqdot, const std::vector<int>& rows,
                     TaylorMatrix& g) {
  const int n = static_cast<int>(index.grad.size());
  g.resize(static_cast<int>(rows.size()), 1, n);
  for (int a = 0; a < static_cast<int>(rows.size()); ++a) {
    const int i = rows[a];
    g.v(a, 0) = index.grad[i];
    g.s1(a, 0) = index.has_rate ? Hqdot[i] + index.grad_rate[i] : Hqdot[i];
    g.s2(a, 0) = 0.5 * index.third[i];
    g.E.row(a) = index.hess.row(i);  // g.e(j)(a, 0) = E(a, j): one column per coordinate
    if (index.has_untracked) g.E.row(a) -= index.hess_untracked.row(i);
  }
}

double smallest_eigenvalue_of_symmetric(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

/// The smallest eigenvalue of the symmetric part of the exact reduced Hessian (the one exact
/// tracking would use), from the Gauss-Newton one in out.reduced and the untracked shares:
/// T_q(exact) - T_q(Gauss-Newton) = H_u(F, :) - X^T H_u(R, :) - [X.e(j)^T g_u(R)]_j, the last
/// term the one evaluate_transversality left out of T_q (out.untracked_curvature). Its caller
/// reads only a negative one: for two free columns a certainly positive definite part returns a
/// positive lower bound instead, without the eigenvalue solver (the floor's level and every number
/// after it as with the solver's eigenvalue).
double smallest_exact_reduced_eigenvalue(const ColumnSplit& split, const IndexJet& index, Transversality& out) {
  const int n = static_cast<int>(out.T_q.cols()), free = static_cast<int>(split.free.size());
  const int related = static_cast<int>(split.related.size());
  out.untracked_rows.resize(related, n);
  for (int a = 0; a < related; ++a) out.untracked_rows.row(a) = index.hess_untracked.row(split.related[a]);
  out.omitted.resize(free, n);
  for (int a = 0; a < free; ++a) out.omitted.row(a) = index.hess_untracked.row(split.free[a]);
  out.omitted.noalias() -= out.X.v.transpose() * out.untracked_rows;
  out.omitted -= out.untracked_curvature;
  out.exact_reduced = out.reduced;
  out.exact_reduced.noalias() += out.omitted * out.Z;
  if (free == 2) {
    const double bound = certain_positive_lower_bound_2x2(out.exact_reduced);
    if (bound > 0.0) return bound;
  }
  return smallest_eigenvalue_of_symmetric(0.5 * (out.exact_reduced + out.exact_reduced.transpose()));
}

/// The level below which the floor lifts the reduced Hessian: the largest of the absolute floor,
/// the penalties' share (penalty_relative |Z^T H_pen Z|) and the saddle's share (saddle_relative
/// times the depth of the exact reduced Hessian's negative eigenvalue, which Gauss-Newton
/// tracking leaves out of T_q).
double floor_level(const ColumnSplit& split, const IndexJet& index, const HessianFloor& floor, Transversality& out) {
  double level = floor.absolute;
  if (floor.penalty_relative > 0.0 && index.has_penalty_curvature) {
    out.reduced_penalty.noalias() = out.Z.transpose() * index.hess_penalty_curvature * out.Z;
    level = std::max(level, floor.penalty_relative * out.reduced_penalty.norm());
  }
  if (floor.saddle_relative > 0.0 && index.has_untracked) {
    const double exact_smallest = smallest_exact_reduced_eigenvalue(split, index, out);
    if (exact_smallest < 0.0) level = std::max(level, -floor.saddle_relative * exact_smallest);
  }
  return level;
}

/// The floor of the reduced Hessian Hr = T_q Z, Z = [-X; I] the basis of null(JJ) (rows in
/// block order): where the smallest eigenvalue of (Hr + Hr^T) / 2 is below the floor, adds the
/// difference mu to T_q's free columns, which adds mu I to Hr. Returns mu (0: T_q untouched).
double lift_reduced_hessian(const ColumnSplit& split, const IndexJet& index, const HessianFloor& floor,
                            Transversality& out) {
  const int n = static_cast<int>(out.T_q.cols()), free = static_cast<int>(split.free.size());
  out.Z.setZero(n, free);
  for (int a = 0; a < static_cast<int>(split.related.size()); ++a) out.Z.row(split.related[a]) = -out.X.v.row(a);
  for (int a = 0; a < free; ++a) out.Z(split.free[a], a) = 1.0;
  out.reduced.noalias() = out.T_q * out.Z;
  const double level = floor_level(split, index, floor, out);
  if (!(level > 0.0)) return 0.0;
  // (Into the kept storage: the same arithmetic without a heap allocation per right-hand side.)
  Eigen::MatrixXd& symmetric = out.symmetric;
  symmetric = 0.5 * (out.reduced + out.reduced.transpose());
  out.shifted = symmetric - level * Eigen::MatrixXd::Identity(free, free);
  if (out.llt.compute(out.shifted).info() == Eigen::Success) return 0.0;  // every eigenvalue is above the floor
  const double smallest = smallest_eigenvalue_of_symmetric(symmetric);
  const double mu = level - smallest;
  if (!(mu > 0.0)) return 0.0;
  for (int a = 0; a < free; ++a) out.T_q(a, split.free[a]) += mu;
  return mu;
}

}  // namespace

void evaluate_transversality(const TaylorMatrix& JJ, const IndexJet& index, const Eigen::VectorXd& qdot,
                             const ColumnSplit& split, Transversality& out, const HessianFloor& floor) {
  JJ.columns(split.related, out.JR);
  JJ.columns(split.free, out.JF);
  evaluate_transversality_split(index, qdot, split, out, floor);
}

void evaluate_transversality_split(const IndexJet& index, const Eigen::VectorXd& qdot, const ColumnSplit& split,
                                   Transversality& out, const HessianFloor& floor) {
  const int n = out.JR.coordinates(), free = static_cast<int>(split.free.size());
  out.lu.compute(out.JR.v);

  TaylorMatrix& X = out.X;  // X = JJ_R^-1 JJ_F, r x (n - r)
  taylor_solve(out.lu, out.JR, out.JF, X);
  out.Hqdot.noalias() = index.hess * qdot;
  gradient_taylor(index, out.Hqdot, split.related, out.gR);
  gradient_taylor(index, out.Hqdot, split.free, out.gF);
  const TaylorMatrix &gR = out.gR, &gF = out.gF;

  // T = gF - X^T gR, coefficient by coefficient (Cauchy products of the s series), as dot
  // products of X's columns with gR's (plain loops: Eigen's matrix-vector kernels cost more than
  // the arithmetic at 2 to 4 columns of 6 to 12 rows).
  const int r = out.JR.rows();
  out.T.resize(free);
  out.T_dot.resize(free);
  out.T_ddot.resize(free);
  const double *g0 = gR.v.data(), *g1 = gR.s1.data(), *g2 = gR.s2.data();
  for (int a = 0; a < free; ++a) {
    const double *x0 = &X.v.coeffRef(0, a), *x1 = &X.s1.coeffRef(0, a), *x2 = &X.s2.coeffRef(0, a);
    out.T[a] = gF.v(a, 0) - dot_small(x0, g0, r);
    double t1 = gF.s1(a, 0);
    t1 -= dot_small(x1, g0, r);
    t1 -= dot_small(x0, g1, r);
    out.T_dot[a] = t1;
    double t2 = gF.s2(a, 0);
    t2 -= dot_small(x2, g0, r);
    t2 -= dot_small(x1, g1, r);
    t2 -= dot_small(x0, g2, r);
    out.T_ddot[a] = 2.0 * t2;
  }
  // T_q(:, j) = gF.e(j) - X.e(j)^T gR.v - X.v^T gR.e(j) (gR, gF have one column), with
  // X.e(j)^T gR.v = JF.e(j)^T y - X.v^T (JR.e(j)^T y), y = JR^-T gR.v (taylor_solve leaves X.e(j)
  // unformed): T_q(:, j) = gF.e(j) - JF.e(j)^T y - X.v^T U(:, j), U(:, j) = gR.e(j) - JR.e(j)^T y.
  out.y = gR.v.col(0);
  out.lu.solve_transposed_in_place(out.y.data());
  out.U = gR.E;     // r x n
  out.T_q = gF.E;   // (n - r) x n
  const double* y = out.y.data();
  for_each_active(out.JR, [&](int j) {
    for (int c = 0; c < r; ++c) out.U(c, j) -= dot_small(&out.JR.E.coeffRef(0, j * r + c), y, r);
    for (int a = 0; a < free; ++a) out.T_q(a, j) -= dot_small(&out.JF.E.coeffRef(0, j * free + a), y, r);
  });
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < free; ++a) out.T_q(a, j) -= dot_small(&X.v.coeffRef(0, a), &out.U.coeffRef(0, j), r);
  if (index.has_untracked) {  // leave the untracked gradient's share of the constraint curvature out
    out.untracked_gradient.resize(static_cast<int>(split.related.size()));
    for (int a = 0; a < static_cast<int>(split.related.size()); ++a)
      out.untracked_gradient[a] = index.grad_untracked[split.related[a]];
    gradient_curvature(out.lu, out.JR, out.JF, X, out.untracked_gradient, out.y_untracked, out.z,
                       out.untracked_curvature);  // X.e(j)^T g_u
    out.T_q += out.untracked_curvature;
  }
  out.floor_lift = floor.enabled() ? lift_reduced_hessian(split, index, floor, out) : 0.0;
}

}  // namespace tandem::gen
