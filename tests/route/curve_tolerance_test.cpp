// The smoothed curve's tolerance (route_detail::kCurveTolerance_m): a start whose own footprint
// clearance is just above the planner's clearance (which ends_clear and the sweep's draws accept)
// can be left, although the curve's bound next to it dips below the clearance; a start below the
// clearance cannot; for the free route's smoothing and the Reeds-Shepp route's pieces alike.

#include <gtest/gtest.h>

#include "route/route_fixtures.hpp"
#include "route/route_parts.hpp"

namespace tandem {
namespace {

constexpr double kMinClearance_m = 0.05;

// The paper formation beside a long wall at y = 3 (parallel to its x axis), so that moving the
// object in -y moves every footprint point away from the wall.
struct WallFixture {
  SceneModel scene = wall_scene();
  FootprintField field{scene, formation_footprint(scene)};
  route_detail::StateChecker checker{field, kMinClearance_m};

  static SceneModel wall_scene() {
    SceneModel s = test::paper_scene_file();
    s.obstacles.push_back(test::box_obstacle("wall", 5.0, 3.0, 30.0, 0.2, 2.0));
    return s;
  }

  // The pose (x, y, 0) whose footprint clearance is `target`, by bisection on y: the clearance
  // grows monotonically as the object moves away from the wall (every footprint element is a
  // convex shape translated perpendicular to a flat wall).
  Eigen::Vector3d pose_at_clearance(double x, double target, double phi = 0.0) const {
    double near = 3.0, far = -3.0;  // y at the wall (clearance 0) and far from it
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (near + far);
      (field.clearance(Eigen::Vector3d(x, mid, phi)) < target ? near : far) = mid;
    }
    return Eigen::Vector3d(x, far, phi);
  }
};

// A start 0.2 mm above the clearance: valid itself, but the curve's bound is checked on pieces of
// at most 1 mm and loses half a piece's length against its end poses, so without the tolerance
// the bound next to such a start (below the clearance: asserted) would reject every curve.
constexpr double kAbove_m = 0.2e-3;
// A start 1 mm below the clearance: the curve starts at the start pose and its bound is a lower
// bound of the clearance along it, so the bound is at most the start's clearance, 0.5 mm beyond
// the tolerance (far above the bisection's error, 6 m / 2^60).
constexpr double kBelow_m = 1.0e-3;

// Poses from `start` straight away from the wall (-y, measured monotone there), `metres` long.
std::vector<Eigen::Vector3d> straight_away(const Eigen::Vector3d& start, double metres) {
  return {start, start + Eigen::Vector3d(0.0, -0.5 * metres, 0.0), start + Eigen::Vector3d(0.0, -metres, 0.0)};
}

TEST(CurveTolerance, ASmoothedRouteLeavesAStartJustAboveTheClearance) {
  const WallFixture f;
  const Eigen::Vector3d start = f.pose_at_clearance(2.0, kMinClearance_m + kAbove_m);
  ASSERT_NEAR(f.field.clearance(start), kMinClearance_m + kAbove_m, 1e-9);
  ASSERT_TRUE(f.checker.valid(start));
  const route_detail::SmoothingResult r = route_detail::smooth_polyline(f.checker, straight_away(start, 1.5), 0.3);
  EXPECT_TRUE(r.ok) << "bound " << r.min_clearance_m;
  EXPECT_LT(r.min_clearance_m, kMinClearance_m);  // what the tolerance is for
  EXPECT_GE(r.min_clearance_m, kMinClearance_m - route_detail::kCurveTolerance_m);
}

TEST(CurveTolerance, ASmoothedRouteDoesNotLeaveAStartBelowTheClearance) {
  const WallFixture f;
  const Eigen::Vector3d start = f.pose_at_clearance(2.0, kMinClearance_m - kBelow_m);
  const route_detail::SmoothingResult r = route_detail::smooth_polyline(f.checker, straight_away(start, 1.5), 0.3);
  EXPECT_FALSE(r.ok) << "bound " << r.min_clearance_m;
  EXPECT_LE(r.min_clearance_m, kMinClearance_m - kBelow_m + 1e-9);
}

// A Reeds-Shepp route's pieces: the object heads away from the wall (phi = -pi/2), drives 1 m
// forward, then 0.2 m backward (a cusp); the same tolerance decides.
TEST(CurveTolerance, ReedsSheppPiecesUseTheSameTolerance) {
  const WallFixture f;
  for (const double offset : {kAbove_m, -kBelow_m}) {
    const Eigen::Vector3d start = f.pose_at_clearance(2.0, kMinClearance_m + offset, -M_PI / 2.0);
    std::vector<Eigen::Vector3d> poses;
    for (int i = 0; i <= 20; ++i) poses.push_back(start + Eigen::Vector3d(0.0, -0.05 * i, 0.0));
    const Eigen::Vector3d turn = poses.back();
    for (int i = 1; i <= 10; ++i) poses.push_back(turn + Eigen::Vector3d(0.0, 0.02 * i, 0.0));
    const route_detail::PiecewiseResult r = route_detail::cusp_pieces(f.checker, poses, 0.1);
    EXPECT_EQ(r.cusps, 1);
    EXPECT_EQ(r.ok, offset > 0.0) << "start " << offset * 1e3 << " mm from the clearance, bound " << r.min_clearance_m;
  }
}

}  // namespace
}  // namespace tandem
