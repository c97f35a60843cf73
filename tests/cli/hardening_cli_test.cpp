// Issue 9 at the CLI level: an absurd mesh scale is exit 2 naming the key, never an abort inside
// FCL (D1); the clearance report honours the scene's wall_time_limit_s (D4); the outputs of a
// plan are one unit: an interrupted run leaves no partial file and never files of two runs
// side by side (D8).

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include "support/cli_path.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// A folder of its own for one test, removed at the end.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("tandem_cli_hard_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

struct CliResult {
  int exit_code = -1;
  std::string err;
};

/// `tandem ARGS`, its exit code and stderr.
CliResult run_cli(const std::string& args, const fs::path& err_file) {
  const std::string command = std::string(tandem::test::cli_path()) + " " + args + " 2>" + err_file.string() + " >/dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), read_text(err_file)};
}

/// Starts `tandem ARGS` as a child process (stderr to /dev/null); returns its pid.
pid_t start_cli(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(tandem::test::cli_path())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 2);
    ::execv(tandem::test::cli_path(), argv.data());
    ::_exit(127);
  }
  return pid;
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

const fs::path kSource = TANDEM_SOURCE_DIR;

TEST(CliHardening, AHugeMeshScaleIsExitTwoNamingTheKey) {
  // D1: `tandem plan` aborted (exit 134) inside FCL after ~1000 Jacobi warnings.
  const Scratch scratch("scale");
  const std::string scene = edited(read_text(kSource / "scenes/paper-meshes.yaml"), "mesh: {file: ../meshes/pmb2/base_collision.stl}",
                                   "mesh: {file: " + (kSource / "meshes/pmb2/base_collision.stl").string() + ", scale: 1e300}");
  const fs::path file = scratch.write("huge.yaml", scene);
  const CliResult r = run_cli("plan " + file.string() + " --out " + (scratch.dir / "out").string(), scratch.dir / "err");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(file.string() + ": robots[0].platform.geometry.mesh.scale: expected a scale in [0.0001, 10000], got 1e300"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(scratch.dir / "out"));
}

TEST(CliHardening, TheClearanceReportHonoursTheWallTimeLimit) {
  // D4: a scene of 1000 boxes; its clearance report alone took ~118 s, past any limit. Since the
  // report culls its exact queries (docs/design.md, "The clearance report's culling") it takes
  // ~2 s of CPU (measured on the 2-core machine, quiet), so the limit here is 0.5 s: 4x below the
  // report, above the plan's own ~0.15 s (release; a slower build may cut the plan instead, which
  // the test accepts).
  const Scratch scratch("bounded");
  std::string obstacles = "obstacles:\n";
  for (int k = 0; k < 1000; ++k)
    obstacles += "  - {name: b" + std::to_string(k) + ", box: {size_m: [0.1, 0.1, 0.1]}, origin: {xyz_m: [" +
                 std::to_string(20 + k % 40) + ", " + std::to_string(20 + k / 40) + ", 0.05]}}\n";
  std::string scene = edited(read_text(kSource / "scenes/paper-case1.yaml"), "enabled: false", "enabled: true");
  scene = edited(scene, "\ncollision:", "\n" + obstacles + "collision:");
  scene = edited(scene, "wall_time_limit_s: 60", "wall_time_limit_s: 0.5");
  const fs::path file = scratch.write("boxes.yaml", scene);
  const Clock::time_point start = Clock::now();
  const CliResult r = run_cli("plan " + file.string() + " --out " + (scratch.dir / "out").string(), scratch.dir / "err");
  const double took_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // Either step may be the one the limit stops (the plan itself on a slow machine).
  const bool clearance_cut = r.err.find("clearance: stopped by the compute-time limit") != std::string::npos;
  const bool plan_cut = r.err.find("compute_time_limit") != std::string::npos;
  EXPECT_TRUE(clearance_cut || plan_cut) << r.err;
  EXPECT_FALSE(fs::exists(scratch.dir / "out/clearance.json"));
  EXPECT_LT(took_s, 60.0);  // a deadline, not a timing check: 0.5 s of planning plus loading
}

TEST(CliHardening, AnInterruptedPlanLeavesThePreviousOutputsWhole) {
  // D8: SIGINT/SIGTERM/SIGKILL left a partial .trajectory.csv.tmp, or a new trajectory.csv
  // beside the old summary.json and clearance.*.
  const Scratch scratch("interrupt");
  const std::string case1 = read_text(kSource / "scenes/paper-case1.yaml");
  const fs::path with_clearance = scratch.write("a.yaml", edited(case1, "enabled: false", "enabled: true"));
  const fs::path slow = scratch.write("slow.yaml", edited(case1, "max_step_s: 0.2", "max_step_s: 0.0001"));
  const fs::path out = scratch.dir / "out";
  ASSERT_EQ(run_cli("plan " + with_clearance.string() + " --report --out " + out.string() + " -q", scratch.dir / "err").exit_code, 0);
  std::ofstream(out / "notes.txt") << "mine\n";  // a file tandem does not write stays
  const std::set<std::string> before = entries(out);
  const std::string trajectory_before = read_text(out / "trajectory.csv");
  EXPECT_EQ(before, (std::set<std::string>{"clearance.csv", "clearance.json", "notes.txt", "report.html", "summary.json",
                                           "trajectory.csv"}));

  for (const int signal : {SIGINT, SIGTERM, SIGKILL}) {
    const pid_t pid = start_cli({"plan", slow.string(), "--out", out.string(), "-q"});
    std::this_thread::sleep_for(std::chrono::milliseconds(700));  // planning (the slow scene takes ~15 s)
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (signal == SIGKILL) {
      EXPECT_TRUE(WIFSIGNALED(status));
    } else {
      EXPECT_TRUE(WIFEXITED(status)) << signal;
      EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
    }
    EXPECT_EQ(entries(out), before) << "signal " << signal;
    EXPECT_EQ(read_text(out / "trajectory.csv"), trajectory_before);
  }
  // The killed run left its hidden staging folder beside `out`; the next run removes it and
  // replaces the outputs as a unit: no report.html of the first run next to the new files.
  ASSERT_EQ(run_cli("plan " + (kSource / "scenes/paper-case1.yaml").string() + " --out " + out.string() + " -q",
                    scratch.dir / "err")
                .exit_code,
            0);
  EXPECT_EQ(entries(out), (std::set<std::string>{"clearance.csv", "clearance.json", "notes.txt", "summary.json", "trajectory.csv"}));
  EXPECT_EQ(entries(scratch.dir), (std::set<std::string>{"a.yaml", "err", "out", "slow.yaml"}));
  EXPECT_EQ(read_text(out / "notes.txt"), "mine\n");
}

}  // namespace
}  // namespace tandem
