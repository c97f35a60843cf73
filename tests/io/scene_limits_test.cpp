// The scene parser's size limits (docs/scene-format.md, "Limits"): a document past one is refused
// quickly, before anything is expanded or allocated for it, with a message naming the file, the
// key path and the value; the largest scene within all the limits is accepted.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>

#include "io/yaml_document.hpp"
#include "io/scene_messages.hpp"

namespace tandem {
namespace {

using test::expect_refusal;

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// Parsing any text of these tests takes milliseconds, under the sanitizers too. Without the
/// limits they run for minutes (an alias bomb standing for 9^9 nodes) or for ever while taking
/// memory (yaml-cpp 0.7's endless documents): 10 s tells the two apart on a loaded machine.
constexpr auto kDeadline = 10s;

/// The message of the tandem::Error that parse_scene throws for `text` ("(accepted)" if none).
/// A parse still running after kDeadline is the bug under test, and it may be taking memory
/// fast: the test program is ended at once instead of waiting for it.
std::string outcome_within_deadline(const std::string& text) {
  std::promise<std::string> outcome;
  std::future<std::string> message = outcome.get_future();
  std::thread parser([&text, &outcome] {
    try {
      parse_scene(text, "x.yaml", "");
      outcome.set_value("(accepted)");
    } catch (const Error& e) {
      outcome.set_value(e.what());
    } catch (...) {
      outcome.set_exception(std::current_exception());
    }
  });
  if (message.wait_for(kDeadline) != std::future_status::ready) {
    std::fprintf(stderr, "parse_scene still running after %lld s: ending the test program\n",
                 static_cast<long long>(kDeadline.count()));
    std::_Exit(EXIT_FAILURE);  // the thread cannot be stopped, and joining it would wait for ever
  }
  parser.join();
  return message.get();
}

std::string platform(bool with_geometry) {
  return std::string("{wheel_radius_m: 0.08, half_axle_m: 0.2, mass_kg: 20, inertia_zz_kgm2: 0.8, ") +
         "wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.00064, yaw_inertia_kgm2: 0.00032}" +
         (with_geometry ? ", geometry: {box: {size_m: [0.5, 0.5, 0.3]}, origin: {xyz_m: [0, 0, 0.15]}}}" : "}");
}

/// Robot `index` of a scene, in block style as the bundled scenes are written.
std::string robot(int index, int links, bool with_geometry, const std::string& platform_text) {
  const std::string box = with_geometry ? ", geometry: {box: {size_m: [0.5, 0.06, 0.06]}, origin: {xyz_m: [0.25, 0, 0]}}" : "";
  std::string text = "  - name: r" + std::to_string(index) + "\n    platform: " + platform_text +
                     "\n    arm:\n      base_offset_m: 0.3\n      links:\n";
  std::string joints;
  for (int k = 0; k < links; ++k) {
    text += "        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 0.04, limits_rad: [-1, 1]" + box + "}\n";
    joints += k ? ", 0" : "0";
  }
  return text + "    grasp: {x_m: 0.845, y_m: 0, phi_rad: 0}\n    initial: {x_m: 0, y_m: " + std::to_string(2 * index) +
         ", theta_rad: 0, joints_rad: [" + joints + "]}\n";
}

struct SceneSize {
  int robots = 1;
  int links = 1;
  int obstacles = 0;
  int pairs = 0;  ///< entries in collision.extra_pairs and in collision.skip_pairs each
  bool geometry = false;
  bool shared_platform = false;  ///< robots 1.. repeat robot 0's platform through an alias
};

/// A valid scene of the given size, with `extra` appended (more top-level keys).
std::string scene(const SceneSize& size, const std::string& extra = "") {
  std::string text = "format: tandem-scene/1\nname: limits\nrobots:\n";
  for (int i = 0; i < size.robots; ++i) {
    const std::string own = size.shared_platform ? "&platform " + platform(size.geometry) : platform(size.geometry);
    text += robot(i, size.links, size.geometry, i > 0 && size.shared_platform ? "*platform" : own);
  }
  text += "object: {mass_kg: 2, inertia_zz_kgm2: 0.476}\nobstacles:" + std::string(size.obstacles ? "\n" : " []\n");
  for (int j = 0; j < size.obstacles; ++j) {
    text += "  - {name: o" + std::to_string(j) + ", box: {size_m: [0.1, 0.1, 0.1]}, origin: {xyz_m: [" +
            std::to_string(5 + j) + ", 5, 0.05]}}\n";
  }
  text += "collision:\n";
  for (const char* list : {"extra_pairs", "skip_pairs"}) {
    text += std::string("  ") + list + ":" + (size.pairs ? "\n" : " []\n");
    for (int p = 0; p < size.pairs; ++p) text += "    - [r" + std::to_string(p % size.robots) + "/platform, obstacles]\n";
  }
  return text + "task: {goal: [1, 0, 0]}\n" + extra;
}

/// Nine levels of aliases, each nine times the last: 9^9 nodes once expanded.
std::string billion_laughs() {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) text += (k ? ", *a" : "*a") + std::to_string(level - 1);
    text += "]\n";
  }
  return text;
}

std::string nested_lists(int levels) { return std::string(levels, '[') + std::string(levels, ']'); }

TEST(SceneLimits, TheTestScenesAreValid) {
  EXPECT_EQ(outcome_within_deadline(scene({})), "(accepted)");
  EXPECT_EQ(outcome_within_deadline(scene({.robots = 2, .links = 3, .obstacles = 2, .pairs = 2, .geometry = true})),
            "(accepted)");
}

TEST(SceneLimits, AliasesWithinTheLimitsStillWork) {
  // Aliases are counted, not refused: a part written once and repeated is fine.
  const SceneModel s = parse_scene(scene({.robots = 3, .geometry = true, .shared_platform = true}), "x.yaml", "");
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[2].platform.mass_kg, 20.0);
  EXPECT_EQ(s.robots[2].platform.geometry.type, GeometrySpec::Type::kBox);
}

TEST(SceneLimits, AnAliasBombIsRefusedBeforeItIsExpanded) {
  // Each level stands for nine times the last and one more node (a0: 10, a4: 66430): the first
  // alias of a4, in a5, takes the count past 100000.
  const std::string message = outcome_within_deadline(scene({}, billion_laughs()));
  expect_refusal(message, "a5[0]", "at most 100000 YAML nodes (aliases counted as expanded)", "");
  EXPECT_NE(message.find("at this alias"), std::string::npos) << message;
}

TEST(SceneLimits, AnAliasInsideItsOwnAnchorIsRefused) {
  expect_refusal(outcome_within_deadline(scene({}, "loop: &loop [1, *loop]\n")), "loop[1]",
                 "an alias of a complete node", "an alias inside its own anchor");
}

TEST(SceneLimits, NestingDeeperThan64LevelsIsRefused) {
  // The top-level mapping is level 1: a value 63 lists deep is at the limit and reaches the
  // checks of the scene (an unknown key), one more is refused by the limit.
  const std::string at_limit = outcome_within_deadline(scene({}, "deep: " + nested_lists(63) + "\n"));
  expect_refusal(at_limit, "deep", "one of the keys", "an unknown key 'deep'");
  const std::string past = outcome_within_deadline(scene({}, "deep: " + nested_lists(64) + "\n"));
  std::string path = "deep";
  for (int level = 0; level < 63; ++level) path += "[0]";
  expect_refusal(past, path, "at most 64 levels of nested lists and mappings", "65 levels at this list");
  // An alias counts as the depth of its anchor: 40 levels under 30 are 71.
  const std::string through_alias = outcome_within_deadline(
      scene({}, "anchor: &deep " + nested_lists(40) + "\nuse: " + std::string(29, '[') + "*deep" + std::string(29, ']') + "\n"));
  EXPECT_NE(through_alias.find(": use[0]"), std::string::npos) << through_alias;
  EXPECT_NE(through_alias.find("got 70 levels at this alias"), std::string::npos) << through_alias;
}

TEST(SceneLimits, AStrayCommaIsMalformedYamlNotEndlessDocuments) {
  // yaml-cpp 0.7 reads a top-level ',' as an empty document without moving past it, for ever:
  // the fuzzer's out-of-memory input, tools/fuzz/corpus/stray-comma.yaml.
  for (const std::string text : {",", ",ormat: tandem-scene/1\nname: x\n-obots: []\n"}) {
    const std::string message = outcome_within_deadline(text);
    EXPECT_EQ(message, "x.yaml: line 1, column 1: malformed YAML: unexpected ','") << text;
  }
}

TEST(SceneLimits, OversizedListsAreRefusedWithTheirKeyPath) {
  expect_refusal(outcome_within_deadline(scene({.robots = 17})), "robots", "a list of 1 to 16 entries", "(17 entries)");
  expect_refusal(outcome_within_deadline(scene({.obstacles = 1001})), "obstacles", "a list of 0 to 1000 entries",
                 "(1001 entries)");
  expect_refusal(outcome_within_deadline(scene({.obstacles = 1, .pairs = 257})), "collision.extra_pairs",
                 "a list of 0 to 256 entries", "(257 entries)");
}

TEST(SceneLimits, TheTrajectorySampleCountIsBounded) {
  // rate_hz x (time_limit_s + max_step_s) samples, at most 200000; 1999.5 + 0.5 s at 100 Hz is
  // exactly the limit (every number exact in binary).
  const std::string stop = "generator: {stop: {time_limit_s: 1999.5}, integrator: {max_step_s: 0.5}}\n";
  EXPECT_EQ(outcome_within_deadline(scene({}, stop + "output: {rate_hz: 100}\n")), "(accepted)");
  expect_refusal(outcome_within_deadline(scene({}, stop + "output: {rate_hz: 100.5}\n")), "output.rate_hz",
                 "at most 100 Hz (200000 samples over generator.stop.time_limit_s + generator.integrator.max_step_s = "
                 "2000 s)",
                 "100.5");
  expect_refusal(outcome_within_deadline(scene({}, "output: {rate_hz: 1e9}\n")), "output.rate_hz", "at most 1665.97 Hz",
                 "1e9");
  // Left at its default, the rate is still named, with the time limit that makes it too high.
  expect_refusal(outcome_within_deadline(scene({}, "generator: {stop: {time_limit_s: 1e7}}\n")), "output.rate_hz",
                 "at most 0.02 Hz", "100 (the default)");
}

TEST(SceneLimits, TextsAndFilesLargerThanOneMebibyteAreRefused) {
  const std::string padded = scene({}) + "#" + std::string(io_detail::kMaxSceneBytes, 'x') + "\n";
  const std::string expected = "(top level): expected a scene of at most 1 MiB, got " + std::to_string(padded.size()) + " bytes";
  EXPECT_EQ(outcome_within_deadline(padded), "x.yaml: " + expected);
  const fs::path file = fs::path(testing::TempDir()) / "scene_limits_large.yaml";
  std::ofstream(file, std::ios::binary) << padded;
  try {
    load_scene(file.string());
    ADD_FAILURE() << "accepted a scene file of " << padded.size() << " bytes";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": " + expected);
  }
  fs::remove(file);
}

TEST(SceneLimits, LongNamesAreCheckedWithoutRecursion) {
  // The name check was a std::regex, which libstdc++ matches with one stack frame a character:
  // a long name overflowed the stack. Half a mebibyte of letters is a valid (if odd) name.
  const std::string long_name(1 << 19, 'n');
  const std::string text = "format: tandem-scene/1\nname: " + long_name + scene({}).substr(std::string("format: tandem-scene/1\nname: limits").size());
  EXPECT_EQ(outcome_within_deadline(text), "(accepted)");
  expect_refusal(outcome_within_deadline("format: tandem-scene/1\nname: " + long_name + "!\n"), "name", "a name of letters", "");
}

TEST(SceneLimits, TheLargestSceneWithinTheLimitsIsAccepted) {
  // Every list at its cap, with geometry on every body and the block style of the bundled
  // scenes: it keeps within the node and byte limits with room to spare (yaml_document.hpp).
  const std::string text = scene({.robots = 16, .links = 8, .obstacles = 1000, .pairs = 256, .geometry = true});
  EXPECT_LT(text.size(), io_detail::kMaxSceneBytes / 4);
  const SceneModel s = parse_scene(text, "x.yaml", "");
  EXPECT_EQ(s.robots.size(), 16u);
  EXPECT_EQ(s.obstacles.size(), 1000u);
  EXPECT_EQ(s.collision.skip_pairs.size(), 256u);
}

}  // namespace
}  // namespace tandem
