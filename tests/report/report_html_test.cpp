// The HTML generator, from the model: every figure, limits drawn, obstacles (rotated ones
// rotated) and the map slice, escaping, full-precision playback data, and tandem::Error for a
// result that does not fit the scene.

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <regex>

#include <nlohmann/json.hpp>

#include <tandem/core/error.hpp>
#include <tandem/report/report.hpp>
#include <tandem/route/route.hpp>
#include <tandem/route/route_json.hpp>

#include "report/report_fixture.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

const char* kFigureIds[] = {"id=\"fig-motion\"",         "id=\"fig-joints\"",    "id=\"fig-torques\"",
                            "id=\"fig-manipulability\"", "id=\"fig-clearance\"", "id=\"fig-playback\"",
                            "id=\"summary-table\""};

struct Fixture {
  SceneModel scene = fixture_scene();
  PlanResult result = fixture_result(scene);
  ClearanceReport clearance = fixture_clearance(scene, result);
  std::string html() const { return report_html(scene, result, &clearance); }
};

/// The points of the first `<polygon>` inside the obstacle group `name` of the motion figure, px.
std::vector<std::array<double, 2>> obstacle_polygon(const std::string& html, const std::string& name) {
  const std::size_t g = html.find("class=\"obstacle\" data-name=\"" + name + "\"");
  const std::size_t p = html.find("points=\"", g) + 8;
  std::istringstream in(html.substr(p, html.find('"', p) - p));
  std::vector<std::array<double, 2>> points;
  std::string pair;
  while (in >> pair) points.push_back({std::stod(pair.substr(0, pair.find(','))), std::stod(pair.substr(pair.find(',') + 1))});
  return points;
}

TEST(ReportHtml, HasEveryFigureAndNoExternalResource) {
  const std::string html = Fixture().html();
  for (const char* id : kFigureIds) EXPECT_NE(html.find(id), std::string::npos) << id;
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  // self-contained: no fetched resource
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  for (const char* id : {"plot-joints-r1", "plot-joints-r2", "plot-torques-r1", "plot-torques-r2", "plot-motion",
                         "plot-manipulability", "plot-clearance", "pb-svg", "pb-slider", "pb-play"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
}

TEST(ReportHtml, DrawsJointAndTorqueLimitsFromTheScene) {
  const std::string html = Fixture().html();
  // 2 robots x 3 joints x (lower, upper)
  EXPECT_EQ(count(html, "class=\"limit joint-limit\""), 12u);
  EXPECT_NE(html.find("data-value=\"1.2566371\""), std::string::npos);  // 2 pi / 5
  EXPECT_NE(html.find("data-value=\"-1.0471976\""), std::string::npos);  // -pi / 3
  // paper-case2: 2 robots x 5 controls x (+, -), u_max = [5, 5, 1, 1, 1]
  EXPECT_EQ(count(html, "class=\"limit torque-limit\""), 20u);
  EXPECT_NE(html.find("data-value=\"5\""), std::string::npos);
  EXPECT_NE(html.find("data-value=\"-1\""), std::string::npos);
  // clearance: delta and delta + epsilon of the scene
  EXPECT_EQ(count(html, "class=\"limit delta\""), 1u);
  EXPECT_NE(html.find("class=\"limit delta\" data-value=\"0.05\""), std::string::npos);
  EXPECT_NE(html.find("class=\"limit activation\" data-value=\"0.15\""), std::string::npos);
}

TEST(ReportHtml, NoTorqueLimitLinesWhenTheSceneHasNone) {
  const SceneModel scene = fixture_scene("", "paper-case1");
  const PlanResult result = fixture_result(scene);
  const std::string html = report_html(scene, result, nullptr);
  EXPECT_EQ(count(html, "torque-limit"), 0u);
  EXPECT_NE(html.find("sets no torque limits"), std::string::npos);
  EXPECT_NE(html.find("no torque limits in the scene"), std::string::npos);
}

TEST(ReportHtml, SummaryTableHasTheResultsNumbers) {
  const std::string html = Fixture().html();
  const std::size_t start = html.find("id=\"summary-table\"");
  ASSERT_NE(start, std::string::npos);
  const std::string table = html.substr(start, html.find("</table>", start) - start);
  for (const char* s : {"converged", "final time T [s]", "4.9", "peak torque ratio", "0.75", "closed-chain residual max",
                        "1e-10", "nonholonomic residual max", "min clearance [m]", "0.2", "leader-follower", "123"})
    EXPECT_NE(table.find(s), std::string::npos) << s;
  EXPECT_NE(html.find("id=\"pairs-table\""), std::string::npos);
  EXPECT_NE(html.find("<td>leader/platform</td><td>object</td><td>robot-object</td>"), std::string::npos);
}

TEST(ReportHtml, ClearanceClassesAndMissingClearance) {
  Fixture f;
  const std::string html = f.html();
  const std::size_t fig = html.find("id=\"fig-clearance\"");
  const std::string section = html.substr(fig, html.find("</section>", fig) - fig);
  EXPECT_NE(section.find("<title>robot-robot</title>"), std::string::npos);
  EXPECT_NE(section.find("<title>robot-object</title>"), std::string::npos);
  EXPECT_NE(section.find("<title>robot-self</title>"), std::string::npos);
  EXPECT_EQ(section.find("<title>robot-map</title>"), std::string::npos);

  const std::string bare = report_html(f.scene, f.result, nullptr);
  EXPECT_NE(bare.find("No clearance data"), std::string::npos);
  EXPECT_NE(bare.find("no clearance data"), std::string::npos);  // summary row
}

TEST(ReportHtml, DrawsObstaclesAsTheirOutlines) {
  const std::string html = Fixture().html();
  // each obstacle in the motion figure and in the playback
  EXPECT_EQ(count(html, "class=\"obstacle\" data-name=\"crate\""), 2u);
  EXPECT_EQ(count(html, "class=\"obstacle\" data-name=\"pillar\""), 2u);
  // the vertical cylinder is a circle, the axis-aligned box a rectangle with axis-aligned edges
  const std::size_t pillar = html.find("data-name=\"pillar\"");
  EXPECT_LT(html.find("<circle", pillar), html.find("</g>", pillar));
  const auto box = obstacle_polygon(html, "crate");
  ASSERT_EQ(box.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& a = box[k];
    const auto& b = box[(k + 1) % 4];
    EXPECT_TRUE(std::abs(a[0] - b[0]) < 1e-3 || std::abs(a[1] - b[1]) < 1e-3) << "edge " << k << " not axis-aligned";
  }
}

TEST(ReportHtml, DrawsARotatedObstacleRotated) {
  // A 0.6 x 0.4 box turned by pi/4 about z, and one tilted by pi/2 about x (its outline on the
  // ground is then 0.6 x 1.0).
  const SceneModel scene = fixture_scene(R"(obstacles:
  - name: crate
    box: {size_m: [0.6, 0.4, 1.0]}
    origin: {xyz_m: [2.5, -0.5, 0.5], rpy_rad: [0, 0, pi/4]}
  - name: tilted
    box: {size_m: [0.6, 0.4, 1.0]}
    origin: {xyz_m: [4.5, -0.5, 0.5], rpy_rad: [pi/2, 0, 0]}
)");
  const PlanResult result = fixture_result(scene);
  const std::string html = report_html(scene, result, nullptr);
  const auto box = obstacle_polygon(html, "crate");
  ASSERT_EQ(box.size(), 4u);
  // Every edge at 45 degrees in the picture (y down does not change that), lengths 0.6 and 0.4.
  std::vector<double> lengths;
  for (std::size_t k = 0; k < 4; ++k) {
    const double dx = box[(k + 1) % 4][0] - box[k][0], dy = box[(k + 1) % 4][1] - box[k][1];
    EXPECT_NEAR(std::abs(dx), std::abs(dy), 0.01) << "edge " << k;  // px, the points have 6 digits
    lengths.push_back(std::hypot(dx, dy));
  }
  std::sort(lengths.begin(), lengths.end());
  EXPECT_NEAR(lengths[0] / lengths[3], 0.4 / 0.6, 1e-4);
  const auto tilted = obstacle_polygon(html, "tilted");
  ASSERT_EQ(tilted.size(), 4u);
  const double w = std::abs(tilted[0][0] - tilted[2][0]), h = std::abs(tilted[0][1] - tilted[2][1]);
  EXPECT_NEAR(std::min(w, h) / std::max(w, h), 0.6 / 1.0, 1e-4);
}

TEST(ReportHtml, DrawsTheMapSliceInTheHeightBandOfTheBodies) {
  TempDir dir("map");
  // A 0.1 m map: three voxels in the band of the bodies (z from 0 to 0.53), one at z = 3 m, one
  // far outside the plan's region.
  octomap::OcTree tree(0.1);
  for (const auto& p : {octomap::point3d(3.05, 1.05, 0.25), octomap::point3d(3.15, 1.05, 0.25),
                        octomap::point3d(3.05, 1.05, 0.45), octomap::point3d(3.05, 1.05, 3.05),
                        octomap::point3d(80.05, 80.05, 0.25)})
    tree.updateNode(p, true);
  ASSERT_TRUE(tree.writeBinary(dir.file("map.bt")));
  const std::string map = "obstacles:\n  - name: room\n    octomap: {file: " + dir.file("map.bt") + "}\n";
  const SceneModel scene = fixture_scene(map);
  const PlanResult result = fixture_result(scene);
  const std::string html = report_html(scene, result, nullptr);
  // (3.05, 1.05) twice in the band is drawn once; both figures draw the map
  EXPECT_EQ(count(html, "<rect class=\"voxel\""), 2u * 2u);
  EXPECT_NE(html.find("class=\"map\" data-name=\"room\""), std::string::npos);
  EXPECT_NE(html.find("z in [0, 0.54] m"), std::string::npos);  // ground to the top of the arm boxes (0.5 + 0.03) and the beam (0.5 + 0.04)

  // A map turned about z: its voxels are drawn as turned squares.
  const SceneModel turned = fixture_scene(map + "    origin: {rpy_rad: [0, 0, 0.3]}\n");
  const std::string turned_html = report_html(turned, fixture_result(turned), nullptr);
  EXPECT_EQ(count(turned_html, "<rect class=\"voxel\""), 0u);
  EXPECT_EQ(count(turned_html, "<polygon class=\"voxel\""), 2u * 2u);
}

TEST(ReportHtml, EscapesNamesAndEmbedsThePlaybackDataAtFullPrecision) {
  Fixture f;
  f.scene.robots[0].name = "lead</script><b>";  // built in code: the scene parser allows no such name
  const std::string html = f.html();
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_NE(html.find("lead&lt;/script&gt;&lt;b&gt;"), std::string::npos);
  const nlohmann::json data = nlohmann::json::parse(element_text(html, "<script type=\"application/json\" id=\"pb-data\">"));
  ASSERT_EQ(data.at("t").size(), 50u);
  EXPECT_EQ(data.at("robots").size(), 2u);
  EXPECT_EQ(data.at("robots")[0].at("name"), "lead</script><b>");
  EXPECT_EQ(data.at("robots")[0].at("q").size(), 3u);
  EXPECT_EQ(data.at("robots")[1].at("l0").get<double>(), 0.3);
  EXPECT_EQ(data.at("robots")[1].at("grasp")[2].get<double>(), M_PI);
  // the samples as planned, bit for bit (robot 2's third joint: coordinate 8 + 5 + 2)
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(data.at("sample")[k].get<std::size_t>(), k);
    EXPECT_EQ(data.at("robots")[1].at("q")[2][k].get<double>(), f.result.samples[k].q[15]);
    EXPECT_EQ(data.at("robots")[0].at("th")[k].get<double>(), f.result.samples[k].q[2]);
  }
  // the beam's outline in O: the 1.69 x 0.08 box
  EXPECT_EQ(data.at("object").at("foot").size(), 4u);
}

TEST(ReportHtml, AnObjectWithoutGeometryIsDrawnAsItsSticks) {
  Fixture f;
  f.scene.object.geometry = {};
  const std::string html = f.html();
  EXPECT_EQ(count(html, "class=\"stick\""), 4u * 2u);  // 4 snapshots x 2 robots
  EXPECT_NE(html.find("\"object\":{\"foot\":[]}"), std::string::npos);
  EXPECT_NE(html.find("drawn as its virtual sticks"), std::string::npos);
}

/// A route: its waypoints (orange), the reference p_d the samples tracked (purple) and the route's
/// footprint at six reference poses; nothing of it for a plan without a found route. The same
/// drawing from a plan folder's route.json (tandem report DIR) as from the plan in memory.
TEST(ReportHtml, DrawsTheRouteTheReferenceAndTheFootprint) {
  Fixture f;
  f.scene.task.route.mode = RouteSettings::Mode::kAuto;  // trajectory.csv then has the ref.* columns
  auto route = std::make_shared<RouteResult>();
  route->status = RouteStatus::kFound;
  route->mode = RouteSettings::Mode::kAuto;
  route->waypoints = {{0, 0, 0}, {1.5, 1.0, 0.3}, {3.0, 0.5, 0.6}};
  FootprintElement disc, capsule;
  disc.body = "leader/platform";
  disc.p0_O = disc.p1_O = Eigen::Vector2d(2.3, 0.0);
  disc.radius_m = 0.35;
  capsule.body = "object";
  capsule.p0_O = Eigen::Vector2d(-0.85, 0);
  capsule.p1_O = Eigen::Vector2d(0.85, 0);
  capsule.radius_m = 0.05;
  route->footprint.elements = {disc, capsule};
  for (std::size_t k = 0; k < f.result.samples.size(); ++k)
    f.result.samples[k].reference_pose = Eigen::Vector3d(0.06 * k, 0.02 * k, 0.01 * k);
  const std::string without = f.html();
  EXPECT_EQ(count(without, "class=\"route\""), 0u);
  f.result.route = route;
  const std::string html = f.html();
  EXPECT_EQ(count(html, "class=\"route\""), 1u);
  EXPECT_EQ(count(html, "class=\"waypoint\""), 3u);
  EXPECT_EQ(count(html, "class=\"route-footprint\""), 6u);
  EXPECT_EQ(count(html, "(route footprint, r = 0.35 m)"), 6u);  // the disc at each of the six poses
  EXPECT_EQ(count(html, "(route footprint, r = 0.05 m)"), 6u);
  EXPECT_EQ(count(html, "class=\"reference\""), 1u);
  EXPECT_NE(html.find("through its 3 waypoints"), std::string::npos);
  route->status = RouteStatus::kNoRoute;
  EXPECT_EQ(count(f.html(), "class=\"route\""), 0u);

  // Through the plan folder: route.json written by the route module, read back by tandem report.
  route->status = RouteStatus::kFound;
  TempDir dir("route");
  write_trajectory_csv(f.scene, f.result, dir.file("trajectory.csv"));
  write_summary_json(f.scene, f.result, dir.file("summary.json"));
  write_text(dir.file("route.json"), route_json(f.scene, route->footprint, *route));
  write_report(dir.str());
  const std::string folder = read_text(dir.file("report.html"));
  const auto route_group = [](const std::string& h) {
    const std::size_t a = h.find("<g class=\"route\">");
    return h.substr(a, h.find("\n</g>\n", a) - a);
  };
  EXPECT_EQ(route_group(folder), route_group(html));
}

TEST(ReportHtml, ResultsThatDoNotFitTheSceneAreErrors) {
  Fixture f;
  PlanResult empty = f.result;
  empty.samples.clear();
  EXPECT_THROW(report_html(f.scene, empty, nullptr), Error);
  PlanResult short_q = f.result;
  short_q.samples[3].q.conservativeResize(10);
  try {
    report_html(f.scene, short_q, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sample 3 has 10 coordinates"), std::string::npos) << e.what();
  }
  // Without torques (another planner's trajectory) the torque figure is empty, not an error.
  PlanResult no_torques = f.result;
  for (TrajectorySample& s : no_torques.samples) s.u.resize(0);
  const std::string html = report_html(f.scene, no_torques, nullptr);
  EXPECT_NE(html.find("the trajectory has no torques"), std::string::npos);
}

}  // namespace
}  // namespace tandem
