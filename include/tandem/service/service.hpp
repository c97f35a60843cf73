#pragma once
/// @file
/// The HTTP planning service (`tandem serve`): plans submitted as JSON run on a bounded pool of
/// worker threads; their status, trajectory, clearance and summary are fetched by id. The API is
/// documented in docs/service-api.md and docs/openapi.yaml.
///
/// Scene files (and the mesh and map files a scene names, inline scenes included) are read only
/// from under the scene root; the service binds the loopback interface unless told otherwise.
/// Every bad request is answered with a 4xx status and `{"error": {"code", "message"}}`.

#include <cstddef>
#include <memory>
#include <string>

namespace tandem {

/// Constant settings of a service instance (the flags of `tandem serve`).
struct ServiceConfig {
  std::string host = "127.0.0.1";          ///< interface to bind (loopback by default)
  int port = 8080;                         ///< 0: any free port (see PlanningServer::port())
  std::string scene_root = "scenes";       ///< the only folder files are read from
  int workers = 2;                         ///< plans running at the same time
  std::size_t max_body_bytes = 1 << 20;    ///< larger request bodies are answered with 413
  double max_plan_time_s = 60.0;           ///< wall-clock time after which a plan is stopped
  int max_queue = 32;                      ///< plans waiting for a worker; more: 429
  int max_results = 64;                    ///< finished plans kept (least recently used dropped)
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
