// The bundled route scenes on the real geb079 map: each route is found, bent away from the
// straight start-goal line by at least 0.5 m, and keeps the footprint clearance; the paper's
// 1.69 m train does not fit into the room behind the doorway.

#include <gtest/gtest.h>

#include <tandem/route/route.hpp>

#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

class BundledRoute : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledRoute, FoundBentAndClear) {
  const SceneModel scene = load_scene(test::kSourceDir + "/scenes/" + GetParam());
  ASSERT_EQ(scene.task.route.mode, RouteSettings::Mode::kAuto);
  const RouteResult r = plan_route(scene);
  ASSERT_EQ(r.status, RouteStatus::kFound) << r.message;
  EXPECT_GE(r.stats.max_deviation_m, 0.5);
  EXPECT_GE(r.stats.min_clearance_m, scene.task.route.min_clearance_m);
  EXPECT_FALSE(r.stats.time_budget_hit);
  EXPECT_LT((r.reference->at(r.reference->duration_s()).p.head<2>() - scene.task.goal.head<2>()).norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Geb079, BundledRoute,
                         ::testing::Values("geb079-route-pallets.yaml", "geb079-route-doorway.yaml",
                                           "geb079-route-narrowings.yaml"));

// The paper's train (PMB2 robots, the 1.69 m beam: 5.4 m of footprint from disc to disc) with
// the doorway scene's goal in the room: its footprint does not fit there.
TEST(BundledRoute, PaperTrainDoesNotFitThroughTheDoorway) {
  SceneModel scene = load_scene(test::kSourceDir + "/scenes/geb079-route-pallets.yaml");
  scene.task.goal = load_scene(test::kSourceDir + "/scenes/geb079-route-doorway.yaml").task.goal;
  const RouteResult r = plan_route(scene);
  EXPECT_EQ(r.status, RouteStatus::kNoRoute);
  EXPECT_NE(r.message.find("goal footprint in collision"), std::string::npos) << r.message;
}

// The paper's train cannot pass the pillar at x = 11.4 m (0.84 m left between it and the clutter
// opposite, 0.8 m of platform disc): a goal west of it, clear in itself, has no route.
TEST(BundledRoute, PaperTrainCannotPassThePillar) {
  SceneModel scene = load_scene(test::kSourceDir + "/scenes/geb079-route-pallets.yaml");
  scene.task.goal << 6.5, 0.0, M_PI;
  scene.task.route.max_iterations = 4000;
  const RouteResult r = plan_route(scene);
  EXPECT_EQ(r.status, RouteStatus::kNoRoute);
  EXPECT_NE(r.message.find("no route within the budget"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace tandem
