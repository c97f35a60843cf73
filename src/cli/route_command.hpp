#pragma once
// `tandem route SCENE`: plan the object's route alone and write route.json (docs/cli.md).

#include <CLI/CLI.hpp>
#include <string>

namespace tandem::cli {

struct RouteCommand {
  std::string scene;
  std::string route;   // "" = as in the scene; straight | auto | waypoints
  std::string out;     // "" = out/<scene name>
  long seed = -1;      // < 0: as in the scene
  bool quiet = false;
  bool json = false;
};

void add_route_command(CLI::App& app, RouteCommand& cmd);
/// Plans the route and writes DIR/route.json. Returns kExitOk for a route (or mode straight),
/// kExitPlanFailed for no_route; tandem::Error propagates (exit 2).
int run_route(const RouteCommand& cmd);

}  // namespace tandem::cli
