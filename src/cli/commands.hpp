#pragma once
// The subcommands of the tandem CLI.

#include <CLI/CLI.hpp>
#include <string>

namespace tandem::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitPlanFailed = 1;
inline constexpr int kExitInvalidInput = 2;
inline constexpr int kExitInternal = 3;

struct PlanCommand {
  std::string scene;
  std::string method;    // "" = as in the scene
  std::string reading;   // "" = as in the scene
  std::string gains;     // "" | constant | auto
  std::string timing;    // "" | paper | optimal
  std::string torque_split;  // "" | minimum-norm | optimized
  std::string route;     // "" | straight | auto | waypoints
  std::string out;
  bool quiet = false;
  bool json = false;
  bool report = false;  // also write report.html (tandem report)
};

void add_plan_command(CLI::App& app, PlanCommand& cmd);
int run_plan(const PlanCommand& cmd);

struct ClearanceCommand {
  std::string scene, trajectory, out;
  bool quiet = false;
};

void add_clearance_command(CLI::App& app, ClearanceCommand& cmd);
int run_clearance(const ClearanceCommand& cmd);

}  // namespace tandem::cli
