#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "cli/commands.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/model/names.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/planning/scene_plan.hpp>
#include <tandem/report/report.hpp>

namespace tandem::cli {
namespace {

void apply_overrides(const PlanCommand& cmd, SceneModel& scene) {
  // The option values were checked against the same tables by CLI11.
  if (auto method = value_named(kMethodNames, cmd.method)) scene.generator.method = *method;
  if (auto reading = value_named(kGainReadingNames, cmd.reading)) scene.generator.reading = *reading;
  if (auto gains = value_named(kGainModeNames, cmd.gains)) scene.generator.gain_mode = *gains;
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
  const ScenePlan planned = plan_scene(scene, progress_printer(scene, cmd.quiet));
  const PlanResult& result = planned.result;
  write_plan_outputs(scene, planned, out);
  if (!cmd.quiet) print_summary(scene, result, out);
  if (planned.clearance && !cmd.quiet) print_clearance(scene, *planned.clearance, out);
  if (cmd.report) {
    write_report(out);
    if (!cmd.quiet) std::fprintf(stderr, "  wrote %s/report.html\n", out.c_str());
  }
  if (cmd.json) std::cout << summary_json(scene, result);
  return planned.accepted ? kExitOk : kExitPlanFailed;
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
