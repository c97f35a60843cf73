#pragma once
// `tandem report DIR`: the visual report (report.html) of a plan's output folder.

#include <CLI/CLI.hpp>
#include <string>

namespace tandem::cli {

struct ReportCommand {
  std::string dir;
  bool quiet = false;
};

void add_report_command(CLI::App& app, ReportCommand& cmd);
/// Writes DIR/report.html. Returns kExitOk; tandem::Error propagates (main maps it to exit 2).
int run_report(const ReportCommand& cmd);

}  // namespace tandem::cli
