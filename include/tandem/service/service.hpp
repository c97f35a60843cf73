#pragma once
/// @file
/// The HTTP planning service (`tandem serve`): plans submitted as JSON run in worker processes
/// (one per plan, at most `workers` at a time), so that a crash inside a geometry library fails
/// that plan only; their status, trajectory, clearance and summary are fetched by id. The API is
/// documented in docs/service-api.md and docs/openapi.yaml.
///
/// Scene files (and the mesh and map files a scene names, inline scenes included) are read only
/// from under the scene root; the service binds the loopback interface unless told otherwise.
/// Every bad request is answered with a 4xx status and `{"error": {"code", "message"}}`.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace tandem {

/// Constant settings of a service instance (the flags of `tandem serve`); the one set of limits
/// both the HTTP front end and the plan service read.
struct ServiceConfig {
  std::string host = "127.0.0.1";          ///< interface to bind (loopback by default)
  int port = 8080;                         ///< 0: any free port (see PlanningServer::port())
  std::string scene_root = "scenes";       ///< the only folder scene files are read from
  /// Further folders that mesh and map files named by scenes may be read from (scene files only
  /// come from scene_root). Confinement is decided on the resolved path (symbolic links
  /// followed), so `../meshes/x.stl` is fine when it resolves under one of these.
  std::vector<std::string> data_roots;
  std::string auth_token_file;             ///< non-empty: every route but /healthz needs `Authorization: Bearer <token>`
  int workers = 2;                         ///< plans running at the same time, each in a worker process
  std::size_t max_body_bytes = 1 << 20;    ///< larger request bodies are answered with 413
  double max_plan_time_s = 60.0;           ///< wall-clock time after which a plan is stopped (clearance included)
  int max_queue = 32;                      ///< plans waiting for a worker; more: 429
  int max_results = 64;                    ///< finished plans kept (least recently used dropped)
  int max_connections = 64;                ///< connections served at once; more are answered 503 and closed
  double read_timeout_s = 5.0;             ///< longest silence while a request is read or a response written
  double header_timeout_s = 10.0;          ///< the request line and headers must arrive within this
  double request_timeout_s = 60.0;         ///< a whole request (headers and body) must arrive within this
  std::string spool_dir;                   ///< where the private spool folder is made (empty: the temp folder)
  /// The tandem program each plan runs in (`tandem __worker TASK`, a fresh process per plan);
  /// empty: this process's own executable, which is right for `tandem serve`. A program that
  /// embeds PlanningServer names an installed `tandem` here.
  std::string worker_executable;
  /// Test only (no flag): a worker whose scene has this name aborts (SIGABRT) at its start, a
  /// real crash of the worker process; empty: never.
  std::string abort_worker_for_scene;
};

/// The HTTP front end and its plan service. Not copyable; stop() (or the destructor) cancels the
/// running plans and joins every thread. start() and stop() are called from one thread.
class PlanningServer {
 public:
  /// Checks the configuration and the scene root; starts nothing.
  /// @throws Error for a missing scene root or a value out of range (names the setting).
  explicit PlanningServer(const ServiceConfig& config);
  ~PlanningServer();
  PlanningServer(const PlanningServer&) = delete;
  PlanningServer& operator=(const PlanningServer&) = delete;

  /// Binds the socket and serves on a background thread; returns the bound port.
  /// @throws Error when the address cannot be bound.
  int start();
  /// The bound port (0 before start()).
  int port() const;
  /// Stops accepting requests, cancels the running plans and joins every thread. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem
