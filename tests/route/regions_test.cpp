// Connected free regions on the (x, y, phi) grid.

#include <gtest/gtest.h>

#include <cmath>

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

/// The grid both pen tests label: 0.25 m x 36 headings at the scene's route clearance.
FreeRegionOptions pen_grid(const SceneModel& scene) {
  FreeRegionOptions options;
  options.cell_m = 0.25;
  options.headings = 36;
  options.min_clearance_m = scene.task.route.min_clearance_m;
  return options;
}

// The goal inside a closed pen is in another region than the start; with the pen's west wall
// mostly gone (a 2 m stub at its south end) the two are connected, and plan_route agrees.
// Grid 0.25 m x 36 headings over 20 x 14 m: 161,280 states.
TEST(FreeRegions, PenClosedAndOpen) {
  for (bool closed : {true, false}) {
    const SceneModel scene = pen_scene(closed);
    const FootprintField field(scene, formation_footprint(scene));
    const FreeRegionOptions options = pen_grid(scene);
    const FreeRegions regions(field, Eigen::Vector4d(-4, 16, -7, 7), options);
    EXPECT_GT(regions.free_states(), 1000);
    const Eigen::Vector3d start = route_start_pose(scene);
    EXPECT_GE(regions.region_of(start), 0);
    EXPECT_GE(regions.region_of(scene.task.goal), 0);
    EXPECT_EQ(regions.connected(start, scene.task.goal), !closed) << (closed ? "closed" : "open");
    if (closed) EXPECT_EQ(regions.region_of(Eigen::Vector3d(8.0, 0.0, 0.0)), -1);  // in the west wall
  }
}

/// The pen with a gap of `gap_m` in the middle of its west wall (0: closed).
SceneModel gap_scene(double gap_m) {
  SceneModel s = pen_scene(gap_m == 0.0);
  if (gap_m > 0.0) {
    s.obstacles.erase(s.obstacles.begin());  // the stub: two walls leave the gap instead
    const double half = 0.5 * gap_m, length = 8.0 - half;
    s.obstacles.push_back(test::box_obstacle("ws", 8.0, -half - 0.5 * length, 0.3, length));
    s.obstacles.push_back(test::box_obstacle("wn", 8.0, half + 0.5 * length, 0.3, length));
  }
  s.task.route.mode = RouteSettings::Mode::kAuto;
  return s;
}

// The claim "no route" (FreeRegions::separation_margin). A 1.3 m gap in the pen's west wall:
// plan_route finds a route through it (the curve keeps 0.07 m against min_clearance_m 0.05 m),
// but no chain of the 0.25 m x 36-heading grid's free states passes it, so that grid calls the
// two sides disconnected (what let a `--regions different` sweep task get a route). On the grid
// relaxed by the margin every reference sample (every 0.05 s) lies in the start's region, and
// the goal too; the closed pen stays closed there (its 0.3 m walls are thicker than anything the
// margin forgives). Measured when written: 1.2 m has no route, 1.4 m and wider are connected on
// both grids.
TEST(FreeRegions, RelaxedGridSeparatesOnlyWhatNoRouteJoins) {
  const Eigen::Vector4d bounds(-4, 16, -7, 7);
  for (double gap : {0.0, 1.3}) {
    const SceneModel scene = gap_scene(gap);
    const FootprintField field(scene, formation_footprint(scene));
    FreeRegionOptions options = pen_grid(scene);
    const FreeRegions plain(field, bounds, options);
    const double margin = FreeRegions::separation_margin(field, options);
    // snap: 0.25 / sqrt 2 + reach pi / 36; looseness: the 4 cm field cell's diagonal and half of it
    EXPECT_NEAR(margin, 0.25 * std::sqrt(0.5) + field.footprint().reach_m * M_PI / 36 + 0.04 * (std::sqrt(2.0) + 0.5),
                1e-12);
    options.min_clearance_m -= margin;
    const FreeRegions relaxed(field, bounds, options);
    const Eigen::Vector3d start = route_start_pose(scene);
    const int region = relaxed.region_of(start);
    ASSERT_GE(region, 0);
    EXPECT_FALSE(plain.connected(start, scene.task.goal)) << "gap " << gap;
    if (gap == 0.0) {
      EXPECT_FALSE(relaxed.connected(start, scene.task.goal));
      continue;
    }
    EXPECT_TRUE(relaxed.connected(start, scene.task.goal));
    const RouteResult route = plan_route(scene);
    ASSERT_EQ(route.status, RouteStatus::kFound) << route.message;
    int off = 0, samples = 0;
    for (double t = 0.0; t <= route.reference->duration_s(); t += 0.05, ++samples)
      off += relaxed.region_of(route.reference->at(t).p) != region;
    EXPECT_EQ(off, 0) << "of " << samples << " reference samples";
    EXPECT_GT(samples, 100);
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
