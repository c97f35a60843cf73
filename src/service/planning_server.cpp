// The HTTP glue of the service: routes, status codes and error bodies. Request parsing lives in
// plan_request.cpp, the job table and workers in plan_service.cpp, response bodies in
// responses.cpp.

#include <tandem/service/service.hpp>

#include <nlohmann/json.hpp>

#include "service/plan_request.hpp"
#include "service/plan_service.hpp"
#include "service/request_error.hpp"
#include "service/responses.hpp"
#include "service/scene_root.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/report/report.hpp>

#include <filesystem>
#include <thread>
#include <unistd.h>

#include "service/httplib_include.hpp"  // last: see there

namespace tandem {

using httplib::Request;
using httplib::Response;
using service::RequestError;

namespace {

constexpr std::size_t kConnectionThreads = 16;

void send_json(Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
}

void send_error(Response& res, int status, const std::string& code, const std::string& message) {
  send_json(res, status, service::error_body(code, message));
}

void check_config(const ServiceConfig& c) {
  throw_unless(c.port >= 0 && c.port <= 65535, "--port: expected 0..65535, got " + std::to_string(c.port));
  throw_unless(c.workers >= 1 && c.workers <= 256, "--workers: expected 1..256, got " + std::to_string(c.workers));
  throw_unless(c.max_queue >= 1, "--max-queue: expected at least 1, got " + std::to_string(c.max_queue));
  throw_unless(c.max_results >= 1, "--max-results: expected at least 1, got " + std::to_string(c.max_results));
  throw_unless(c.max_body_bytes >= 1024, "--max-body-bytes: expected at least 1024, got " + std::to_string(c.max_body_bytes));
  throw_unless(c.max_plan_time_s > 0, "--max-plan-time: expected a positive number of seconds, got " +
                                          std::to_string(c.max_plan_time_s));
}

service::PlanServiceLimits limits_of(const ServiceConfig& c) {
  return {c.workers, c.max_queue, c.max_results, c.max_plan_time_s};
}

/// The `format` query parameter (or an Accept header naming `alternative`), one of two values.
bool wants_alternative(const Request& req, const std::string& usual, const std::string& alternative,
                       const std::string& alternative_type) {
  if (!req.has_param("format")) return req.get_header_value("Accept").find(alternative_type) != std::string::npos;
  const std::string format = req.get_param_value("format");
  if (format == usual || format == alternative) return format == alternative;
  throw RequestError(400, "invalid_format", "format: expected " + usual + " or " + alternative + ", got '" + format + "'");
}

}  // namespace

struct PlanningServer::Impl {
  using Method = void (Impl::*)(const Request&, Response&);

  const ServiceConfig config;
  const service::SceneRoot root;
  service::PlanService plans;
  httplib::Server http;
  std::thread listener;
  int port = 0;
  bool stopped = false;

  explicit Impl(const ServiceConfig& c) : config((check_config(c), c)), root(c.scene_root), plans(limits_of(c)) {
    http.set_payload_max_length(config.max_body_bytes);
    // Connection threads (httplib's default is max(8, cores - 1)): a kept-alive client holds one.
    http.new_task_queue = [] { return new httplib::ThreadPool(kConnectionThreads); };
    install_routes();
  }

  httplib::Server::Handler guarded(Method method) {
    return [this, method](const Request& req, Response& res) {
      try {
        (this->*method)(req, res);
      } catch (const RequestError& e) {
        send_error(res, e.status(), e.code(), e.what());
      } catch (const Error& e) {
        send_error(res, 400, "invalid_input", e.what());
      } catch (const std::exception& e) {
        send_error(res, 500, "internal_error", e.what());
      }
    };
  }

  void install_routes() {
    const std::string plan = R"(/v1/plans/([^/]+))";
    http.Get("/healthz", guarded(&Impl::get_health));
    http.Get("/v1/scenes", guarded(&Impl::get_scenes));
    http.Post("/v1/plans", guarded(&Impl::post_plan));
    http.Get(plan, guarded(&Impl::get_plan));
    http.Delete(plan, guarded(&Impl::delete_plan));
    http.Get(plan + "/trajectory", guarded(&Impl::get_trajectory));
    http.Get(plan + "/clearance", guarded(&Impl::get_clearance));
    http.Get(plan + "/summary", guarded(&Impl::get_summary));
    http.Get(plan + "/report", guarded(&Impl::get_report));
    http.set_error_handler(httplib::Server::HandlerWithResponse(
        [this](const Request& req, Response& res) { return fill_empty_error(req, res); }));
    http.set_exception_handler([](const Request&, Response& res, std::exception_ptr) {
      send_error(res, 500, "internal_error", "unexpected exception while serving the request");
    });
  }

  /// Error statuses httplib sets by itself (no route, body too large, ...) get a JSON body too.
  httplib::Server::HandlerResponse fill_empty_error(const Request& req, Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (res.status == 404) {
      send_error(res, 404, "not_found", "no route for " + req.method + " " + req.path);
    } else if (res.status == 413) {
      send_error(res, 413, "payload_too_large",
                 "request body: larger than the limit of " + std::to_string(config.max_body_bytes) + " bytes (--max-body-bytes)");
    } else {
      send_error(res, res.status, "http_" + std::to_string(res.status), "the request could not be served");
    }
    return httplib::Server::HandlerResponse::Handled;
  }

  void get_health(const Request&, Response& res) {
    const service::PlanService::Counts n = plans.counts();
    send_json(res, 200, nlohmann::json{{"status", "ok"}, {"workers", config.workers}, {"queued", n.queued},
                                       {"running", n.running}, {"finished_kept", n.finished}}
                            .dump() + "\n");
  }

  void get_scenes(const Request&, Response& res) {
    send_json(res, 200, nlohmann::json{{"scenes", root.scene_names()}}.dump() + "\n");
  }

  void post_plan(const Request& req, Response& res) {
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind("application/json", 0) != 0)
      throw RequestError(415, "unsupported_media_type", "Content-Type: expected application/json, got '" + type + "'");
    const std::string id = plans.submit(service::parse_plan_request(req.body, root));
    res.set_header("Location", "/v1/plans/" + id);
    send_json(res, 202, service::status_json(*plans.find(id)));
  }

  service::JobSnapshot job(const Request& req) {
    const std::string id = req.matches[1];
    std::optional<service::JobSnapshot> found = plans.find(id);
    if (!found)
      throw RequestError(404, "plan_not_found", "plan '" + id + "': no such plan (never submitted, or dropped from the results kept)");
    return *found;
  }

  /// The job of the request, which must have finished with a plan.
  service::JobSnapshot done_job(const Request& req) {
    service::JobSnapshot j = job(req);
    if (j.state == service::JobState::kDone) return j;
    std::string message = "plan '" + j.id + "': is " + service::state_name(j.state) + "; results exist once it is done";
    if (j.state == service::JobState::kFailed) message += " (it failed: " + j.error_message + ")";
    throw RequestError(409, "plan_not_done", message);
  }

  void get_plan(const Request& req, Response& res) { send_json(res, 200, service::status_json(job(req))); }

  void delete_plan(const Request& req, Response& res) {
    const service::JobSnapshot j = plans.cancel(req.matches[1]);
    send_json(res, j.state == service::JobState::kCancelled ? 200 : 202, service::status_json(j));
  }

  void get_trajectory(const Request& req, Response& res) {
    const service::JobSnapshot j = done_job(req);
    if (wants_alternative(req, "json", "csv", "text/csv")) {
      res.set_content(trajectory_csv(*j.scene, j.outcome->result), "text/csv");
    } else {
      res.set_content(service::trajectory_json(*j.scene, j.outcome->result), "application/json");
    }
  }

  void get_clearance(const Request& req, Response& res) {
    const service::JobSnapshot j = done_job(req);
    if (!j.outcome->clearance)
      throw RequestError(404, "no_clearance", "plan '" + j.id + "': the scene has no collision geometry to check, so no clearance report");
    if (wants_alternative(req, "json", "csv", "text/csv")) {
      res.set_content(clearance_csv(*j.outcome->clearance), "text/csv");
    } else {
      res.set_content(clearance_json(*j.scene, *j.outcome->clearance), "application/json");
    }
  }

  void get_summary(const Request& req, Response& res) {
    const service::JobSnapshot j = done_job(req);
    res.set_content(summary_json(*j.scene, j.outcome->result), "application/json");
  }

  /// report.html of a finished plan: the outputs are written to a private temporary folder and
  /// rendered by the same code as `tandem report` (map files were checked against the scene
  /// root when the plan was accepted).
  void get_report(const Request& req, Response& res) {
    const service::JobSnapshot j = done_job(req);
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("tandem-report-" + j.id + "-" + std::to_string(::getpid()) + "-" +
                                                      std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())));
    fs::create_directories(dir);
    try {
      write_trajectory_csv(*j.scene, j.outcome->result, (dir / "trajectory.csv").string());
      write_summary_json(*j.scene, j.outcome->result, (dir / "summary.json").string());
      if (j.outcome->clearance) write_clearance(*j.scene, *j.outcome->clearance, dir.string());
      res.set_content(report_html(dir.string()), "text/html; charset=utf-8");
    } catch (...) {
      fs::remove_all(dir);
      throw;
    }
    fs::remove_all(dir);
  }
};

PlanningServer::PlanningServer(const ServiceConfig& config) : impl_(std::make_unique<Impl>(config)) {}

PlanningServer::~PlanningServer() { stop(); }

int PlanningServer::start() {
  Impl& s = *impl_;
  throw_unless(!s.listener.joinable() && !s.stopped, "the server was already started");
  const int port = s.config.port == 0 ? s.http.bind_to_any_port(s.config.host)
                                      : (s.http.bind_to_port(s.config.host, s.config.port) ? s.config.port : -1);
  throw_unless(port > 0, "--host/--port: cannot listen on " + s.config.host + ":" + std::to_string(s.config.port));
  s.port = port;
  s.listener = std::thread([&s] { s.http.listen_after_bind(); });
  // httplib's stop() only ends a listener that is running: wait for it (bounded).
  for (int waited_ms = 0; !s.http.is_running() && waited_ms < 5000; ++waited_ms)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  throw_unless(s.http.is_running(), "--host/--port: the listener on " + s.config.host + ":" + std::to_string(port) + " did not start");
  return port;
}

int PlanningServer::port() const { return impl_->port; }

void PlanningServer::stop() {
  Impl& s = *impl_;
  if (s.stopped) return;
  s.stopped = true;
  s.http.stop();
  if (s.listener.joinable()) s.listener.join();
  s.plans.stop();
}

}  // namespace tandem
