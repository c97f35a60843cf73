#pragma once
// LU factorisation with partial pivoting for the generator's small square matrices (EE and
// JJ_R: 6 x 6 to 16 x 16), with the solves and the 1-norm condition estimate the generator needs.
// The same algorithm as Eigen::PartialPivLU's unblocked path (the pivot is the first largest
// magnitude of the column) and as Eigen's rcond() (Hager's estimate with Higham's alternating
// vector), written as plain loops over the column-major factors: Eigen's dynamic-size
// triangular solves and its blocking heuristics cost more than the arithmetic at these sizes
// (docs/PERFORMANCE.md, "The core toward 1000x"). Results agree with Eigen's up to the order of
// the sums (tests/generator/small_lu_test.cpp).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace tandem::gen {

class SmallLU {
 public:
  /// Factorises the square matrix `a` (its storage is reused when the size does not change).
  template <typename Derived>
  void compute(const Eigen::MatrixBase<Derived>& a) {
    lu_ = a;
    factorize();
  }

  /// Factorises [top; bottom] (one copy: the stacked matrix is written into the factors' storage).
  template <typename Top, typename Bottom>
  void compute_stacked(const Eigen::MatrixBase<Top>& top, const Eigen::MatrixBase<Bottom>& bottom) {
    lu_.resize(top.rows() + bottom.rows(), top.cols());
    lu_.topRows(top.rows()) = top;
    lu_.bottomRows(bottom.rows()) = bottom;
    factorize();
  }

  int rows() const { return static_cast<int>(lu_.rows()); }
  const Eigen::MatrixXd& matrix_lu() const { return lu_; }

  /// b := A^-1 b for one column of rows() values.
  void solve_in_place(double* b) const {
    // The generator's sizes with compile-time bounds, which the compiler unrolls.
    switch (rows()) {
      case 6: return solve_sized<6>(b);
      case 8: return solve_sized<8>(b);
      case 12: return solve_sized<12>(b);
      case 16: return solve_sized<16>(b);
      default: return solve_sized<0>(b);
    }
  }

  /// B := A^-1 B for every column of B (rows() rows).
  template <typename Derived>
  void solve_in_place(Eigen::MatrixBase<Derived>& b) const {
    const auto columns = [&]<int N>() {
      for (Eigen::Index c = 0; c < b.cols(); ++c) solve_sized<N>(&b.derived().coeffRef(0, c));
    };
    switch (rows()) {  // (one dispatch for all columns)
      case 6: return columns.template operator()<6>();
      case 8: return columns.template operator()<8>();
      case 12: return columns.template operator()<12>();
      case 16: return columns.template operator()<16>();
      default: return columns.template operator()<0>();
    }
  }

  /// b := A^-T b.
  void solve_transposed_in_place(double* b) const {
    switch (rows()) {
      case 6: return solve_transposed_sized<6>(b);
      case 8: return solve_transposed_sized<8>(b);
      case 12: return solve_transposed_sized<12>(b);
      case 16: return solve_transposed_sized<16>(b);
      default: return solve_transposed_sized<0>(b);
    }
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const {
    Eigen::VectorXd x = rhs;
    solve_in_place(x.data());
    return x;
  }

  /// An upper bound of the 1-norm condition number, from the factors alone (two triangular solves,
  /// against the estimate's five to eleven): ||A||_1 ||U^-1||_1 ||L^-1||_1, each triangular
  /// inverse bounded by its comparison matrix M(T) (|t_ii| on the diagonal, -|t_ij| off it):
  /// |T^-1| <= M(T)^-1 entrywise, so ||T^-1||_1 <= max(M(T)^-T e) (Higham, "Accuracy and Stability
  /// of Numerical Algorithms", 2nd ed., Sec. 8.2). Infinite or NaN for a zero pivot.
  double condition_upper_bound() const {
    const int n = rows();
    const double* lu = lu_.data();
    Eigen::VectorXd& y = work_;
    y.resize(n);
    double u_norm = 0.0, l_norm = 0.0;
    for (int i = 0; i < n; ++i) {  // M(U)^T y = e, M(U)^T lower triangular
      const double* col = lu + static_cast<std::ptrdiff_t>(i) * n;
      double sum = 1.0;
      for (int k = 0; k < i; ++k) sum += std::abs(col[k]) * y[k];
      y[i] = sum / std::abs(col[i]);
      u_norm = std::max(u_norm, y[i]);
    }
    for (int i = n - 1; i >= 0; --i) {  // M(L)^T y = e, unit upper triangular
      const double* col = lu + static_cast<std::ptrdiff_t>(i) * n;
      double sum = 1.0;
      for (int k = i + 1; k < n; ++k) sum += std::abs(col[k]) * y[k];
      y[i] = sum;
      l_norm = std::max(l_norm, y[i]);
    }
    return l1_norm_ * u_norm * l_norm;
  }

  /// The reciprocal 1-norm condition number, estimated as Eigen's PartialPivLU::rcond() does.
  double rcond() const {
    const int n = rows();
    if (n == 0) return 1.0;
    if (l1_norm_ == 0.0) return 0.0;
    if (n == 1) return 1.0;
    const double inverse_norm = inverse_l1_norm_estimate();
    return inverse_norm == 0.0 ? 0.0 : (1.0 / inverse_norm) / l1_norm_;
  }

 private:
  /// solve_in_place on N x N factors (N = 0: rows()). For a fixed N the column is solved in a
  /// local copy, which the compiler knows no store to the factors can change (the same
  /// operations in the same order as on b itself).
  template <int N>
  void solve_sized(double* b) const {
    if constexpr (N > 0) {
      std::array<double, N> x;
      for (int i = 0; i < N; ++i) x[i] = b[i];
      solve_body<N>(x.data());
      for (int i = 0; i < N; ++i) b[i] = x[i];
    } else {
      solve_body<0>(b);
    }
  }

  template <int N>
  void solve_body(double* b) const {
    const int n = N > 0 ? N : rows();
    const double* lu = lu_.data();
    const int* transpositions = transpositions_.data();
    for (int k = 0; k < n; ++k) std::swap(b[k], b[transpositions[k]]);
    for (int k = 0; k < n; ++k) {  // L y = P b, L unit lower
      const double bk = b[k];
      const double* col = lu + static_cast<std::ptrdiff_t>(k) * n;
      for (int i = k + 1; i < n; ++i) b[i] -= col[i] * bk;
    }
    for (int k = n - 1; k >= 0; --k) {  // U x = y
      const double* col = lu + static_cast<std::ptrdiff_t>(k) * n;
      const double bk = b[k] /= col[k];
      for (int i = 0; i < k; ++i) b[i] -= col[i] * bk;
    }
  }

  /// solve_transposed_in_place on N x N factors (N = 0: rows()), in a local copy as solve_sized.
  template <int N>
  void solve_transposed_sized(double* b) const {
    if constexpr (N > 0) {
      std::array<double, N> x;
      for (int i = 0; i < N; ++i) x[i] = b[i];
      solve_transposed_body<N>(x.data());
      for (int i = 0; i < N; ++i) b[i] = x[i];
    } else {
      solve_transposed_body<0>(b);
    }
  }

  template <int N>
  void solve_transposed_body(double* b) const {
    const int n = N > 0 ? N : rows();
    const double* lu = lu_.data();
    const int* transpositions = transpositions_.data();
    for (int i = 0; i < n; ++i) {  // U^T y = b
      const double* col = lu + static_cast<std::ptrdiff_t>(i) * n;
      double s = b[i];
      for (int k = 0; k < i; ++k) s -= col[k] * b[k];
      b[i] = s / col[i];
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T z = y
      const double* col = lu + static_cast<std::ptrdiff_t>(i) * n;
      double s = b[i];
      for (int k = i + 1; k < n; ++k) s -= col[k] * b[k];
      b[i] = s;
    }
    for (int k = n - 1; k >= 0; --k) std::swap(b[k], b[transpositions[k]]);
  }

  void factorize() {
    switch (rows()) {
      case 6: return factorize_sized<6>();
      case 8: return factorize_sized<8>();
      case 12: return factorize_sized<12>();
      case 16: return factorize_sized<16>();
      default: return factorize_sized<0>();
    }
  }

  /// The factorisation of N x N (N = 0: rows()), in place in lu_.
  template <int N>
  void factorize_sized() {
    const int n = N > 0 ? N : rows();
    transpositions_.resize(n);
    double* lu = lu_.data();
    l1_norm_ = 0.0;
    for (int c = 0; c < n; ++c) {
      const double* col = lu + static_cast<std::ptrdiff_t>(c) * n;
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += std::abs(col[i]);
      l1_norm_ = std::max(l1_norm_, sum);
    }
    for (int k = 0; k < n; ++k) {
      double* colk = lu + static_cast<std::ptrdiff_t>(k) * n;
      int pivot = k;
      double biggest = std::abs(colk[k]);
      for (int i = k + 1; i < n; ++i)
        if (std::abs(colk[i]) > biggest) {
          biggest = std::abs(colk[i]);
          pivot = i;
        }
      transpositions_[k] = pivot;
      if (biggest != 0.0) {
        if (pivot != k)
          for (int c = 0; c < n; ++c) {
            double* col = lu + static_cast<std::ptrdiff_t>(c) * n;
            std::swap(col[k], col[pivot]);
          }
        const double d = colk[k];
        for (int i = k + 1; i < n; ++i) colk[i] /= d;
      }
      for (int c = k + 1; c < n; ++c) {  // the trailing corner minus l_k u_k^T
        double* colc = lu + static_cast<std::ptrdiff_t>(c) * n;
        const double ukc = colc[k];
        if (ukc == 0.0) continue;  // EE and JJ_R are sparse (one robot's columns, the zero wheel columns)
        for (int i = k + 1; i < n; ++i) colc[i] -= colk[i] * ukc;
      }
    }
  }

  static double l1(const Eigen::VectorXd& v) { return v.cwiseAbs().sum(); }

  /// Eigen's rcond_invmatrix_L1_norm_estimate on this factorisation.
  double inverse_l1_norm_estimate() const {
    const int n = rows();
    Eigen::VectorXd& v = work_;
    Eigen::VectorXd& sign = sign_;
    Eigen::VectorXd& old_sign = old_sign_;
    v.setConstant(n, 1.0 / n);
    solve_in_place(v.data());
    double lower_bound = l1(v), old_lower_bound = lower_bound;
    Eigen::Index max_index = -1, old_max_index = -1;
    for (int k = 0; k < 4; ++k) {
      sign = (v.array() < 0.0).select(-Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n));
      if (k > 0 && sign == old_sign) break;
      v = sign;
      solve_transposed_in_place(v.data());
      v.cwiseAbs().maxCoeff(&max_index);
      if (max_index == old_max_index) break;
      v.setZero(n);
      v[max_index] = 1.0;
      solve_in_place(v.data());
      lower_bound = l1(v);
      if (lower_bound <= old_lower_bound) break;
      old_sign = sign;
      old_max_index = max_index;
      old_lower_bound = lower_bound;
    }
    double alternating = 1.0;
    for (int i = 0; i < n; ++i) {
      v[i] = alternating * (1.0 + static_cast<double>(i) / static_cast<double>(n - 1));
      alternating = -alternating;
    }
    solve_in_place(v.data());
    return std::max(lower_bound, 2.0 * l1(v) / (3.0 * n));
  }

  Eigen::MatrixXd lu_;
  std::vector<int> transpositions_;
  double l1_norm_ = 0.0;
  mutable Eigen::VectorXd work_, sign_, old_sign_;  // workspace of rcond()
};

}  // namespace tandem::gen
