// The route stage of plan(): task.route planned once (tandem/route), its timed reference tracked
// by every run of the generator, and each output sample's p_d recorded for trajectory.csv.

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "planning/attempt_choice.hpp"
#include "planning/plan_stages.hpp"
#include <tandem/model/names.hpp>
#include <tandem/route/route.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::planning {
namespace {

/// Routes plan() tries at most for one task (plan_route's variants 0, 1, 2).
constexpr int kRouteVariants = 3;
/// Reeds-Shepp variants plan() tries per turning radius beyond 0 and 1 (reeds_shepp: retry), last.
constexpr int kExtraReedsSheppVariants = 4;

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

/// The plan came closer than collision.delta_m to something in the generator's own distances.
bool too_close(const SceneModel& scene, const PlanResult& r) {
  return scene.collision.enabled && r.metrics.min_distance_m < scene.collision.delta_m;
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
  // A screen is the generator's run alone: no gain search or timing stage (they need samples).
  PlanResult r = options.screen ? plan_once(tracked, along) : plan_without_route(tracked, along);
  if (!options.screen) record_reference(*route->reference, r);
  r.compute_time_s += route->stats.planning_time_s;
  r.route = std::move(route);
  return r;
}

/// Whether plan() screens its attempts after the first: task.route.planner.screen_rel_tol > 0,
/// and the generator's run is the whole plan (a gain search judges runs by their samples'
/// torques, which a screen does not keep).
bool screens(const SceneModel& scene) {
  const bool gain_search = scene.generator.gain_mode == GainMode::kAutoScale &&
                           std::any_of(scene.robots.begin(), scene.robots.end(),
                                       [](const RobotModel& r) { return r.torque_limits.size() > 0; });
  return scene.task.route.screen_rel_tol > 0.0 && !gain_search;
}

/// The scene of an attempt's screen: the integrator's tolerances loosened to screen_rel_tol (the
/// absolute tolerance by the same factor), never tightened.
SceneModel screen_scene(const SceneModel& scene) {
  SceneModel s = scene;
  const double factor = scene.task.route.screen_rel_tol / scene.generator.rel_tol;
  if (factor > 1.0) {
    s.generator.rel_tol *= factor;
    s.generator.abs_tol *= factor;
  }
  return s;
}

/// One way plan() tries a task: a route (plan_route's variant; free, or Reeds-Shepp with a
/// turning radius) and whether the generator's steering term is on.
struct Attempt {
  int variant = 0;
  double radius_m = 0.0;  ///< 0: a free route; > 0: a Reeds-Shepp route of this turning radius
  bool steering = false;
};

/// The attempts in the order plan() makes them: the free routes' variants 0, 1, 2 (Reeds-Shepp
/// ones instead with reeds_shepp: only); with reeds_shepp: retry, the Reeds-Shepp variants 0 and
/// 1 of turning_radius_m after the free variants 0 and 1, then variants 0 and 1 of each of
/// retry_radii_m; with steering.retry, each route first without the term and then with it.
/// Without either retry key: the variants alone, as before.
std::vector<Attempt> attempts_of(const SceneModel& scene) {
  const RouteSettings& s = scene.task.route;
  const bool rs_only = s.reeds_shepp == RouteSettings::ReedsShepp::kOnly;
  const bool rs_retry = s.mode == RouteSettings::Mode::kAuto && s.reeds_shepp == RouteSettings::ReedsShepp::kRetry;
  const bool steer = scene.generator.steering.enabled();
  const bool steer_retry = scene.generator.steering.retry && steer;
  std::vector<Attempt> routes;
  for (int v = 0; v < kRouteVariants; ++v) {
    routes.push_back({v, rs_only ? s.turning_radius_m : 0.0, steer});
    if (rs_retry && v < 2) routes.push_back({v, s.turning_radius_m, steer});
  }
  if (rs_retry) {
    for (double radius : s.retry_radii_m)
      for (int v = 0; v < 2; ++v) routes.push_back({v, radius, steer});
    // Last, further Reeds-Shepp searches (other seeds) of every radius: which route a formation
    // can track is close to chance on the geb079 sweep (docs/design.md "Attempts").
    std::vector<double> radii = {s.turning_radius_m};
    radii.insert(radii.end(), s.retry_radii_m.begin(), s.retry_radii_m.end());
    for (double radius : radii)
      for (int v = 2; v < 2 + kExtraReedsSheppVariants; ++v) routes.push_back({v, radius, steer});
  }
  if (!steer_retry) return routes;
  std::vector<Attempt> all;
  for (const Attempt& a : routes) {
    all.push_back({a.variant, a.radius_m, false});
    all.push_back({a.variant, a.radius_m, true});
  }
  return all;
}

std::string attempt_name(const Attempt& a, const RouteSettings& s) {
  std::string name;
  if (a.radius_m > 0.0 && s.reeds_shepp == RouteSettings::ReedsShepp::kRetry) {
    name = "Reeds-Shepp ";
    if (a.radius_m != s.turning_radius_m) {
      std::ostringstream r;
      r << "(" << a.radius_m << " m) ";
      name += r.str();
    }
  }
  return name + "variant " + std::to_string(a.variant) + (a.steering ? " steered" : "");
}

}  // namespace

PlanResult plan_along_route(const SceneModel& scene, const PlanOptions& options) {
  if (scene.timing.mode != TimingMode::kPaper) timing::check_timing_input(scene);  // before the route's cost
  AttemptChoice choice;
  double compute_s = 0.0;
  const std::vector<Attempt> attempts = attempts_of(scene);
  const bool screen = screens(scene);
  // A route per (variant, radius), planned once: the steered attempt tracks the same route again.
  std::shared_ptr<const RouteResult> route;
  Attempt planned{-1, -1.0, false};
  std::vector<double> exhausted;  // radii (0: free) whose variants have run out
  const auto is_exhausted = [&](double radius) {
    return std::find(exhausted.begin(), exhausted.end(), radius) != exhausted.end();
  };
  for (size_t k = 0; k < attempts.size(); ++k) {
    const Attempt& a = attempts[k];
    if (k > 0 && compute_s >= scene.generator.wall_time_limit_s) break;  // the limit bounds them all
    if (is_exhausted(a.radius_m)) continue;
    if (planned.variant != a.variant || planned.radius_m != a.radius_m) {
      SceneModel kind = scene;
      kind.task.route.reeds_shepp = a.radius_m > 0.0 ? RouteSettings::ReedsShepp::kOnly : RouteSettings::ReedsShepp::kOff;
      if (a.radius_m > 0.0) kind.task.route.turning_radius_m = a.radius_m;
      route = std::make_shared<const RouteResult>(plan_route(kind, a.variant));
      planned = a;
      compute_s += route->stats.planning_time_s;
      if (route->status != RouteStatus::kFound) {
        if (k == 0) return no_route(scene, std::move(route));
        exhausted.push_back(a.radius_m);  // no further alternative of this kind
        continue;
      }
    }
    SceneModel steered = scene;
    if (!a.steering) steered.generator.steering.heading = 0.0;
    const std::string name = attempt_name(a, scene.task.route);
    // After the first attempt, a screen first: only an attempt whose screen converges is planned
    // at full accuracy (the plan returned is always a full one).
    std::string screen_note;
    if (k > 0 && screen) {
      PlanOptions screen_options = options;
      screen_options.screen = true;
      PlanResult sr = track(screen_scene(steered), screen_options, route, compute_s);
      compute_s += sr.compute_time_s - sr.route->stats.planning_time_s;
      if (sr.status != PlanStatus::kConverged) {
        if (choice.take_failed_screen(sr.status, name) == AttemptChoice::Next::kStop) break;
        continue;
      }
      screen_note = " (screen converged)";
    }
    PlanResult r = track(steered, options, route, compute_s);
    compute_s += r.compute_time_s - r.route->stats.planning_time_s;
    const bool close = r.status == PlanStatus::kConverged && too_close(scene, r);
    const AttemptChoice::Next next = choice.take_plan(k, std::move(r), close, name, screen_note);
    if (next == AttemptChoice::Next::kReturn) return choice.result(compute_s);
    if (next == AttemptChoice::Next::kStop) break;
  }
  return choice.result(compute_s);
}

}  // namespace tandem::planning
