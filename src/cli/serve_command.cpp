#include "cli/serve_command.hpp"

#include <csignal>
#include <cstdio>
#include <pthread.h>
#include <sys/stat.h>

#include "cli/commands.hpp"

namespace tandem::cli {
namespace {

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

sigset_t termination_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void add_serve_command(CLI::App& app, ServeOptions& options) {
  CLI::App* sub = app.add_subcommand("serve", "HTTP/JSON planning service (docs/service-api.md)");
  sub->add_option("--host", options.host, "Interface to bind (loopback by default)")->capture_default_str();
  sub->add_option("--port", options.port, "TCP port (0: any free port)")->capture_default_str();
  sub->add_option("--scene-root", options.scene_root, "The only folder scene files are read from")->capture_default_str();
  sub->add_option("--data-root", options.data_roots,
                  "A further folder mesh and map files may be read from (repeatable; paths are checked where they resolve)");
  sub->add_option("--auth-token-file", options.auth_token_file,
                  "File holding the bearer token every request but /healthz must send (Authorization: Bearer ...)");
  sub->add_option("--workers", options.workers, "Plans running at the same time, each in a worker process")->capture_default_str();
  sub->add_option("--max-body-bytes", options.max_body_bytes, "Largest request body (larger: 413)")->capture_default_str();
  sub->add_option("--max-plan-time", options.max_plan_time_s, "Wall-clock seconds after which a plan (and its clearance) is stopped")
      ->capture_default_str();
  sub->add_option("--max-queue", options.max_queue, "Plans waiting for a worker (more: 429)")->capture_default_str();
  sub->add_option("--max-results", options.max_results, "Finished plans kept (least recently used dropped)")
      ->capture_default_str();
  sub->add_option("--max-connections", options.max_connections, "Connections served at once (more: 503 and closed)")
      ->capture_default_str();
  sub->add_option("--read-timeout", options.read_timeout_s, "Seconds a read or write may wait for the client")->capture_default_str();
  sub->add_option("--header-timeout", options.header_timeout_s, "Seconds within which the request line and headers must arrive")
      ->capture_default_str();
  sub->add_option("--request-timeout", options.request_timeout_s, "Seconds within which a whole request must arrive")
      ->capture_default_str();
  sub->add_option("--spool-dir", options.spool_dir, "Where the private spool folder of the workers is made (default: the temp folder)");
}

int run_serve(const ServeOptions& options) {
  // Block the signals before any thread starts, so that every thread inherits the mask and only
  // sigwait() below receives them.
  const sigset_t signals = termination_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  if (!options.auth_token_file.empty()) {
    struct stat info {};
    if (::stat(options.auth_token_file.c_str(), &info) == 0 && (info.st_mode & 077) != 0)
      std::fprintf(stderr, "tandem serve: warning: %s can be read by other users (chmod 600 it)\n", options.auth_token_file.c_str());
  } else if (!is_loopback(options.host)) {
    std::fprintf(stderr, "tandem serve: warning: no --auth-token-file: anyone who reaches %s can plan, read and delete plans\n",
                 options.host.c_str());
  }
  PlanningServer server(options);
  const int port = server.start();
  if (!is_loopback(options.host))
    std::fprintf(stderr, "tandem serve: warning: listening on %s, which is not a loopback address\n", options.host.c_str());
  std::fprintf(stderr, "tandem serve: listening on http://%s:%d (scene root %s, %d workers)\n", options.host.c_str(), port,
               options.scene_root.c_str(), options.workers);
  int received = 0;
  sigwait(&signals, &received);
  std::fprintf(stderr, "tandem serve: %s received, stopping\n", received == SIGINT ? "SIGINT" : "SIGTERM");
  server.stop();
  return kExitOk;
}

}  // namespace tandem::cli
