#pragma once
// The repository's root, where the tests find the bundled scenes, meshes and maps.

#include <string>

namespace tandem::test {

inline const std::string kSourceDir = TANDEM_SOURCE_DIR;

}  // namespace tandem::test
