#include "cli/report_command.hpp"

#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include <tandem/report/report.hpp>

namespace tandem::cli {

void add_report_command(CLI::App& app, ReportCommand& cmd) {
  CLI::App* sub = app.add_subcommand(
      "report", "Write DIR/report.html: the plan's figures (motion, joints, torques, manipulability, clearance, playback)");
  sub->add_option("dir", cmd.dir, "A plan's output folder (trajectory.csv, summary.json, optional clearance.*)")->required();
  sub->add_flag("--quiet,-q", cmd.quiet, "Do not print the report's path on stderr");
}

int run_report(const ReportCommand& cmd) {
  write_report(cmd.dir);
  if (!cmd.quiet) std::fprintf(stderr, "wrote %s\n", (std::filesystem::path(cmd.dir) / "report.html").string().c_str());
  return kExitOk;
}

}  // namespace tandem::cli
