#pragma once
// A synthetic plan output folder (trajectory.csv, summary.json, clearance.*) for the report
// tests: two robots with three joints, torque limits, a box and a cylinder obstacle.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tandem::testing {

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("tandem_report_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string str() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::string& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

inline std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json geometry_box(double x, double y, double z, double ox = 0, double oy = 0, double oz = 0) {
  return {{"type", "box"}, {"size_m", {x, y, z}}, {"origin_xyz_m", {ox, oy, oz}}};
}

inline nlohmann::json robot_json(const std::string& name, bool torque_limits) {
  const double pi = 3.14159265358979323846;
  nlohmann::json links = nlohmann::json::array();
  const double lengths[] = {0.5, 0.5, 0.3};
  const double limits[] = {2 * pi / 5, pi / 3, pi / 3};
  for (int k = 0; k < 3; ++k)
    links.push_back({{"length_m", lengths[k]},
                     {"limits_rad", {-limits[k], limits[k]}},
                     {"geometry", geometry_box(lengths[k], 0.06, 0.06, lengths[k] / 2)}});
  nlohmann::json robot = {{"name", name},
                          {"platform", {{"geometry", geometry_box(0.5, 0.5, 0.3, 0, 0, 0.15)}}},
                          {"arm", {{"base_offset_m", 0.3}, {"plane_height_m", 0.5}, {"links", links}}},
                          {"torque_limits_Nm", nlohmann::json::array()}};
  if (torque_limits) robot["torque_limits_Nm"] = {5.0, 5.0, 1.0, 1.0, 1.0};
  return robot;
}

inline nlohmann::json summary_json(bool torque_limits = true) {
  nlohmann::json obstacles = nlohmann::json::array();
  obstacles.push_back({{"name", "crate"}, {"geometry", geometry_box(0.6, 0.4, 1.0, 2.5, -0.5, 0.5)}});
  obstacles.push_back({{"name", "pillar"},
                       {"geometry", {{"type", "cylinder"}, {"radius_m", 0.2}, {"length_m", 2.0}, {"origin_xyz_m", {4.5, 0.0, 1.0}}}}});
  return {{"status", "converged"},
          {"message", "stop criterion (eq. 78) met"},
          {"scene", "report-fixture"},
          {"method", "leader-follower"},
          {"converged", true},
          {"limits_satisfied", true},
          {"final_time_s", 4.9},
          {"lambda_L", 1.0},
          {"max_torque_ratio", 0.75},
          {"closed_chain_residual_max_m", 1e-10},
          {"nonholonomic_residual_max", 1e-9},
          {"parameters",
           {{"name", "report-fixture"},
            {"robots", {robot_json("leader", torque_limits), robot_json("follower", torque_limits)}},
            {"object", {{"name", "beam"}, {"plane_height_m", 0.5}, {"geometry", geometry_box(1.69, 0.08, 0.08)}}},
            {"obstacles", obstacles},
            {"collision", {{"enabled", true}, {"delta_m", 0.05}, {"epsilon_m", 0.1}}},
            {"task", {{"goal", {4.0, 2.0, -1.5707963}}}}}}};
}

/// 50 samples of a made-up motion; `drop` removes one column from the header and rows.
inline std::string trajectory_csv(const std::string& drop = "") {
  std::vector<std::string> cols = {"t"};
  for (int i = 1; i <= 2; ++i) {
    const std::string p = "r" + std::to_string(i) + ".";
    for (const char* suffix : {"", "_dot", "_ddot"})
      for (const char* c : {"x", "y", "theta", "phi1", "phi2", "q1", "q2", "q3"}) cols.push_back(p + c + suffix);
    for (int k = 1; k <= 5; ++k) cols.push_back(p + "u" + std::to_string(k));
    cols.push_back(p + "w");
  }
  for (const char* c : {"w_total", "obj.x", "obj.y", "obj.phi"}) cols.push_back(c);
  std::ostringstream out;
  bool first = true;
  for (const auto& c : cols)
    if (c != drop) out << (first ? "" : ",") << c, first = false;
  out << "\n";
  for (int s = 0; s < 50; ++s) {
    const double t = 0.1 * s;
    first = true;
    for (const auto& c : cols) {
      if (c == drop) continue;
      double v = std::sin(0.3 * t + static_cast<double>(c.size()));
      if (c == "t") v = t;
      if (c == "r1.x" || c == "r2.x") v = 0.5 * t;
      if (c == "r1.y") v = -1.0 + 0.2 * t;
      if (c == "r2.y") v = 2.0 + 0.1 * t;
      if (c == "obj.x") v = 1.15 + 0.5 * t;
      if (c == "obj.y") v = 0.5 + 0.15 * t;
      if (c.find(".q") != std::string::npos && c.find("_") == std::string::npos) v = 0.8 * std::sin(0.5 * t);
      out << (first ? "" : ",") << v;
      first = false;
    }
    out << "\n";
  }
  return out.str();
}

inline std::string clearance_csv() {
  std::ostringstream out;
  out << "t,robot-robot,robot-object,robot-map,object-map,robot-self\n";
  for (int s = 0; s < 50; ++s) out << 0.1 * s << ',' << 1.0 + 0.01 * s << ',' << 0.2 + 0.001 * s << ",,," << 0.3 << "\n";
  return out.str();
}

inline nlohmann::json clearance_json() {
  return {{"delta_m", 0.05},
          {"epsilon_m", 0.1},
          {"min_clearance_m", 0.2},
          {"violations", 0},
          {"samples", 50},
          {"pairs",
           {{{"a", "leader.platform"}, {"b", "beam"}, {"class", "robot-object"}, {"min_distance_m", 0.2}, {"t_min_s", 0.0}, {"violations", 0}},
            {{"a", "leader.platform"}, {"b", "follower.platform"}, {"class", "robot-robot"}, {"min_distance_m", 1.0}, {"t_min_s", 0.0}, {"violations", 0}}}}};
}

/// Writes the full fixture into `dir`.
inline void write_fixture(const std::string& dir, bool torque_limits = true, bool clearance = true) {
  write_text(dir + "/summary.json", summary_json(torque_limits).dump(2));
  write_text(dir + "/trajectory.csv", trajectory_csv());
  if (clearance) {
    write_text(dir + "/clearance.csv", clearance_csv());
    write_text(dir + "/clearance.json", clearance_json().dump(2));
  }
}

inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

}  // namespace tandem::testing
