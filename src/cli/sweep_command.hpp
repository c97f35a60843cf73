#pragma once
// `tandem sweep`: a family of tasks derived from one scene, planned in parallel (docs/cli.md).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <string>

namespace tandem::cli {

struct SweepCommand {
  std::string scene;
  int goals = 0;  // 0: not given (required unless tasks_file)
  std::uint64_t seed = 1;
  std::string goal_region, start_region;  // "" = the scene's goal / start
  std::string method;                     // "" = as in the scene; leader-follower | centralized | both
  std::string timing;                     // "" = as in the scene; paper | optimal | both
  std::string tasks_file;                 // "" = draw the tasks; else plan the units of this tasks.csv
  int jobs = 1;
  std::string out;
  bool free_space = false;
  double margin_m = 0.0;
  std::string path_check = "formation";
  std::string regions;  ///< "", "same" or "different" (--regions)
  int max_attempts = 1000;
  double min_distance_m = 0.0, max_distance_m = std::numeric_limits<double>::infinity();
  std::string penalties, gains, reading;  // "" = as in the scene
  std::string route;                      // "" = as in the scene; straight | auto | waypoints (every task)
  bool keep_runs = false;
  bool draw_only = false;
  bool quiet = false;
  bool json = false;
};

void add_sweep_command(CLI::App& app, SweepCommand& cmd);
/// @throws Error for a bad scene or option (the message names it and its value).
int run_sweep(const SweepCommand& cmd);

}  // namespace tandem::cli
