#pragma once
/// @file
/// A geometric path q(s) for the timing stage: the coordinates as a C2 function of a path
/// parameter s, with its first and second derivatives. The timing stage only reads it; it does
/// not know where the path came from (docs/design.md, "Timing").

#include <Eigen/Core>
#include <vector>

namespace tandem::timing {

/// q(s), q'(s) = dq/ds and q''(s) = d2q/ds2 on [s_begin(), s_end()].
class Path {
 public:
  virtual ~Path() = default;
  virtual double s_begin() const = 0;
  virtual double s_end() const = 0;
  virtual int dimension() const = 0;
  /// Evaluates the path at s (clamped to [s_begin, s_end]).
  virtual void evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const = 0;
  /// q(s) alone (the grid's curvature test needs no derivatives). Default: from evaluate().
  virtual Eigen::VectorXd position(double s) const {
    Eigen::VectorXd q, dq, ddq;
    evaluate(s, q, dq, ddq);
    return q;
  }
  /// Where q'' jumps (the joins of a piecewise path that is only C1), increasing: the torques
  /// jump there, and the timing puts grid points there (evaluated as evaluate() does at that s,
  /// i.e. from the side it chooses; the other side is checked inside its interval). Default:
  /// none (a C2 path).
  virtual std::vector<double> breakpoints() const { return {}; }
};

/// One knot of a HermitePath: q and its first two derivatives with respect to s.
struct PathKnot {
  double s = 0.0;
  Eigen::VectorXd q, dq, ddq;
};

/// The quintic Hermite interpolant of knots (s_k, q_k, q'_k, q''_k): on each interval the
/// degree-5 polynomial matching q, q', q'' at both ends, so the path is C2 and reproduces any
/// quintic exactly; the error is O(h^6) in q, O(h^5) in q', O(h^4) in q'' for knot spacing h.
/// Knots closer than 1e-6 of the median spacing to the next one are dropped (the last knot is
/// kept): the second derivative of a very short interval amplifies rounding by 1/h^2.
/// It has no breakpoints(): q'' is continuous at the knots, only q''' jumps there, by the
/// interpolation error O(h^3), so the torques along it (functions of q, q', q'') only bend.
class HermitePath final : public Path {
 public:
  /// @throws Error unless there are at least 2 knots of the same dimension with increasing s.
  explicit HermitePath(std::vector<PathKnot> knots);
  double s_begin() const override { return knots_.front().s; }
  double s_end() const override { return knots_.back().s; }
  int dimension() const override { return static_cast<int>(knots_.front().q.size()); }
  void evaluate(double s, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const override;
  Eigen::VectorXd position(double s) const override;
  const std::vector<PathKnot>& knots() const { return knots_; }

 private:
  /// The piece that holds s (clamped): its first knot, and r = (s - s_k) / h in [0, 1].
  size_t piece(double& s, double& r) const;
  std::vector<PathKnot> knots_;
};

}  // namespace tandem::timing
