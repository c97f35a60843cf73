#pragma once
// Catching a divergence before the state is non-finite (issue 10, item 2). The planner records
// the size of the generator's terms at every output sample; when a rate of the state passes
// kDivergedRate it stops with PlanStatus::kDiverged and a message naming the time, the rate and
// how each term grew over the last second: the task error, the transversality rows (the index
// gradient, where the penalties enter), the nonholonomic rows, cond(EE) and the active penalty
// pairs. A state that turns non-finite within one step gets the same account of its last
// second.

#include <Eigen/Core>
#include <deque>
#include <span>
#include <string>

#include "generator/block.hpp"

namespace tandem::planning {

/// |qd_i| (m/s for x, y; rad/s for angles) past which the state has run away: 50x the fastest
/// wheel rate of the bundled plans and 100x their fastest joint rate.
inline constexpr double kDivergedRate = 1000.0;

struct TermSizes {
  double t = 0.0;
  double task = 0.0;            ///< |e| of the task rows
  double transversality = 0.0;  ///< |T|
  double nonholonomic = 0.0;    ///< |A qd|
  double condition = 0.0;       ///< max cond(EE) over blocks
  long penalty_pairs = 0;       ///< pairs within the activation distance
  double min_distance_m = 0.0;  ///< over those pairs (inf when none)
};

/// The sizes of the terms at the generator's last evaluation.
TermSizes term_sizes(double t, std::span<const gen::GeneratorBlock> blocks, const gen::GeneratorDiagnostics& diag);

/// The last second of term sizes, one entry per output sample.
class TermHistory {
 public:
  void record(const TermSizes& sizes);
  /// "since t = 2.2 s: |T| 4e-03 -> 2.1e+02, ..." comparing `now` with the oldest record within
  /// the last second (empty without one).
  std::string growth(const TermSizes& now) const;
  const TermSizes* last() const { return sizes_.empty() ? nullptr : &sizes_.back(); }

 private:
  std::deque<TermSizes> sizes_;
};

/// The index and value of the largest |qd_i|, named as in trajectory.csv (r1.theta, ...).
std::string fastest_rate(const SceneModel& scene, const Eigen::VectorXd& qd, double& rate);

}  // namespace tandem::planning
