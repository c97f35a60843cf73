#include <chrono>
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
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/report/report.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::cli {
namespace {

void apply_overrides(const PlanCommand& cmd, SceneModel& scene) {
  // The option values were checked against the same tables by CLI11.
  if (auto method = value_named(kMethodNames, cmd.method)) scene.generator.method = *method;
  if (auto reading = value_named(kGainReadingNames, cmd.reading)) scene.generator.reading = *reading;
  if (auto gains = value_named(kGainModeNames, cmd.gains)) scene.generator.gain_mode = *gains;
  if (auto timing = value_named(kTimingModeNames, cmd.timing)) scene.timing.mode = *timing;
  if (auto split = value_named(kTorqueSplitNames, cmd.torque_split)) scene.timing.torque_split = *split;
}

/// Progress on stderr: a bar redrawn in place on a terminal, plain lines otherwise.
std::function<bool(double, double)> progress_printer(const SceneModel& scene, bool quiet) {
  if (quiet) return {};
  const bool tty = isatty(fileno(stderr));
  auto last = std::make_shared<double>(-1.0);
  return [tty, last, limit = scene.generator.time_limit_s](double t, double distance) {
    if (t - *last < (tty ? 0.1 : 1.0)) return true;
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
  std::fprintf(stderr, "  wrote %s/clearance.json and %s/clearance.csv\n", out.c_str(), out.c_str());
}

}  // namespace

void add_plan_command(CLI::App& app, PlanCommand& cmd) {
  CLI::App* sub = app.add_subcommand("plan", "Plan the scene's task and write trajectory.csv and summary.json");
  sub->add_option("scene", cmd.scene, "Scene file (YAML)")->required();
  sub->add_option("--method", cmd.method, "Override the scene's generator")
      ->check(CLI::IsMember(names_of(kMethodNames)));
  sub->add_option("--reading", cmd.reading, "Override how scaled gains are read (design.md section 5)")
      ->check(CLI::IsMember(names_of(kGainReadingNames)));
  sub->add_option("--gains", cmd.gains, "constant: the scene's lambda_L; auto: the largest that keeps |u| <= u_max")
      ->check(CLI::IsMember(names_of(kGainModeNames)));
  sub->add_option("--timing", cmd.timing, "paper: the generator's timing; optimal: TOPP-RA along its path (timing.json)")
      ->check(CLI::IsMember(names_of(kTimingModeNames)));
  sub->add_option("--torque-split", cmd.torque_split, "With --timing optimal: minimum-norm (eq. 14) or optimized")
      ->check(CLI::IsMember(names_of(kTorqueSplitNames)));
  sub->add_option("--out", cmd.out, "Output folder (default: out/<scene name>)");
  sub->add_flag("--quiet,-q", cmd.quiet, "No progress or summary on stderr");
  sub->add_flag("--json", cmd.json, "Print summary.json to stdout");
  sub->add_flag("--report", cmd.report, "Also write report.html, the plan's figures (as tandem report)");
}

int run_plan(const PlanCommand& cmd) {
  SceneModel scene = load_scene(cmd.scene);
  apply_overrides(cmd, scene);
  const std::string out = cmd.out.empty() ? "out/" + scene.name : cmd.out;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  throw_unless(!ec, out + ": cannot create the output folder: " + ec.message());
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  PlanOptions options;
  options.progress = progress_printer(scene, cmd.quiet);
  if (scene.collision.enabled) options.world = world.get();
  const PlanResult result = plan(scene, options);
  write_trajectory_csv(scene, result, out + "/trajectory.csv");
  write_summary_json(scene, result, out + "/summary.json");
  if (result.timing) timing::write_timing_json(scene, *result.timing, out + "/timing.json");
  if (!cmd.quiet) print_summary(scene, result, out);
  std::optional<ClearanceReport> clearance;
  if (world) {
    clearance = compute_clearance(scene, *world, result.samples);
    write_clearance(scene, *clearance, out);
    if (!cmd.quiet) print_clearance(scene, *clearance, out);
  }
  const long violations = clearance ? clearance->violations() : 0;
  if (cmd.report) {
    write_file_atomically(out + "/report.html", report_html(scene, result, clearance ? &*clearance : nullptr));
    if (!cmd.quiet) std::fprintf(stderr, "  wrote %s/report.html\n", out.c_str());
  }
  if (cmd.json) std::cout << summary_json(scene, result);
  const bool clear = !scene.collision.enabled || violations == 0;
  return result.converged && result.limits_satisfied && clear ? kExitOk : kExitPlanFailed;
}

void add_clearance_command(CLI::App& app, ClearanceCommand& cmd) {
  CLI::App* sub = app.add_subcommand("clearance", "Collision-clearance report of any trajectory in the trajectory.csv format");
  sub->add_option("scene", cmd.scene, "Scene file (YAML) whose robots, object and obstacles the trajectory moves")->required();
  sub->add_option("trajectory", cmd.trajectory, "trajectory.csv (tandem's or another planner's)")->required();
  sub->add_option("--out", cmd.out, "Output folder for clearance.json and clearance.csv")->required();
  sub->add_flag("--quiet,-q", cmd.quiet, "No summary on stderr");
}

int run_clearance(const ClearanceCommand& cmd) {
  const SceneModel scene = load_scene(cmd.scene);
  const std::vector<TrajectorySample> samples = read_trajectory_csv(scene, cmd.trajectory);
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  throw_unless(world != nullptr, cmd.scene + ": no body has collision geometry: nothing to report");
  std::error_code ec;
  std::filesystem::create_directories(cmd.out, ec);
  throw_unless(!ec, cmd.out + ": cannot create the output folder: " + ec.message());
  const ClearanceReport report = compute_clearance(scene, *world, samples);
  write_clearance(scene, report, cmd.out);
  if (!cmd.quiet) print_clearance(scene, report, cmd.out);
  return report.violations() == 0 ? kExitOk : kExitPlanFailed;
}

}  // namespace tandem::cli
