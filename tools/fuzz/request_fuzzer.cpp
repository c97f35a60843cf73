// libFuzzer target for the service's request parsing: any POST /v1/plans body (JSON text) must
// either become a plan request or raise service::RequestError with a 4xx status (never crash,
// hang, leak, hit undefined behaviour, or throw anything else, which the service would answer
// with a 500). The scene root is a scratch copy of the bundled scenes and meshes, so that named
// scenes, inline scenes and their mesh and map files are all reached. Built by
// tools/fuzz/CMakeLists.txt with clang, -fsanitize=fuzzer,address,undefined.
//
// Seeds: tools/fuzz/requests (run on a scratch copy, as tools/test-all.sh does):
//   corpus=$(mktemp -d) && cp tools/fuzz/requests/* "$corpus"/
//   build-fuzz/request_fuzzer -max_total_time=60 -rss_limit_mb=4096 "$corpus"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "service/plan_request.hpp"
#include "service/request_error.hpp"
#include "service/scene_root.hpp"

namespace {

namespace fs = std::filesystem;

const tandem::service::SceneRoot* g_root = nullptr;

/// root/scenes (the bundled scenes) and root/meshes, as a repository checkout has them.
std::string make_scene_root() {
  const fs::path root = fs::temp_directory_path() / ("tandem-request-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  fs::copy(fs::path(TANDEM_SOURCE_DIR) / "scenes", root / "scenes", fs::copy_options::recursive);
  fs::copy(fs::path(TANDEM_SOURCE_DIR) / "meshes", root / "meshes", fs::copy_options::recursive);
  std::atexit([] {
    std::error_code ignored;
    fs::remove_all(fs::temp_directory_path() / ("tandem-request-fuzz-" + std::to_string(::getpid())), ignored);
  });
  return root.string();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string root = make_scene_root();
  static const tandem::service::SceneRoot scene_root(root + "/scenes", {root + "/meshes"});
  g_root = &scene_root;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  try {
    tandem::service::parse_plan_request(body, *g_root);
  } catch (const tandem::service::RequestError& e) {
    if (e.status() < 400 || e.status() >= 500) {
      std::fprintf(stderr, "request refused with status %d: %s\n", e.status(), e.what());
      std::abort();
    }
  }
  return 0;
}
