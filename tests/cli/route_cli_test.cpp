// tandem plan --route: route.json in the plan's folder, the ref.* columns and the summary's route
// section with a route; none of them in straight mode; bad values named.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_run.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::fresh_dir;
using test::run_cli;
using test::scene_path;

std::string header_of(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  return line;
}

nlohmann::json json_of(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Paper case 1 in the open field: route auto is the straight motion timed under the reference
// limits (12.6 s); the plan tracks it and writes route.json beside its other outputs.
TEST(RouteCli, PlanWithRouteAutoWritesRouteJson) {
  const fs::path out = fresh_dir("route_auto");
  const CliRun r = run_cli("plan " + scene_path("paper-case1.yaml") + " --route auto --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("route (auto)"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(out / "route.json"));
  const nlohmann::json route = json_of(out / "route.json");
  EXPECT_EQ(route["format"], "tandem-route/1");
  EXPECT_EQ(route["status"], "found");
  EXPECT_TRUE(route["reference"].is_object());
  EXPECT_TRUE(ends_with(header_of(out / "trajectory.csv"), ",obj.phi,ref.x,ref.y,ref.phi"));
  const nlohmann::json summary = json_of(out / "summary.json");
  EXPECT_EQ(summary["status"], "converged");
  EXPECT_EQ(summary["route"]["mode"], "auto");
  EXPECT_EQ(summary["route"]["status"], "found");
  EXPECT_EQ(summary["parameters"]["task"]["route"]["mode"], "auto");  // the echo holds the override
  EXPECT_NEAR(summary["final_time_s"].get<double>(), summary["route"]["statistics"]["reference_duration_s"].get<double>(),
              1.0);  // stops once the reference has arrived (within a second of settling)
}

TEST(RouteCli, StraightWritesNoRoute) {
  const fs::path out = fresh_dir("route_straight");
  const CliRun r = run_cli("plan " + scene_path("paper-case1.yaml") + " --route straight -q --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "route.json"));
  EXPECT_TRUE(ends_with(header_of(out / "trajectory.csv"), ",obj.x,obj.y,obj.phi"));
  EXPECT_EQ(json_of(out / "summary.json")["route"], nlohmann::json({{"mode", "straight"}}));
}

TEST(RouteCli, BadRouteValuesAreNamed) {
  const fs::path out = fresh_dir("route_bad");
  const CliRun unknown = run_cli("plan " + scene_path("paper-case1.yaml") + " --route sideways --out " + out.string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--route"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("sideways"), std::string::npos) << unknown.err;
  const CliRun none = run_cli("plan " + scene_path("paper-case1.yaml") + " --route waypoints --out " + out.string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("paper-case1.yaml"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("task.route.waypoints is empty"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace tandem
