#include "service/plan_request.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "service/request_error.hpp"
#include "service/scene_root.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/model/names.hpp>
#include <tandem/route/route.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::service {
namespace {

using nlohmann::json;

constexpr int kMaxJsonDepth = 64;
const char* const kInlineYamlName = "scene_yaml";
const char* const kInlineJsonName = "scene_json";

RequestError bad_request(const std::string& message) { return RequestError(400, "invalid_request", message); }

json parse_body(const std::string& body) {
  const json::parser_callback_t limit_depth = [](int depth, json::parse_event_t, json&) {
    if (depth > kMaxJsonDepth) throw bad_request("request body: nesting deeper than 64 levels");
    return true;
  };
  json request;
  try {
    request = json::parse(body, limit_depth);
  } catch (const json::parse_error& e) {
    throw RequestError(400, "invalid_json", std::string("request body: not valid JSON: ") + e.what());
  } catch (const json::out_of_range& e) {  // a number past the range of a double: 1e400
    throw RequestError(400, "invalid_json", std::string("request body: a number out of the range of a double: ") + e.what());
  } catch (const json::exception& e) {
    throw RequestError(400, "invalid_json", std::string("request body: not valid JSON: ") + e.what());
  }
  if (!request.is_object()) throw bad_request("request body: expected a JSON object, got " + std::string(request.type_name()));
  static const std::set<std::string> kKeys = {"scene", kInlineYamlName, kInlineJsonName, "method", "reading", "gains", "timing", "route", "task"};
  for (const auto& [key, value] : request.items())
    if (!kKeys.count(key))
      throw bad_request("request body: unknown key '" + key +
                        "' (expected scene, scene_yaml, scene_json, method, reading, gains, timing, route, task)");
  return request;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw RequestError(404, "scene_not_found", file.filename().string() + ": cannot read the scene file");
  return text.str();
}

const std::string& string_member(const json& request, const char* key) {
  if (!request[key].is_string())
    throw bad_request(std::string(key) + ": expected a string, got " + request[key].type_name());
  return request[key].get_ref<const std::string&>();
}

/// Parses the YAML text after the lexical file check; files are then checked once resolved.
SceneModel parse_checked(const std::string& text, const std::string& source, const std::string& base_dir,
                         const SceneRoot& root) {
  root.check_file_keys(text, source, base_dir);
  SceneModel scene = parse_scene(text, source, base_dir);
  root.check_scene_files(scene);
  return scene;
}

SceneModel read_scene(const json& request, const SceneRoot& root) {
  const int sources = static_cast<int>(request.count("scene") + request.count(kInlineYamlName) + request.count(kInlineJsonName));
  if (sources != 1)
    throw bad_request("request body: expected exactly one of scene, scene_yaml, scene_json, got " + std::to_string(sources));
  if (request.contains("scene")) {
    const std::filesystem::path file = root.scene_file(string_member(request, "scene"));
    const std::string source = file.lexically_relative(root.path()).generic_string();
    return parse_checked(read_text(file), source, file.parent_path().string(), root);
  }
  if (request.contains(kInlineYamlName))
    return parse_checked(string_member(request, kInlineYamlName), kInlineYamlName, root.path().string(), root);
  const json& inline_scene = request[kInlineJsonName];
  if (!inline_scene.is_object())
    throw bad_request(std::string(kInlineJsonName) + ": expected a JSON object, got " + inline_scene.type_name());
  return parse_checked(inline_scene.dump(), kInlineJsonName, root.path().string(), root);  // JSON is YAML
}

/// The value named by the string `request[key]` in a name table of tandem/model/names.hpp.
template <class Enum, std::size_t N>
Enum choice(const json& request, const char* key, const std::array<EnumName<Enum>, N>& table) {
  const std::string& value = string_member(request, key);
  if (const std::optional<Enum> v = value_named(table, value)) return *v;
  throw RequestError(400, "invalid_override",
                     std::string(key) + ": expected one of " + joined_names(table) + ", got '" + value + "'");
}

Eigen::Vector3d pose(const json& task, const char* key) {
  const json& value = task[key];
  const std::string where = std::string("task.") + key;
  if (!value.is_array() || value.size() != 3)
    throw RequestError(400, "invalid_override", where + ": expected [x_m, y_m, phi_rad], got " + value.dump());
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    if (!value[k].is_number() || !std::isfinite(value[k].get<double>()))
      throw RequestError(400, "invalid_override", where + "[" + std::to_string(k) + "]: expected a finite number, got " + value[k].dump());
    p[k] = value[k].get<double>();
  }
  return p;
}

void apply_task_override(const json& task, SceneModel& scene) {
  if (!task.is_object()) throw RequestError(400, "invalid_override", std::string("task: expected an object, got ") + task.type_name());
  for (const auto& [key, value] : task.items())
    if (key != "goal" && key != "start")
      throw RequestError(400, "invalid_override", "task: unknown key '" + key + "' (expected goal, start)");
  if (task.contains("goal")) scene.task.goal = pose(task, "goal");
  if (task.contains("start")) scene.task.expected_start = pose(task, "start");
}

/// The same overrides as `tandem plan --method --reading --gains --timing --route`.
void apply_overrides(const json& request, SceneModel& scene) {
  if (request.contains("method")) scene.generator.method = choice(request, "method", kMethodNames);
  if (request.contains("reading")) scene.generator.reading = choice(request, "reading", kGainReadingNames);
  if (request.contains("gains")) scene.generator.gain_mode = choice(request, "gains", kGainModeNames);
  if (request.contains("timing")) scene.timing.mode = choice(request, "timing", kTimingModeNames);
  if (request.contains("route")) {
    const RouteSettings::Mode mode = choice(request, "route", kRouteModeNames);
    if (mode == RouteSettings::Mode::kWaypoints && scene.task.route.waypoints.empty())
      throw RequestError(400, "invalid_override", "route: waypoints needs the scene's task.route.waypoints, which is empty");
    set_route_mode(scene, mode);
  }
  if (request.contains("task")) apply_task_override(request["task"], scene);
}

}  // namespace

PlanRequest parse_plan_request(const std::string& body, const SceneRoot& root) {
  const json request = parse_body(body);
  try {
    SceneModel scene = read_scene(request, root);
    apply_overrides(request, scene);
    consistent_start(scene);  // a start the planner would refuse is refused now
    timing::check_timing_input(scene);
    PlanRequest out;
    out.scene = std::make_shared<const SceneModel>(std::move(scene));
    return out;
  } catch (const Error& e) {
    throw RequestError(400, "invalid_scene", e.what());
  }
}

}  // namespace tandem::service
