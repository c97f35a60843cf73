// The scene keys of the timing stage: `timing` (a choice or a mapping) and
// `robots[i].velocity_limits_rad_s`.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>

namespace tandem {
namespace {

std::string case2_text() {
  std::ifstream in(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case2.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

SceneModel parse(const std::string& text) { return parse_scene(text, "x.yaml", TANDEM_SOURCE_DIR); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TimingScene, DefaultIsThePaperTiming) {
  const SceneModel s = parse(case2_text());
  EXPECT_EQ(s.timing.mode, TimingMode::kPaper);
  EXPECT_EQ(s.timing.torque_split, TorqueSplit::kMinimumNorm);
  EXPECT_EQ(s.robots[0].velocity_limits.size(), 0);
}

TEST(TimingScene, ScalarAndMappingForms) {
  EXPECT_EQ(parse(case2_text() + "timing: optimal\n").timing.mode, TimingMode::kOptimal);
  EXPECT_EQ(parse(case2_text() + "timing: paper\n").timing.mode, TimingMode::kPaper);
  const SceneModel s = parse(case2_text() +
                             "timing: {mode: optimal, torque_split: optimized, grid_tolerance: 1e-5, max_grid_points: 500}\n");
  EXPECT_EQ(s.timing.mode, TimingMode::kOptimal);
  EXPECT_EQ(s.timing.torque_split, TorqueSplit::kOptimized);
  EXPECT_EQ(s.timing.grid_tolerance, 1e-5);
  EXPECT_EQ(s.timing.max_grid_points, 500);
}

TEST(TimingScene, BadValuesNameTheKey) {
  EXPECT_EQ(error_of(case2_text() + "timing: fast\n"), "x.yaml: timing: expected one of paper, optimal, got fast");
  EXPECT_NE(error_of(case2_text() + "timing: {mode: optimal, torque_split: best}\n").find("timing.torque_split"),
            std::string::npos);
  EXPECT_NE(error_of(case2_text() + "timing: {grid_tolerance: 0}\n").find("timing.grid_tolerance: expected a positive number"),
            std::string::npos);
  EXPECT_NE(error_of(case2_text() + "timing: {max_grid_points: 1}\n").find("timing.max_grid_points"), std::string::npos);
  EXPECT_NE(error_of(case2_text() + "timing: {mode: optimal, grid: 3}\n").find("grid"), std::string::npos);
}

TEST(TimingScene, VelocityLimitsPerRobot) {
  std::string text = case2_text();
  const std::string anchor = "    torque_limits_Nm: [5, 5, 1, 1, 1]         # Sec. 7.3: u_max = -u_min, wheels first, then joints 1..3\n";
  ASSERT_NE(text.find(anchor), std::string::npos);
  text.replace(text.find(anchor), anchor.size(), anchor + "    velocity_limits_rad_s: [20, 20, 1.5, 2, 2.5]\n");
  const SceneModel s = parse(text);
  ASSERT_EQ(s.robots[0].velocity_limits.size(), 5);
  EXPECT_EQ(s.robots[0].velocity_limits[4], 2.5);
  EXPECT_EQ(s.robots[1].velocity_limits.size(), 0);
  std::string bad = text;
  bad.replace(bad.find("[20, 20, 1.5, 2, 2.5]"), 21, "[20, 20, 1.5, 2]");
  EXPECT_NE(error_of(bad).find("x.yaml: robots[0].velocity_limits_rad_s: expected a list of 5 positive velocity limits"),
            std::string::npos)
      << error_of(bad);
  bad = text;
  bad.replace(bad.find("[20, 20, 1.5, 2, 2.5]"), 21, "[20, 20, 1.5, 2, 0]");
  EXPECT_NE(error_of(bad).find("robots[0].velocity_limits_rad_s[4]: expected a positive number, got 0"), std::string::npos)
      << error_of(bad);
}

}  // namespace
}  // namespace tandem
