// Connected free regions on the (x, y, phi) grid.

#include <gtest/gtest.h>

#include <tandem/core/error.hpp>
#include <tandem/route/free_regions.hpp>
#include <tandem/route/route.hpp>

#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

SceneModel pen_scene(bool closed) {
  SceneModel s = test::paper_scene_at({0.0, 0.0, M_PI / 2}, {12.0, 0.0, 0.0});
  s.obstacles.push_back(test::box_obstacle("w", 8.0, closed ? 0.0 : -3.0, 0.3, closed ? 8.0 : 2.0));
  s.obstacles.push_back(test::box_obstacle("e", 16.0, 0.0, 0.3, 8.0));
  s.obstacles.push_back(test::box_obstacle("s", 12.0, -4.0, 8.0, 0.3));
  s.obstacles.push_back(test::box_obstacle("n", 12.0, 4.0, 8.0, 0.3));
  return s;
}

// The goal inside a closed pen is in another region than the start; with the pen's west wall
// mostly gone (a 2 m stub at its south end) the two are connected, and plan_route agrees.
// Grid 0.25 m x 36 headings over 20 x 14 m: 161,280 states.
TEST(FreeRegions, PenClosedAndOpen) {
  for (bool closed : {true, false}) {
    const SceneModel scene = pen_scene(closed);
    const FootprintField field(scene, formation_footprint(scene));
    FreeRegionOptions options;
    options.cell_m = 0.25;
    options.headings = 36;
    options.min_clearance_m = scene.task.route.min_clearance_m;
    const FreeRegions regions(field, Eigen::Vector4d(-4, 16, -7, 7), options);
    EXPECT_GT(regions.free_states(), 1000);
    const Eigen::Vector3d start = route_start_pose(scene);
    EXPECT_GE(regions.region_of(start), 0);
    EXPECT_GE(regions.region_of(scene.task.goal), 0);
    EXPECT_EQ(regions.connected(start, scene.task.goal), !closed) << (closed ? "closed" : "open");
    if (closed) EXPECT_EQ(regions.region_of(Eigen::Vector3d(8.0, 0.0, 0.0)), -1);  // in the west wall
  }
}

TEST(FreeRegions, TooManyStatesIsAnError) {
  const SceneModel scene = test::paper_scene_file();
  const FootprintField field(scene, formation_footprint(scene));
  FreeRegionOptions options;
  options.cell_m = 0.001;
  EXPECT_THROW(FreeRegions(field, Eigen::Vector4d(0, 100, 0, 100), options), Error);
}

}  // namespace
}  // namespace tandem
