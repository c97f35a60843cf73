// The tandem CLI end to end: the output contract, exit codes and bad input (the message names
// the file, the key path and the value; no partial outputs are left behind).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>

#include "support/cli_run.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::fresh_dir;
using test::run_cli;
using test::scene_path;

/// A copy of paper-case1.yaml with `from` replaced by `to` (first occurrence).
fs::path edited_scene(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(scene_path("paper-case1.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path file = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << text;
  return file;
}

TEST(Cli, PlanWritesTheOutputContract) {
  const fs::path out = fresh_dir("plan");
  const CliRun r = run_cli("plan " + scene_path("paper-case1.yaml") + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  std::ifstream csv(out / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  std::string expected;
  for (const auto& c : trajectory_columns(scene)) expected += (expected.empty() ? "" : ",") + c;
  EXPECT_EQ(header, expected);
  const auto samples = read_trajectory_csv(scene, (out / "trajectory.csv").string());
  std::ifstream js(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  for (const char* key : {"method", "status", "converged", "final_time_s", "max_abs_torque", "max_torque_ratio",
                          "closed_chain_residual_max_m", "nonholonomic_residual_max", "joint_limit_use_max",
                          "cond_E_max", "steps", "rhs_evaluations", "compute_time_s", "parameters"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "converged");
  // 100 Hz samples from t = 0 plus the final instant.
  const double T = j["final_time_s"];
  EXPECT_EQ(samples.size(), static_cast<size_t>(std::floor(T * 100.0 + 1e-9)) + 2);
  EXPECT_NEAR(samples.back().t, T, 1e-9);
  EXPECT_NEAR(samples[1].t - samples[0].t, 0.01, 1e-12);
  EXPECT_EQ(j["max_abs_torque"]["leader"].size(), 5u);
}

TEST(Cli, MalformedSceneIsAnInputErrorNamingFileKeyAndValue) {
  const fs::path scene = edited_scene("negative_link", "length_m: 0.5", "length_m: -0.5");
  const fs::path out = fresh_dir("bad");
  const CliRun r = run_cli("plan " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(scene.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("length_m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-0.5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
}

TEST(Cli, StartOutsideJointLimitsIsAnInputError) {
  const fs::path scene = edited_scene("outside", "joints_rad: [0, pi/4, pi/4]", "joints_rad: [0, 1.2, pi/4]");
  const CliRun r = run_cli("plan " + scene.string() + " --out " + fresh_dir("outside").string());
  EXPECT_EQ(r.exit_code, 2);
  // D10 (issue 9): the key the file has, not the model's `initial.q`.
  EXPECT_NE(r.err.find(scene.string() + ": robots[0].initial.joints_rad[1]: expected an angle strictly inside the joint limits"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got 1.2"), std::string::npos) << r.err;
}

TEST(Cli, SingularStartIsAnInputError) {
  // cond(EE) at the paper's start is a few hundred; a threshold of 10 declares it singular.
  const fs::path scene = edited_scene("singular", "singular_condition: 1e12", "singular_condition: 10");
  const CliRun r = run_cli("plan " + scene.string() + " --out " + fresh_dir("singular").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("singular start"), std::string::npos) << r.err;
}

TEST(Cli, NoConvergenceWithinTheTimeLimitExitsWithOne) {
  const fs::path scene = edited_scene("short", "time_limit_s: 120", "time_limit_s: 2");
  const fs::path out = fresh_dir("short");
  const CliRun r = run_cli("plan " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  std::ifstream js(out / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(js)["status"], "not_converged");
}

TEST(Cli, APlanThroughAnObstacleExitsWithOneClearanceViolated) {
  // Penalties off (as bundled) and a post on the beam's straight path: the generator converges
  // through it; the exact clearance report makes the verdict (issue 10, item 1).
  const fs::path scene = edited_scene("post", "\ncollision:",
                                      "\nobstacles:\n  - {name: post, cylinder: {radius_m: 0.1, length_m: 1.0}, "
                                      "origin: {xyz_m: [2.79, 1.36, 0.5]}}\n\ncollision:");
  {  // the scene's 60 s wall-time limit also bounds the clearance report: a loaded machine under
     // the sanitizers took 16 s for the plan and 45 s for the report (10 s of CPU in all)
    std::ifstream in(scene);
    std::stringstream text;
    text << in.rdbuf();
    std::string edited = text.str();
    edited.replace(edited.find("wall_time_limit_s: 60"), std::string("wall_time_limit_s: 60").size(), "wall_time_limit_s: 600");
    std::ofstream(scene) << edited;
  }
  const fs::path out = fresh_dir("post");
  const CliRun r = run_cli("plan " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("clearance_violated"), std::string::npos) << r.err;
  std::ifstream js(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(js);
  EXPECT_EQ(summary["status"], "clearance_violated");
  EXPECT_EQ(summary["clearance_ok"], false);
  EXPECT_TRUE(fs::exists(out / "clearance.json"));
  fs::remove_all(out);
}

TEST(Cli, HelpAndUnknownOptions) {
  EXPECT_EQ(run_cli("plan --help").exit_code, 0);
  EXPECT_EQ(run_cli("plan " + scene_path("paper-case1.yaml") + " --method sideways").exit_code, 2);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

TEST(Cli, ClearanceReportForAPlanAndForAnyTrajectoryFile) {
  const fs::path out = fresh_dir("clearance_plan");
  ASSERT_EQ(run_cli("plan " + scene_path("paper-case1.yaml") + " --out " + out.string()).exit_code, 0);
  std::ifstream js(out / "clearance.json");
  const nlohmann::json plan_report = nlohmann::json::parse(js);
  for (const char* key : {"delta_m", "epsilon_m", "min_clearance_m", "pairs"}) EXPECT_TRUE(plan_report.contains(key)) << key;
  ASSERT_FALSE(plan_report["pairs"].empty());
  for (const auto& p : plan_report["pairs"])
    for (const char* key : {"a", "b", "min_distance_m", "t_min_s", "witness_a", "witness_b", "time_below_activation_s",
                            "violations"})
      EXPECT_TRUE(p.contains(key)) << key;
  // The same report from the trajectory file alone.
  const fs::path again = fresh_dir("clearance_file");
  const CliRun r = run_cli("clearance " + scene_path("paper-case1.yaml") + " " + (out / "trajectory.csv").string() +
                           " --out " + again.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ifstream js2(again / "clearance.json");
  const nlohmann::json file_report = nlohmann::json::parse(js2);
  EXPECT_NEAR(file_report["min_clearance_m"].get<double>(), plan_report["min_clearance_m"].get<double>(), 1e-9);
  std::ifstream csv(again / "clearance.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,robot-robot,robot-object,robot-map,object-map,robot-self");
}

TEST(Cli, ClearanceRejectsAMalformedTrajectory) {
  const fs::path bad = fs::temp_directory_path() / ("bad_traj_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(bad) << "t,r1.x\n0,1\n";
  const CliRun r = run_cli("clearance " + scene_path("paper-case1.yaml") + " " + bad.string() + " --out " +
                           fresh_dir("clearance_bad").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing required column"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tandem
