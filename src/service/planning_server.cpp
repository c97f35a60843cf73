// The HTTP glue of the service: routes, status codes and error bodies, the checks made before a
// request body is read (route and method, authentication, media type). Request parsing lives in
// plan_request.cpp, the job table and workers in plan_service.cpp and worker_process.cpp, the
// connection handling in http_connection.cpp, response bodies in responses.cpp.

#include <tandem/service/service.hpp>

#include <nlohmann/json.hpp>

#include "service/auth.hpp"
#include "service/plan_request.hpp"
#include "service/plan_service.hpp"
#include "service/request_error.hpp"
#include "service/responses.hpp"
#include "service/scene_root.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/report/report.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <thread>
#include <unistd.h>

#include "service/http_connection.hpp"  // last: it includes httplib.h (see httplib_include.hpp)

namespace tandem {

using httplib::Request;
using httplib::Response;
using service::RequestError;

namespace {

/// Connections waiting to be accepted (httplib's compiled value is 5; the kernel caps this at
/// net.core.somaxconn).
constexpr int kListenBacklog = 1024;
constexpr std::size_t kMaxQuotedPath = 200;

void send_json(Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
}

void send_error(Response& res, int status, const std::string& code, const std::string& message) {
  send_json(res, status, service::error_body(code, message));
}

std::string quoted_path(const std::string& path) {
  return path.size() > kMaxQuotedPath ? path.substr(0, kMaxQuotedPath) + "..." : path;
}

void check_config(const ServiceConfig& c) {
  const auto seconds = [](double s) { return std::to_string(s); };
  throw_unless(c.port >= 0 && c.port <= 65535, "--port: expected 0..65535, got " + std::to_string(c.port));
  throw_unless(c.workers >= 1 && c.workers <= 256, "--workers: expected 1..256, got " + std::to_string(c.workers));
  throw_unless(c.max_queue >= 1, "--max-queue: expected at least 1, got " + std::to_string(c.max_queue));
  throw_unless(c.max_results >= 1, "--max-results: expected at least 1, got " + std::to_string(c.max_results));
  throw_unless(c.max_body_bytes >= 1024, "--max-body-bytes: expected at least 1024, got " + std::to_string(c.max_body_bytes));
  throw_unless(c.max_plan_time_s > 0, "--max-plan-time: expected a positive number of seconds, got " + seconds(c.max_plan_time_s));
  throw_unless(c.max_connections >= 1 && c.max_connections <= 4096,
               "--max-connections: expected 1..4096, got " + std::to_string(c.max_connections));
  throw_unless(c.read_timeout_s > 0, "--read-timeout: expected a positive number of seconds, got " + seconds(c.read_timeout_s));
  throw_unless(c.header_timeout_s > 0, "--header-timeout: expected a positive number of seconds, got " + seconds(c.header_timeout_s));
  throw_unless(c.request_timeout_s >= c.header_timeout_s,
               "--request-timeout: expected at least --header-timeout (" + seconds(c.header_timeout_s) + " s), got " +
                   seconds(c.request_timeout_s));
}

service::ConnectionLimits connection_limits(const ServiceConfig& c) {
  const auto ms = [](double s) { return std::chrono::milliseconds(static_cast<long long>(s * 1000.0)); };
  service::ConnectionLimits limits;
  limits.max_connections = static_cast<std::size_t>(c.max_connections);
  limits.read_timeout = ms(c.read_timeout_s);
  limits.header_timeout = ms(c.header_timeout_s);
  limits.request_timeout = ms(c.request_timeout_s);
  return limits;
}

std::optional<service::BearerToken> token_of(const ServiceConfig& c) {
  if (c.auth_token_file.empty()) return std::nullopt;
  return service::BearerToken(c.auth_token_file);
}

/// The methods a path allows; empty when there is no such route.
std::vector<std::string> allowed_methods(const std::string& path) {
  if (path == "/healthz" || path == "/v1/scenes") return {"GET", "HEAD"};
  if (path == "/v1/plans") return {"POST"};
  const std::string prefix = "/v1/plans/";
  if (path.rfind(prefix, 0) != 0) return {};
  const std::string rest = path.substr(prefix.size());
  const std::size_t slash = rest.find('/');
  if (rest.empty() || slash == 0) return {};
  if (slash == std::string::npos) return {"GET", "HEAD", "DELETE"};
  const std::string part = rest.substr(slash + 1);
  if (part == "trajectory" || part == "clearance" || part == "summary" || part == "report") return {"GET", "HEAD"};
  return {};
}

std::string joined(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : ", ") + w;
  return text;
}

bool has_body(const Request& req) {
  return req.has_header("Transfer-Encoding") || (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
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
  const std::optional<service::BearerToken> token;
  service::PlanService plans;
  service::GuardedServer http;
  std::thread listener;
  int port = 0;
  bool stopped = false;

  explicit Impl(const ServiceConfig& c)
      : config((check_config(c), c)), root(c.scene_root, c.data_roots), token(token_of(c)), plans(c), http(connection_limits(c)) {
    http.set_payload_max_length(config.max_body_bytes);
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
    http.set_pre_routing_handler([this](const Request& req, Response& res) { return check_before_body(req, res); });
    http.set_error_handler(httplib::Server::HandlerWithResponse(
        [this](const Request& req, Response& res) { return fill_empty_error(req, res); }));
    http.set_exception_handler([](const Request&, Response& res, std::exception_ptr) {
      send_error(res, 500, "internal_error", "unexpected exception while serving the request");
    });
  }

  /// Route and method, the bearer token and the media type, checked before a body is read: a
  /// refused request's body is never read (its connection is closed after the answer).
  httplib::Server::HandlerResponse check_before_body(const Request& req, Response& res) {
    try {
      const std::vector<std::string> methods = allowed_methods(req.path);
      if (methods.empty()) throw RequestError(404, "not_found", "no route for " + req.method + " " + quoted_path(req.path));
      if (std::find(methods.begin(), methods.end(), req.method) == methods.end()) {
        res.set_header("Allow", joined(methods));
        throw RequestError(405, "method_not_allowed",
                           req.method + " " + quoted_path(req.path) + ": expected one of " + joined(methods));
      }
      if (token && req.path != "/healthz" && !token->accepts(req.get_header_value("Authorization"))) {
        res.set_header("WWW-Authenticate", "Bearer realm=\"tandem\"");
        throw RequestError(401, "unauthorized",
                           req.has_header("Authorization") ? "Authorization: the bearer token is not valid"
                                                           : "Authorization: expected 'Bearer <token>' (the service runs with --auth-token-file)");
      }
      const std::string type = req.get_header_value("Content-Type");
      if (req.method == "POST" && type.rfind("application/json", 0) != 0)
        throw RequestError(415, "unsupported_media_type",
                           "Content-Type: expected application/json, got '" + quoted_path(type) + "'");
    } catch (const RequestError& e) {
      send_error(res, e.status(), e.code(), e.what());
      if (has_body(req)) {
        res.set_header("Connection", "close");
        if (service::ConnectionState* connection = service::current_connection()) connection->close_after_response = true;
      }
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  }

  /// Error statuses httplib sets by itself (no route, body too large, ...) get a JSON body too.
  httplib::Server::HandlerResponse fill_empty_error(const Request& req, Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const service::ConnectionState* connection = service::current_connection();
    if (connection && connection->header_timed_out) {
      send_error(res, 408, "request_timeout",
                 "the request line and headers did not arrive within " + std::to_string(config.header_timeout_s) + " s (--header-timeout)");
    } else if (connection && connection->request_timed_out) {
      send_error(res, 408, "request_timeout",
                 "the request did not arrive within " + std::to_string(config.request_timeout_s) + " s (--request-timeout)");
    } else if (res.status == 404) {
      send_error(res, 404, "not_found", "no route for " + req.method + " " + quoted_path(req.path));
    } else if (res.status == 400) {
      send_error(res, 400, "bad_request", "malformed HTTP request (request line, headers or body encoding)");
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
                                       {"running", n.running}, {"finished_kept", n.finished},
                                       {"workers_crashed", n.workers_crashed}, {"worker_peak_rss_kb", n.worker_peak_rss_kb}}
                            .dump() + "\n");
  }

  void get_scenes(const Request&, Response& res) {
    send_json(res, 200, nlohmann::json{{"scenes", root.scene_names()}}.dump() + "\n");
  }

  void post_plan(const Request& req, Response& res) {  // Content-Type checked in check_before_body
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

  /// report.html of a finished plan, rendered from the plan in memory by the same code as
  /// `tandem report` (map and mesh files were checked against the scene root when the plan was
  /// accepted).
  void get_report(const Request& req, Response& res) {
    const service::JobSnapshot j = done_job(req);
    const ClearanceReport* clearance = j.outcome->clearance ? &*j.outcome->clearance : nullptr;
    res.set_content(report_html(*j.scene, j.outcome->result, clearance), "text/html; charset=utf-8");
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
  s.http.set_listen_backlog(kListenBacklog);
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
