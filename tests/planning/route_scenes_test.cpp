// The bundled route scenes on the real geb079 map (issue 11: "every bundled route scene converges
// with both methods, clearance >= delta in the exact FCL clearance report, with the object's path
// visibly bent"): the scene as bundled (its route and steering keys, penalties on), each method,
// converged, within the limits, every checked pair at least delta apart over all output samples,
// and the route off the straight start-goal line by 0.5 m or more.
//
// No tolerance beyond the acceptance conditions: the measured margins (docs/scenes.md) are
// 0.064 m above delta for narrowings (0.0941 m, delta 0.03 m), 0.133 m for pallets (0.1729 m,
// delta 0.04 m) and 0.040 m for the doorway (0.0700 m, delta 0.03 m), far above the distance
// engine's error (include/tandem/geometry/fcl_world.hpp).
//
// Cost (release, this 2-core machine under load): narrowings about 12 s of CPU a method (the plan
// tracks the free route without and then with the steering term, then the exact clearance of
// ~8600 samples against the map): 27 / 38 s wall alone, 32 / 43 s in the suite at -j2, over the
// 10 s a test should take; they are the acceptance check. Pallets (four attempts, the
// last converges) about 4.5 s of CPU a method since the clearance report culls queries by the
// bodies' motion (src/planning/clearance.cpp; before, 42 s of its 43 s were the report's exact
// queries of every pair at each of its 7055 samples). Doorway (its formation drives forward,
// docs/scenes.md) about 1 s of CPU a method.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/route/route.hpp>

namespace tandem {
namespace {

struct RouteSceneCase {
  const char* scene;
  Method method;
};

void expect_converged_clear_and_bent(const RouteSceneCase& c) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/" + c.scene + ".yaml");
  ASSERT_NE(scene.task.route.mode, RouteSettings::Mode::kStraight);
  ASSERT_TRUE(scene.collision.enabled) << "a bundled scene plans with its penalties on";
  scene.generator.method = c.method;
  // Sanitizer builds run about 10x slower: the scene's compute-time limit is a guard for users.
  scene.generator.wall_time_limit_s = std::max(scene.generator.wall_time_limit_s, 900.0);
  std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  ASSERT_TRUE(world);
  PlanOptions options;
  options.world = world.get();
  const PlanResult r = plan(scene, options);
  ASSERT_TRUE(r.converged) << c.scene << ", " << method_name(c.method) << ": " << r.message;
  EXPECT_TRUE(r.limits_satisfied);
  ASSERT_TRUE(r.route);
  EXPECT_GE(r.route->stats.max_deviation_m, 0.5);
  const ClearanceReport report = compute_clearance(scene, *world, r.samples);
  EXPECT_GE(report.min_clearance_m, scene.collision.delta_m);
  EXPECT_EQ(report.violations(), 0);
  std::printf("%s, %s: converged, T %.2f s, min clearance %.4f m (delta %.3f m); %s\n", c.scene,
              method_name(c.method), r.final_time_s, report.min_clearance_m, scene.collision.delta_m, r.message.c_str());
}

class BundledRouteScene : public ::testing::TestWithParam<RouteSceneCase> {};

TEST_P(BundledRouteScene, ConvergesClearAndBent) { expect_converged_clear_and_bent(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Geb079, BundledRouteScene,
                         ::testing::Values(RouteSceneCase{"geb079-route-narrowings", Method::kLeaderFollower},
                                           RouteSceneCase{"geb079-route-narrowings", Method::kCentralized},
                                           RouteSceneCase{"geb079-route-pallets", Method::kLeaderFollower},
                                           RouteSceneCase{"geb079-route-pallets", Method::kCentralized},
                                           RouteSceneCase{"geb079-route-doorway", Method::kLeaderFollower},
                                           RouteSceneCase{"geb079-route-doorway", Method::kCentralized}),
                         [](const auto& info) {
                           const std::string scene = info.param.scene;
                           return scene.substr(scene.rfind('-') + 1) +
                                  (info.param.method == Method::kLeaderFollower ? "_lf" : "_c");
                         });

}  // namespace
}  // namespace tandem
