#pragma once
// The whole text of a file, for tests that edit a bundled scene or read an output back.

#include <fstream>
#include <sstream>
#include <string>

namespace tandem::test {

inline std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace tandem::test
