// Reeds-Shepp routes (task.route.planner.reeds_shepp): the dense poses of a Reeds-Shepp path move
// the object along its own x axis within the turning radius, the cusp pieces each move one way,
// and a route planned in this mode gives a reference whose velocity stays along the object's axis.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <tandem/route/route.hpp>

#include "route/route_fixtures.hpp"
#include "route/route_parts.hpp"

namespace tandem {
namespace {

/// Sideways share of a step a -> b: |d x h| / |d| with h the middle heading (0: along the axis).
double sideways_share(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector2d d = (b - a).head<2>();
  const double phi = 0.5 * (a.z() + b.z());
  return std::fabs(d.x() * std::sin(phi) - d.y() * std::cos(phi)) / d.norm();
}

// From a pose to one 0.6 m to its side (a parallel shift: the shortest path has cusps), and to one
// turned round behind it. Every step of at most 5 cm moves along the heading: a chord of an arc
// of radius rho leaves the heading by half its angle, |dphi| / 2 <= spacing / (2 rho) (0.025 for
// rho = 1 m); the heading turns by at most spacing / rho per step (+1e-9 for rounding); the ends
// are the given poses (phi modulo 2 pi) and the steps are no longer than the spacing.
TEST(ReedsSheppPoses, MoveAlongTheAxisWithinTheTurningRadius) {
  const double rho = 1.0, spacing = 0.05;
  for (const Eigen::Vector3d& b : {Eigen::Vector3d(0.0, 0.6, 0.0), Eigen::Vector3d(-1.0, 0.5, 3.0)}) {
    const Eigen::Vector3d a(2.0, -1.0, 0.3);
    const Eigen::Vector3d goal = a + Eigen::Vector3d(std::cos(a.z()) * b.x() - std::sin(a.z()) * b.y(),
                                                     std::sin(a.z()) * b.x() + std::cos(a.z()) * b.y(), b.z());
    const std::vector<Eigen::Vector3d> p = route_detail::reeds_shepp_poses(a, goal, rho, spacing);
    ASSERT_GE(p.size(), 3u);
    EXPECT_EQ(p.front(), a);
    EXPECT_LT((p.back().head<2>() - goal.head<2>()).norm(), 1e-9);
    EXPECT_NEAR(std::remainder(p.back().z() - goal.z(), 2 * M_PI), 0.0, 1e-9);
    int reversals = 0, last_sign = 0;
    for (size_t i = 1; i < p.size(); ++i) {
      const Eigen::Vector2d d = (p[i] - p[i - 1]).head<2>();
      EXPECT_LE(d.norm(), spacing + 1e-9) << i;
      EXPECT_LE(std::fabs(p[i].z() - p[i - 1].z()), spacing / rho + 1e-9) << i;
      if (d.norm() < 1e-9) continue;
      EXPECT_LE(sideways_share(p[i - 1], p[i]), 0.5 * spacing / rho + 1e-9) << i;
      const double phi = 0.5 * (p[i].z() + p[i - 1].z());
      const int sign = d.dot(Eigen::Vector2d(std::cos(phi), std::sin(phi))) >= 0 ? 1 : -1;
      if (last_sign != 0 && sign != last_sign) ++reversals;
      last_sign = sign;
    }
    // A sideways shift of 0.6 m at rho = 1 m needs the object to reverse at least once.
    if (b.z() == 0.0) EXPECT_GE(reversals, 1);
  }
}

// The cusp pieces of a path with reversals: each piece's curve starts and ends on the poses it
// was cut at (the cusps), moves one way only (forward or backward along the heading, sampled at
// 2000 points), and the pieces join end to start.
TEST(ReedsSheppPoses, CuspPiecesEachMoveOneWay) {
  const SceneModel scene = test::paper_scene_file();  // no obstacles: every pose is clear
  const FootprintField field(scene, formation_footprint(scene));
  const route_detail::StateChecker checker{field, 0.0};
  const Eigen::Vector3d a(0.0, 0.0, 0.0), b(0.0, 0.8, 0.0);
  const std::vector<Eigen::Vector3d> p = route_detail::reeds_shepp_poses(a, b, 1.0, 0.05);
  const route_detail::PiecewiseResult r = route_detail::cusp_pieces(checker, p, 0.25);
  ASSERT_TRUE(r.ok);
  ASSERT_GE(r.cusps, 1);
  ASSERT_EQ(r.curves.size(), static_cast<size_t>(r.cusps + 1));
  EXPECT_LT((r.curves.front().point(0.0) - a).norm(), 1e-12);
  EXPECT_LT((r.curves.back().point(1.0).head<2>() - b.head<2>()).norm(), 1e-9);
  for (size_t k = 0; k < r.curves.size(); ++k) {
    if (k > 0) EXPECT_LT((r.curves[k].point(0.0) - r.curves[k - 1].point(1.0)).norm(), 1e-12);
    int sign = 0;
    for (int i = 1; i < 2000; ++i) {
      const std::array<Eigen::Vector3d, 4> d = r.curves[k].derivatives(i / 2000.0);
      const double along = d[1].x() * std::cos(d[0].z()) + d[1].y() * std::sin(d[0].z());
      if (std::fabs(along) < 1e-9) continue;
      const int s = along > 0 ? 1 : -1;
      if (sign == 0) sign = s;
      EXPECT_EQ(s, sign) << "piece " << k << " at u = " << i / 2000.0;
    }
  }
}

// A Reeds-Shepp route around a crate in the open field (the paper's formation, crate across the
// straight line): found, and wherever the reference moves faster than 1 cm/s its (x, y) velocity
// is within 0.1 rad of the object's axis (the curve through control points 0.25 m apart on the
// path; measured: below 0.03 rad); each piece ends at rest.
TEST(ReedsSheppRoute, TheReferenceMovesAlongTheObjectsAxis) {
  SceneModel scene = test::paper_scene_at({0.0, 0.0, 0.0}, {8.0, 0.5, 0.0});
  scene.obstacles.push_back(test::box_obstacle("crate", 4.0, 0.2, 0.8, 0.8));
  scene.task.route.mode = RouteSettings::Mode::kAuto;
  scene.task.route.reeds_shepp = RouteSettings::ReedsShepp::kOnly;
  scene.task.route.turning_radius_m = 2.0;
  const RouteResult r = plan_route(scene);
  ASSERT_EQ(r.status, RouteStatus::kFound) << r.message;
  EXPECT_GE(r.stats.min_clearance_m, scene.task.route.min_clearance_m);
  EXPECT_GE(r.stats.max_deviation_m, 0.5);
  const double T = r.reference->duration_s();
  int moving = 0;
  for (int k = 0; k <= 4000; ++k) {
    const ReferenceState s = r.reference->at(T * k / 4000.0);
    const Eigen::Vector2d v = s.v.head<2>();
    if (v.norm() < 0.01) continue;
    ++moving;
    const double off = std::fabs(v.x() * std::sin(s.p.z()) - v.y() * std::cos(s.p.z())) / v.norm();
    EXPECT_LT(off, std::sin(0.1)) << "t = " << T * k / 4000.0;
  }
  EXPECT_GT(moving, 2000);
  EXPECT_LT((r.reference->at(T).p.head<2>() - scene.task.goal.head<2>()).norm(), 1e-9);
}

// The lower bound that the Reeds-Shepp searches prune their nearest-neighbour queries with
// (search.cpp, BoundedNearest) never exceeds OMPL's distance, on seeded random pairs of poses
// 0-10 m apart in every heading (a bound above the distance would let a query skip the true
// nearest state); the 1e-9 m allows for rounding of the path's length. Straight ahead along the
// heading, the bound is the distance (within 1e-9 m).
TEST(ReedsSheppNearest, LowerBoundNeverExceedsTheDistance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-5.0, 5.0), phi(-M_PI, M_PI);
  for (double rho : {1.0, 2.0}) {
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d a(xy(rng), xy(rng), phi(rng)), b(xy(rng), xy(rng), phi(rng));
      EXPECT_LE(route_detail::reeds_shepp_lower_bound(a, b, rho), route_detail::reeds_shepp_distance(a, b, rho) + 1e-9)
          << "rho " << rho << " pair " << k;
    }
    const Eigen::Vector3d a(1.0, 2.0, 0.7), b = a + Eigen::Vector3d(3.0 * std::cos(0.7), 3.0 * std::sin(0.7), 0.0);
    EXPECT_NEAR(route_detail::reeds_shepp_lower_bound(a, b, rho), 3.0, 1e-12);
    EXPECT_NEAR(route_detail::reeds_shepp_distance(a, b, rho), 3.0, 1e-9);
  }
}

// The turning part of the bound (a path must turn onto the line between the origins and off it)
// stays below OMPL's distance where it is tightest or least well conditioned: both headings
// near the line's normal, short and long moves, headings along the line, the two regimes' seam
// (d = rho (sin da + sin db)), and equal positions. 1e-9 m of slack: OMPL's length is rounded.
TEST(ReedsSheppNearest, TurningBoundNeverExceedsTheDistance) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sign(-1.0, 1.0);
  int tighter = 0, pairs = 0;
  for (double rho : {0.7, 1.0, 2.0}) {
    for (int k = 0; k < 4000; ++k) {
      const double psi = M_PI * sign(rng);
      const double da = k % 4 == 0 ? M_PI_2 - 1e-6 * unit(rng) : M_PI_2 * unit(rng);
      const double db = k % 3 == 0 ? M_PI_2 - 1e-6 * unit(rng) : M_PI_2 * unit(rng);
      const double seam = rho * (std::sin(da) + std::sin(db));
      const double d = k % 5 == 0 ? seam * (1.0 + 1e-9 * sign(rng)) : (k % 2 ? 3.0 * rho * unit(rng) : 12.0 * unit(rng));
      // Headings off the line by da and db, either way along it and to either side.
      const double ha = psi + (sign(rng) < 0 ? M_PI : 0.0) + (sign(rng) < 0 ? -da : da);
      const double hb = psi + (sign(rng) < 0 ? M_PI : 0.0) + (sign(rng) < 0 ? -db : db);
      const Eigen::Vector3d a(5.0 * sign(rng), 5.0 * sign(rng), std::remainder(ha, 2.0 * M_PI));
      const Eigen::Vector3d b(a.x() + d * std::cos(psi), a.y() + d * std::sin(psi), std::remainder(hb, 2.0 * M_PI));
      const double bound = route_detail::reeds_shepp_lower_bound(a, b, rho);
      const double simple = std::max((b - a).head<2>().norm(), rho * std::fabs(std::remainder(b.z() - a.z(), 2.0 * M_PI)));
      EXPECT_LE(bound, route_detail::reeds_shepp_distance(a, b, rho) + 1e-9) << "rho " << rho << " pair " << k;
      EXPECT_GE(bound, simple);
      tighter += bound > simple + 1e-6;
      ++pairs;
    }
  }
  // It is what prunes: far from a, a heading across the line costs rho (pi/2 - 1) (a quarter turn
  // instead of rho of straight), here on most pairs.
  EXPECT_GT(tighter, pairs / 2);
  const Eigen::Vector3d a(0.0, 0.0, 0.0), b(6.0, 0.0, M_PI_2);
  EXPECT_NEAR(route_detail::reeds_shepp_lower_bound(a, b, 1.0), 6.0 + (M_PI_2 - 1.0), 1e-12);
  EXPECT_LE(route_detail::reeds_shepp_lower_bound(a, b, 1.0), route_detail::reeds_shepp_distance(a, b, 1.0));  // 6.643
}

// The searches' state space takes its paths from a memo of recent ones: its distances and
// interpolations equal OMPL's own bit for bit, asked once, twice in a row, and in turn with others.
TEST(ReedsSheppNearest, MemoisedPathsAreOmplsOwn) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> xy(-4.0, 4.0), phi(-M_PI, M_PI), unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> poses;
  for (int i = 0; i < 12; ++i) poses.emplace_back(xy(rng), xy(rng), phi(rng));
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d& a = poses[rng() % poses.size()];
    const Eigen::Vector3d& b = poses[rng() % poses.size()];
    const double rho = k % 2 ? 1.0 : 1.5;
    const double t = k % 7 == 0 ? 1.0 : (k % 11 == 0 ? 0.0 : unit(rng));
    const route_detail::ReedsSheppStep step = route_detail::search_space_step(a, b, t, rho);
    EXPECT_EQ(step.distance_m, route_detail::reeds_shepp_distance(a, b, rho)) << "pair " << k;
    const Eigen::Vector3d at = route_detail::reeds_shepp_interpolate(a, b, t, rho);
    EXPECT_EQ(step.at.x(), at.x()) << "pair " << k;
    EXPECT_EQ(step.at.y(), at.y()) << "pair " << k;
    EXPECT_EQ(step.at.z(), at.z()) << "pair " << k;
  }
}

// The pruned nearest-neighbour query finds a pose at the least distance of all (brute force over
// OMPL's distance), for seeded random trees of 1 to 300 poses in a corridor-sized box and
// random queries. Compared by distance, not index: two poses at equal distance are equally right.
TEST(ReedsSheppNearest, FindsTheNearestPose) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> x(0.0, 20.0), y(-1.2, 1.2), phi(-M_PI, M_PI);
  const double rho = 1.0;
  for (int size : {1, 2, 15, 60, 300}) {
    std::vector<Eigen::Vector3d> tree;
    for (int i = 0; i < size; ++i) tree.emplace_back(x(rng), y(rng), phi(rng));
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d q(x(rng), y(rng), phi(rng));
      double least = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& p : tree) least = std::min(least, route_detail::reeds_shepp_distance(q, p, rho));
      const size_t found = route_detail::reeds_shepp_nearest(tree, q, rho);
      ASSERT_LT(found, tree.size());
      EXPECT_EQ(route_detail::reeds_shepp_distance(q, tree[found], rho), least) << "tree of " << size << ", query " << k;
    }
  }
}

// RRT-Connect asks one query again after adding states (BoundedNearest then compares only the
// states added since): the answer is still the first pose of least distance (brute force over
// OMPL's distance), for a query asked after every addition to a growing tree, equal distances
// included (poses added twice).
TEST(ReedsSheppNearest, RepeatedQueryOnAGrowingTree) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> x(0.0, 10.0), y(-1.2, 1.2), phi(-M_PI, M_PI);
  const double rho = 1.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d q(x(rng), y(rng), phi(rng));
    std::vector<Eigen::Vector3d> all;
    for (int i = 0; i < 40; ++i) all.emplace_back(x(rng), y(rng), phi(rng));
    all.push_back(all[3]);  // a tie: the earlier one is the answer
    const std::vector<size_t> found = route_detail::reeds_shepp_nearest_growing(all, q, rho);
    ASSERT_EQ(found.size(), all.size());
    for (size_t n = 1; n <= all.size(); ++n) {
      size_t best = 0;
      for (size_t i = 1; i < n; ++i)
        if (route_detail::reeds_shepp_distance(q, all[i], rho) < route_detail::reeds_shepp_distance(q, all[best], rho)) best = i;
      EXPECT_EQ(found[n - 1], best) << "trial " << trial << ", tree of " << n;
    }
  }
}

}  // namespace
}  // namespace tandem
