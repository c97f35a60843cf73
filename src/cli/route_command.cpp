#include "cli/route_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/model/names.hpp>
#include <tandem/route/footprint_field.hpp>
#include <tandem/route/route.hpp>
#include <tandem/route/route_json.hpp>

namespace tandem::cli {
namespace {

void print_route(const SceneModel& scene, const RouteResult& r, const std::string& file) {
  const RouteStatistics& s = r.stats;
  std::fprintf(stderr, "%s: route %s\n  %s\n", scene.name.c_str(), route_status_name(r.status), r.message.c_str());
  if (r.status == RouteStatus::kFound) {
    std::fprintf(stderr, "  from (%.3f, %.3f, %.4f) to (%.3f, %.3f, %.4f), turn %s, %zu waypoints:\n", r.start.x(),
                 r.start.y(), r.start.z(), r.goal.x(), r.goal.y(), r.goal.z(),
                 r.turn > 0 ? "counter-clockwise" : (r.turn < 0 ? "clockwise" : "none"), r.waypoints.size());
    for (const Eigen::Vector3d& w : r.waypoints) std::fprintf(stderr, "    (%.3f, %.3f, %.4f)\n", w.x(), w.y(), w.z());
    std::fprintf(stderr, "  path %.3f m, rotation %.3f rad, off the straight line by up to %.3f m, reference %.2f s\n",
                 s.path_length_m, s.rotation_rad, s.max_deviation_m, r.reference->duration_s());
  }
  if (r.status != RouteStatus::kNoRoute) {
    if (std::isfinite(s.min_clearance_m)) std::fprintf(stderr, "  footprint clearance >= %.4f m\n", s.min_clearance_m);
    else std::fprintf(stderr, "  no obstacles: the footprint is clear everywhere\n");
  }
  std::fprintf(stderr,
               "  planned in %.3f s (search %.3f, simplify %.3f, smoothing %.3f), %ld states checked, %ld iterations%s;"
               " footprint field built in %.3f s\n",
               s.planning_time_s, s.search_time_s, s.simplify_time_s, s.smoothing_time_s, s.states_checked, s.iterations,
               s.direct ? " (straight motion clear: no search)" : "", s.field_time_s);
  std::fprintf(stderr, "  wrote %s\n", file.c_str());
}

}  // namespace

void add_route_command(CLI::App& app, RouteCommand& cmd) {
  CLI::App* sub = app.add_subcommand("route", "Plan the object's route alone (task.route) and write route.json");
  sub->add_option("scene", cmd.scene, "Scene file (YAML)")->required();
  sub->add_option("--route", cmd.route, "Override task.route.mode")->check(CLI::IsMember(names_of(kRouteModeNames)));
  sub->add_option("--seed", cmd.seed, "Override task.route.planner.seed")->check(CLI::Range(0L, 4294967295L));
  sub->add_option("--out", cmd.out, "Output folder (default: out/<scene name>)");
  sub->add_flag("--quiet,-q", cmd.quiet, "No summary on stderr");
  sub->add_flag("--json", cmd.json, "Print route.json to stdout");
}

int run_route(const RouteCommand& cmd) {
  SceneModel scene = load_scene(cmd.scene);
  if (auto mode = value_named(kRouteModeNames, cmd.route)) set_route_mode(scene, *mode);
  if (cmd.seed >= 0) scene.task.route.seed = static_cast<unsigned>(cmd.seed);
  const std::string out = cmd.out.empty() ? "out/" + scene.name : cmd.out;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  throw_unless(!ec, out + ": cannot create the output folder: " + ec.message());
  const FootprintField field(scene, formation_footprint(scene));
  RouteResult result = plan_route(scene, field);
  result.stats.field_time_s = field.build_time_s();
  const std::string file = out + "/route.json";
  write_route_json(scene, field.footprint(), result, file);
  if (!cmd.quiet) print_route(scene, result, file);
  if (cmd.json) std::cout << route_json(scene, field.footprint(), result);
  return result.status == RouteStatus::kNoRoute ? kExitPlanFailed : kExitOk;
}

}  // namespace tandem::cli
