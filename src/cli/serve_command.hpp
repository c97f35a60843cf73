#pragma once
// `tandem serve`: the HTTP planning service (docs/service-api.md).

#include <CLI/CLI.hpp>

#include <tandem/service/service.hpp>

namespace tandem::cli {

using ServeOptions = ServiceConfig;

void add_serve_command(CLI::App& app, ServeOptions& options);
/// Serves until SIGINT or SIGTERM; returns the exit code.
/// @throws Error for a bad setting or an address that cannot be bound.
int run_serve(const ServeOptions& options);

}  // namespace tandem::cli
