// `tandem sweep` end to end: the same rows whatever --jobs is, a row equal to what `tandem plan`
// gives for the task (open field and a map), kept runs, progress, and bad options (exit 2, the
// message names the option and the value, nothing written).

#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include <tandem/io/scene.hpp>

#include "support/cli_run.hpp"
#include <tandem/sweep/sweep.hpp>

namespace tandem::sweep {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::fresh_dir;
using test::run_cli;
using test::scene_path;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& file) { return nlohmann::json::parse(read(file)); }

/// sweep.csv as rows of column -> text (RFC 4180 quotes undone).
std::vector<std::map<std::string, std::string>> read_rows(const fs::path& file) {
  const std::string text = read(file);
  std::vector<std::vector<std::string>> records(1);
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted && c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += text[++i];
    else if (c == '"') quoted = !quoted;
    else if (!quoted && c == ',') records.back().push_back(std::exchange(cell, ""));
    else if (!quoted && c == '\n') {
      records.back().push_back(std::exchange(cell, ""));
      records.emplace_back();
    } else cell += c;
  }
  records.pop_back();  // after the last line break
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t r = 1; r < records.size(); ++r) {
    EXPECT_EQ(records[r].size(), records[0].size()) << "row " << r;
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < records[0].size() && c < records[r].size(); ++c) row[records[0][c]] = records[r][c];
    rows.push_back(row);
  }
  return rows;
}

double num(const std::string& text) { return std::stod(text); }

std::string exact(double v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

/// A copy of scene `name` with each (from, to) replaced once, written to a temporary file;
/// relative mesh and map paths made absolute so that the copy loads from anywhere.
fs::path edited_scene(const char* name, const std::vector<std::pair<std::string, std::string>>& edits,
                      const std::string& tag, const std::string& appended = "") {
  std::string text = read(scene_path(name)) + appended;
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  for (size_t at; (at = text.find("../meshes/")) != std::string::npos;)
    text.replace(at, 10, std::string(TANDEM_SOURCE_DIR) + "/meshes/");
  const fs::path file = fs::temp_directory_path() / ("tandem_sweep_" + tag + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << text;
  return file;
}

/// summary.json without what may differ between two runs of one task: the compute time, and
/// the scene's file name (and with `parameters` false, all echoed parameters: file paths).
nlohmann::json comparable(nlohmann::json j, bool parameters = true) {
  j.erase("compute_time_s");
  j["provenance"].erase("source_file");
  if (!parameters) j.erase("parameters");
  return j;
}

void expect_row_is_the_plan(const std::map<std::string, std::string>& row, const fs::path& plan_dir, int plan_exit) {
  const nlohmann::json s = read_json(plan_dir / "summary.json");
  EXPECT_EQ(row.at("status"), s["status"].get<std::string>());
  EXPECT_EQ(num(row.at("exit_code")), plan_exit);
  // Exact: both are the same doubles, written in round-trip form. final_time_s is the
  // generator's T; after the timing stage summary.json's final_time_s is the re-timed one.
  if (row.at("timing") == "optimal") {
    EXPECT_EQ(num(row.at("timed_final_time_s")), s["final_time_s"].get<double>());
    EXPECT_EQ(num(row.at("final_time_s")), read_json(plan_dir / "timing.json")["path_time_s"].get<double>());
  } else {
    EXPECT_EQ(row.at("timing"), "paper");
    EXPECT_EQ(row.at("timed_final_time_s"), "");
    EXPECT_EQ(num(row.at("final_time_s")), s["final_time_s"].get<double>());
  }
  EXPECT_EQ(num(row.at("max_torque_ratio")), s["max_torque_ratio"].get<double>());
  EXPECT_EQ(num(row.at("joint_limit_use_max")), s["joint_limit_use_max"].get<double>());
  EXPECT_EQ(num(row.at("cond_E_max")), s["cond_E_max"].get<double>());
  EXPECT_EQ(num(row.at("steps")), s["steps"].get<double>());
  EXPECT_EQ(row.at("method"), s["method"].get<std::string>());
  if (fs::exists(plan_dir / "clearance.json")) {
    const nlohmann::json c = read_json(plan_dir / "clearance.json");
    EXPECT_EQ(num(row.at("min_clearance_m")), c["min_clearance_m"].get<double>());
    EXPECT_EQ(num(row.at("clearance_violations")), c["violations"].get<double>());
    EXPECT_EQ(row.at("clearance_ok"), c["violations"].get<long>() == 0 ? "true" : "false");
  } else {
    EXPECT_EQ(row.at("min_clearance_m"), "");
    EXPECT_EQ(row.at("clearance_ok"), "");
  }
}

const std::string kOpenField = "--goals 2 --seed 11 --goal-region \"1 5 -1 3 -pi 0\" --method both -q";

/// Paper case 1 stopped after 5 s of motion (the plans converge at ~13 s): rows with every
/// measure of a plan at a third of the compute time, for tests of what a sweep does with rows
/// rather than of how plans end.
fs::path short_case1() {
  return edited_scene("paper-case1.yaml", {{"time_limit_s: 120", "time_limit_s: 5"}}, "case1_short");
}

TEST(SweepCli, TheSameRowsWhateverJobsIs) {
  const fs::path one = fresh_dir("jobs1"), three = fresh_dir("jobs3");
  const std::string scene = short_case1().string();
  const CliRun a = run_cli("sweep " + scene + " " + kOpenField + " --jobs 1 --out " + one.string());
  const CliRun b = run_cli("sweep " + scene + " " + kOpenField + " --jobs 3 --out " + three.string());
  ASSERT_LE(a.exit_code, 1) << a.err;
  EXPECT_EQ(a.exit_code, b.exit_code) << b.err;
  auto ra = read_rows(one / "sweep.csv"), rb = read_rows(three / "sweep.csv");
  ASSERT_EQ(ra.size(), 4u);  // 2 tasks x 2 methods, in task order
  ASSERT_EQ(rb.size(), 4u);
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i]["task"], std::to_string(i / 2));
    EXPECT_EQ(ra[i]["method"], i % 2 ? "centralized" : "leader-follower");
    EXPECT_FALSE(ra[i]["compute_time_s"].empty());
    EXPECT_GT(std::stod(ra[i]["cpu_time_s"]), 0.0);
    for (auto* row : {&ra[i], &rb[i]}) {  // wall clock and CPU time: the columns that vary
      row->erase("compute_time_s");
      row->erase("cpu_time_s");
    }
    EXPECT_EQ(ra[i], rb[i]) << "row " << i;
  }
  nlohmann::json sa = read_json(one / "summary.json"), sb = read_json(three / "summary.json");
  for (auto* s : {&sa, &sb}) {
    (*s)["all"].erase("compute_time_s");
    (*s)["all"].erase("cpu_time_s");
    for (const char* by : {"methods", "timings"})
      for (auto& [name, g] : (*s)[by].items()) {
        g.erase("compute_time_s");
        g.erase("cpu_time_s");
      }
  }
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(sa["all"]["runs"], 4);
  EXPECT_EQ(sa["options"]["seed"], 11);
  EXPECT_EQ(sa["methods"]["centralized"]["runs"], 2);
  EXPECT_EQ(sa["timings"]["paper"]["runs"], 4);  // the scene's timing
  long counted = 0, succeeded = 0;
  for (auto& [status, n] : sa["all"]["status"].items()) counted += n.get<long>();
  EXPECT_EQ(counted, 4);
  EXPECT_EQ(sa["all"]["status"]["not_converged"], 4);  // stopped at 5 s of motion
  EXPECT_EQ(a.exit_code, 1);
  for (const auto& row : ra) succeeded += row.at("exit_code") == "0";
  EXPECT_EQ(sa["all"]["succeeded"], succeeded);
  EXPECT_EQ(sa["all"]["final_time_s"]["n"], succeeded);
  EXPECT_EQ(sa["all"]["timed_final_time_s"]["n"], 0);  // paper timing: no re-timed T
  // The beam and the robots have boxes: every run's clearance is checked (penalties off).
  EXPECT_EQ(sa["all"]["clearance"]["ok"].get<long>() + sa["all"]["clearance"]["violated"].get<long>(), 4);
  // Another seed draws other goals (drawing is enough to see it).
  const fs::path other = fresh_dir("seed12");
  run_cli("sweep " + scene + " --goals 1 --seed 12 --goal-region \"1 5 -1 3 -pi 0\" -q --draw-only --out " + other.string());
  const auto rc = read_rows(other / "tasks.csv");
  ASSERT_EQ(rc.size(), 1u);
  EXPECT_NE(rc[0].at("goal_x"), ra[0]["goal_x"]);
}

TEST(SweepCli, ARowIsWhatTandemPlanGivesForTheTask) {
  const fs::path out = fresh_dir("rows");
  const CliRun r = run_cli("sweep " + scene_path("paper-case1.yaml") + " --goals 1 --seed 3 --goal-region \"1 5 -1 3 -pi 0\" "
                           "--start-region \"0 2 0 1 1 2\" --method both --keep-runs -q --out " + out.string());
  ASSERT_LE(r.exit_code, 1) << r.err;
  const auto rows = read_rows(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  for (const auto& row : rows) {
    const Eigen::Vector3d start(num(row.at("start_x")), num(row.at("start_y")), num(row.at("start_phi")));
    const SceneModel placed = place_formation(scene, start);
    const auto& q1 = placed.robots[0].initial_q;
    const auto& q2 = placed.robots[1].initial_q;
    const fs::path file = edited_scene(
        "paper-case1.yaml",
        {{"x_m: 0\n      y_m: -1\n      theta_rad: 0",
          "x_m: " + exact(q1[0]) + "\n      y_m: " + exact(q1[1]) + "\n      theta_rad: " + exact(q1[2])},
         {"x_m: 0\n      y_m: 2\n      theta_rad: 0",
          "x_m: " + exact(q2[0]) + "\n      y_m: " + exact(q2[1]) + "\n      theta_rad: " + exact(q2[2])},
         {"start: [1.15, 0.5, pi/2]", "start: [" + row.at("start_x") + ", " + row.at("start_y") + ", " + row.at("start_phi") + "]"},
         {"goal: [4.0, 2.0, -pi/2]", "goal: [" + row.at("goal_x") + ", " + row.at("goal_y") + ", " + row.at("goal_phi") + "]"}},
        "case1");
    const fs::path plan_dir = fresh_dir("plan_" + row.at("method"));
    const CliRun p = run_cli("plan " + file.string() + " --method " + row.at("method") + " -q --out " + plan_dir.string());
    ASSERT_LE(p.exit_code, 1) << p.err;
    expect_row_is_the_plan(row, plan_dir, p.exit_code);
    // The kept run holds tandem plan's files: the same summary and the same trajectory, byte for byte.
    const fs::path kept = out / "runs" / ("0-" + row.at("method") + "-paper");
    EXPECT_EQ(comparable(read_json(kept / "summary.json")), comparable(read_json(plan_dir / "summary.json")));
    EXPECT_EQ(read(kept / "trajectory.csv"), read(plan_dir / "trajectory.csv"));
  }
}

TEST(SweepCli, AMapRowIsWhatTandemPlanGivesForTheTask) {
  // 10 Hz output: the exact clearance report of every sample is most of a map plan's cost.
  const std::string coarse = "output: {rate_hz: 10}\n";
  const fs::path base = edited_scene("geb079-corridor.yaml", {}, "geb079_base", coarse);
  const fs::path out = fresh_dir("map");
  const CliRun r = run_cli("sweep " + base.string() + " --goals 1 --seed 2 --free-space "
                           "--start-region \"23 23.5 0.4 0.9 3 3.3\" --goal-region \"23.5 24 0.4 0.9 3 3.3\" "
                           "--keep-runs -q --out " + out.string());
  ASSERT_LE(r.exit_code, 1) << r.err;
  const auto rows = read_rows(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 1u);
  const auto& row = rows[0];
  EXPECT_FALSE(row.at("min_clearance_m").empty());
  const SceneModel scene = load_scene(scene_path("geb079-corridor.yaml"));
  const Eigen::Vector3d start(num(row.at("start_x")), num(row.at("start_y")), num(row.at("start_phi")));
  const SceneModel placed = place_formation(scene, start);
  const auto& q1 = placed.robots[0].initial_q;
  const auto& q2 = placed.robots[1].initial_q;
  const auto xyt = [](const Eigen::VectorXd& q) {
    return "x_m: " + exact(q[0]) + ", y_m: " + exact(q[1]) + ", theta_rad: " + exact(q[2]);
  };
  const fs::path file = edited_scene(
      "geb079-corridor.yaml",
      {{"x_m: 25.7986, y_m: 0.2964, theta_rad: pi", xyt(q1)},
       {"x_m: 21.2014, y_m: 0.2964, theta_rad: 0", xyt(q2)},
       {"start: [23.5, 0.65, pi]", "start: [" + row.at("start_x") + ", " + row.at("start_y") + ", " + row.at("start_phi") + "]"},
       {"goal: [25.35, 0.65, pi]", "goal: [" + row.at("goal_x") + ", " + row.at("goal_y") + ", " + row.at("goal_phi") + "]"}},
      "geb079", coarse);
  const fs::path plan_dir = fresh_dir("plan_map");
  const CliRun p = run_cli("plan " + file.string() + " -q --out " + plan_dir.string());
  ASSERT_LE(p.exit_code, 1) << p.err;
  expect_row_is_the_plan(row, plan_dir, p.exit_code);
  const fs::path kept = out / "runs" / ("0-" + row.at("method") + "-paper");
  EXPECT_EQ(comparable(read_json(kept / "summary.json"), false), comparable(read_json(plan_dir / "summary.json"), false));
  EXPECT_EQ(read(kept / "clearance.json"), read(plan_dir / "clearance.json"));
  EXPECT_EQ(read(kept / "trajectory.csv"), read(plan_dir / "trajectory.csv"));
}

TEST(SweepCli, DrawOnlyWritesTheTasksThatASweepPlans) {
  const fs::path drawn = fresh_dir("drawn"), planned = fresh_dir("planned");
  const std::string scene = short_case1().string();
  const std::string args = "sweep " + scene + " --goals 2 --seed 4 --goal-region \"1 5 -1 3 -pi 0\" -q";
  ASSERT_EQ(run_cli(args + " --draw-only --out " + drawn.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(drawn / "sweep.csv"));
  EXPECT_FALSE(fs::exists(drawn / "summary.json"));
  const auto tasks = read_rows(drawn / "tasks.csv");
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0].at("start_x"), "");  // the scene's start
  run_cli(args + " --out " + planned.string());
  EXPECT_EQ(read(drawn / "tasks.csv"), read(planned / "tasks.csv"));
  const auto rows = read_rows(planned / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (size_t i = 0; i < rows.size(); ++i)
    for (const char* c : {"task", "seed", "attempts", "goal_x", "goal_y", "goal_phi"})
      EXPECT_EQ(tasks[i].at(c), rows[i].at(c)) << c;
  // A batch engine's share: each line of tasks.csv planned on its own (--tasks-file) gives
  // that unit's row of the whole sweep.
  const std::string text = read(drawn / "tasks.csv");
  const std::string header = text.substr(0, text.find('\n') + 1);
  std::istringstream lines(text.substr(header.size()));
  std::string line;
  for (size_t i = 0; std::getline(lines, line); ++i) {
    ASSERT_LT(i, rows.size());
    const fs::path share = fresh_dir("share" + std::to_string(i));
    fs::create_directories(share);
    std::ofstream(share / "part.csv") << header << line << "\n";
    const fs::path out = share / "out";
    const CliRun r = run_cli("sweep " + scene + " --tasks-file " + (share / "part.csv").string() +
                             " -q --out " + out.string());
    ASSERT_LE(r.exit_code, 1) << r.err;
    EXPECT_EQ(read(out / "tasks.csv"), header + line + "\n");  // the units it planned, as given
    auto one = read_rows(out / "sweep.csv");
    ASSERT_EQ(one.size(), 1u);
    auto whole = rows[i];
    for (auto* row : {&one[0], &whole}) {
      row->erase("compute_time_s");
      row->erase("cpu_time_s");
    }
    EXPECT_EQ(one[0], whole) << "unit " << i;
    EXPECT_EQ(read_json(out / "summary.json")["options"]["units"], 1);
  }
}

TEST(SweepCli, BothTimingsGiveARowEachWithTheGeneratorsTAndTheRetimedT) {
  const fs::path out = fresh_dir("timing");
  const CliRun r = run_cli("sweep " + scene_path("paper-case2.yaml") + " --goals 1 --seed 3 --goal-region \"3 4 1 2 -2 -1\" "
                           "--timing both --keep-runs -q --out " + out.string());
  ASSERT_LE(r.exit_code, 1) << r.err;
  const auto rows = read_rows(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);  // per task and method: paper, then optimal
  EXPECT_EQ(rows[0].at("timing"), "paper");
  EXPECT_EQ(rows[1].at("timing"), "optimal");
  EXPECT_EQ(rows[0].at("goal_x"), rows[1].at("goal_x"));
  // The timing stage only re-times the generator's path: the same generator run, bit for bit.
  EXPECT_EQ(rows[0].at("final_time_s"), rows[1].at("final_time_s"));
  ASSERT_EQ(rows[1].at("status"), "converged") << rows[1].at("message");
  // Paper case 2 is slowed by its constant gains (32.9 s in docs/paper-reproduction.md); the
  // time-optimal timing of the same path takes a fraction of it (4.5-9.4 s there).
  EXPECT_LT(num(rows[1].at("timed_final_time_s")), 0.5 * num(rows[1].at("final_time_s")));
  EXPECT_LE(num(rows[1].at("max_torque_ratio")), 1.0 + 1e-9);  // the stage keeps every limit
  for (const auto& row : rows) {
    const fs::path kept = out / "runs" / ("0-leader-follower-" + row.at("timing"));
    expect_row_is_the_plan(row, kept, std::stoi(row.at("exit_code")));
    EXPECT_EQ(fs::exists(kept / "timing.json"), row.at("timing") == "optimal");
  }
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["options"]["timing"], "both");
  EXPECT_EQ(s["timings"]["paper"]["runs"], 1);
  EXPECT_EQ(s["timings"]["optimal"]["runs"], 1);
  EXPECT_EQ(s["timings"]["paper"]["timed_final_time_s"]["n"], 0);
  EXPECT_EQ(s["timings"]["optimal"]["timed_final_time_s"]["n"], rows[1].at("exit_code") == "0" ? 1 : 0);
}

TEST(SweepCli, ProgressIsOneLinePerRunWithoutATerminalAndNothingWhenQuiet) {
  const fs::path out = fresh_dir("progress");
  const std::string args = "sweep " + scene_path("paper-case1.yaml") + " --goals 2 --goal-region \"3 4 1 2 -1 -1\" --out " + out.string();
  const CliRun loud = run_cli(args);
  EXPECT_NE(loud.err.find("run 1/2: task "), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find("run 2/2: task "), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find("wrote "), std::string::npos) << loud.err;
  const CliRun quiet = run_cli(args + " --quiet");
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.exit_code, loud.exit_code);
}

TEST(SweepCli, BadOptionsNameTheOptionAndTheValue) {
  const std::string scene = scene_path("paper-case1.yaml");
  const struct {
    std::string args, expected;
  } cases[] = {
      {"--goals 2 --goal-region \"1 2 3\"", "--goal-region '1 2 3'"},
      {"--goals 2 --goal-region \"0 1 0 1 0 phi\"", "'phi'"},
      {"--goals 2 --goal-region \"2 1 0 1 0 1\"", "x0 = 2 is above x1 = 1"},
      {"--goals 0 --goal-region \"0 1 0 1 0 1\"", "--goals"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --jobs 0", "--jobs"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --method sideways", "sideways"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --margin 0.1", "--margin"},
      {"--goals 2", "--goal-region / --start-region"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --max-distance 0", "--max-distance: expected a positive number, got 0"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --min-distance 3 --max-distance 2", "--min-distance 3 is above --max-distance 2"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --min-distance 5 --max-attempts 7", "--max-attempts 7"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --free-space", "no free space to draw in"},
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --timing fast", "fast"},
      // paper-case1 has no torque or velocity limit to time against.
      {"--goals 2 --goal-region \"0 1 0 1 0 1\" --timing both", "--timing optimal: "},
      {"--goal-region \"0 1 0 1 0 1\"", "--goals: the number of tasks is required (or --tasks-file)"},
      {"--goals 2 --tasks-file tasks.csv", "--tasks-file"},
      {"--tasks-file " + fresh_dir("missing").string() + ".csv", "cannot read the tasks file"},
  };
  for (const auto& c : cases) {
    const fs::path out = fresh_dir("bad");
    const CliRun r = run_cli("sweep " + scene + " " + c.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out / "sweep.csv")) << c.args;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << c.args;
  }
  const CliRun missing = run_cli("sweep scenes/none.yaml --goals 1 --goal-region \"0 1 0 1 0 1\" --out " + fresh_dir("bad").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("scenes/none.yaml"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace tandem::sweep
