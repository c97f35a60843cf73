// `tandem sweep`: draws the tasks, runs the units (tandem::sweep::run_task) on --jobs threads,
// and collects the rows. Nothing here plans: a batch engine could run the same units.

#include "cli/sweep_command.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <Eigen/Geometry>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "sweep/progress.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/model/names.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/route/route.hpp>
#include <tandem/route/route_json.hpp>
#include <tandem/sweep/draw.hpp>
#include <tandem/sweep/sweep.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::cli {
namespace {

using sweep::Progress;
using sweep::SweepRow;
using sweep::SweepTask;

std::optional<sweep::PoseRegion> region(const std::string& text, const std::string& option) {
  if (text.empty()) return std::nullopt;
  return sweep::parse_pose_region(text, option);
}

sweep::DrawSpec draw_spec(const SweepCommand& cmd) {
  sweep::DrawSpec spec;
  spec.seed = cmd.seed;
  spec.start_region = region(cmd.start_region, "--start-region");
  spec.goal_region = region(cmd.goal_region, "--goal-region");
  throw_unless(spec.start_region || spec.goal_region,
               "--goal-region / --start-region: give at least one region to draw the tasks from");
  spec.free_space = cmd.free_space;
  spec.margin_m = cmd.margin_m;
  spec.path = cmd.path_check == "none"     ? sweep::PathCheck::kNone
              : cmd.path_check == "object" ? sweep::PathCheck::kObject
                                           : sweep::PathCheck::kFormation;
  spec.regions = cmd.regions == "same"        ? sweep::Connectivity::kSame
                 : cmd.regions == "different" ? sweep::Connectivity::kDifferent
                                              : sweep::Connectivity::kAny;
  spec.max_attempts = cmd.max_attempts;
  spec.min_distance_m = cmd.min_distance_m;
  spec.max_distance_m = cmd.max_distance_m;
  char text[96];
  std::snprintf(text, sizeof text, "--min-distance %g is above --max-distance %g", cmd.min_distance_m, cmd.max_distance_m);
  throw_unless(spec.min_distance_m <= spec.max_distance_m, text);
  return spec;
}

/// The overrides every task shares (method is set per unit).
sweep::TaskOverrides shared_overrides(const SweepCommand& cmd) {
  sweep::TaskOverrides o;
  // The option values were checked against the same tables by CLI11.
  if (!cmd.penalties.empty()) o.penalties = cmd.penalties == "on";
  o.gains = value_named(kGainModeNames, cmd.gains);
  o.reading = value_named(kGainReadingNames, cmd.reading);
  return o;
}

std::vector<Method> methods(const SweepCommand& cmd, const SceneModel& scene) {
  if (cmd.method == "both") {
    std::vector<Method> all;
    for (const auto& entry : kMethodNames) all.push_back(entry.value);
    return all;
  }
  return {value_named(kMethodNames, cmd.method).value_or(scene.generator.method)};
}

std::vector<TimingMode> timings(const SweepCommand& cmd, const SceneModel& scene) {
  if (cmd.timing == "both") {
    std::vector<TimingMode> all;
    for (const auto& entry : kTimingModeNames) all.push_back(entry.value);
    return all;
  }
  return {value_named(kTimingModeNames, cmd.timing).value_or(scene.timing.mode)};
}

/// The object positions the draws can reach: the (x, y) box around the start and goal regions
/// (or the scene's start or goal where a region is not given).
Eigen::Vector4d region_bounds(const sweep::DrawSpec& spec, const SceneModel& scene) {
  Eigen::AlignedBox2d box;
  const auto add = [&](const std::optional<sweep::PoseRegion>& r, const Eigen::Vector3d& fixed) {
    if (r) {
      box.extend(r->lo.head<2>());
      box.extend(r->hi.head<2>());
    } else {
      box.extend(fixed.head<2>());
    }
  };
  add(spec.start_region, sweep::start_object_pose(scene));
  add(spec.goal_region, scene.task.goal);
  return {box.min().x(), box.max().x(), box.min().y(), box.max().y()};
}

/// Every unit of the sweep in row order: per task, per method, per timing.
std::vector<SweepTask> draw_units(const SweepCommand& cmd, const SceneModel& scene, sweep::DrawStats& stats,
                                  Progress& progress) {
  const sweep::DrawSpec spec = draw_spec(cmd);
  std::unique_ptr<sweep::FreeSpace> free;
  if (spec.free_space) free = std::make_unique<sweep::FreeSpace>(scene, spec.margin_m);
  if (spec.regions != sweep::Connectivity::kAny) {
    free->label_regions(region_bounds(spec, scene), spec.regions);
    progress.note("labelled " + std::to_string(free->region_count()) +
                  " connected free regions of the formation's footprint (0.1 m x 72 headings)");
  }
  std::vector<SweepTask> units;
  for (int k = 0; k < cmd.goals; ++k) {
    SweepTask task = sweep::draw_task(scene, spec, k, free.get(), &stats);
    const sweep::TaskOverrides drawn = task.overrides;
    task.overrides = shared_overrides(cmd);
    task.overrides.start_W = drawn.start_W;
    task.overrides.goal_W = drawn.goal_W;
    for (Method m : methods(cmd, scene))
      for (TimingMode t : timings(cmd, scene)) {
        task.overrides.method = m;
        task.overrides.timing = t;
        units.push_back(task);
      }
  }
  if (spec.free_space || stats.distance_rejected > 0)
    progress.note("drew " + std::to_string(cmd.goals) + " tasks (rejected: " + std::to_string(stats.distance_rejected) +
                  " start-goal distances, " + std::to_string(stats.start_blocked) + " start footprints, " +
                  std::to_string(stats.goal_blocked) + " goal footprints, " + std::to_string(stats.path_blocked) +
                  " paths, " + std::to_string(stats.region_rejected) + " in the wrong regions)");
  return units;
}

/// DIR/runs/<task>-<method>-<timing>, the task number zero-padded to the width of the largest.
std::string run_folder(const std::string& out, const SweepRow& row, int last_task) {
  const int width = static_cast<int>(std::to_string(last_task).size());
  std::string index = std::to_string(row.task);
  index.insert(0, static_cast<size_t>(std::max(0, width - static_cast<int>(index.size()))), '0');
  return out + "/runs/" + index + "-" + row.method + "-" + row.timing;
}

/// A kept run's files, as `tandem plan` writes them (one unit, OutputFolder): trajectory.csv,
/// summary.json, timing.json with optimal timing, and clearance.json / clearance.csv when the
/// report is complete.
void write_run(const SceneModel& scene, const CheckedPlan& run, const std::string& dir) {
  std::filesystem::create_directories(std::filesystem::path(dir).parent_path());
  OutputFolder folder(dir, plan_output_files());
  folder.add("trajectory.csv", trajectory_csv(scene, run.result));
  folder.add("summary.json", summary_json(scene, run.result));
  if (run.result.timing) folder.add("timing.json", timing::timing_json(scene, *run.result.timing));
  if (run.result.route) folder.add("route.json", route_json(scene, run.result.route->footprint, *run.result.route));
  if (run.clearance && run.clearance->status == ClearanceStatus::kComplete) {
    folder.add("clearance.json", clearance_json(scene, *run.clearance));
    folder.add("clearance.csv", clearance_csv(*run.clearance));
  }
  folder.commit();
}

/// Runs the units on `jobs` threads; rows come back in unit order whatever finishes first.
std::vector<SweepRow> run_units(const SweepCommand& cmd, const SceneModel& scene, const std::vector<SweepTask>& units,
                                Progress& progress) {
  std::vector<SweepRow> rows(units.size());
  int last_task = 0;
  for (const SweepTask& u : units) last_task = std::max(last_task, u.index);
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    for (size_t u; (u = next++) < units.size();) {
      try {
        const sweep::TaskOutcome outcome = sweep::run_task(scene, units[u]);
        if (cmd.keep_runs && outcome.plan) {
          write_run(*outcome.scene, *outcome.plan, run_folder(cmd.out, outcome.row, last_task));
        }
        rows[u] = outcome.row;
        progress.finished(rows[u]);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = units.size();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(cmd.jobs, static_cast<int>(units.size())); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  progress.end();
  if (error) std::rethrow_exception(error);
  return rows;
}

using OrderedJson = nlohmann::ordered_json;

OrderedJson or_scene(const std::string& s) { return s.empty() ? OrderedJson("scene") : OrderedJson(s); }

/// summary.json's `options`: what was asked (the draw settings, or the tasks file) and the
/// rejection counts of the draws.
std::string options_json(const SweepCommand& cmd, const SceneModel& scene, const sweep::DrawSpec* spec,
                         const sweep::DrawStats& stats, std::size_t units) {
  OrderedJson j = {{"scene_file", cmd.scene}, {"scene", scene.name}, {"route", route_mode_name(scene.task.route.mode)}};
  if (!spec) {
    j["tasks_file"] = cmd.tasks_file;
    j["units"] = units;
    return j.dump();
  }
  const auto region_json = [](const std::optional<sweep::PoseRegion>& r) {
    if (!r) return OrderedJson(nullptr);
    return OrderedJson{r->lo[0], r->hi[0], r->lo[1], r->hi[1], r->lo[2], r->hi[2]};
  };
  const OrderedJson rest = {
      {"tasks", cmd.goals},
      {"units", units},
      {"seed", cmd.seed},
      {"goal_region", region_json(spec->goal_region)},
      {"start_region", region_json(spec->start_region)},
      {"method", or_scene(cmd.method)},
      {"timing", or_scene(cmd.timing)},
      {"penalties", or_scene(cmd.penalties)},
      {"gains", or_scene(cmd.gains)},
      {"reading", or_scene(cmd.reading)},
      {"free_space", spec->free_space},
      {"margin_m", spec->margin_m},
      {"path_check", spec->free_space ? OrderedJson(cmd.path_check) : OrderedJson(nullptr)},
      {"regions", cmd.regions.empty() ? OrderedJson(nullptr) : OrderedJson(cmd.regions)},
      {"min_distance_m", spec->min_distance_m},
      {"max_distance_m", std::isfinite(spec->max_distance_m) ? OrderedJson(spec->max_distance_m) : OrderedJson(nullptr)},
      {"max_attempts", spec->max_attempts},
      {"rejected", {{"distance", stats.distance_rejected}, {"start_footprint", stats.start_blocked},
                    {"goal_footprint", stats.goal_blocked}, {"path", stats.path_blocked},
                    {"regions", stats.region_rejected}}}};
  for (const auto& [key, value] : rest.items()) j[key] = value;
  return j.dump();
}

void print_totals(const std::vector<SweepRow>& rows, const std::string& out) {
  std::map<std::string, std::pair<int, int>> by_run;  // "method, timing timing" -> ok, runs
  for (const SweepRow& r : rows) {
    auto& [ok, n] = by_run[r.method + ", " + r.timing + " timing"];
    ok += r.exit_code == 0;
    ++n;
  }
  for (const auto& [m, counts] : by_run)
    std::fprintf(stderr, "  %s: %d of %d runs succeeded (%.1f%%)\n", m.c_str(), counts.first, counts.second,
                 100.0 * counts.first / counts.second);
  std::fprintf(stderr, "  wrote %s/sweep.csv and %s/summary.json\n", out.c_str(), out.c_str());
}

/// Refuses a timing the scene cannot take (e.g. `optimal` without torque or velocity limits)
/// before anything is planned, rather than failing every run.
void check_timings(const SceneModel& scene, const std::vector<SweepTask>& units) {
  std::set<TimingMode> checked;
  for (const SweepTask& u : units) {
    const TimingMode mode = u.overrides.timing.value_or(scene.timing.mode);
    if (!checked.insert(mode).second) continue;
    SceneModel s = scene;
    s.timing.mode = mode;
    try {
      timing::check_timing_input(s);
    } catch (const Error& e) {
      throw Error(std::string("--timing ") + timing_mode_name(mode) + ": " + e.what());
    }
  }
}

/// A finite number > 0 (CLI11 names the option in front of the message).
const CLI::Validator kPositive(
    [](std::string& text) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      const bool ok = end && *end == '\0' && std::isfinite(v) && v > 0;
      return ok ? std::string() : "expected a positive number, got " + text;
    },
    "POSITIVE");

}  // namespace

void add_sweep_command(CLI::App& app, SweepCommand& cmd) {
  CLI::App* sub = app.add_subcommand("sweep", "Plan a family of tasks drawn from one scene; write sweep.csv and summary.json");
  sub->add_option("scene", cmd.scene, "Scene file (YAML): the robots, object, map and settings of every task")->required();
  std::vector<CLI::Option*> draw;  // the options that say how to draw the tasks (not with --tasks-file)
  draw.push_back(sub->add_option("--goals,--tasks", cmd.goals, "Number of tasks (required unless --tasks-file)")
                     ->check(CLI::Range(1, 1000000)));
  draw.push_back(sub->add_option("--seed", cmd.seed, "Seed of the task draws (default 1)"));
  draw.push_back(sub->add_option("--goal-region", cmd.goal_region, "Object goals drawn uniformly in \"x0 x1 y0 y1 phi0 phi1\" (m, rad; pi allowed)"));
  draw.push_back(sub->add_option("--start-region", cmd.start_region, "Object starts drawn the same way (default: the scene's start); the robots keep the start formation"));
  std::vector<std::string> method_names = names_of(kMethodNames), timing_names = names_of(kTimingModeNames);
  method_names.push_back("both");
  timing_names.push_back("both");
  draw.push_back(sub->add_option("--method", cmd.method, "Generator(s): one row per task and method (default: the scene's)")
                     ->check(CLI::IsMember(method_names)));
  draw.push_back(sub->add_option("--timing", cmd.timing, "Timing stage(s): one row per task, method and timing (default: the scene's timing.mode)")
                     ->check(CLI::IsMember(timing_names)));
  sub->add_option("--jobs,-j", cmd.jobs, "Plans run at a time (threads); more than the cores slows each plan")
      ->check(CLI::Range(1, 256));
  sub->add_option("--out", cmd.out, "Output folder for sweep.csv, summary.json (and runs/)")->required();
  CLI::Option* free = sub->add_flag("--free-space", cmd.free_space, "Reject tasks whose start or goal footprint or straight path is not clear of the map and obstacles");
  sub->add_option("--margin", cmd.margin_m, "With --free-space: clear means at least collision.delta_m + this (m, default 0)")
      ->check(CLI::Range(0.0, 100.0))
      ->needs(free);
  draw.push_back(free);
  sub->add_option("--path-check", cmd.path_check, "With --free-space: carry the whole start formation (default) or the object alone along the straight line, or none")
      ->check(CLI::IsMember({"object", "formation", "none"}))
      ->needs(free);
  draw.push_back(sub->add_option("--regions", cmd.regions,
                                 "With --free-space: keep tasks whose start and goal lie in one connected free region of the formation's route footprint (same) or in two (different: no_route tasks)")
                     ->check(CLI::IsMember({"same", "different"}))
                     ->needs(free));
  draw.push_back(sub->add_option("--min-distance", cmd.min_distance_m, "Redraw tasks whose object travels less than this in (x, y) (m)")
                     ->check(CLI::Range(0.0, 1e6)));
  draw.push_back(sub->add_option("--max-distance", cmd.max_distance_m, "Redraw tasks whose object travels more than this in (x, y) (m)")
                     ->check(kPositive));
  draw.push_back(sub->add_option("--max-attempts", cmd.max_attempts, "Draws per task before giving up (default 1000)")
                     ->check(CLI::Range(1, 100000000)));
  draw.push_back(sub->add_option("--penalties", cmd.penalties, "Override collision.enabled")->check(CLI::IsMember({"on", "off"})));
  draw.push_back(sub->add_option("--gains", cmd.gains, "Override generator.gains.mode")->check(CLI::IsMember(names_of(kGainModeNames))));
  draw.push_back(sub->add_option("--reading", cmd.reading, "Override generator.gains.reading")
                     ->check(CLI::IsMember(names_of(kGainReadingNames))));
  sub->add_option("--route", cmd.route, "Override task.route.mode for every task: straight, auto (a planned route for "
                 "each task) or waypoints")
      ->check(CLI::IsMember(names_of(kRouteModeNames)));
  draw.push_back(sub->add_flag("--draw-only", cmd.draw_only, "Write DIR/tasks.csv (the drawn tasks) and stop: no plans"));
  CLI::Option* tasks = sub->add_option("--tasks-file", cmd.tasks_file,
                                       "Plan the units of this tasks.csv (from --draw-only or a sweep's DIR) instead of drawing tasks");
  for (CLI::Option* o : draw) tasks->excludes(o);
  sub->add_flag("--keep-runs", cmd.keep_runs, "Keep every run's tandem plan outputs in DIR/runs/<task>-<method>-<timing>/");
  sub->add_flag("--quiet,-q", cmd.quiet, "No progress or summary on stderr");
  sub->add_flag("--json", cmd.json, "Print summary.json to stdout");
}

/// The units of the sweep: drawn (then `spec` is set), or read from --tasks-file.
std::vector<SweepTask> sweep_units(const SweepCommand& cmd, const SceneModel& scene, std::optional<sweep::DrawSpec>& spec,
                                   sweep::DrawStats& stats, Progress& progress) {
  if (!cmd.tasks_file.empty()) {
    std::ifstream in(cmd.tasks_file, std::ios::binary);
    throw_unless(in.good(), cmd.tasks_file + ": cannot read the tasks file (--tasks-file)");
    std::ostringstream text;
    text << in.rdbuf();
    return sweep::read_tasks_csv(text.str(), cmd.tasks_file);
  }
  throw_unless(cmd.goals > 0, "--goals: the number of tasks is required (or --tasks-file)");
  spec = draw_spec(cmd);
  return draw_units(cmd, scene, stats, progress);
}

SceneModel sweep_scene(const SweepCommand& cmd) {
  SceneModel scene = load_scene(cmd.scene);
  if (auto route = value_named(kRouteModeNames, cmd.route)) set_route_mode(scene, *route);
  return scene;
}

int run_sweep(const SweepCommand& cmd) {
  const SceneModel scene = sweep_scene(cmd);
  if (cmd.tasks_file.empty()) draw_spec(cmd);  // checks the regions before anything is made or drawn
  // Meshes and maps stay loaded while a world holds them: one for the whole sweep.
  const std::unique_ptr<CollisionWorld> keep_loaded = make_scene_world(scene);
  std::optional<sweep::DrawSpec> spec;
  sweep::DrawStats stats;
  Progress progress(stderr, isatty(fileno(stderr)), cmd.quiet);
  const std::vector<SweepTask> units = sweep_units(cmd, scene, spec, stats, progress);
  check_timings(scene, units);
  std::error_code ec;
  std::filesystem::create_directories(cmd.out, ec);
  throw_unless(!ec, cmd.out + ": cannot create the output folder: " + ec.message());
  write_file_atomically(cmd.out + "/tasks.csv", sweep::tasks_csv(units));
  if (cmd.draw_only) {
    progress.note("  wrote " + cmd.out + "/tasks.csv (--draw-only: nothing planned)");
    return kExitOk;
  }
  progress.start(static_cast<int>(units.size()));
  const std::vector<SweepRow> rows = run_units(cmd, scene, units, progress);
  const std::string summary =
      sweep::sweep_summary_json(rows, options_json(cmd, scene, spec ? &*spec : nullptr, stats, units.size()));
  write_file_atomically(cmd.out + "/sweep.csv", sweep::sweep_csv(rows));
  write_file_atomically(cmd.out + "/summary.json", summary);
  if (!cmd.quiet) print_totals(rows, cmd.out);
  if (cmd.json) std::cout << summary;
  for (const SweepRow& r : rows)
    if (r.exit_code != 0) return kExitPlanFailed;
  return kExitOk;
}

}  // namespace tandem::cli
