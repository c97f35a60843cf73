#pragma once
// Shared pieces of the service tests: a temporary scene root (with files and symbolic links
// outside it), a server on a free loopback port, and small HTTP helpers.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "support/cli_path.hpp"
#include "io/number_expression.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/service/service.hpp>

#include "service/responses.hpp"
#include "service/httplib_include.hpp"  // last: its <resolv.h> breaks Eigen headers parsed after it

namespace tandem::service_test {

namespace fs = std::filesystem;
using nlohmann::json;

inline std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string case1_text() { return read_file(fs::path(TANDEM_SOURCE_DIR) / "scenes/paper-case1.yaml"); }

/// `text` with the first `from` replaced by `to` (the test fails if `from` is absent).
inline std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// `text` with collision checking switched on (the paper scenes have it off).
inline std::string with_collisions_enabled(const std::string& text) { return edited(text, "enabled: false", "enabled: true"); }

/// Case 1 with a tiny largest step: about 15 s of compute on one core, so it is still running
/// when a test cancels it or stops the server.
inline std::string slow_case1_text() { return edited(case1_text(), "max_step_s: 0.2", "max_step_s: 0.0001"); }

/// The YAML scene as a JSON object, number expressions (2*pi/5) evaluated as the loader does.
inline json yaml_to_json(const YAML::Node& node) {
  if (node.IsMap()) {
    json out = json::object();
    for (const auto& entry : node) out[entry.first.Scalar()] = yaml_to_json(entry.second);
    return out;
  }
  if (node.IsSequence()) {
    json out = json::array();
    for (const auto& element : node) out.push_back(yaml_to_json(element));
    return out;
  }
  const std::string& text = node.Scalar();
  if (text == "true" || text == "false") return text == "true";
  if (node.Tag() != "!") {
    char* end = nullptr;
    const long long integer = std::strtoll(text.c_str(), &end, 10);
    if (!text.empty() && *end == '\0') return integer;
    if (const std::optional<double> value = io_detail::parse_number_expression(text)) return *value;
  }
  return text;
}

/// A folder holding paper-case1.yaml, a mesh and links that point outside it, next to an
/// `outside` folder with the same files. Removed on destruction.
struct SceneRootFolder {
  fs::path base, root, outside;

  explicit SceneRootFolder(const std::string& name) {
    base = fs::temp_directory_path() / ("tandem_service_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(base);
    root = base / "root";
    outside = base / "outside";
    fs::create_directories(root / "meshes");
    fs::create_directories(outside);
    const fs::path mesh = fs::path(TANDEM_SOURCE_DIR) / "tests/data/tetra_ascii.stl";
    for (const fs::path& dir : {root, outside}) std::ofstream(dir / "paper-case1.yaml") << case1_text();
    fs::copy_file(mesh, root / "meshes/tetra.stl");
    fs::copy_file(mesh, outside / "tetra.stl");
    fs::create_symlink(outside / "paper-case1.yaml", root / "escape.yaml");  // symlink escape (file)
    fs::create_directory_symlink(outside, root / "elsewhere");               // symlink escape (folder)
    fs::create_symlink(outside / "tetra.stl", root / "meshes/link.stl");      // symlink escape (mesh)
    std::ofstream(root / "bad-value.yaml") << edited(case1_text(), "lambda_L: 1.0", "lambda_L: -1.0");
  }
  ~SceneRootFolder() { fs::remove_all(base); }
};

/// A server on a free loopback port, stopped on destruction.
struct RunningServer {
  std::unique_ptr<PlanningServer> server;
  int port = 0;

  explicit RunningServer(ServiceConfig config) {
    config.port = 0;
    // Plans run in the built tandem program (a test binary has no worker mode).
    if (config.worker_executable.empty()) config.worker_executable = tandem::test::cli_path();
    // Sanitizer plans on a loaded 2-core machine ran 70 s, past the service's 60 s default limit;
    // tests that test the limit set their own.
    if (config.max_plan_time_s == ServiceConfig{}.max_plan_time_s) config.max_plan_time_s = 240.0;
    server = std::make_unique<PlanningServer>(config);
    port = server->start();
  }
  ~RunningServer() { server->stop(); }

  std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port);
    c->set_connection_timeout(5);
    c->set_read_timeout(30);
    return c;
  }
};

struct Reply {
  int status = 0;  ///< 0: no answer
  std::string body;
  json parsed() const { return json::parse(body, nullptr, false); }
};

inline Reply as_reply(const httplib::Result& r) { return r ? Reply{r->status, r->body} : Reply{}; }

inline Reply post_json(httplib::Client& c, const std::string& body) {
  return as_reply(c.Post("/v1/plans", body, "application/json"));
}

inline Reply get(httplib::Client& c, const std::string& path) { return as_reply(c.Get(path.c_str())); }

/// Polls GET /v1/plans/{id} until the state is final (at most `timeout_s`).
// A deadline, not a timing check: generous so that sanitizer builds (about 10x slower) pass too.
inline json wait_until_finished(httplib::Client& c, const std::string& id, double timeout_s = 300.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json status;
  while (std::chrono::steady_clock::now() < deadline) {
    const Reply r = get(c, "/v1/plans/" + id);
    status = r.parsed();
    if (r.status != 200) return status;
    const std::string state = status.value("state", "");
    if (state != "queued" && state != "running") return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status;
}

/// The error code of an error body ("" when the body is not one).
inline std::string error_code(const Reply& r) {
  const json j = r.parsed();
  return j.is_object() && j.contains("error") ? j["error"].value("code", "") : "";
}

inline std::string error_message(const Reply& r) {
  const json j = r.parsed();
  return j.is_object() && j.contains("error") ? j["error"].value("message", "") : "";
}

}  // namespace tandem::service_test
