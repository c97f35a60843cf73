#pragma once
// Matrices of Taylor2 numbers, stored by coefficient: M(q + s qdot + eps) truncated to
//   v + s1 s + s2 s^2 + sum_j e[j] eps_j      (see autodiff/taylor2.hpp).
// Products and the solve with J_R (eq. 28, 61) act coefficient-wise, so one LU factorisation of
// the value part serves every coefficient.

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "generator/small_lu.hpp"

namespace tandem::gen {

struct TaylorMatrix {
  Eigen::MatrixXd v, s1, s2;
  Eigen::MatrixXd E;  // rows x (cols * coordinates): column block j is dM/dq_j
  int n = 0;          // coordinates
  // The coordinates j whose e(j) a writer may set (empty: all). The others are zero by
  // construction (a robot's J does not depend on x, y or the wheels, A only on the heading):
  // set_block copies only these, the destination's other entries keep their zeros.
  std::vector<int> active;

  /// Sizes the matrix, zeroed; when the sizes do not change it keeps its entries and storage.
  /// Callers either overwrite every entry they read or, like the block's JJ, write the same
  /// entries at every evaluation (the others stay zero).
  void resize(int rows, int cols, int coordinates) {
    if (rows == this->rows() && cols == this->cols() && coordinates == n) return;
    v.setZero(rows, cols);
    s1.setZero(rows, cols);
    s2.setZero(rows, cols);
    E.setZero(rows, cols * coordinates);
    n = coordinates;
  }
  int rows() const { return static_cast<int>(v.rows()); }
  int cols() const { return static_cast<int>(v.cols()); }
  int coordinates() const { return n; }
  auto e(int j) { return E.middleCols(j * cols(), cols()); }
  auto e(int j) const { return E.middleCols(j * cols(), cols()); }

  /// Columns `indices` of this matrix, every coefficient, into `out` (reusing its storage).
  void columns(const std::vector<int>& indices, TaylorMatrix& out) const {
    const int r = rows(), k = static_cast<int>(indices.size()), c = cols();
    out.resize(r, k, coordinates());
    out.active = active;  // (no allocation once out holds as many)
    const auto copy = [r](const double* from, double* to) { std::copy(from, from + r, to); };
    for (int a = 0; a < k; ++a) {
      const int i = indices[a];
      copy(&v.coeffRef(0, i), &out.v.coeffRef(0, a));
      copy(&s1.coeffRef(0, i), &out.s1.coeffRef(0, a));
      copy(&s2.coeffRef(0, i), &out.s2.coeffRef(0, a));
      if (active.empty()) {
        for (int j = 0; j < coordinates(); ++j) copy(&E.coeffRef(0, j * c + i), &out.E.coeffRef(0, j * k + a));
      } else {
        for (int j : active) copy(&E.coeffRef(0, j * c + i), &out.E.coeffRef(0, j * k + a));
      }
    }
  }

  /// Writes `block` at (row, col), shifting its coordinate directions by `coordinate_offset`.
  void set_block(int row, int col, const TaylorMatrix& block, int coordinate_offset, double sign = 1.0) {
    const int r = block.rows(), k = block.cols(), c = cols();
    const auto copy = [r, sign](const double* from, double* to) {
      if (r == 3 && sign == 1.0) {  // the robots' J and A: three rows, most of them unsigned
        to[0] = from[0];
        to[1] = from[1];
        to[2] = from[2];
        return;
      }
      if (r == 3) {
        to[0] = sign * from[0];
        to[1] = sign * from[1];
        to[2] = sign * from[2];
        return;
      }
      for (int i = 0; i < r; ++i) to[i] = sign * from[i];
    };
    for (int a = 0; a < k; ++a) {
      copy(&block.v.coeffRef(0, a), &v.coeffRef(row, col + a));
      copy(&block.s1.coeffRef(0, a), &s1.coeffRef(row, col + a));
      copy(&block.s2.coeffRef(0, a), &s2.coeffRef(row, col + a));
      if (block.active.empty()) {
        for (int j = 0; j < block.coordinates(); ++j)
          copy(&block.E.coeffRef(0, j * k + a), &E.coeffRef(row, (coordinate_offset + j) * c + col + a));
      } else {
        for (int j : block.active)
          copy(&block.E.coeffRef(0, j * k + a), &E.coeffRef(row, (coordinate_offset + j) * c + col + a));
      }
    }
  }
};

/// C -= A B for small column-major matrices (plain loops: Eigen's dynamic-size products choose
/// a blocked kernel from 20 rows + columns + depth on, whose setup outweighs these sizes).
template <typename DerivedA, typename DerivedB, typename DerivedC>
void subtract_product(const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b,
                      Eigen::MatrixBase<DerivedC>& c) {
  const Eigen::Index rows = a.rows(), depth = a.cols();
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    double* cj = &c.derived().coeffRef(0, j);
    for (Eigen::Index k = 0; k < depth; ++k) {
      const double bkj = b.derived().coeff(k, j);
      if (bkj == 0.0) continue;
      const double* ak = &a.derived().coeffRef(0, k);
      for (Eigen::Index i = 0; i < rows; ++i) cj[i] -= ak[i] * bkj;
    }
  }
}

/// X = R^-1 F for Taylor matrices, with `lu` the factorisation of R.v:
///   X.v = R^-1 F.v, X.s1 = R^-1 (F.s1 - R.s1 X.v), X.s2 = R^-1 (F.s2 - R.s1 X.s1 - R.s2 X.v),
///   X.e[j] = R^-1 W[j],  W[j] = F.e[j] - R.e[j] X.v.
/// The gradient part is left unsolved: X.E holds W (R X.E, rows of R), because its only use, the
/// products X.E^T g of the transversality, are W^T (R^-T g): one transposed solve for each g
/// instead of one solve per column of W (taylor_gradient_product).
inline void taylor_solve(const SmallLU& lu, const TaylorMatrix& R, const TaylorMatrix& F, TaylorMatrix& X) {
  X.resize(F.rows(), F.cols(), F.coordinates());
  X.v = F.v;  // resize keeps the storage when the sizes do not change
  lu.solve_in_place(X.v);
  X.s1 = F.s1;
  subtract_product(R.s1, X.v, X.s1);
  lu.solve_in_place(X.s1);
  X.s2 = F.s2;
  subtract_product(R.s1, X.s1, X.s2);
  subtract_product(R.s2, X.v, X.s2);
  lu.solve_in_place(X.s2);
  X.E = F.E;
  const auto subtract = [&](int j) {
    if (R.e(j).isZero(0.0)) return;  // JJ does not depend on q_j
    auto xj = X.e(j);
    subtract_product(R.e(j), X.v, xj);
  };
  if (R.active.empty()) {
    for (int j = 0; j < F.coordinates(); ++j) subtract(j);
  } else {
    for (int j : R.active) subtract(j);  // R.e(j) is zero for the others
  }
}

/// out = (R^-1 W)^T g = W^T (R^-T g) for X from taylor_solve (X.E = W) and g of R's rows; `y` is
/// workspace. Block j of out (X's columns) is X.e(j)^T g.
inline void taylor_gradient_product(const SmallLU& lu, const TaylorMatrix& X, const Eigen::VectorXd& g,
                                    Eigen::VectorXd& y, Eigen::VectorXd& out) {
  y = g;
  lu.solve_transposed_in_place(y.data());
  out.noalias() = X.E.transpose() * y;
}

}  // namespace tandem::gen
