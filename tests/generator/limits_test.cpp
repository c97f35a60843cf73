// The generators' size limits (src/generator/limits.hpp) are checked when a scene is loaded and
// when a plan starts, with a message naming the method, the robots and the limit; a scene
// beyond them is invalid input (exit 2), never an internal error in the middle of a plan.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_path.hpp"
#include "generator/limits.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

namespace fs = std::filesystem;

/// paper-case1.yaml with `extra` more copies of its follower (follower2, follower3, ...) and
/// the given method: 3-link robots, 4 cooperative-manipulability variables each.
std::string scene_with_robots(int extra, const std::string& method) {
  std::ifstream in(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const size_t begin = text.find("  - name: follower"), end = text.find("\nobject:");
  const std::string follower = text.substr(begin, end - begin + 1);
  std::string copies;
  for (int k = 2; k < 2 + extra; ++k) {
    std::string copy = follower;
    copy.replace(0, std::string("  - name: follower").size(), "  - name: follower" + std::to_string(k));
    copies += copy;
  }
  text.insert(end + 1, copies);
  const std::string method_line = "  method: leader-follower";
  text.replace(text.find(method_line), method_line.size(), "  method: " + method);
  return text;
}

SceneModel parse(int extra, const std::string& method) {
  return parse_scene(scene_with_robots(extra, method), "many-robots.yaml", std::string(TANDEM_SOURCE_DIR) + "/scenes");
}

TEST(GeneratorLimits, CentralizedWithinTheLimitsLoads) {
  // 6 robots of 3 links: 6 x 4 = 24 manipulability variables, 48 coordinates.
  EXPECT_NO_THROW(parse(4, "centralized"));
}

TEST(GeneratorLimits, CentralizedBeyondTheJetLimitIsRefusedAtLoadNamingIt) {
  // 7 robots of 3 links: 28 manipulability variables > 24.
  try {
    parse(5, "centralized");
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("many-robots.yaml: generator.method: centralized supports at most 24"), std::string::npos) << m;
    EXPECT_NE(m.find("needs 28"), std::string::npos) << m;
    EXPECT_NE(m.find("follower6 (3 links)"), std::string::npos) << m;
  }
}

TEST(GeneratorLimits, LeaderFollowerHasNoStackedLimit) { EXPECT_NO_THROW(parse(5, "leader-follower")); }

TEST(GeneratorLimits, AMethodOverrideIsCheckedBeforeThePlan) {
  SceneModel scene = parse(5, "leader-follower");
  scene.generator.method = Method::kCentralized;
  EXPECT_THROW(gen::check_generator_limits(scene), Error);
  EXPECT_THROW(plan(scene), Error);
}

TEST(GeneratorLimits, TheCliRefusesAnOverrideBeyondTheLimitWithExitTwo) {
  const fs::path file = fs::temp_directory_path() / ("tandem_limits_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << scene_with_robots(5, "leader-follower");
  const fs::path err = file.string() + ".err";
  const std::string cmd = std::string(tandem::test::cli_path()) + " plan " + file.string() + " --method centralized --quiet --out " +
                          (fs::temp_directory_path() / "tandem_limits_out").string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::stringstream text;
  text << std::ifstream(err).rdbuf();
  EXPECT_NE(text.str().find("supports at most 24 cooperative-manipulability variables"), std::string::npos)
      << text.str();
  fs::remove(file);
  fs::remove(err);
}

}  // namespace
}  // namespace tandem
