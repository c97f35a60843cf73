#pragma once
// Inputs for the report tests, built from the model: a scene (paper-case2.yaml, with its torque
// limits, plus obstacles given as YAML), a made-up plan result (50 samples of a smooth motion)
// and a clearance report, and temporary folders.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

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

/// Two obstacles: a box `crate` and a vertical cylinder `pillar`.
inline const char* kFixtureObstacles = R"(obstacles:
  - name: crate
    box: {size_m: [0.6, 0.4, 1.0]}
    origin: {xyz_m: [2.5, -0.5, 0.5]}
  - name: pillar
    cylinder: {radius_m: 0.2, length_m: 2.0}
    origin: {xyz_m: [4.5, 0.0, 1.0]}
)";

/// scenes/<base>.yaml with `obstacles` (YAML block text, or "") inserted before its collision
/// section; relative files resolve against scenes/.
inline SceneModel fixture_scene(const std::string& obstacles = kFixtureObstacles, const std::string& base = "paper-case2") {
  const std::string dir = std::string(TANDEM_SOURCE_DIR) + "/scenes";
  std::string text = read_text(dir + "/" + base + ".yaml");
  text.insert(text.find("\ncollision:") + 1, obstacles);
  return parse_scene(text, "fixture.yaml", dir);
}

/// `count` samples, 0.1 s apart, of a made-up smooth motion from the scene's start: platforms
/// drive along x, joints swing, torques and manipulability are sines.
inline PlanResult fixture_result(const SceneModel& scene, int count = 50) {
  PlanResult r;
  r.status = PlanStatus::kConverged;
  r.message = "stop criterion (eq. 78) met";
  r.converged = r.limits_satisfied = true;
  r.final_time_s = 0.1 * (count - 1);
  r.lambda_L = 1.0;
  r.metrics.max_torque_ratio = 0.75;
  r.metrics.closed_chain_residual_max_m = 1e-10;
  r.metrics.nonholonomic_residual_max = 1e-9;
  r.steps = 123;
  for (const RobotModel& robot : scene.robots) {
    r.metrics.max_abs_torque.push_back(Eigen::VectorXd::Constant(robot.control_count(), 0.5));
    r.metrics.torque_ratio.push_back(Eigen::VectorXd::Constant(robot.control_count(), 0.1));
  }
  for (int s = 0; s < count; ++s) {
    TrajectorySample sample;
    sample.t = 0.1 * s;
    sample.q.resize(scene.coordinate_count());
    sample.u.resize(0);
    int offset = 0;
    std::vector<double> u;
    for (const RobotModel& robot : scene.robots) {
      Eigen::VectorXd q = robot.initial_q;
      q[0] += 0.5 * sample.t;
      q[2] += 0.2 * std::sin(0.3 * sample.t);
      for (int k = 0; k < robot.joint_count(); ++k) q[5 + k] += 0.3 * std::sin(0.5 * sample.t + k);
      sample.q.segment(offset, q.size()) = q;
      offset += static_cast<int>(q.size());
      for (int k = 0; k < robot.control_count(); ++k) u.push_back(0.8 * std::sin(0.3 * sample.t + k));
    }
    sample.qd = sample.qdd = Eigen::VectorXd::Zero(sample.q.size());
    sample.u = Eigen::Map<Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
    sample.w = Eigen::VectorXd::Constant(scene.robot_count(), 0.2 + 0.01 * s);
    sample.w_total = 0.04 + 0.001 * s;
    sample.object_pose = Eigen::Vector3d(1.15 + 0.05 * s, 0.5, M_PI / 2);
    r.samples.push_back(sample);
  }
  return r;
}

/// A clearance report of the fixture's samples: robot-robot, robot-object and robot-self
/// distances (the map classes have no pair).
inline ClearanceReport fixture_clearance(const SceneModel& scene, const PlanResult& result) {
  ClearanceReport c;
  c.delta_m = scene.collision.delta_m;
  c.epsilon_m = scene.collision.epsilon_m;
  c.min_clearance_m = 0.2;
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < result.samples.size(); ++s) {
    c.t.push_back(result.samples[s].t);
    c.class_min.push_back({1.0 + 0.01 * s, 0.2 + 0.001 * s, inf, inf, 0.3});
  }
  PairClearance object_pair;
  object_pair.a = {BodyId::Kind::kPlatform, 0, -1};
  object_pair.b = {BodyId::Kind::kObject, -1, -1};
  object_pair.min_distance_m = 0.2;
  PairClearance robots_pair;
  robots_pair.a = {BodyId::Kind::kPlatform, 0, -1};
  robots_pair.b = {BodyId::Kind::kPlatform, 1, -1};
  robots_pair.min_distance_m = 1.0;
  c.pairs = {robots_pair, object_pair};
  return c;
}

inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

/// The text of the first `<tag ... id="id">...</tag>` element's content, e.g. the pb-data JSON.
inline std::string element_text(const std::string& html, const std::string& open) {
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return "";
  const std::size_t start = html.find('>', a) + 1;
  const std::string tag = open.substr(1, open.find(' ') - 1);
  return html.substr(start, html.find("</" + tag + ">", start) - start);
}

}  // namespace tandem::testing
