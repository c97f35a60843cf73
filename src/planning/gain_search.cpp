// Automatic selection of the largest constant gain (Sec. 4.4, 5.3): u is linear in Lambda at
// every state, but the state itself depends on Lambda, so the constant lambda_L that keeps every
// torque within its limit over the whole run is found over full runs: a bracket from the
// first run's peak ratio, then bisection in log(lambda).

#include <algorithm>
#include <cmath>

#include "planning/plan_stages.hpp"
#include <tandem/planning/plan.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem {
namespace {

bool has_torque_limits(const SceneModel& scene) {
  for (const auto& r : scene.robots)
    if (r.torque_limits.size()) return true;
  return false;
}

/// Peak torque ratio of a run; a run that did not converge counts as infeasible.
double score(const PlanResult& r) { return r.converged ? r.metrics.max_torque_ratio : INFINITY; }

}  // namespace

/// The generator's plan: constant gains or the gain search.
static PlanResult plan_generator(const SceneModel& scene, const PlanOptions& options) {
  if (scene.generator.gain_mode != GainMode::kAutoScale || !has_torque_limits(scene)) return plan_once(scene, options);
  constexpr double kMargin = 0.995;  // aim just inside the limits
  constexpr double kRelativeTolerance = 0.005;
  SceneModel trial = scene;
  std::vector<std::pair<double, double>> history;
  auto run = [&](double lambda) {
    trial.generator.lambda_L = lambda;
    PlanResult r = plan_once(trial, options);
    history.emplace_back(lambda, score(r));
    return r;
  };
  // Bracket [lo (feasible), hi (infeasible)] around the scene's lambda_L. Torques scale
  // roughly with lambda_L (time scaling), which gives the first guess on either side.
  double lo = 0.0, hi = 0.0;
  PlanResult first = run(scene.generator.lambda_L);
  PlanResult best = first;
  if (score(first) <= 1.0) {
    lo = scene.generator.lambda_L;
    hi = lo * std::clamp(kMargin / std::max(score(first), 1e-3), 1.05, 4.0);
    for (int i = 0; i < 12; ++i) {
      PlanResult r = run(hi);
      if (score(r) > 1.0) break;
      lo = hi;
      best = std::move(r);
      hi *= 2.0;
    }
  } else {
    hi = scene.generator.lambda_L;
    lo = std::isfinite(score(first)) ? hi * kMargin / score(first) : hi / 4.0;
    PlanResult lo_result = run(lo);
    for (int i = 0; i < 12 && score(lo_result) > 1.0; ++i) {
      hi = lo;
      lo /= 2.0;
      lo_result = run(lo);
    }
    if (score(lo_result) > 1.0) {
      lo_result.gain_search = history;
      lo_result.message += "; no gain keeps every torque within its limit";
      return lo_result;
    }
    best = std::move(lo_result);
  }
  while (hi / lo > 1.0 + kRelativeTolerance) {
    const double mid = std::sqrt(lo * hi);
    PlanResult r = run(mid);
    if (score(r) <= 1.0) {
      lo = mid;
      best = std::move(r);
    } else {
      hi = mid;
    }
  }
  best.gain_search = history;
  return best;
}

PlanResult planning::plan_without_route(const SceneModel& scene, const PlanOptions& options) {
  if (scene.timing.mode == TimingMode::kPaper) return plan_generator(scene, options);
  timing::check_timing_input(scene);  // before the generator runs
  return timing::retime_plan(scene, plan_generator(scene, options));
}

PlanResult plan(const SceneModel& scene, const PlanOptions& options) {
  if (options.reference || scene.task.route.mode == RouteSettings::Mode::kStraight)
    return planning::plan_without_route(scene, options);
  return planning::plan_along_route(scene, options);
}

}  // namespace tandem
