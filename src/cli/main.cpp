// tandem: command-line front end. Only this file (and the service) catch tandem::Error.
//
// Exit codes: 0 plan converged and within every limit; 1 plan ran but did not converge or broke a
// limit; 2 invalid input (scene, files, options); 3 internal error.

#include <cstring>

#include "service/worker_process.hpp"
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "cli/commands.hpp"
#include "cli/serve_command.hpp"
#include "cli/report_command.hpp"
#include "cli/route_command.hpp"
#include "cli/sweep_command.hpp"
#include <tandem/core/error.hpp>

namespace {

/// `text` with every byte that is not part of a valid UTF-8 character written as \xNN: a
/// message may quote input bytes (a 0xFF in a scene), which must not reach the terminal raw.
std::string printable(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    const std::size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size() && !(c == 0xC0 || c == 0xC1 || c > 0xF4);
    for (std::size_t k = 1; valid && k < length; ++k) valid = (byte(i + k) & 0xC0) == 0x80;
    if (valid) {
      out.append(text, i, length);
      i += length;
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
      out += escaped;
      ++i;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  // Internal: the service's worker process for one plan (src/service/worker_process.hpp).
  if (argc == 3 && std::strcmp(argv[1], "__worker") == 0) tandem::service::run_worker_program(argv[2]);
  CLI::App app{"tandem: trajectories for cooperating mobile manipulators carrying one object (Pajak 2018)"};
  app.require_subcommand(1);
  tandem::cli::PlanCommand plan;
  tandem::cli::add_plan_command(app, plan);
  tandem::cli::ClearanceCommand clearance;
  tandem::cli::add_clearance_command(app, clearance);
  tandem::cli::ServeOptions serve;
  tandem::cli::add_serve_command(app, serve);
  tandem::cli::ReportCommand report;
  tandem::cli::add_report_command(app, report);
  tandem::cli::RouteCommand route;
  tandem::cli::add_route_command(app, route);
  tandem::cli::SweepCommand sweep;
  tandem::cli::add_sweep_command(app, sweep);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : tandem::cli::kExitInvalidInput;
  }
  try {
    if (app.got_subcommand("plan")) return tandem::cli::run_plan(plan);
    if (app.got_subcommand("clearance")) return tandem::cli::run_clearance(clearance);
    if (app.got_subcommand("serve")) return tandem::cli::run_serve(serve);
    if (app.got_subcommand("report")) return tandem::cli::run_report(report);
    if (app.got_subcommand("route")) return tandem::cli::run_route(route);
    if (app.got_subcommand("sweep")) return tandem::cli::run_sweep(sweep);
  } catch (const tandem::Error& e) {
    std::cerr << "tandem: error: " << printable(e.what()) << "\n";
    return tandem::cli::kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "tandem: internal error: " << printable(e.what()) << "\n";
    return tandem::cli::kExitInternal;
  }
  return tandem::cli::kExitInternal;
}
