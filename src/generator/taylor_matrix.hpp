#pragma once
// Matrices of Taylor2 numbers, stored by coefficient: M(q + s qdot + eps) truncated to
//   v + s1 s + s2 s^2 + sum_j e[j] eps_j      (see autodiff/taylor2.hpp).
// Products and the solve with J_R (eq. 28, 61) act coefficient-wise, so one LU factorisation of
// the value part serves every coefficient.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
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
    // (copy_small, not std::copy: a call to memmove per column of a few values cost more than the copy.)
    for (int a = 0; a < k; ++a) {
      const int i = indices[a];
      copy_small(&v.coeffRef(0, i), &out.v.coeffRef(0, a), r);
      copy_small(&s1.coeffRef(0, i), &out.s1.coeffRef(0, a), r);
      copy_small(&s2.coeffRef(0, i), &out.s2.coeffRef(0, a), r);
      if (active.empty()) {
        for (int j = 0; j < coordinates(); ++j) copy_small(&E.coeffRef(0, j * c + i), &out.E.coeffRef(0, j * k + a), r);
      } else {
        for (int j : active) copy_small(&E.coeffRef(0, j * c + i), &out.E.coeffRef(0, j * k + a), r);
      }
    }
  }

  /// to[0 .. n) = from[0 .. n), unrolled for the generator's row counts.
  static void copy_small(const double* from, double* to, int n) {
    const auto fixed = [&]<int N>() {
      for (int i = 0; i < N; ++i) to[i] = from[i];
    };
    switch (n) {
      case 3: return fixed.template operator()<3>();
      case 6: return fixed.template operator()<6>();
      case 12: return fixed.template operator()<12>();
      default:
        for (int i = 0; i < n; ++i) to[i] = from[i];
    }
  }

  /// Writes `block` at (row, col), shifting its coordinate directions by `coordinate_offset`.
  void set_block(int row, int col, const TaylorMatrix& block, int coordinate_offset, double sign = 1.0) {
    for (int a = 0; a < block.cols(); ++a) set_block_column(row, col + a, block, a, coordinate_offset, sign);
  }

  /// Writes column `a` of `block`, times `sign`, at (row, col), its coordinate directions shifted by
  /// `coordinate_offset` (only block.active's when it has them).
  void set_block_column(int row, int col, const TaylorMatrix& block, int a, int coordinate_offset, double sign = 1.0) {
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
    copy(&block.v.coeffRef(0, a), &v.coeffRef(row, col));
    copy(&block.s1.coeffRef(0, a), &s1.coeffRef(row, col));
    copy(&block.s2.coeffRef(0, a), &s2.coeffRef(row, col));
    if (block.active.empty()) {
      for (int j = 0; j < block.coordinates(); ++j)
        copy(&block.E.coeffRef(0, j * k + a), &E.coeffRef(row, (coordinate_offset + j) * c + col));
    } else {
      for (int j : block.active) copy(&block.E.coeffRef(0, j * k + a), &E.coeffRef(row, (coordinate_offset + j) * c + col));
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

/// C -= A B for full column-major matrices of doubles, A rows x depth, B depth x cols (the
/// operations and their order of subtract_product), unrolled for the generator's row counts with
/// each column of C in a local copy.
inline void subtract_product_small(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& c) {
  const int rows = static_cast<int>(a.rows()), depth = static_cast<int>(a.cols()), cols = static_cast<int>(b.cols());
  const auto fixed = [&]<int N>() {
    for (int j = 0; j < cols; ++j) {
      double* cj = &c.coeffRef(0, j);
      std::array<double, N> x;
      for (int i = 0; i < N; ++i) x[i] = cj[i];
      const double* bj = &b.coeffRef(0, j);
      for (int k = 0; k < depth; ++k) {
        const double bkj = bj[k];
        if (bkj == 0.0) continue;
        const double* ak = &a.coeffRef(0, k);
        for (int i = 0; i < N; ++i) x[i] -= ak[i] * bkj;
      }
      for (int i = 0; i < N; ++i) cj[i] = x[i];
    }
  };
  switch (rows) {
    case 6: return fixed.template operator()<6>();
    case 12: return fixed.template operator()<12>();
    default: subtract_product(a, b, c);
  }
}

/// sum_i a[i] b[i], unrolled for the generator's row counts (one accumulator, in index order).
inline double dot_small(const double* a, const double* b, int n) {
  const auto fixed = [&]<int N>() {
    double s = 0.0;
    for (int i = 0; i < N; ++i) s += a[i] * b[i];
    return s;
  };
  switch (n) {
    case 2: return fixed.template operator()<2>();
    case 4: return fixed.template operator()<4>();
    case 6: return fixed.template operator()<6>();
    case 12: return fixed.template operator()<12>();
    default: {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += a[i] * b[i];
      return s;
    }
  }
}

/// X = R^-1 F for Taylor matrices, with `lu` the factorisation of R.v, value and rates only:
///   X.v = R^-1 F.v, X.s1 = R^-1 (F.s1 - R.s1 X.v), X.s2 = R^-1 (F.s2 - R.s1 X.s1 - R.s2 X.v).
/// The gradient part X.e[j] = R^-1 (F.e[j] - R.e[j] X.v) is not formed (X.E is left as it is):
/// its only use, the products X.e(j)^T g of the transversality, are
/// F.e(j)^T y - X.v^T (R.e(j)^T y) with y = R^-T g (gradient_curvature): one transposed solve for
/// each g and two small products per coordinate, instead of an r x r by r x (n - r) product per
/// coordinate.
inline void taylor_solve(const SmallLU& lu, const TaylorMatrix& R, const TaylorMatrix& F, TaylorMatrix& X) {
  X.resize(F.rows(), F.cols(), F.coordinates());
  X.v = F.v;  // resize keeps the storage when the sizes do not change
  lu.solve_in_place(X.v);
  X.s1 = F.s1;
  subtract_product_small(R.s1, X.v, X.s1);
  lu.solve_in_place(X.s1);
  X.s2 = F.s2;
  subtract_product_small(R.s1, X.s1, X.s2);
  subtract_product_small(R.s2, X.v, X.s2);
  lu.solve_in_place(X.s2);
}

/// The coordinates whose e(j) can be nonzero in R and F (R.active, the same as F's when both are
/// columns of one matrix; all when empty), through `visit(j)`.
template <typename Visit>
void for_each_active(const TaylorMatrix& R, Visit&& visit) {
  if (R.active.empty()) {
    for (int j = 0; j < R.coordinates(); ++j) visit(j);
  } else {
    for (int j : R.active) visit(j);
  }
}

/// out(:, j) = X.e(j)^T g for every coordinate j, X = R^-1 F from taylor_solve and g of R's rows:
/// F.e(j)^T y - X.v^T (R.e(j)^T y), y = R.v^-T g (into `y`; `z` is workspace). out is
/// F.cols() x coordinates, zero where R and F do not depend on q_j.
inline void gradient_curvature(const SmallLU& lu, const TaylorMatrix& R, const TaylorMatrix& F,
                               const TaylorMatrix& X, const Eigen::VectorXd& g, Eigen::VectorXd& y,
                               Eigen::VectorXd& z, Eigen::MatrixXd& out) {
  const int r = R.rows(), f = F.cols();
  y = g;
  lu.solve_transposed_in_place(y.data());
  z.resize(r);
  out.setZero(f, F.coordinates());
  for_each_active(R, [&](int j) {
    for (int c = 0; c < r; ++c) z[c] = dot_small(&R.E.coeffRef(0, j * r + c), y.data(), r);  // R.e(j)^T y
    for (int a = 0; a < f; ++a)
      out(a, j) = dot_small(&F.E.coeffRef(0, j * f + a), y.data(), r) - dot_small(&X.v.coeffRef(0, a), z.data(), r);
  });
}

}  // namespace tandem::gen
