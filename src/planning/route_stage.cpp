// The route stage of plan(): task.route planned once (tandem/route), its timed reference tracked
// by every run of the generator, and each output sample's p_d recorded for trajectory.csv.

#include <algorithm>
#include <memory>

#include "planning/plan_stages.hpp"
#include <tandem/model/names.hpp>
#include <tandem/route/route.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::planning {
namespace {

/// Routes plan() tries at most for one task (plan_route's variants 0, 1, 2).
constexpr int kRouteVariants = 3;

/// The route's timed reference as the generators see it.
class RouteTracking final : public ObjectReference {
 public:
  explicit RouteTracking(const RouteReference& reference) : reference_(reference) {}
  ReferenceSample at(double t_s) const override {
    const ReferenceState s = reference_.at(t_s);
    return {s.p, s.v, s.a};
  }
  double arrival_time_s() const override { return reference_.duration_s(); }

 private:
  const RouteReference& reference_;
};

PlanResult no_route(const SceneModel& scene, std::shared_ptr<const RouteResult> route) {
  PlanResult r;
  r.status = PlanStatus::kNoRoute;
  r.message = std::string("no route (task.route.mode ") + route_mode_name(scene.task.route.mode) + "): " + route->message;
  r.limits_satisfied = true;  // nothing moved
  r.lambda_L = scene.generator.lambda_L;
  r.compute_time_s = route->stats.planning_time_s;
  r.route = std::move(route);
  return r;
}

/// The path parameter s (the generator's time) of the re-timed instant t: TOPP-RA keeps s_ddot
/// constant over each grid interval, so s is exactly quadratic in t there.
double path_time(const timing::TimingReport& timing, double t) {
  const std::vector<double>& ts = timing.t_s;
  if (ts.empty()) return t;
  const auto after = std::upper_bound(ts.begin(), ts.end(), t);
  if (after == ts.begin()) return timing.s.front();
  const size_t i = static_cast<size_t>(after - ts.begin()) - 1;
  if (i + 1 >= ts.size()) return timing.s.back();
  const double dt = t - ts[i];
  return std::min(timing.s[i] + timing.s_dot[i] * dt + 0.5 * timing.s_ddot[i] * dt * dt, timing.s[i + 1]);
}

/// p_d at every sample: at its own time, or at its path parameter when the timing stage re-timed it.
void record_reference(const RouteReference& reference, PlanResult& r) {
  for (TrajectorySample& s : r.samples) s.reference_pose = reference.at(r.timing ? path_time(*r.timing, s.t) : s.t).p;
}

/// Failures of the generator on one route that another route may avoid (an arm pinned at its
/// limits, a singular or runaway formation, a contact, no arrival in time).
bool worth_another_route(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSingular:
    case PlanStatus::kJointLimitReached:
    case PlanStatus::kContact:
    case PlanStatus::kNotConverged:
    case PlanStatus::kDiverged:
    case PlanStatus::kIntegratorFailure: return true;
    default: return false;
  }
}

/// The generator's plan along `route` (found), with what is left of the compute-time limit after
/// `spent_s` (the routes planned and tracked before).
PlanResult track(const SceneModel& scene, const PlanOptions& options, std::shared_ptr<const RouteResult> route,
                 double spent_s) {
  const RouteTracking tracking(*route->reference);
  // The generator stops at the route's end: the goal with phi unwrapped along the route (the
  // turning direction the route chose). The motion time limit counts from the reference's arrival.
  SceneModel tracked = scene;
  tracked.task.goal = route->goal;
  tracked.generator.time_limit_s += route->reference->duration_s();
  tracked.generator.wall_time_limit_s -= spent_s;
  PlanOptions along = options;
  along.reference = &tracking;
  PlanResult r = plan_without_route(tracked, along);
  record_reference(*route->reference, r);
  r.compute_time_s += route->stats.planning_time_s;
  r.route = std::move(route);
  return r;
}

}  // namespace

PlanResult plan_along_route(const SceneModel& scene, const PlanOptions& options) {
  if (scene.timing.mode != TimingMode::kPaper) timing::check_timing_input(scene);  // before the route's cost
  PlanResult first;
  std::string tried;
  double compute_s = 0.0;
  for (int variant = 0; variant < kRouteVariants; ++variant) {
    if (variant > 0 && compute_s >= scene.generator.wall_time_limit_s) break;  // the limit bounds them all
    auto route = std::make_shared<const RouteResult>(plan_route(scene, variant));
    compute_s += route->stats.planning_time_s;
    if (route->status != RouteStatus::kFound) {
      if (variant == 0) return no_route(scene, std::move(route));
      break;  // no further alternative
    }
    PlanResult r = track(scene, options, std::move(route), compute_s);
    compute_s += r.compute_time_s - r.route->stats.planning_time_s;
    if (variant == 0 && !worth_another_route(r.status)) return r;
    if (variant > 0 && r.status == PlanStatus::kConverged) {
      r.message += "; route variant " + std::to_string(variant) + " (" + tried + ")";
      r.compute_time_s = compute_s;
      return r;
    }
    tried += std::string(tried.empty() ? "" : ", ") + "variant " + std::to_string(variant) + ": " + status_name(r.status);
    if (variant == 0) first = std::move(r);
    else if (!worth_another_route(r.status)) break;
  }
  first.message += "; no other route helped (" + tried + ")";
  first.compute_time_s = compute_s;
  return first;
}

}  // namespace tandem::planning
