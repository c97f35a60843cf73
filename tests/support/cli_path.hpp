#pragma once
// The `tandem` program a test runs: $TANDEM_TEST_CLI when it is set (the sanitized test programs
// share their objects with the release ones and run the sanitized tool: tests/CMakeLists.txt),
// else the tool built beside the tests.

#include <cstdlib>

namespace tandem::test {

inline const char* cli_path() {
  const char* chosen = std::getenv("TANDEM_TEST_CLI");
  return chosen != nullptr && *chosen != '\0' ? chosen : TANDEM_CLI_PATH;
}

}  // namespace tandem::test
