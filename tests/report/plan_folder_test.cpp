// `tandem report DIR` reads a plan folder back into the model: the scene from summary.json's
// echo, the result from its numbers and trajectory.csv, the clearance report from clearance.*;
// and tandem::Error naming the file (key path, row, column) for missing or malformed inputs.
//
// Tolerances: trajectory.csv and clearance.csv carry 12 and 10 significant digits, so the
// samples read back agree with the written ones to 1e-11 relative (5e-12 rounding, with margin);
// summary.json and clearance.json numbers are exact (shortest round-trip form).

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/report/report.hpp>

#include "support/scene_compare.hpp"
#include "report/report_fixture.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

/// Writes the fixture's outputs into `dir` as `tandem plan` does.
struct PlanDir {
  TempDir dir{"folder"};
  SceneModel scene = fixture_scene();
  PlanResult result = fixture_result(scene);
  ClearanceReport clearance = fixture_clearance(scene, result);
  PlanDir() {
    write_trajectory_csv(scene, result, dir.file("trajectory.csv"));
    write_summary_json(scene, result, dir.file("summary.json"));
    write_clearance(scene, clearance, dir.str());
  }
};

/// read_plan_folder(dir) throws an Error whose message contains every string of `parts`.
void expect_error(const std::string& dir, const std::vector<std::string>& parts) {
  try {
    read_plan_folder(dir);
    ADD_FAILURE() << "no error for " << dir;
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const std::string& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
  }
}

TEST(PlanFolder, ReadsBackTheSceneTheResultAndTheClearance) {
  PlanDir p;
  const PlanFolder back = read_plan_folder(p.dir.str());
  const std::vector<std::string> diff = scene_differences(p.scene, back.scene);
  EXPECT_TRUE(diff.empty()) << diff.front();
  EXPECT_EQ(back.scene.source_file, "fixture.yaml");  // provenance
  EXPECT_EQ(back.result.status, p.result.status);
  EXPECT_EQ(back.result.message, p.result.message);
  EXPECT_EQ(back.result.final_time_s, p.result.final_time_s);
  EXPECT_EQ(back.result.steps, p.result.steps);
  EXPECT_EQ(back.result.metrics.max_torque_ratio, p.result.metrics.max_torque_ratio);
  EXPECT_EQ(back.result.metrics.max_abs_torque[1], p.result.metrics.max_abs_torque[1]);
  ASSERT_EQ(back.result.samples.size(), p.result.samples.size());
  for (std::size_t k = 0; k < back.result.samples.size(); ++k) {
    const TrajectorySample &a = back.result.samples[k], &b = p.result.samples[k];
    EXPECT_TRUE(a.q.isApprox(b.q, 1e-11)) << k;
    ASSERT_EQ(a.u.size(), b.u.size());
    EXPECT_TRUE(a.u.isApprox(b.u, 1e-11)) << k;
    EXPECT_TRUE(a.w.isApprox(b.w, 1e-11)) << k;
    EXPECT_NEAR(a.w_total, b.w_total, 1e-11);
    EXPECT_TRUE(a.object_pose.isApprox(b.object_pose, 1e-11)) << k;
  }
  ASSERT_TRUE(back.clearance);
  EXPECT_EQ(back.clearance->delta_m, p.clearance.delta_m);
  EXPECT_EQ(back.clearance->min_clearance_m, p.clearance.min_clearance_m);
  ASSERT_EQ(back.clearance->pairs.size(), 2u);
  EXPECT_EQ(back.clearance->pairs[1].a, p.clearance.pairs[1].a);
  EXPECT_EQ(back.clearance->pairs[1].b, p.clearance.pairs[1].b);
  ASSERT_EQ(back.clearance->class_min.size(), p.clearance.class_min.size());
  EXPECT_EQ(back.clearance->class_min[7][2], std::numeric_limits<double>::infinity());
  EXPECT_NEAR(back.clearance->class_min[7][0], p.clearance.class_min[7][0], 1e-9);
  // the report of the folder is the report of the model
  const std::string html = report_html(back.scene, back.result, &*back.clearance);
  EXPECT_NE(html.find("class=\"obstacle\" data-name=\"crate\""), std::string::npos);
}

TEST(PlanFolder, ClearanceIsOptionalButBothFilesOrNeither) {
  PlanDir p;
  std::filesystem::remove(p.dir.file("clearance.json"));
  expect_error(p.dir.str(), {p.dir.file("clearance.json"), "missing", "both or neither"});
  std::filesystem::remove(p.dir.file("clearance.csv"));
  EXPECT_FALSE(read_plan_folder(p.dir.str()).clearance);
}

TEST(PlanFolder, MissingFilesNameTheFile) {
  TempDir dir("missing");
  expect_error(dir.str(), {dir.file("summary.json"), "missing"});
  PlanDir p;
  std::filesystem::remove(p.dir.file("trajectory.csv"));
  expect_error(p.dir.str(), {p.dir.file("trajectory.csv"), "missing"});
  expect_error(dir.file("nonexistent-folder"), {"nonexistent-folder/summary.json"});
}

TEST(PlanFolder, MalformedSummaryNamesTheFileAndKey) {
  PlanDir p;
  const std::string file = p.dir.file("summary.json");
  const nlohmann::json good = nlohmann::json::parse(read_text(file));
  write_text(file, "{\"status\": ");
  expect_error(p.dir.str(), {file, "not valid JSON"});
  write_text(file, "[1, 2]");
  expect_error(p.dir.str(), {file, "JSON object"});

  nlohmann::json s = good;
  s.erase("parameters");
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file, "parameters", "missing"});

  // The echo goes through the scene parser: its messages name the summary and the key path.
  s = good;
  s["parameters"]["robots"][1]["arm"]["links"][2]["length_m"] = -0.5;
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file + ": parameters: robots[1].arm.links[2].length_m", "expected a size", "-0.5"});
  s = good;
  s["parameters"]["robots"][0]["torque_limits_Nm"] = {1.0, 2.0};
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file + ": parameters: robots[0].torque_limits_Nm", "2 wheels, then 3 joints"});
  s = good;
  s["parameters"]["generator"]["stop"]["time_limit"] = 3;  // an unknown key: the echo is strict too
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file + ": parameters: generator.stop", "time_limit"});

  s = good;
  s.erase("final_time_s");
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file, "final_time_s", "missing"});
  s = good;
  s["status"] = "great";
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file, "status", "one of converged, singular"});
  s = good;
  s["max_abs_torque"]["follower"][4] = "x";
  write_text(file, s.dump());
  expect_error(p.dir.str(), {file, "max_abs_torque.follower[4]", "a number or null"});
}

TEST(PlanFolder, MalformedTrajectoryNamesTheFileRowAndColumn) {
  PlanDir p;
  const std::string file = p.dir.file("trajectory.csv");
  const std::string good = read_text(file);
  std::string header = good.substr(0, good.find('\n'));
  write_text(file, header.substr(0, header.find(",r2.q3,")) + "\n");
  expect_error(p.dir.str(), {file, "missing required column"});

  std::string csv = good;
  const std::size_t row4 = csv.find('\n', csv.find('\n', csv.find('\n') + 1) + 1) + 1;
  csv.replace(row4, csv.find(',', row4) - row4, "abc");
  write_text(file, csv);
  expect_error(p.dir.str(), {file, "row 4", "column 't'", "'abc'"});

  write_text(file, good + "1,2,3\n");
  expect_error(p.dir.str(), {file, "row 52", "cells"});
  write_text(file, header + "\n");
  expect_error(p.dir.str(), {file, "no samples"});
  write_text(file, "");
  expect_error(p.dir.str(), {file, "empty"});
}

TEST(PlanFolder, MalformedClearanceNamesTheFile) {
  PlanDir p;
  const std::string csv = p.dir.file("clearance.csv"), json = p.dir.file("clearance.json");
  const std::string good_csv = read_text(csv), good_json = read_text(json);
  write_text(csv, "t,robot-robot,robot-wall\n0,1,2\n");
  expect_error(p.dir.str(), {csv, "header", "robot-wall"});
  write_text(csv, good_csv.substr(0, good_csv.find('\n')) + "\n0,x,,,,\n");
  expect_error(p.dir.str(), {csv, "row 2", "robot-robot", "'x'"});
  write_text(csv, good_csv);
  write_text(json, "{ nope");
  expect_error(p.dir.str(), {json, "not valid JSON"});
  nlohmann::json c = nlohmann::json::parse(good_json);
  c["delta_m"] = "small";
  write_text(json, c.dump());
  expect_error(p.dir.str(), {json, "delta_m", "a number"});
  c = nlohmann::json::parse(good_json);
  c["pairs"][0]["b"] = "obstacle:ghost";
  write_text(json, c.dump());
  expect_error(p.dir.str(), {json, "pairs[0].b", "a body with collision geometry"});
}

TEST(WriteReport, WritesReportHtmlWholeAndLeavesItWhenAnInputIsBad) {
  PlanDir p;
  write_report(p.dir.str());
  const std::string html = read_text(p.dir.file("report.html"));
  EXPECT_NE(html.find("id=\"fig-playback\""), std::string::npos);
  for (const auto& entry : std::filesystem::directory_iterator(p.dir.str()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  write_text(p.dir.file("trajectory.csv"), "t\n");
  EXPECT_THROW(write_report(p.dir.str()), Error);
  EXPECT_EQ(read_text(p.dir.file("report.html")), html);
}

}  // namespace
}  // namespace tandem
