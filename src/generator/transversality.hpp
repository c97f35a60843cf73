#pragma once
// The transversality condition T(q) = I_F - (JJ_R^-1 JJ_F)^T I_R (eq. 30, 39, 63) with its
// Jacobian T_q and its second directional derivative D^2 T[qdot, qdot], from the Taylor
// expansions of the constraint matrix JJ = [J; A] and of the index gradient.

#include <vector>

#include <Eigen/Cholesky>

#include "generator/index_jet.hpp"
#include "generator/taylor_matrix.hpp"
#include <tandem/model/system_model.hpp>

namespace tandem::gen {

/// The split of the block coordinates into related (R) and free (F) columns (eq. 27, 60).
struct ColumnSplit {
  std::vector<int> related;
  std::vector<int> free;
};

struct Transversality {
  Eigen::VectorXd T;         // T(q), n - r
  Eigen::MatrixXd T_q;       // dT/dq, (n - r) x n
  Eigen::VectorXd T_dot;     // DT[qdot] = T_q qdot
  Eigen::VectorXd T_ddot;    // D^2 T[qdot, qdot] = (d/dt T_q) qdot
  double floor_lift = 0.0;   // mu added to the reduced Hessian by the HessianFloor (0: untouched)

  // Workspace, kept between evaluations so that a right-hand side reuses its storage.
  TaylorMatrix JR, JF, X, gR, gF;  // X.E unformed: see taylor_solve
  SmallLU lu;                // of JJ_R

  /// Estimate of cond(JJ_R) (1-norm), taken when asked: only the output samples report it.
  double condition_JR() const { return 1.0 / lu.rcond(); }
  Eigen::VectorXd Hqdot;        // the index Hessian times qdot
  Eigen::VectorXd y, y_untracked, z;  // JR^-T gR.v, JR^-T g_u (gradient_curvature) and workspace
  Eigen::MatrixXd U;            // gR.e(j) - JR.e(j)^T y for every coordinate j (r x n)
  Eigen::MatrixXd Z, reduced, reduced_penalty;
  Eigen::VectorXd untracked_gradient;  // Gauss-Newton's share left out of T_q ...
  Eigen::MatrixXd untracked_curvature;  // ... and X.e(j)^T g_u for every j ((n - r) x n)
  Eigen::MatrixXd untracked_rows, omitted, exact_reduced;    // the floor's saddle share
  Eigen::MatrixXd symmetric, shifted;  // the floor's (Hr + Hr^T) / 2 and its shift by the level
  // The floor's positive-definiteness test. Eigen's LLT leaves its info() unset until its first
  // compute, and the blocks move their Transversality while they are built, which reads it
  // (UBSan: an invalid ComputationInfo): it starts factorised, on a 1 x 1 identity. Every use
  // computes it again on the matrix at hand.
  Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd::Identity(1, 1)};
};

/// A lower bound of the smallest eigenvalue of (M + M^T) / 2 for a 2 x 2 M whose symmetric part is
/// certainly positive definite, else 0. With a, b, c its entries, the smallest eigenvalue is det /
/// lambda_max > det / (a + c); the bound is returned when that is above 1e-9 of the matrix's size
/// (a + c + 2|b|) and det above 1e-9 of a c + b^2 (det's own rounding is a few 1e-16 of that): far
/// beyond the rounding of a backward-stable eigenvalue solver (a few 1e-16 of the size), so the
/// solver's smallest eigenvalue is positive too. The floor reads only a negative one.
double certain_positive_lower_bound_2x2(const Eigen::MatrixXd& M);

/// `JJ` (r x n Taylor matrix over the n block coordinates), `index` the index derivatives over the
/// same coordinates, `qdot` the block velocity. `floor` lifts T_q where the reduced Hessian
/// folds (off by default: then T_q is the exact Jacobian, up to Gauss-Newton tracking).
void evaluate_transversality(const TaylorMatrix& JJ, const IndexJet& index, const Eigen::VectorXd& qdot,
                             const ColumnSplit& split, Transversality& out, const HessianFloor& floor = {});

/// The same with JJ's columns already in out.JR (split.related) and out.JF (split.free), as the
/// generator's blocks write them (no copy of JJ).
void evaluate_transversality_split(const IndexJet& index, const Eigen::VectorXd& qdot, const ColumnSplit& split,
                                   Transversality& out, const HessianFloor& floor = {});

}  // namespace tandem::gen
