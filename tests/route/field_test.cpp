// The footprint field: conservative distances against the exact geometry, heights (2.5D),
// unknown map space, and the cache.

#include <gtest/gtest.h>

#include <random>

#include <tandem/route/footprint_field.hpp>

#include "route/layer_grid.hpp"
#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

// Random boxes, random points: the layer's lower bound never exceeds the exact distance to the
// boxes, and falls short of it by at most the conservatism of the grid: a cell is occupied when
// the box reaches within half its diagonal of the centre (up to 1.42 cells of bloat) and the
// lookup gives away up to 1.42 cells more; 3 cells bound both. 10 seeded scenes x 500 points.
TEST(FootprintField, LayerLowerBoundAgainstExactBoxes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 10.0), size(0.05, 1.5), yaw(-M_PI, M_PI);
  for (int scene_index = 0; scene_index < 10; ++scene_index) {
    SceneModel scene = test::paper_scene_file();
    for (int k = 0; k < 6; ++k)
      scene.obstacles.push_back(test::box_obstacle("b" + std::to_string(k), u(rng), u(rng), size(rng), size(rng), 1.0, yaw(rng)));
    route_detail::LayerRequest request;
    request.z_min_m = 0.0;
    request.z_max_m = 0.3;
    request.bounds_m << -1, 11, -1, 11;
    request.cell_m = 0.05;
    bool built = false;
    route_detail::SceneMaps maps(scene);
    const auto layer = route_detail::layer_for(scene, maps, request, built);
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector2d p(u(rng), u(rng));
      double exact = 1e9;
      for (const ObstacleSpec& o : scene.obstacles) exact = std::min(exact, test::rectangle_distance(o, p));
      const double bound = layer->lower_bound(p);
      ASSERT_LE(bound, exact + 1e-9) << "point " << p.transpose();
      if (exact > 0.0) ASSERT_GE(bound, exact - 3.0 * request.cell_m) << "point " << p.transpose();
    }
  }
}

// A low box (a pallet, 0.15 m) blocks the platforms' layer but not the beam's (0.46..0.54 m): the
// beam may pass over it, the platforms may not.
TEST(FootprintField, HeightsAreKeptApart) {
  SceneModel scene = test::paper_scene_file();
  scene.obstacles.push_back(test::box_obstacle("pallet", 5.0, 0.0, 1.0, 1.0, 0.15));
  const FootprintField field(scene, formation_footprint(scene));
  ASSERT_EQ(field.layer_count(), 2);  // platforms 0..0.3; links and beam 0.46..0.54 merged
  const FieldLayerView low = field.layer(0), high = field.layer(1);
  EXPECT_NEAR(low.z_max_m, 0.3, 1e-12);
  EXPECT_NEAR(high.z_min_m, 0.46, 1e-12);
  EXPECT_LT(field.point_distance(0, Eigen::Vector2d(5.0, 0.0)), 0.0);   // inside the pallet, low
  EXPECT_GT(field.point_distance(1, Eigen::Vector2d(5.0, 0.0)), 100.0);  // nothing up there
}

// The footprint's clearance is a lower bound of the exact 2D distance between its elements and a
// box (computed here by sampling the capsules' boundaries densely, 2 mm); and not more than 3
// cells plus the sample spacing along a segment below it. 300 seeded poses around the box.
TEST(FootprintField, ClearanceIsConservative) {
  SceneModel scene = test::paper_scene_file();
  scene.obstacles.push_back(test::box_obstacle("crate", 3.0, 1.0, 0.8, 0.4, 1.0, 0.3));
  const FootprintField field(scene, formation_footprint(scene));
  const Footprint& fp = field.footprint();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0), yaw(-M_PI, M_PI);
  int near_ones = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d pose(3.0 + u(rng), 1.0 + u(rng), yaw(rng));
    double exact = 1e9;
    for (const FootprintElement& e : fp.elements) {
      const double c = std::cos(pose.z()), s = std::sin(pose.z());
      const auto world = [&](const Eigen::Vector2d& q) {
        return Eigen::Vector2d(pose.x() + c * q.x() - s * q.y(), pose.y() + s * q.x() + c * q.y());
      };
      const Eigen::Vector2d a = world(e.p0_O), b = world(e.p1_O);
      const int n = 1 + static_cast<int>((b - a).norm() / 0.002);
      for (int i = 0; i <= n; ++i)
        exact = std::min(exact, test::rectangle_distance(scene.obstacles[0], a + (static_cast<double>(i) / n) * (b - a)) - e.radius_m);
    }
    // The segment-to-box distance minus the radius is the capsule's distance (0 when it overlaps).
    const double bound = field.clearance(pose);
    ASSERT_LE(bound, std::max(exact, 0.0) + 1e-9) << pose.transpose();
    if (exact > 0.0 && exact < 0.5) {
      ++near_ones;
      ASSERT_GE(bound, exact - 3.0 * scene.task.route.cell_m - 0.5 * scene.task.route.cell_m) << pose.transpose();
    }
    EXPECT_EQ(field.clear(pose, 0.05), bound >= 0.05);
  }
  EXPECT_GT(near_ones, 20);  // the near range was exercised
}

// geb079: outside the map is unknown space, occupied unless the scene says otherwise; the
// corridor is free. Layers come from the cache the second time.
TEST(FootprintField, UnknownSpaceOnTheRealMap) {
  SceneModel scene = load_scene(test::kSourceDir + "/scenes/geb079-corridor.yaml");
  const FootprintField field(scene, formation_footprint(scene));
  ASSERT_TRUE(field.has_map());
  EXPECT_GT(field.build_time_s(), 0.0);
  const int low = 0;
  EXPECT_GT(field.point_distance(low, Eigen::Vector2d(10.0, 0.0)), 0.5);   // the corridor's middle
  EXPECT_LT(field.point_distance(low, Eigen::Vector2d(10.0, 6.0)), 0.0);   // north of it: walls and unknown
  EXPECT_LT(field.point_distance(low, Eigen::Vector2d(40.0, 0.0)), 0.0);   // beyond the map
  const FootprintField again(scene, formation_footprint(scene));
  EXPECT_EQ(again.build_time_s(), 0.0);  // every layer from the cache

  scene.task.route.unknown_is_free = true;
  const FootprintField open(scene, formation_footprint(scene));
  EXPECT_GT(open.point_distance(low, Eigen::Vector2d(40.0, 0.0)), 5.0);  // the map ends at x = 31
}

TEST(FootprintField, NoObstaclesNoLimit) {
  const SceneModel scene = test::paper_scene_file();
  const FootprintField field(scene, formation_footprint(scene));
  EXPECT_EQ(field.layer_count(), 0);
  EXPECT_TRUE(field.clear(Eigen::Vector3d(100, -50, 2), 10.0));
  EXPECT_EQ(field.clearance(Eigen::Vector3d::Zero(), 7.0), 7.0);
}

}  // namespace
}  // namespace tandem
