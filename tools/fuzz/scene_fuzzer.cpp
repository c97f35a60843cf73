// libFuzzer target for the scene parser: any input must either parse or raise tandem::Error
// (never crash, hang, leak or hit undefined behaviour). Built by tools/fuzz/CMakeLists.txt with
// clang, -fsanitize=fuzzer,address,undefined.
//
// Short run:              build-fuzz/scene_fuzzer -max_total_time=60 tools/fuzz/corpus
// Longer run:            build-fuzz/scene_fuzzer -max_total_time=3600 -jobs=2 tools/fuzz/corpus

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
