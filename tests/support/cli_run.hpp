#pragma once
// Running the built `tandem` program from a test: its exit code and stderr, the bundled scenes,
// fresh output folders. Names are unique per test process (ctest runs each test case as a
// process of its own, so parallel runs do not share files).

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_path.hpp"

namespace tandem::test {

struct CliRun {
  int exit_code;
  std::string err;
};

/// `tandem ARGS` with stdout discarded.
inline CliRun run_cli(const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path err = fs::temp_directory_path() / ("tandem_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(tandem::test::cli_path()) + " " + args + " 2>" + err.string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {WEXITSTATUS(status), s.str()};
}

/// A bundled scene file.
inline std::string scene_path(const char* name) { return std::string(TANDEM_SOURCE_DIR) + "/scenes/" + name; }

/// An empty (removed) folder name of this process in the temp folder.
inline std::filesystem::path fresh_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("tandem_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace tandem::test
