// libFuzzer target for the scene parser: any input must either parse or raise tandem::Error
// (never crash, hang, leak or hit undefined behaviour). Built by tools/fuzz/CMakeLists.txt with
// clang, -fsanitize=fuzzer,address,undefined.
//
// libFuzzer adds the inputs it finds to the corpus folder, so run it on a scratch copy of the
// seeds (tools/fuzz/corpus: regression inputs of the bugs it found; and the bundled scenes), as
// tools/test-all.sh does:
//   corpus=$(mktemp -d) && cp tools/fuzz/corpus/* scenes/*.yaml "$corpus"/
//   Short run:   build-fuzz/scene_fuzzer -max_total_time=60 -rss_limit_mb=4096 "$corpus"
//   Longer run:  build-fuzz/scene_fuzzer -max_total_time=3600 -rss_limit_mb=4096 -jobs=2 "$corpus"

#include <cstddef>
#include <cstdint>
#include <string>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    tandem::parse_scene(text, "fuzz.yaml", "/nonexistent-fuzz-root");
  } catch (const tandem::Error&) {
    // Invalid input is expected; anything else escaping is a bug and aborts the run.
  }
  return 0;
}
