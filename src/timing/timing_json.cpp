// timing.json: the re-timing's profile per grid point (docs/cli.md), written and read back.

#include <cmath>

#include <nlohmann/json.hpp>

#include <tandem/io/outputs.hpp>
#include <tandem/timing/plan_timing.hpp>

#include "io/json_access.hpp"

namespace tandem::timing {
namespace {

using io_detail::JsonAt;

std::vector<double> number_list(const JsonAt& grid, const std::string& key, std::size_t size) {
  return grid.at(key, "a list of " + std::to_string(size) + " numbers").numbers(size);
}

std::vector<std::string> text_list(const JsonAt& grid, const std::string& key, std::size_t size) {
  std::vector<std::string> out;
  for (const JsonAt& e : grid.at(key, "a list of " + std::to_string(size) + " strings").list(size))
    out.push_back(e.string());
  return out;
}

}  // namespace

std::string timing_json(const SceneModel& scene, const TimingReport& r) {
  nlohmann::json j;
  j["format"] = "tandem-timing/1";
  j["scene"] = scene.name;
  j["timing"] = "optimal";
  j["torque_split"] = r.torque_split;
  j["path_time_s"] = r.path_time_s;
  j["duration_s"] = r.duration_s;
  j["compute_time_s"] = r.compute_time_s;
  j["grid_points"] = r.s.size();
  j["refinements"] = r.refinements;
  j["max_interior_load"] = r.max_interior_load;
  j["max_velocity_ratio"] = r.max_velocity_ratio;
  j["grid"] = {{"s", r.s},           {"t_s", r.t_s},         {"s_dot", r.s_dot}, {"s_ddot", r.s_ddot},
               {"binding", r.binding}, {"binding_limit", r.binding_limit}, {"load", r.load}};
  return j.dump(1) + "\n";
}

void write_timing_json(const SceneModel& scene, const TimingReport& report, const std::string& file) {
  write_file_atomically(file, timing_json(scene, report));
}

TimingReport read_timing_json(const std::string& file) {
  const nlohmann::json j = io_detail::read_json_object(file);
  const JsonAt top(j, file);
  const JsonAt format = top.at("format", "\"tandem-timing/1\"");
  if (format.string() != "tandem-timing/1") format.fail("\"tandem-timing/1\"");
  TimingReport r;
  r.torque_split = top.at("torque_split", "a string").string();
  r.path_time_s = top.at("path_time_s", "a number").number();
  r.duration_s = top.at("duration_s", "a number").number();
  r.compute_time_s = top.at("compute_time_s", "a number").number();
  r.refinements = static_cast<int>(top.at("refinements", "an integer").integer());
  r.max_interior_load = top.at("max_interior_load", "a number").number();
  r.max_velocity_ratio = top.at("max_velocity_ratio", "a number").number();
  const JsonAt grid = top.at("grid", "an object of per-point lists");
  const std::size_t n = grid.at("s", "a list of numbers").list().size();
  r.s = number_list(grid, "s", n);
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(r.s[k]) || (k > 0 && !(r.s[k] > r.s[k - 1])))
      grid.at("s").at(k).fail("finite numbers increasing along the list");
  r.t_s = number_list(grid, "t_s", n);
  r.s_dot = number_list(grid, "s_dot", n);
  r.s_ddot = number_list(grid, "s_ddot", n);
  r.binding = text_list(grid, "binding", n);
  r.binding_limit = text_list(grid, "binding_limit", n);
  r.load = number_list(grid, "load", n);
  return r;
}

}  // namespace tandem::timing
