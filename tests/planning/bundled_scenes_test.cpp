// The bundled scenes of the geometry issue (docs/scenes.md): for each, the plan with collision
// penalties converges, stays within the torque limits and keeps every checked pair at least delta
// apart; the same plan without penalties (options.world = nullptr, clearance still measured with
// the scene's world) has some pair closer than delta. That contrast is what shows that the
// penalties, not the placement of the obstacles, keep the clearance.
//
// Tolerances: none beyond the acceptance conditions themselves. The penalties are soft, so the
// check is the measured minimum over all pairs and all output samples (100 Hz) against delta;
// measured margins (docs/scenes.md) are, with penalties / without: paper-meshes 2.7 cm above
// delta / 3.7 cm below it, geb079-corridor 10.4 cm above / 0.35 cm below, close-pass
// 7.6 cm above / 2.4 cm below, geb079-wall-pass 8.1 cm above / 4 cm below (contact),
// freiburg1-office 9.8 cm above / 4 cm below (contact), far larger than
// the distance engine's error (closed forms ~1e-12 m, GJK pairs with the cylinder <= 5e-5 m,
// mesh-capsule pairs <= 5e-5 m, map pairs exact for their proxy; include/tandem/geometry/
// fcl_world.hpp) and than the run-to-run change of an adaptive integration (identical on one
// machine).
// Cost on one core (release), plan with penalties + clearance of both plans: paper-meshes
// ~1.3 s + ~6 s, geb079-corridor ~0.1 s + ~10 s, close-pass ~0.1 s + ~4 s, and the whole test
// (map loading included) ~10 s of CPU for geb079-wall-pass and ~11 s for freiburg1-office.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

struct Outcome {
  bool converged = false, limits = false;
  double min_clearance_m = 0.0;
  long violations = 0;
  std::string closest;
};

Outcome run(const SceneModel& scene, bool penalties) {
  std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  EXPECT_TRUE(world) << "the scene has no checkable pair";
  PlanOptions options;
  options.world = penalties ? world.get() : nullptr;
  const PlanResult r = plan(scene, options);
  Outcome o;
  o.converged = r.converged;
  o.limits = r.limits_satisfied;
  const ClearanceReport c = compute_clearance(scene, *world, r.samples);
  o.min_clearance_m = c.min_clearance_m;
  o.violations = c.violations();
  EXPECT_TRUE(r.converged) << (penalties ? "with" : "without") << " penalties: " << r.message;
  return o;
}

class BundledScene : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledScene, PenaltiesKeepTheClearanceThatIsLostWithoutThem) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + GetParam() + ".yaml");
  // The scene's compute-time limit (60 s) is a guard for users; sanitizer builds run about 10x
  // slower than the 8 s a release build needs here, so the test lifts it.
  scene.generator.wall_time_limit_s = 900.0;
  ASSERT_TRUE(scene.collision.enabled) << "a bundled scene plans with its penalties on";
  const double delta = scene.collision.delta_m;

  const Outcome with = run(scene, true);
  EXPECT_TRUE(with.converged);
  EXPECT_TRUE(with.limits);
  EXPECT_GE(with.min_clearance_m, delta);
  EXPECT_EQ(with.violations, 0);

  const Outcome without = run(scene, false);
  EXPECT_LT(without.min_clearance_m, delta);
  EXPECT_GT(without.violations, 0);

  std::printf("%s: min clearance %.4f m with penalties, %.4f m without (delta %.3f m, %ld samples below delta)\n",
              GetParam(), with.min_clearance_m, without.min_clearance_m, delta, without.violations);
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledScene, ::testing::Values("paper-meshes", "geb079-corridor", "close-pass",
                                                                   "geb079-wall-pass", "freiburg1-office"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

// The same scenes with the other generator (issue 10: "every bundled scene converges with both
// methods, clearance >= delta"): penalties on, converged, within the limits, every checked pair at
// least delta apart. Measured (docs/scenes.md): paper-meshes centralized 0.0667 m, close-pass
// centralized 0.0564 m (delta 0.04 / 0.05 m), geb079-wall-pass centralized 0.1139 m,
// freiburg1-office centralized 0.1555 m, geb079-corridor centralized 0.0716 m (delta 0.04 m; its
// penalty-free centralized plan drives into the end wall). Cost ~8 s + ~4 s + ~8 s + ~9 s + ~10 s
// (release).
class BundledSceneOtherMethod : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledSceneOtherMethod, PenaltiesKeepTheClearanceWithTheOtherMethod) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + GetParam() + ".yaml");
  scene.generator.wall_time_limit_s = 900.0;
  scene.generator.method =
      scene.generator.method == Method::kLeaderFollower ? Method::kCentralized : Method::kLeaderFollower;
  const Outcome with = run(scene, true);
  EXPECT_TRUE(with.limits);
  EXPECT_GE(with.min_clearance_m, scene.collision.delta_m);
  EXPECT_EQ(with.violations, 0);
  std::printf("%s, %s: min clearance %.4f m (delta %.3f m)\n", GetParam(), method_name(scene.generator.method),
              with.min_clearance_m, scene.collision.delta_m);
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledSceneOtherMethod,
                         ::testing::Values("paper-meshes", "close-pass", "geb079-wall-pass", "freiburg1-office",
                                           "geb079-corridor"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace tandem
