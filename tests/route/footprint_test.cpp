// The formation's footprint: hand-computed elements of the paper formation, and the displacement
// bound of the route metric.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <tandem/route/footprint.hpp>
#include <tandem/route/route.hpp>

#include "route/route_fixtures.hpp"

namespace tandem {
namespace {

const FootprintElement& element(const Footprint& fp, const std::string& body) {
  const auto it = std::find_if(fp.elements.begin(), fp.elements.end(), [&](const auto& e) { return e.body == body; });
  EXPECT_NE(it, fp.elements.end()) << body;
  return *it;
}

// Reference values by hand (scenes/paper-case1.yaml): the leader's platform P at (0, -1), heading
// 0; joints (0, pi/4, pi/4) put O at (0.3 + 0.5 + 0.5 cos 45deg, -1 + 0.5 sin 45deg + 0.3 + 0.845)
// = (1.15355, 0.49856) with phi = pi/2, so a world offset (dx, dy) from O is (dy, -dx) in O.
// Tolerance 1e-9 m: the same arithmetic in another order.
TEST(Footprint, PaperFormationByHand) {
  SceneModel scene = test::paper_scene_file();
  scene.task.route.platform_slack_m = 0.15;
  scene.task.route.arm_slack_m = 0.05;
  const Footprint fp = formation_footprint(scene);
  ASSERT_EQ(fp.elements.size(), 9u);  // object, 2 platforms, 6 links
  const double ox = 0.3 + 0.5 + 0.5 * std::cos(M_PI / 4), oy = -1 + 0.5 * std::sin(M_PI / 4) + 0.3 + 0.845;

  const FootprintElement& platform = element(fp, "leader/platform");
  EXPECT_NEAR(platform.p0_O.x(), -1 - oy, 1e-9);  // (dy, -dx) of P = (0, -1)
  EXPECT_NEAR(platform.p0_O.y(), ox, 1e-9);
  EXPECT_EQ(platform.p0_O, platform.p1_O);
  EXPECT_NEAR(platform.radius_m, std::hypot(0.25, 0.25) + 0.15, 1e-9);  // the box's half diagonal turns about P
  EXPECT_NEAR(platform.z_min_m, 0.0, 1e-12);
  EXPECT_NEAR(platform.z_max_m, 0.3, 1e-12);

  const FootprintElement& object = element(fp, "object");  // the 1.69 x 0.08 beam: a capsule along O's x
  EXPECT_NEAR(std::max(object.p0_O.x(), object.p1_O.x()), 0.845, 1e-9);
  EXPECT_NEAR(std::min(object.p0_O.x(), object.p1_O.x()), -0.845, 1e-9);
  EXPECT_NEAR(object.p0_O.y(), 0.0, 1e-9);
  EXPECT_NEAR(object.radius_m, 0.04, 1e-9);
  EXPECT_NEAR(object.z_min_m, 0.46, 1e-12);
  EXPECT_NEAR(object.z_max_m, 0.54, 1e-12);

  const FootprintElement& link1 = element(fp, "leader/link1");  // x from 0.3 to 0.8 at y = -1 in W
  const Eigen::Vector2d a(-1 - oy, ox - 0.3), b(-1 - oy, ox - 0.8);
  const bool forward = (link1.p0_O - a).norm() < (link1.p0_O - b).norm();
  EXPECT_NEAR((link1.p0_O - (forward ? a : b)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((link1.p1_O - (forward ? b : a)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(link1.radius_m, 0.03 + 0.05, 1e-9);  // half the 6 cm box width plus the arm slack
  EXPECT_NEAR(link1.z_min_m, 0.47, 1e-12);
  EXPECT_NEAR(link1.z_max_m, 0.53, 1e-12);

  double reach = 0.0, smallest = 1e9;
  for (const FootprintElement& e : fp.elements) {
    reach = std::max({reach, e.p0_O.norm() + e.radius_m, e.p1_O.norm() + e.radius_m});
    smallest = std::min(smallest, e.radius_m);
  }
  EXPECT_DOUBLE_EQ(fp.reach_m, reach);
  EXPECT_DOUBLE_EQ(fp.smallest_feature_m, 0.04);
}

TEST(Footprint, BodiesWithoutGeometryHaveNoElement) {
  SceneModel scene = test::paper_scene_file();
  scene.object.geometry.type = GeometrySpec::Type::kNone;
  for (RobotModel& r : scene.robots) r.arm.links[1].geometry.type = GeometrySpec::Type::kNone;
  EXPECT_EQ(formation_footprint(scene).elements.size(), 6u);
}

// The metric's promise: moving the object from a to b moves no footprint point (segment ends and
// the points between, pushed out by the radius) farther than footprint_displacement(a, b).
// 2000 seeded random pose pairs; rounding tolerance 1e-12 m.
TEST(Footprint, DisplacementBoundsEveryPoint) {
  const Footprint fp = formation_footprint(test::paper_scene_file());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const double bound = footprint_displacement(fp, a, b);
    for (const FootprintElement& e : fp.elements)
      for (double t : {0.0, 0.3, 1.0})
        for (double angle : {0.0, 1.0, 2.0, 4.0}) {
          const Eigen::Vector2d q = e.p0_O + t * (e.p1_O - e.p0_O) + e.radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
          const auto place = [&](const Eigen::Vector3d& p) {
            return Eigen::Vector2d(p.x() + std::cos(p.z()) * q.x() - std::sin(p.z()) * q.y(),
                                   p.y() + std::sin(p.z()) * q.x() + std::cos(p.z()) * q.y());
          };
          ASSERT_LE((place(b) - place(a)).norm(), bound + 1e-12);
        }
  }
}

}  // namespace
}  // namespace tandem
