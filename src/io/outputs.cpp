#include <tandem/io/outputs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/scene_json.hpp"
#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>
#include <tandem/version.hpp>

namespace tandem {
namespace {

const char* kCoordinateNames[] = {"x", "y", "theta", "phi1", "phi2"};

std::vector<std::string> coordinate_names(const RobotModel& robot, int index) {
  std::vector<std::string> names;
  const std::string p = "r" + std::to_string(index + 1) + ".";
  for (const char* c : kCoordinateNames) names.push_back(p + c);
  for (int k = 0; k < robot.joint_count(); ++k) names.push_back(p + "q" + std::to_string(k + 1));
  return names;
}

nlohmann::ordered_json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json per_robot(const SceneModel& scene, const std::vector<Eigen::VectorXd>& values) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (size_t i = 0; i < values.size(); ++i) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (int k = 0; k < values[i].size(); ++k) list.push_back(finite_or_null(values[i][k]));
    out[scene.robots[i].name] = list;
  }
  return out;
}

}  // namespace

std::vector<std::string> trajectory_columns(const SceneModel& scene) {
  std::vector<std::string> cols = {"t"};
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const auto names = coordinate_names(robot, i);
    for (const char* suffix : {"", "_dot", "_ddot"})
      for (const auto& n : names) cols.push_back(n + suffix);
    for (int k = 0; k < robot.control_count(); ++k) cols.push_back("r" + std::to_string(i + 1) + ".u" + std::to_string(k + 1));
    cols.push_back("r" + std::to_string(i + 1) + ".w");
  }
  for (const char* c : {"w_total", "obj.x", "obj.y", "obj.phi"}) cols.push_back(c);
  return cols;
}

void write_file_atomically(const std::string& file, const std::string& text) {
  const std::filesystem::path target(file);
  const std::filesystem::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp");
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    throw_unless(static_cast<bool>(out), file + ": cannot open for writing");
    out << text;
    out.flush();
    throw_unless(static_cast<bool>(out), file + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp);
    throw Error(file + ": cannot rename the temporary file: " + ec.message());
  }
}

void write_trajectory_csv(const SceneModel& scene, const PlanResult& result, const std::string& file) {
  std::ostringstream out;
  out << std::setprecision(12);
  const auto cols = trajectory_columns(scene);
  for (size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
  out << '\n';
  for (const TrajectorySample& s : result.samples) {
    out << s.t;
    int offset = 0, offset_u = 0;
    for (int i = 0; i < scene.robot_count(); ++i) {
      const RobotModel& robot = scene.robots[i];
      const int n = robot.coordinate_count(), nu = robot.control_count();
      for (const Eigen::VectorXd* v : {&s.q, &s.qd, &s.qdd})
        for (int k = 0; k < n; ++k) out << ',' << (*v)[offset + k];
      for (int k = 0; k < nu; ++k) out << ',' << s.u[offset_u + k];
      out << ',' << s.w[i];
      offset += n;
      offset_u += nu;
    }
    out << ',' << s.w_total << ',' << s.object_pose[0] << ',' << s.object_pose[1] << ',' << s.object_pose[2] << '\n';
  }
  write_file_atomically(file, out.str());
}

std::string summary_json(const SceneModel& scene, const PlanResult& r) {
  nlohmann::ordered_json j;
  j["method"] = method_name(scene.generator.method);
  j["scene"] = scene.name;
  j["status"] = status_name(r.status);
  j["message"] = r.message;
  j["converged"] = r.converged;
  j["limits_satisfied"] = r.limits_satisfied;
  j["final_time_s"] = r.final_time_s;
  j["lambda_L"] = r.lambda_L;
  j["max_abs_torque"] = per_robot(scene, r.metrics.max_abs_torque);
  j["torque_ratio"] = per_robot(scene, r.metrics.torque_ratio);
  j["max_torque_ratio"] = r.metrics.max_torque_ratio;
  j["closed_chain_residual_max_m"] = r.metrics.closed_chain_residual_max_m;
  j["closed_chain_orientation_residual_max_rad"] = r.metrics.closed_chain_orientation_residual_max_rad;
  j["initial_closed_chain_residual_m"] = r.metrics.initial_closed_chain_residual_m;
  j["nonholonomic_residual_max"] = r.metrics.nonholonomic_residual_max;
  j["joint_limit_use_max"] = r.metrics.joint_limit_use_max;
  j["cond_E_max"] = r.metrics.cond_E_max;
  j["cond_JR_max"] = r.metrics.cond_JR_max;
  j["min_distance_m"] = finite_or_null(r.metrics.min_distance_m);
  j["steps"] = r.steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  j["compute_time_s"] = r.compute_time_s;
  j["samples"] = r.samples.size();
  nlohmann::ordered_json search = nlohmann::ordered_json::array();
  for (const auto& [lambda, ratio] : r.gain_search)
    search.push_back({{"lambda_L", lambda}, {"max_torque_ratio", finite_or_null(ratio)}});
  j["gain_search"] = search;
  j["provenance"] = {{"source_file", scene.source_file}, {"tandem_version", kVersion}};
  j["parameters"] = io::scene_to_json(scene);
  return j.dump(2) + "\n";
}

void write_summary_json(const SceneModel& scene, const PlanResult& result, const std::string& file) {
  write_file_atomically(file, summary_json(scene, result));
}

}  // namespace tandem
