#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <unistd.h>

#include "cli/commands.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/model/names.hpp>
#include <tandem/planning/checked_plan.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/report/report.hpp>
#include <tandem/route/route.hpp>
#include <tandem/route/route_json.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::atomic<int> g_stop_signal{0};  // lock-free: set from the signal handler
extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }

/// While alive, SIGINT and SIGTERM ask the run to stop at its next step (the plan, the clearance
/// report and the writing of outputs check it); a second signal ends the process at once.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    action.sa_flags = SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  static bool received() { return g_stop_signal != 0; }

 private:
  struct sigaction previous_int_ {}, previous_term_ {};
};

/// The exit code of a run stopped by a signal (128 + its number), with a note on stderr.
int stopped_by_signal(const std::string& out) {
  const int signal = g_stop_signal;
  std::fprintf(stderr, "\ntandem: %s received: stopped; no outputs written (%s keeps its previous files)\n",
               signal == SIGINT ? "SIGINT" : "SIGTERM", out.c_str());
  return 128 + signal;
}

/// The end of the run's compute-time budget: the scene's wall_time_limit_s from `started` bounds
/// the plan and every step after it (clearance, report).
Clock::time_point deadline_of(const SceneModel& scene, Clock::time_point started) {
  return started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(scene.generator.wall_time_limit_s));
}

ClearanceLimits clearance_limits(Clock::time_point deadline) { return {deadline, [] { return StopSignals::received(); }}; }

void print_clearance_cut(const SceneModel& scene, const ClearanceReport& r, std::size_t samples) {
  std::fprintf(stderr, "  clearance: stopped by the compute-time limit (generator.stop.wall_time_limit_s = %g s) after %zu of %zu "
               "samples; no clearance report written\n", scene.generator.wall_time_limit_s, r.t.size(), samples);
}

void apply_overrides(const PlanCommand& cmd, SceneModel& scene) {
  // The option values were checked against the same tables by CLI11.
  if (auto method = value_named(kMethodNames, cmd.method)) scene.generator.method = *method;
  if (auto reading = value_named(kGainReadingNames, cmd.reading)) scene.generator.reading = *reading;
  if (auto gains = value_named(kGainModeNames, cmd.gains)) scene.generator.gain_mode = *gains;
  if (auto timing = value_named(kTimingModeNames, cmd.timing)) scene.timing.mode = *timing;
  if (auto split = value_named(kTorqueSplitNames, cmd.torque_split)) scene.timing.torque_split = *split;
  if (auto route = value_named(kRouteModeNames, cmd.route)) set_route_mode(scene, *route);
}

/// Progress on stderr (unless quiet): a bar redrawn in place on a terminal, plain lines
/// otherwise. Returns false (stop) once SIGINT or SIGTERM came.
std::function<bool(double, double)> progress_printer(const SceneModel& scene, bool quiet) {
  const bool tty = isatty(fileno(stderr));
  auto last = std::make_shared<double>(-1.0);
  return [quiet, tty, last, limit = scene.generator.time_limit_s](double t, double distance) {
    if (StopSignals::received()) return false;
    if (quiet || t - *last < (tty ? 0.1 : 1.0)) return true;
    *last = t;
    if (tty) {
      const int width = 30, filled = static_cast<int>(width * std::min(1.0, t / limit));
      std::fprintf(stderr, "\r[%.*s%*s] t = %6.2f s  |f1 - pf| = %.4f", filled, "##############################",
                   width - filled, "", t, distance);
    } else {
      std::fprintf(stderr, "t = %.2f s, |f1 - pf| = %.4f\n", t, distance);
    }
    return true;
  };
}

void print_route(const RouteResult& route, const std::string& out) {
  const RouteStatistics& s = route.stats;
  if (route.status != RouteStatus::kFound) {
    std::fprintf(stderr, "  route (%s): %s; wrote %s/route.json\n", route_mode_name(route.mode), route_status_name(route.status),
                 out.c_str());
    return;
  }
  std::fprintf(stderr, "  route (%s): %zu waypoints, %.3f m, off the straight line by up to %.3f m, footprint clearance >= %.4g m, "
               "reference %.2f s, planned in %.3f s; wrote %s/route.json\n", route_mode_name(route.mode), route.waypoints.size(),
               s.path_length_m, s.max_deviation_m, s.min_clearance_m, s.reference_duration_s, s.planning_time_s, out.c_str());
}

void print_summary(const SceneModel& scene, const PlanResult& r, const std::string& out) {
  std::fprintf(stderr, "%s%s: %s, %s after %.3f s of motion (%ld steps, %ld evaluations, %.3f s compute)\n",
               isatty(fileno(stderr)) ? "\r\n" : "", scene.name.c_str(), method_name(scene.generator.method),
               status_name(r.status), r.final_time_s, r.steps, r.rhs_evaluations, r.compute_time_s);
  std::fprintf(stderr, "  %s\n", r.message.c_str());
  std::fprintf(stderr, "  closed-chain residual %.2e m, nonholonomic residual %.2e, joint-limit use %.3f, cond(EE) max %.3g\n",
               r.metrics.closed_chain_residual_max_m, r.metrics.nonholonomic_residual_max,
               r.metrics.joint_limit_use_max, r.metrics.cond_E_max);
  if (r.metrics.max_torque_ratio > 0)
    std::fprintf(stderr, "  lambda_L %.5g, peak |u|/u_max %.4f (%s)\n", r.lambda_L, r.metrics.max_torque_ratio,
                 r.limits_satisfied ? "within limits" : "LIMIT EXCEEDED");
  if (r.timing)
    std::fprintf(stderr, "  timing: optimal (%s split): T = %.3f s on the generator's path of %.3f s (%zu grid points, %.3f s compute), wrote %s/timing.json\n",
                 r.timing->torque_split.c_str(), r.final_time_s, r.timing->path_time_s, r.timing->s.size(),
                 r.timing->compute_time_s, out.c_str());
  if (r.route) print_route(*r.route, out);
  std::fprintf(stderr, "  wrote %s/trajectory.csv and %s/summary.json\n", out.c_str(), out.c_str());
}

void print_clearance(const SceneModel& scene, const ClearanceReport& r, const std::string& out) {
  const PairClearance* worst = nullptr;
  for (const auto& p : r.pairs)
    if (!worst || p.min_distance_m < worst->min_distance_m) worst = &p;
  if (worst)
    std::fprintf(stderr, "  clearance: min %.4f m (%s - %s at t = %.2f s), delta %.3f m, %ld samples below delta\n",
                 worst->min_distance_m, body_name(scene, worst->a).c_str(), body_name(scene, worst->b).c_str(),
                 worst->t_min_s, r.delta_m, r.violations());
  for (const std::string& w : r.warnings) std::fprintf(stderr, "  clearance warning: %s\n", w.c_str());
  std::fprintf(stderr, "  wrote %s/clearance.json and %s/clearance.csv\n", out.c_str(), out.c_str());
}

}  // namespace

void add_plan_command(CLI::App& app, PlanCommand& cmd) {
  CLI::App* sub = app.add_subcommand("plan", "Plan the scene's task and write trajectory.csv and summary.json");
  sub->add_option("scene", cmd.scene, "Scene file (YAML)")->required();
  sub->add_option("--method", cmd.method, "Override the scene's generator")
      ->check(CLI::IsMember(names_of(kMethodNames)));
  sub->add_option("--reading", cmd.reading, "Override how scaled gains are read (literal or time-scaling: docs/design.md)")
      ->check(CLI::IsMember(names_of(kGainReadingNames)));
  sub->add_option("--gains", cmd.gains, "constant: the scene's lambda_L; auto: the largest that keeps |u| <= u_max")
      ->check(CLI::IsMember(names_of(kGainModeNames)));
  sub->add_option("--timing", cmd.timing, "paper: the generator's timing; optimal: TOPP-RA along its path (timing.json)")
      ->check(CLI::IsMember(names_of(kTimingModeNames)));
  sub->add_option("--torque-split", cmd.torque_split, "With --timing optimal: minimum-norm (eq. 14) or optimized")
      ->check(CLI::IsMember(names_of(kTorqueSplitNames)));
  sub->add_option("--route", cmd.route, "Override task.route.mode: straight (the paper's line), auto (a planned route) "
                 "or waypoints (the scene's); a route writes route.json")
      ->check(CLI::IsMember(names_of(kRouteModeNames)));
  sub->add_option("--out", cmd.out, "Output folder (default: out/<scene name>)");
  sub->add_flag("--quiet,-q", cmd.quiet, "No progress or summary on stderr");
  sub->add_flag("--json", cmd.json, "Print summary.json to stdout");
  sub->add_flag("--report", cmd.report, "Also write report.html, the plan's figures (as tandem report)");
}

int run_plan(const PlanCommand& cmd) {
  const Clock::time_point started = Clock::now();
  SceneModel scene = load_scene(cmd.scene);
  apply_overrides(cmd, scene);
  const std::string out = cmd.out.empty() ? "out/" + scene.name : cmd.out;
  OutputFolder folder(out, plan_output_files());  // written as one unit at the end (commit)
  const StopSignals stop_signals;
  CheckedPlanOptions options;
  options.progress = progress_printer(scene, cmd.quiet);
  options.clearance_limits = clearance_limits(deadline_of(scene, started));
  const CheckedPlan checked = plan_checked(scene, options);
  const PlanResult& result = checked.result;
  const std::optional<ClearanceReport>& report = checked.clearance;
  if (StopSignals::received() || (report && report->status == ClearanceStatus::kCancelled)) return stopped_by_signal(out);
  folder.add("trajectory.csv", trajectory_csv(scene, result));
  folder.add("summary.json", summary_json(scene, result));
  if (result.timing) folder.add("timing.json", timing::timing_json(scene, *result.timing));
  if (result.route) folder.add("route.json", route_json(scene, result.route->footprint, *result.route));
  if (report && report->status == ClearanceStatus::kComplete) {
    folder.add("clearance.json", clearance_json(scene, *report));
    folder.add("clearance.csv", clearance_csv(*report));
  }
  const bool clearance_cut = report && report->status != ClearanceStatus::kComplete;
  if (cmd.report && !clearance_cut) folder.add("report.html", report_html(scene, result, report ? &*report : nullptr));
  if (StopSignals::received()) return stopped_by_signal(out);
  folder.commit();
  if (!cmd.quiet) {
    print_summary(scene, result, out);
    if (clearance_cut) print_clearance_cut(scene, *report, result.samples.size());
    else if (report) print_clearance(scene, *report, out);
    if (cmd.report && !clearance_cut) std::fprintf(stderr, "  wrote %s/report.html\n", out.c_str());
  }
  if (cmd.json) std::cout << summary_json(scene, result);
  return plan_succeeded(result) && !clearance_cut ? kExitOk : kExitPlanFailed;
}

void add_clearance_command(CLI::App& app, ClearanceCommand& cmd) {
  CLI::App* sub = app.add_subcommand("clearance", "Collision-clearance report of any trajectory in the trajectory.csv format");
  sub->add_option("scene", cmd.scene, "Scene file (YAML) whose robots, object and obstacles the trajectory moves")->required();
  sub->add_option("trajectory", cmd.trajectory, "trajectory.csv (tandem's or another planner's)")->required();
  sub->add_option("--out", cmd.out, "Output folder for clearance.json and clearance.csv")->required();
  sub->add_flag("--quiet,-q", cmd.quiet, "No summary on stderr");
}

int run_clearance(const ClearanceCommand& cmd) {
  const Clock::time_point started = Clock::now();
  const SceneModel scene = load_scene(cmd.scene);
  const std::vector<TrajectorySample> samples = read_trajectory_csv(scene, cmd.trajectory);
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  throw_unless(world != nullptr, cmd.scene + ": no body has collision geometry: nothing to report");
  OutputFolder folder(cmd.out, {"clearance.json", "clearance.csv"});  // the folder's other files stay
  const StopSignals stop_signals;
  const ClearanceReport report = compute_clearance(scene, *world, samples, clearance_limits(deadline_of(scene, started)));
  if (report.status == ClearanceStatus::kCancelled) return stopped_by_signal(cmd.out);
  if (report.status == ClearanceStatus::kTimeLimit) {
    print_clearance_cut(scene, report, samples.size());
    return kExitPlanFailed;
  }
  folder.add("clearance.json", clearance_json(scene, report));
  folder.add("clearance.csv", clearance_csv(report));
  folder.commit();
  if (!cmd.quiet) print_clearance(scene, report, cmd.out);
  return report.violations() == 0 ? kExitOk : kExitPlanFailed;
}

}  // namespace tandem::cli
