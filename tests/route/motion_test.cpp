// The continuous motion check: it does not jump through thin walls, and agrees with dense
// sampling of the straight motion.

#include <gtest/gtest.h>

#include <random>

#include "route/route_fixtures.hpp"
#include "route/route_parts.hpp"

namespace tandem {
namespace {

// A 2 cm wall across the way: both ends are clear, a check at the ends (or at a coarse
// resolution) passes, the continuous check does not.
TEST(MotionCheck, ThinWallIsNotJumped) {
  SceneModel scene = test::paper_scene_file();
  scene.obstacles.push_back(test::box_obstacle("wall", 5.0, 0.0, 0.02, 20.0, 2.0));
  const FootprintField field(scene, formation_footprint(scene));
  const route_detail::StateChecker checker{field, 0.05};
  const Eigen::Vector3d a(1.0, 0.0, 0.0), b(9.0, 0.0, 0.0);
  ASSERT_TRUE(checker.valid(a));
  ASSERT_TRUE(checker.valid(b));
  double fraction = -1.0;
  EXPECT_FALSE(route_detail::motion_clear(checker, a, b, &fraction));
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 0.5);  // stopped before the wall
  EXPECT_TRUE(checker.valid(a + fraction * (b - a)));
  EXPECT_TRUE(route_detail::motion_clear(checker, a, Eigen::Vector3d(1.0, 0.0, 3.0)));  // turning on the spot is fine
}

// Seeded random motions among boxes: whenever the check passes, 400 poses along the motion keep
// the clearance; a failing check has at least one pose below it (or within the floor step of
// one: the check steps by the smallest feature where nothing is to spare).
TEST(MotionCheck, AgreesWithDenseSampling) {
  SceneModel scene = test::paper_scene_file();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 12.0), size(0.1, 1.0), yaw(-M_PI, M_PI);
  for (int k = 0; k < 8; ++k)
    scene.obstacles.push_back(test::box_obstacle("b" + std::to_string(k), u(rng), u(rng), size(rng), size(rng)));
  const FootprintField field(scene, formation_footprint(scene));
  const route_detail::StateChecker checker{field, 0.05};
  int passed = 0, failed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), yaw(rng)), b(u(rng), u(rng), yaw(rng));
    if (!checker.valid(a) || !checker.valid(b)) continue;
    const bool clear = route_detail::motion_clear(checker, a, b);
    double least = 1e9;
    for (int i = 0; i <= 400; ++i) least = std::min(least, field.clearance(a + (i / 400.0) * (b - a)));
    if (clear) {
      ++passed;
      EXPECT_GE(least, 0.05 - 1e-9) << a.transpose() << " -> " << b.transpose();
    } else {
      ++failed;
      EXPECT_LT(least, 0.05 + field.footprint().smallest_feature_m) << a.transpose() << " -> " << b.transpose();
    }
  }
  EXPECT_GT(passed, 10);
  EXPECT_GT(failed, 10);
}

TEST(MotionCheck, NearestTurn) {
  const Eigen::Vector3d a(0, 0, 3.0);
  EXPECT_NEAR(route_detail::nearest_turn(a, Eigen::Vector3d(1, 1, -3.0)).z(), 2 * M_PI - 3.0, 1e-12);
  EXPECT_NEAR(route_detail::nearest_turn(a, Eigen::Vector3d(1, 1, 3.0 + 4 * M_PI)).z(), 3.0, 1e-12);
}

}  // namespace
}  // namespace tandem
