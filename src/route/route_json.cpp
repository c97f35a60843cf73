// route.json (route_json.hpp).

#include <tandem/route/route_json.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include <tandem/io/outputs.hpp>

namespace tandem {
namespace {

using nlohmann::json;

json pose(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

const char* mode_name(RouteSettings::Mode mode) {
  switch (mode) {
    case RouteSettings::Mode::kStraight: return "straight";
    case RouteSettings::Mode::kAuto: return "auto";
    case RouteSettings::Mode::kWaypoints: return "waypoints";
  }
  return "straight";
}

json footprint_json(const Footprint& fp) {
  json elements = json::array();
  for (const FootprintElement& e : fp.elements)
    elements.push_back({{"body", e.body},
                        {"p0_O_m", json::array({e.p0_O.x(), e.p0_O.y()})},
                        {"p1_O_m", json::array({e.p1_O.x(), e.p1_O.y()})},
                        {"radius_m", e.radius_m},
                        {"z_m", json::array({e.z_min_m, e.z_max_m})}});
  return {{"reach_m", fp.reach_m}, {"smallest_feature_m", fp.smallest_feature_m}, {"elements", elements}};
}

json statistics_json(const RouteStatistics& s) {
  return {{"planning_time_s", s.planning_time_s}, {"field_time_s", s.field_time_s},
          {"search_time_s", s.search_time_s},     {"simplify_time_s", s.simplify_time_s},
          {"smoothing_time_s", s.smoothing_time_s}, {"states_checked", s.states_checked},
          {"iterations", s.iterations},           {"tree_states", s.tree_states},
          {"direct", s.direct},                   {"time_budget_hit", s.time_budget_hit},
          {"smoothing_rounds", s.smoothing_rounds}, {"path_length_m", s.path_length_m},
          {"rotation_rad", s.rotation_rad},       {"footprint_clearance_m", s.min_clearance_m},
          {"max_deviation_m", s.max_deviation_m}, {"reference_duration_s", s.reference_duration_s}};
}

const char* turn_name(int turn) { return turn > 0 ? "counter-clockwise" : (turn < 0 ? "clockwise" : "none"); }

json waypoints_json(const RouteResult& route) {
  json waypoints = json::array();
  for (const Eigen::Vector3d& w : route.waypoints) waypoints.push_back(pose(w));
  return waypoints;
}

json reference_json(const SceneModel& scene, const RouteReference& ref, double rate_hz) {
  const RouteSettings& s = scene.task.route;
  json samples = {{"t", json::array()}};
  const char* names[] = {"x", "y", "phi", "vx", "vy", "vphi", "ax", "ay", "aphi"};
  for (const char* n : names) samples[n] = json::array();
  const int n = static_cast<int>(std::floor(ref.duration_s() * rate_hz));
  for (int k = 0; k <= n + 1; ++k) {
    const double t = k <= n ? k / rate_hz : ref.duration_s();
    if (k == n + 1 && std::fabs(t - n / rate_hz) < 1e-12) break;  // the final instant was a sample
    const ReferenceState r = ref.at(t);
    samples["t"].push_back(t);
    const Eigen::Vector3d* parts[] = {&r.p, &r.v, &r.a};
    for (int p = 0; p < 3; ++p)
      for (int c = 0; c < 3; ++c) samples[names[3 * p + c]].push_back((*parts[p])[c]);
  }
  json control = json::array();
  for (const RouteCurve* curve : ref.curves())
    for (const Eigen::Vector3d& c : curve->control_points()) control.push_back(pose(c));
  const auto& pk = ref.peaks();
  return {{"duration_s", ref.duration_s()},
          {"ramp_share", ref.ramp_share()},
          {"limits",
           {{"max_speed_mps", s.max_speed_mps}, {"max_acceleration_mps2", s.max_acceleration_mps2},
            {"max_jerk_mps3", s.max_jerk_mps3}, {"max_angular_speed_radps", s.max_angular_speed_radps},
            {"max_angular_acceleration_radps2", s.max_angular_acceleration_radps2},
            {"max_angular_jerk_radps3", s.max_angular_jerk_radps3}}},
          {"peaks",
           {{"speed_mps", pk[0]}, {"acceleration_mps2", pk[1]}, {"jerk_mps3", pk[2]}, {"angular_speed_radps", pk[3]},
            {"angular_acceleration_radps2", pk[4]}, {"angular_jerk_radps3", pk[5]}}},
          {"control_points", control},
          {"rate_hz", rate_hz},
          {"samples", samples}};
}

}  // namespace

std::string route_json(const SceneModel& scene, const Footprint& footprint, const RouteResult& route, double rate_hz) {
  json j;
  j["format"] = "tandem-route/1";
  j["scene"] = scene.name;
  j["mode"] = mode_name(route.mode);
  j["status"] = route_status_name(route.status);
  j["message"] = route.message;
  j["start"] = pose(route.start);
  j["goal"] = pose(route.goal);
  j["goal_requested"] = pose(scene.task.goal);
  j["turn"] = turn_name(route.turn);
  j["variant"] = route.variant;
  j["waypoints"] = waypoints_json(route);
  j["footprint"] = footprint_json(footprint);
  j["statistics"] = statistics_json(route.stats);
  j["reference"] = route.reference ? reference_json(scene, *route.reference, rate_hz) : json(nullptr);
  return j.dump(2) + "\n";
}

std::string route_summary_json(const RouteResult& route) {
  json j;
  j["mode"] = mode_name(route.mode);
  j["status"] = route_status_name(route.status);
  j["message"] = route.message;
  j["goal"] = pose(route.goal);
  j["turn"] = turn_name(route.turn);
  j["variant"] = route.variant;
  j["waypoints"] = waypoints_json(route);
  j["statistics"] = statistics_json(route.stats);
  return j.dump();
}

void write_route_json(const SceneModel& scene, const Footprint& footprint, const RouteResult& route,
                      const std::string& file) {
  write_file_atomically(file, route_json(scene, footprint, route));
}

}  // namespace tandem
