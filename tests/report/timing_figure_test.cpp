// The re-timing's figure (fig-timing): s_dot(s) and the binding actuator per grid interval, in
// the report of a plan with timing: optimal and not in one with timing: paper; timing.json read
// back by `tandem report DIR`; and the figure of a real re-timing (paper case 2) naming the
// actuators TOPP-RA found binding.

#include <gtest/gtest.h>

#include <regex>
#include <set>

#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/report/report.hpp>
#include <tandem/timing/plan_timing.hpp>

#include "report/report_fixture.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

/// A made-up re-timing of the fixture's path: 6 grid points, three stretches (leader joint 1 at
/// its torque limit, follower wheel 1 at its velocity limit, leader joint 1 again).
std::shared_ptr<timing::TimingReport> fixture_timing() {
  auto r = std::make_shared<timing::TimingReport>();
  r->torque_split = "minimum-norm";
  r->path_time_s = 4.9;
  r->duration_s = 2.5;
  r->s = {0.0, 1.0, 2.0, 3.0, 4.0, 4.9};
  r->t_s = {0.0, 0.8, 1.3, 1.7, 2.1, 2.5};
  r->s_dot = {0.0, 1.7, 2.3, 2.4, 2.1, 0.0};
  r->s_ddot = {1.4, 0.6, 0.1, -0.3, -2.4, -2.4};
  r->binding = {"leader/u3", "follower/u1", "follower/u1", "leader/u3", "leader/u3", "leader/u3"};
  r->binding_limit = {"torque", "velocity", "velocity", "torque", "torque", "torque"};
  r->load = {0.9995, 0.9995, 0.9995, 0.9995, 0.9995, 0.9995};
  return r;
}

struct TimingFixture {
  SceneModel scene = fixture_scene();
  PlanResult result = fixture_result(scene);
};

/// The `<rect class="binding" ...>` elements: (data-actuator, data-limit, data-s0, data-s1).
std::vector<std::array<std::string, 4>> binding_rects(const std::string& html) {
  const std::regex rect(
      "<rect class=\"binding\" data-actuator=\"([^\"]*)\" data-limit=\"([^\"]*)\" data-s0=\"([^\"]*)\" "
      "data-s1=\"([^\"]*)\"");
  std::vector<std::array<std::string, 4>> out;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), rect); it != std::sregex_iterator(); ++it)
    out.push_back({(*it)[1], (*it)[2], (*it)[3], (*it)[4]});
  return out;
}

TEST(TimingFigure, AnOptimalTimingReportShowsSdotAndTheBindingActuators) {
  TimingFixture f;
  f.result.timing = fixture_timing();
  const std::string html = report_html(f.scene, f.result);
  EXPECT_EQ(count(html, "id=\"fig-timing\""), 1u);
  EXPECT_EQ(count(html, "id=\"plot-timing-sdot\""), 1u);
  EXPECT_EQ(count(html, "id=\"plot-timing-binding\""), 1u);
  // The s_dot curve is drawn through all 6 grid points (a polyline of 6 points).
  const std::string sdot = element_text(html, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" id=\"plot-timing-sdot\"");
  const std::smatch line = [&] {
    std::smatch m;
    std::regex_search(sdot, m, std::regex("<polyline class=\"series\"[^>]*points=\"([^\"]*)\"><title>s_dot"));
    return m;
  }();
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(count(line[1].str(), ","), 6u);
  // One band per stretch, with the grid's s at its ends; intervals take their first point's binding.
  const auto rects = binding_rects(html);
  ASSERT_EQ(rects.size(), 3u);
  EXPECT_EQ(rects[0], (std::array<std::string, 4>{"leader/u3", "torque", "0", "1"}));
  EXPECT_EQ(rects[1], (std::array<std::string, 4>{"follower/u1", "velocity", "1", "3"}));
  EXPECT_EQ(rects[2], (std::array<std::string, 4>{"leader/u3", "torque", "3", "4.9"}));
  // The legend names robot and actuator, the kind of limit and the share of T (0.8 + 0.8 and 0.9 of 2.5 s).
  const std::string legend = element_text(html, "<p class=\"legend\" id=\"timing-binding-legend\"");
  EXPECT_NE(legend.find("leader u3 (joint 1) (64% of T)"), std::string::npos) << legend;
  EXPECT_NE(legend.find("follower u1 (wheel 1) (velocity limit) (36% of T)"), std::string::npos) << legend;
  EXPECT_EQ(count(element_text(html, "<table class=\"pairs\" id=\"timing-binding-table\""), "<tr><td>"), 3u);
  EXPECT_NE(html.find("<th>timing</th><td>optimal (TOPP-RA, minimum-norm split)"), std::string::npos);
}

TEST(TimingFigure, APaperTimingReportHasNone) {
  const TimingFixture f;
  const std::string html = report_html(f.scene, f.result);
  for (const char* absent : {"fig-timing", "plot-timing", "class=\"binding\"", "timing-binding", "<th>timing</th>"})
    EXPECT_EQ(html.find(absent), std::string::npos) << absent;
  EXPECT_NE(html.find("id=\"fig-torques\""), std::string::npos);  // the rest is there
}

TEST(TimingFigure, TandemReportReadsTimingJsonBack) {
  TimingFixture f;
  f.result.timing = fixture_timing();
  TempDir dir("timing");
  write_trajectory_csv(f.scene, f.result, dir.file("trajectory.csv"));
  write_summary_json(f.scene, f.result, dir.file("summary.json"));
  timing::write_timing_json(f.scene, *f.result.timing, dir.file("timing.json"));
  const PlanFolder back = read_plan_folder(dir.str());
  ASSERT_TRUE(back.result.timing);
  const timing::TimingReport &a = *back.result.timing, &b = *f.result.timing;
  // timing.json's numbers are exact (shortest round-trip form).
  EXPECT_EQ(a.s, b.s);
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.s_dot, b.s_dot);
  EXPECT_EQ(a.binding, b.binding);
  EXPECT_EQ(a.binding_limit, b.binding_limit);
  EXPECT_EQ(a.load, b.load);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.torque_split, b.torque_split);
  write_report(dir.str());
  EXPECT_EQ(binding_rects(read_text(dir.file("report.html"))).size(), 3u);
}

TEST(TimingFigure, AMalformedTimingJsonNamesFileAndKey) {
  TimingFixture f;
  f.result.timing = fixture_timing();
  TempDir dir("timing_bad");
  write_trajectory_csv(f.scene, f.result, dir.file("trajectory.csv"));
  write_summary_json(f.scene, f.result, dir.file("summary.json"));
  std::string text = timing::timing_json(f.scene, *f.result.timing);
  text.replace(text.find("\"follower/u1\""), 13, "7");
  write_text(dir.file("timing.json"), text);
  try {
    read_plan_folder(dir.str());
    ADD_FAILURE() << "no error for a number among the binding names";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("timing.json"), std::string::npos) << message;
    EXPECT_NE(message.find("grid.binding[1]"), std::string::npos) << message;
  }
}

TEST(TimingFigure, PaperCase2ReportNamesTheActuatorsThatBind) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case2.yaml");
  scene.generator.reading = GainReading::kTimeScaling;
  scene.timing.mode = TimingMode::kOptimal;
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.converged && r.timing) << r.message;
  const std::string html = report_html(scene, r);
  std::set<std::string> drawn, found;
  for (const auto& rect : binding_rects(html)) drawn.insert(rect[0]);
  for (std::size_t i = 0; i + 1 < r.timing->s.size(); ++i) found.insert(r.timing->binding[i]);
  EXPECT_EQ(drawn, found);
  // The issue found several actuators binding along this path (joints of both arms, a wheel).
  EXPECT_GE(drawn.size(), 3u);
  EXPECT_TRUE(drawn.count("leader/u1") || drawn.count("leader/u2") || drawn.count("follower/u1") ||
              drawn.count("follower/u2"));
}

}  // namespace
}  // namespace tandem
