// The HTML generator: every figure, limits drawn, obstacles and map slice, escaping, playback
// data, and tandem::Error naming the file for missing or malformed inputs.

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <filesystem>

#include <tandem/core/error.hpp>
#include <tandem/report/report.hpp>

#include "report/report_fixture.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

const char* kFigureIds[] = {"id=\"fig-motion\"",         "id=\"fig-joints\"",    "id=\"fig-torques\"",
                            "id=\"fig-manipulability\"", "id=\"fig-clearance\"", "id=\"fig-playback\"",
                            "id=\"summary-table\""};

/// Runs report_html and expects an Error whose message contains every string of `parts`.
void expect_error(const std::string& dir, const std::vector<std::string>& parts) {
  try {
    report_html(dir);
    ADD_FAILURE() << "no error for " << dir;
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const std::string& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
  }
}

TEST(ReportHtml, HasEveryFigureAndNoExternalResource) {
  TempDir dir("figures");
  write_fixture(dir.str());
  const std::string html = report_html(dir.str());
  for (const char* id : kFigureIds) EXPECT_NE(html.find(id), std::string::npos) << id;
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  // self-contained: no fetched resource
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // one plot panel per robot for joints and torques
  for (const char* id : {"plot-joints-r1", "plot-joints-r2", "plot-torques-r1", "plot-torques-r2", "plot-motion",
                         "plot-manipulability", "plot-clearance", "pb-svg", "pb-slider", "pb-play"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
}

TEST(ReportHtml, DrawsJointAndTorqueLimits) {
  TempDir dir("limits");
  write_fixture(dir.str());
  const std::string html = report_html(dir.str());
  // 2 robots x 3 joints x (lower, upper)
  EXPECT_EQ(count(html, "class=\"limit joint-limit\""), 12u);
  EXPECT_NE(html.find("data-value=\"1.2566371\""), std::string::npos);  // 2 pi / 5
  EXPECT_NE(html.find("data-value=\"-1.0471976\""), std::string::npos);  // -pi / 3
  // 2 robots x 5 controls x (+, -)
  EXPECT_EQ(count(html, "class=\"limit torque-limit\""), 20u);
  EXPECT_NE(html.find("data-value=\"5\""), std::string::npos);
  EXPECT_NE(html.find("data-value=\"-1\""), std::string::npos);
  // clearance: delta and delta + epsilon
  EXPECT_EQ(count(html, "class=\"limit delta\""), 1u);
  EXPECT_NE(html.find("class=\"limit delta\" data-value=\"0.05\""), std::string::npos);
  EXPECT_NE(html.find("class=\"limit activation\" data-value=\"0.15\""), std::string::npos);
}

TEST(ReportHtml, NoTorqueLimitLinesWhenTheSceneHasNone) {
  TempDir dir("nolimits");
  write_fixture(dir.str(), /*torque_limits=*/false);
  const std::string html = report_html(dir.str());
  EXPECT_EQ(count(html, "torque-limit"), 0u);
  EXPECT_NE(html.find("sets no torque limits"), std::string::npos);
  EXPECT_NE(html.find("no torque limits in the scene"), std::string::npos);
}

TEST(ReportHtml, SummaryTableHasTheNumbers) {
  TempDir dir("summary");
  write_fixture(dir.str());
  const std::string html = report_html(dir.str());
  const std::size_t start = html.find("id=\"summary-table\"");
  ASSERT_NE(start, std::string::npos);
  const std::string table = html.substr(start, html.find("</table>", start) - start);
  for (const char* s : {"converged", "final time T [s]", "4.9", "peak torque ratio", "0.75", "closed-chain residual max",
                        "1e-10", "nonholonomic residual max", "min clearance [m]", "0.2"})
    EXPECT_NE(table.find(s), std::string::npos) << s;
  EXPECT_NE(html.find("id=\"pairs-table\""), std::string::npos);
}

TEST(ReportHtml, ClearanceClassesAndMissingClearance) {
  TempDir dir("clearance");
  write_fixture(dir.str());
  const std::string html = report_html(dir.str());
  const std::size_t fig = html.find("id=\"fig-clearance\"");
  const std::string section = html.substr(fig, html.find("</section>", fig) - fig);
  // robot-robot, robot-object and robot-self have data; the map classes are empty cells
  EXPECT_NE(section.find("<title>robot-robot</title>"), std::string::npos);
  EXPECT_NE(section.find("<title>robot-object</title>"), std::string::npos);
  EXPECT_NE(section.find("<title>robot-self</title>"), std::string::npos);
  EXPECT_EQ(section.find("<title>robot-map</title>"), std::string::npos);

  TempDir bare("noclearance");
  write_fixture(bare.str(), true, /*clearance=*/false);
  const std::string h2 = report_html(bare.str());
  EXPECT_NE(h2.find("id=\"fig-clearance\""), std::string::npos);
  EXPECT_NE(h2.find("No clearance data"), std::string::npos);
  EXPECT_NE(h2.find("no clearance data"), std::string::npos);  // summary row
}

TEST(ReportHtml, DrawsPrimitiveObstacles) {
  TempDir dir("obstacles");
  write_fixture(dir.str());
  const std::string html = report_html(dir.str());
  // each obstacle in the motion figure and in the playback
  EXPECT_EQ(count(html, "class=\"obstacle\" data-name=\"crate\""), 2u);
  EXPECT_EQ(count(html, "class=\"obstacle\" data-name=\"pillar\""), 2u);
}

TEST(ReportHtml, DrawsTheMapSliceInThePlansHeightBand) {
  TempDir dir("map");
  write_fixture(dir.str());
  // A 0.1 m map: three voxels in the band of the bodies (z from 0 to 0.53), one at z = 3 m, one
  // far outside the plan's region.
  octomap::OcTree tree(0.1);
  for (const auto& p : {octomap::point3d(3.05, 1.05, 0.25), octomap::point3d(3.15, 1.05, 0.25),
                        octomap::point3d(3.05, 1.05, 0.45), octomap::point3d(3.05, 1.05, 3.05),
                        octomap::point3d(80.05, 80.05, 0.25)})
    tree.updateNode(p, true);
  ASSERT_TRUE(tree.writeBinary(dir.file("map.bt")));
  nlohmann::json summary = summary_json();
  summary["parameters"]["obstacles"].push_back(
      {{"name", "room"}, {"octomap", {{"file", dir.file("map.bt")}, {"occupancy_threshold", 0.5}}}, {"origin_xyz_m", {0, 0, 0}}});
  write_text(dir.file("summary.json"), summary.dump());
  const std::string html = report_html(dir.str());
  // (3.05, 1.05) twice in the band is drawn once; both figures draw the map
  EXPECT_EQ(count(html, "class=\"voxel\""), 2u * 2u);
  EXPECT_NE(html.find("class=\"map\" data-name=\"room\""), std::string::npos);

  // a missing map file names the file
  summary["parameters"]["obstacles"].back()["octomap"]["file"] = dir.file("gone.bt");
  write_text(dir.file("summary.json"), summary.dump());
  expect_error(dir.str(), {"gone.bt"});
}

TEST(ReportHtml, EscapesNamesAndEmbedsParseablePlaybackData) {
  TempDir dir("escape");
  write_fixture(dir.str());
  nlohmann::json summary = summary_json();
  summary["parameters"]["robots"][0]["name"] = "lead</script><b>";
  write_text(dir.file("summary.json"), summary.dump());
  const std::string html = report_html(dir.str());
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_NE(html.find("lead&lt;/script&gt;&lt;b&gt;"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"pb-data\">";
  const std::size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  const nlohmann::json data = nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  EXPECT_EQ(data.at("t").size(), 50u);
  EXPECT_EQ(data.at("robots").size(), 2u);
  EXPECT_EQ(data.at("robots")[0].at("name"), "lead</script><b>");
  EXPECT_EQ(data.at("robots")[0].at("q").size(), 3u);
  EXPECT_DOUBLE_EQ(data.at("obj").at("len").get<double>(), 1.69);
  EXPECT_DOUBLE_EQ(data.at("robots")[1].at("l0").get<double>(), 0.3);
}

TEST(ReportHtml, BeamDefaultsTo169WithoutABoxGeometry) {
  TempDir dir("beam");
  write_fixture(dir.str());
  nlohmann::json summary = summary_json();
  summary["parameters"]["object"]["geometry"] = {{"type", "none"}};
  write_text(dir.file("summary.json"), summary.dump());
  const std::string html = report_html(dir.str());
  EXPECT_NE(html.find("\"obj\":{\"len\":1.69,"), std::string::npos);
}

TEST(ReportInputs, MissingFilesNameTheFile) {
  TempDir dir("missing");
  expect_error(dir.str(), {dir.file("summary.json"), "missing"});
  write_text(dir.file("summary.json"), summary_json().dump());
  expect_error(dir.str(), {dir.file("trajectory.csv"), "missing"});
  expect_error(dir.file("nonexistent-folder"), {"nonexistent-folder/summary.json"});
}

TEST(ReportInputs, MalformedSummaryNamesTheFileAndKey) {
  TempDir dir("badsummary");
  write_fixture(dir.str());
  write_text(dir.file("summary.json"), "{\"status\": ");
  expect_error(dir.str(), {dir.file("summary.json"), "not valid JSON"});
  write_text(dir.file("summary.json"), "[1, 2]");
  expect_error(dir.str(), {dir.file("summary.json"), "JSON object"});

  nlohmann::json s = summary_json();
  s.erase("parameters");
  write_text(dir.file("summary.json"), s.dump());
  expect_error(dir.str(), {dir.file("summary.json"), "parameters"});

  s = summary_json();
  s["parameters"]["robots"][1]["arm"]["links"][2]["length_m"] = "long";
  write_text(dir.file("summary.json"), s.dump());
  expect_error(dir.str(), {dir.file("summary.json"), "parameters.robots[1].arm.links[2].length_m", "a number"});

  s = summary_json();
  s["parameters"]["robots"][0]["torque_limits_Nm"] = {1.0, 2.0};
  write_text(dir.file("summary.json"), s.dump());
  expect_error(dir.str(), {dir.file("summary.json"), "torque_limits_Nm", "5 limits"});

  s = summary_json();
  s.erase("final_time_s");
  write_text(dir.file("summary.json"), s.dump());
  expect_error(dir.str(), {dir.file("summary.json"), "final_time_s"});
}

TEST(ReportInputs, MalformedTrajectoryNamesTheFileRowAndColumn) {
  TempDir dir("badtrajectory");
  write_fixture(dir.str());
  write_text(dir.file("trajectory.csv"), trajectory_csv("r2.q3"));
  expect_error(dir.str(), {dir.file("trajectory.csv"), "missing column 'r2.q3'"});

  std::string csv = trajectory_csv();
  const std::size_t row3 = csv.find('\n', csv.find('\n', csv.find('\n') + 1) + 1) + 1;  // start of row 4
  csv.replace(row3, csv.find(',', row3) - row3, "abc");
  write_text(dir.file("trajectory.csv"), csv);
  expect_error(dir.str(), {dir.file("trajectory.csv"), "row 4", "column 't'", "'abc'"});

  write_text(dir.file("trajectory.csv"), trajectory_csv() + "1,2,3\n");
  expect_error(dir.str(), {dir.file("trajectory.csv"), "row 52", "cells"});

  const std::string header = trajectory_csv().substr(0, trajectory_csv().find('\n') + 1);
  write_text(dir.file("trajectory.csv"), header);
  expect_error(dir.str(), {dir.file("trajectory.csv"), "no data rows"});

  write_text(dir.file("trajectory.csv"), "");
  expect_error(dir.str(), {dir.file("trajectory.csv"), "empty"});
}

TEST(ReportInputs, MalformedClearanceNamesTheFile) {
  TempDir dir("badclearance");
  write_fixture(dir.str());
  write_text(dir.file("clearance.csv"), "t,robot-robot,robot-wall\n0,1,2\n");
  expect_error(dir.str(), {dir.file("clearance.csv"), "unknown pair class 'robot-wall'"});
  write_text(dir.file("clearance.csv"), "t,robot-robot\n0,x\n");
  expect_error(dir.str(), {dir.file("clearance.csv"), "row 2", "robot-robot", "'x'"});
  write_text(dir.file("clearance.csv"), clearance_csv());
  write_text(dir.file("clearance.json"), "{ nope");
  expect_error(dir.str(), {dir.file("clearance.json"), "not valid JSON"});
  nlohmann::json c = clearance_json();
  c["delta_m"] = "small";
  write_text(dir.file("clearance.json"), c.dump());
  expect_error(dir.str(), {dir.file("clearance.json"), "delta_m"});
}

TEST(WriteReport, WritesReportHtmlWholeAndNamesUnwritableFiles) {
  TempDir dir("write");
  write_fixture(dir.str());
  write_report(dir.str());
  const std::string html = read_text(dir.file("report.html"));
  EXPECT_EQ(html, report_html(dir.str()));
  for (const auto& entry : std::filesystem::directory_iterator(dir.str()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  // a malformed input leaves the previous report untouched
  write_text(dir.file("trajectory.csv"), "t\n");
  EXPECT_THROW(write_report(dir.str()), Error);
  EXPECT_EQ(read_text(dir.file("report.html")), html);
}

}  // namespace
}  // namespace tandem
