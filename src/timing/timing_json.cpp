// timing.json: the re-timing's profile per grid point (docs/cli.md).

#include <nlohmann/json.hpp>

#include <tandem/io/outputs.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::timing {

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

}  // namespace tandem::timing
