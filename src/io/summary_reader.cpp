// Reads summary.json back (the inverse of summary_json in outputs.cpp): the scene from its echo,
// the result from its numbers.

#include <filesystem>

#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>

#include "io/json_access.hpp"
#include "core/numbers.hpp"

namespace tandem {
namespace {

using io_detail::JsonAt;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PlanStatus status_of(const JsonAt& value) {
  if (const std::optional<PlanStatus> status = value_named(kPlanStatusNames, value.string())) return *status;
  value.fail("one of " + joined_names(kPlanStatusNames));
}

/// `max_abs_torque` / `torque_ratio`: per robot name, per actuator (null: no limit).
std::vector<Eigen::VectorXd> per_robot(const JsonAt& summary, const std::string& key, const SceneModel& scene) {
  const JsonAt map = summary.at(key, "an object of robot names");
  std::vector<Eigen::VectorXd> values;
  for (const RobotModel& robot : scene.robots) {
    const std::vector<double> v = map.at(robot.name, "a list per actuator").numbers(robot.control_count(), kNaN);
    values.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  }
  return values;
}

void read_metrics(const JsonAt& s, const SceneModel& scene, PlanMetrics& m) {
  m.max_abs_torque = per_robot(s, "max_abs_torque", scene);
  m.torque_ratio = per_robot(s, "torque_ratio", scene);
  m.max_torque_ratio = s.at("max_torque_ratio").number();
  m.closed_chain_residual_max_m = s.at("closed_chain_residual_max_m").number();
  m.closed_chain_orientation_residual_max_rad = s.at("closed_chain_orientation_residual_max_rad").number();
  m.initial_closed_chain_residual_m = s.at("initial_closed_chain_residual_m").number();
  m.nonholonomic_residual_max = s.at("nonholonomic_residual_max").number();
  m.joint_limit_use_max = s.at("joint_limit_use_max").number();
  m.cond_E_max = s.at("cond_E_max").number();
  m.cond_JR_max = s.at("cond_JR_max").number();
  if (s.has("hessian_floor_lift_max")) m.hessian_floor_lift_max = s.at("hessian_floor_lift_max").number();
  if (s.has("min_distance_m")) m.min_distance_m = s.at("min_distance_m").number_or(kInfinity);
}

}  // namespace

PlanSummary read_summary_json(const std::string& file) {
  const nlohmann::json j = io_detail::read_json_object(file);
  const JsonAt s(j, file);
  PlanSummary out;
  const JsonAt parameters = s.at("parameters", "the scene echo (a tandem-scene/1 document)");
  if (!parameters.value().is_object()) parameters.fail("the scene echo (a tandem-scene/1 document)");
  out.scene = parse_scene(parameters.value().dump(2), file + ": parameters",
                          std::filesystem::path(file).parent_path().string());
  if (s.has("provenance")) {
    const JsonAt provenance = s.at("provenance");
    out.scene.source_file = provenance.at("source_file", "the scene file's name").string();
    out.tandem_version = provenance.at("tandem_version", "a version").string();
  }
  PlanResult& r = out.result;
  r.status = status_of(s.at("status", "a status name"));
  r.message = s.at("message", "a string").string();
  r.converged = s.at("converged", "true or false").boolean();
  r.limits_satisfied = s.at("limits_satisfied", "true or false").boolean();
  r.final_time_s = s.at("final_time_s", "a number").number();
  r.lambda_L = s.at("lambda_L", "a number").number();
  read_metrics(s, out.scene, r.metrics);
  r.steps = static_cast<long>(s.at("steps", "an integer").integer());
  r.rhs_evaluations = static_cast<long>(s.at("rhs_evaluations", "an integer").integer());
  r.compute_time_s = s.at("compute_time_s", "a number").number();
  for (const JsonAt& trial : s.at("gain_search", "a list").list())
    r.gain_search.emplace_back(trial.at("lambda_L").number(), trial.at("max_torque_ratio").number_or(kNaN));
  return out;
}

}  // namespace tandem
