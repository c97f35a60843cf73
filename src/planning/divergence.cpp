#include "planning/divergence.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "generator/singularity.hpp"

namespace tandem::planning {

TermSizes term_sizes(double t, std::span<const gen::GeneratorBlock> blocks, const gen::GeneratorDiagnostics& diag) {
  TermSizes s;
  s.t = t;
  double task = 0.0, transversality = 0.0, nonholonomic = 0.0;
  for (const gen::GeneratorBlock& b : blocks) {
    const gen::ErrorMeasure& e = b.error();
    const int rows = b.task_rows();
    task += e.E1.head(rows).squaredNorm();
    transversality += e.E1.tail(e.E1.size() - rows).squaredNorm();
    nonholonomic += e.E2.squaredNorm();
  }
  s.task = std::sqrt(task);
  s.transversality = std::sqrt(transversality);
  s.nonholonomic = std::sqrt(nonholonomic);
  s.condition = diag.condition_E;
  s.penalty_pairs = diag.collision_pairs_active;
  s.min_distance_m = diag.min_distance_m;
  return s;
}

void TermHistory::record(const TermSizes& sizes) {
  sizes_.push_back(sizes);
  while (sizes_.size() > 2 && sizes_[1].t <= sizes.t - 1.0) sizes_.pop_front();
}

std::string TermHistory::growth(const TermSizes& now) const {
  if (sizes_.empty()) return "";
  const TermSizes& then = sizes_.front();
  std::ostringstream s;
  s.precision(2);
  s << std::scientific << "since t = " << std::defaultfloat << then.t << " s: |task error| " << std::scientific
    << then.task << " -> " << now.task << ", |transversality| " << then.transversality << " -> " << now.transversality
    << ", |A qd| " << then.nonholonomic << " -> " << now.nonholonomic << ", cond(EE) " << then.condition << " -> "
    << now.condition << std::defaultfloat << ", active penalty pairs " << then.penalty_pairs << " -> " << now.penalty_pairs;
  if (now.penalty_pairs > 0 || then.penalty_pairs > 0)
    s << " (closest " << then.min_distance_m << " -> " << now.min_distance_m << " m)";
  return s.str();
}

std::string fastest_rate(const SceneModel& scene, const Eigen::VectorXd& qd, double& rate) {
  Eigen::Index at = 0;
  rate = qd.cwiseAbs().maxCoeff(&at);
  for (int i = scene.robot_count() - 1; i >= 0; --i)
    if (at >= scene.coordinate_offset(i)) return gen::coordinate_name(i, static_cast<int>(at) - scene.coordinate_offset(i));
  return "?";
}

}  // namespace tandem::planning
