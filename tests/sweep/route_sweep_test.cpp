// tandem sweep --route: every task planned along its own route (kept runs hold route.json), the
// mode in summary.json's options; a bad value named.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::fresh_dir;
using test::run_cli;
using test::scene_path;

TEST(RouteSweep, EveryTaskAlongItsRoute) {
  const fs::path out = fresh_dir("route_sweep");
  const CliRun r = run_cli("sweep " + scene_path("paper-case1.yaml") +
                           " --goals 2 --seed 3 --goal-region \"2 4 1 3 -pi/2 0\" --route auto --keep-runs -q --out " +
                           out.string());
  ASSERT_LE(r.exit_code, 1) << r.err;  // 1: some task did not succeed (still rows)
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["options"]["route"], "auto");
  int runs = 0;
  for (const auto& run : fs::directory_iterator(out / "runs")) {
    ++runs;
    EXPECT_TRUE(fs::exists(run.path() / "route.json")) << run.path();
    std::ifstream s(run.path() / "summary.json");
    EXPECT_EQ(nlohmann::json::parse(s)["route"]["mode"], "auto") << run.path();
  }
  EXPECT_EQ(runs, 2);
}

TEST(RouteSweep, BadRouteIsNamed) {
  const fs::path out = fresh_dir("route_sweep_bad");
  const CliRun r = run_cli("sweep " + scene_path("paper-case1.yaml") + " --goals 1 --route bent --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--route"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace tandem
