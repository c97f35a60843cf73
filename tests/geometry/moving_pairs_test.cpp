// Moving pairs through round covers (geometry/sphere_pairs.hpp, collision.moving_distance):
// the cover distance against exact FCL on the bundled meshes (never above it, never below it by
// more than the stated bound 2 (r_A + r_B)), the witness model against central differences, the
// world's sphere pairs against its exact pairs, `refined` against exact, and paper-meshes planned
// with the covers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <tandem/geometry/fcl_world.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

#include "geometry/body_geometry.hpp"
#include "geometry/fcl_distance.hpp"
#include "geometry/scene_builder.hpp"
#include "geometry/sphere_pairs.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;
using geometry_detail::BodyGeometry;
using geometry_detail::CoverPairWorkspace;
using geometry_detail::RoundCover;

GeometrySpec beam_mesh() {  // the carried 2x4 of scenes/paper-meshes.yaml, stretched to 1.69 m
  GeometrySpec g = mesh("meshes/objects/2x4x48.dae");
  g.mesh_scale = Eigen::Vector3d(1.69 / 1.2192, 1, 1);
  return g;
}

struct NamedBody {
  std::string name;
  GeometrySpec spec;
};

std::vector<NamedBody> moving_bodies() {
  return {{"pmb2 hull", mesh("meshes/pmb2/base_collision.stl")},
          {"beam", beam_mesh()},
          {"capsule", capsule(0.03, 0.44)},
          {"husky chassis", mesh("meshes/husky/base_link.stl")}};
}

// Seeded random poses of two bodies with their centres 0.2-0.9 m apart: the exact distance is
// then mostly a few cm to a few dm (the activation band of the bundled scenes is 0.24-0.54 m).
TEST(MovingCovers, CoverDistanceBoundsTheExactMeshDistanceFromBelow) {
  const std::vector<NamedBody> bodies = moving_bodies();
  constexpr double kCell = 0.05;  // collision.sphere_cell_m's default
  std::vector<BodyGeometry> geometry;
  std::vector<RoundCover> covers;
  for (const NamedBody& b : bodies) {
    geometry.push_back(geometry_detail::make_body_geometry(b.spec, b.name));
    covers.push_back(geometry_detail::make_round_cover(geometry.back(), kCell));
  }
  EXPECT_TRUE(covers[2].exact);
  EXPECT_EQ(covers[2].underestimate_bound_m(), 0.0);
  for (const RoundCover& c : covers) EXPECT_LE(c.max_sphere_radius_m, kCell * std::sqrt(3.0) / 2 + 1e-12);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> gap(0.2, 0.9);
  CoverPairWorkspace ws;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i; j < bodies.size(); ++j) {
      if (i == 2 && j == 2) continue;  // capsule-capsule keeps its closed form in the world
      double worst_below = 0.0, mean_below = 0.0;
      int n = 0;
      for (int trial = 0; trial < 30; ++trial) {
        const Eigen::Isometry3d X_WA = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
        Eigen::Isometry3d X_WB = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
        X_WB.translation() = gap(rng) * Eigen::Vector3d(random_rotation(rng).col(0));
        const Eigen::Isometry3d X_WGA = X_WA * geometry[i].spec.X_BG, X_WGB = X_WB * geometry[j].spec.X_BG;
        const auto exact = geometry_detail::fcl_distance(*geometry[i].fcl_geometry, X_WGA, *geometry[j].fcl_geometry,
                                                         X_WGB, std::numeric_limits<double>::infinity(), false);
        ASSERT_TRUE(exact);
        const auto cover = geometry_detail::cover_distance(covers[i], X_WGA, covers[j], X_WGB,
                                                           std::numeric_limits<double>::infinity(), ws);
        ASSERT_TRUE(cover);
        // Conservative: never above the exact distance (FCL's mesh-capsule answers are exact to
        // ~5e-5 m, tandem/geometry/fcl_world.hpp; mesh-mesh to 1e-9 m).
        const double fcl_tolerance = (i == 2 || j == 2) ? 5e-5 : 1e-9;
        EXPECT_LE(cover->distance, exact->distance + fcl_tolerance) << bodies[i].name << " - " << bodies[j].name;
        // ... and below it by at most the stated bound, where the bodies are apart.
        if (cover->distance > 0.0) {
          const double bound = covers[i].underestimate_bound_m() + covers[j].underestimate_bound_m();
          EXPECT_GE(cover->distance, exact->distance - bound - fcl_tolerance) << bodies[i].name << " - " << bodies[j].name;
          // The witness: core points at the reported distance plus both radii.
          EXPECT_NEAR((cover->core_WB - cover->core_WA).norm() - cover->radius_a - cover->radius_b, cover->distance, 1e-12);
          worst_below = std::max(worst_below, exact->distance - cover->distance);
          mean_below += exact->distance - cover->distance;
          ++n;
        }
      }
      std::printf("%s - %s: cover below exact by at most %.4f m (mean %.4f m, %d poses apart), bound %.4f m\n",
                  bodies[i].name.c_str(), bodies[j].name.c_str(), worst_below, n ? mean_below / n : 0.0, n,
                  covers[i].underestimate_bound_m() + covers[j].underestimate_bound_m());
      EXPECT_GT(n, 10);
    }
}

// A seed: pairs whose cover distance reaches it are not answered; below it the answer is the same.
TEST(MovingCovers, SeedCullsWithoutChangingTheAnswer) {
  const BodyGeometry hull = geometry_detail::make_body_geometry(mesh("meshes/pmb2/base_collision.stl"), "hull");
  const BodyGeometry link = geometry_detail::make_body_geometry(capsule(0.03, 0.44), "link");
  const RoundCover a = geometry_detail::make_round_cover(hull, 0.05), b = geometry_detail::make_round_cover(link, 0.05);
  std::mt19937 rng(5);
  CoverPairWorkspace ws;
  int answered = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d X_WA = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
    const Eigen::Isometry3d X_WB = random_pose(rng, Eigen::Vector3d(0.3, 0, 0), 0.3);
    const auto full = geometry_detail::cover_distance(a, X_WA, b, X_WB, std::numeric_limits<double>::infinity(), ws);
    ASSERT_TRUE(full);
    const auto seeded = geometry_detail::cover_distance(a, X_WA, b, X_WB, 0.15, ws);
    EXPECT_EQ(seeded.has_value(), full->distance < 0.15);
    if (seeded) {
      ++answered;
      EXPECT_EQ(seeded->distance, full->distance);
    }
  }
  EXPECT_GT(answered, 5);
}

// cover_distance's culls (cluster pairs, an element of B against a cluster of A, and a sphere of
// A by its reach from its cluster's centre) skip only elements that could not be the answer: the
// distance is the smallest element distance of all pairs, computed with the same operations in
// A's frame, bit for bit. Poses from overlapping to a few dm apart; a hull's spheres against a
// capsule's segment and against the beam's spheres.
TEST(MovingCovers, CullsKeepTheSmallestElementDistanceBitForBit) {
  const BodyGeometry hull = geometry_detail::make_body_geometry(mesh("meshes/pmb2/base_collision.stl"), "hull");
  const BodyGeometry link = geometry_detail::make_body_geometry(capsule(0.03, 0.44), "link");
  const BodyGeometry beam = geometry_detail::make_body_geometry(beam_mesh(), "beam");
  const RoundCover a = geometry_detail::make_round_cover(hull, 0.05);
  ASSERT_FALSE(a.exact);
  ASSERT_EQ(a.element_reach.size(), a.elements.size());
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> gap(0.0, 0.8);
  CoverPairWorkspace ws;
  for (const BodyGeometry* other : {&link, &beam}) {
    const RoundCover b = geometry_detail::make_round_cover(*other, 0.05);
    int apart = 0;
    for (int trial = 0; trial < 60; ++trial) {
      const Eigen::Isometry3d X_WA = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
      Eigen::Isometry3d X_WB = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
      X_WB.translation() = gap(rng) * Eigen::Vector3d(random_rotation(rng).col(0));
      const Eigen::Isometry3d X_AB = X_WA.inverse() * X_WB;
      double smallest = std::numeric_limits<double>::infinity();
      for (const geometry_detail::RoundElement& eb : b.elements) {
        const bool b_point = eb.a_G == eb.b_G;
        const Eigen::Vector3d b0 = X_AB * eb.a_G;
        const Eigen::Vector3d b1 = b_point ? b0 : Eigen::Vector3d(X_AB * eb.b_G);
        const Eigen::Vector3d axis = b1 - b0;
        const double axis2 = b_point ? 0.0 : axis.squaredNorm();
        for (const geometry_detail::RoundElement& ea : a.elements) {
          const Eigen::Vector3d pb =
              b_point ? b0 : Eigen::Vector3d(b0 + std::clamp((ea.a_G - b0).dot(axis) / axis2, 0.0, 1.0) * axis);
          smallest = std::min(smallest, std::sqrt((pb - ea.a_G).squaredNorm()) - ea.radius - eb.radius);
        }
      }
      for (double seed : {std::numeric_limits<double>::infinity(), 0.2}) {
        const auto cover = geometry_detail::cover_distance(a, X_WA, b, X_WB, seed, ws);
        ASSERT_EQ(cover.has_value(), smallest < seed) << "trial " << trial << ", seed " << seed;
        if (!cover) continue;
        EXPECT_EQ(cover->distance, std::max(smallest, 0.0)) << "trial " << trial << ", seed " << seed;
        if (smallest > 0.0 && seed > 1.0) ++apart;
      }
    }
    EXPECT_GT(apart, 20);  // most poses apart (the skips act there), some in overlap
  }
}

// cover_distance's temporal coherence: one workspace carried along paths (small steps toward
// and away from the hull, turning, and random jumps) answers as a new workspace at every pose,
// bit for bit, witnesses included; the bound it keeps is used (a pose beyond the band leaves it
// set). It fails if the bound is not carried by the motion (the approach then goes unanswered).
TEST(MovingCovers, CoherentPairBoundKeepsEveryAnswerBitForBit) {
  const BodyGeometry hull = geometry_detail::make_body_geometry(mesh("meshes/pmb2/base_collision.stl"), "hull");
  const BodyGeometry beam = geometry_detail::make_body_geometry(beam_mesh(), "beam");
  const BodyGeometry link = geometry_detail::make_body_geometry(capsule(0.03, 0.44), "link");
  const RoundCover a = geometry_detail::make_round_cover(hull, 0.05);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  constexpr double kSeed = 0.3;
  for (const BodyGeometry* other : {&beam, &link}) {
    const RoundCover b = geometry_detail::make_round_cover(*other, 0.05);
    CoverPairWorkspace carried;
    int answered = 0, kept = 0;
    const Eigen::Isometry3d X_WA = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
    Eigen::Isometry3d X_WB = random_pose(rng, Eigen::Vector3d(0.8, 0, 0), 0.0);
    for (int step = 0; step < 600; ++step) {
      if (step % 150 == 0) {
        X_WB = random_pose(rng, Eigen::Vector3d(0.8, 0, 0), 0.2);  // a jump
      } else {
        // Toward A for 75 steps, then away, 6 mm a step, turning 0.005 rad about a random axis.
        const Eigen::Vector3d toward = (X_WA.translation() - X_WB.translation()).normalized();
        X_WB.translation() += (step % 150 < 75 ? 0.006 : -0.006) * toward;
        const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
        X_WB.linear() = Eigen::AngleAxisd(0.005, axis).toRotationMatrix() * X_WB.linear();
      }
      CoverPairWorkspace fresh;
      const auto expected = geometry_detail::cover_distance(a, X_WA, b, X_WB, kSeed, fresh);
      const auto got = geometry_detail::cover_distance(a, X_WA, b, X_WB, kSeed, carried);
      ASSERT_EQ(got.has_value(), expected.has_value()) << "step " << step;
      if (carried.memo_a != 0) ++kept;
      if (!got) continue;
      ++answered;
      EXPECT_EQ(got->distance, expected->distance) << "step " << step;
      EXPECT_EQ(got->core_WA, expected->core_WA) << "step " << step;
      EXPECT_EQ(got->core_WB, expected->core_WB) << "step " << step;
      EXPECT_EQ(got->radius_a, expected->radius_a);
      EXPECT_EQ(got->radius_b, expected->radius_b);
    }
    EXPECT_GT(answered, 50);
    EXPECT_GT(kept, 50);
  }
}

// The world with MovingDistance::kSpheres against the exact world on two moving mesh platforms
// (the PMB2 hull and the beam): never above, reported wherever the exact distance is inside the
// activation distance, witnesses consistent; all_pairs requests stay exact; and the witness-point
// model (the penalties' derivative, collision_penalty.cpp) against central differences of the
// reported distance as body B moves along a random twist.
TEST(MovingCovers, WorldSpherePairsAgainstExactAndTheirGradient) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), beam_mesh());
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), platform(1)}};
  FclWorldOptions spheres_options;
  spheres_options.moving_distance = FclWorldOptions::MovingDistance::kSpheres;
  auto spheres = make_fcl_world(scene, pairs, spheres_options);
  auto exact = make_fcl_world(scene, pairs);
  std::mt19937 rng(31);
  DistanceRequest request;
  request.activation_distance_m = 0.5;
  DistanceResult rs, re;
  int compared = 0, differentiated = 0;
  double worst_fd = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Isometry3d X0 = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
    Eigen::Isometry3d X1 = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
    X1.translation() = std::uniform_real_distribution<double>(0.3, 0.8)(rng) * Eigen::Vector3d(random_rotation(rng).col(0));
    spheres->distances(two_poses(X0, X1), request, rs);
    exact->distances(two_poses(X0, X1), request, re);
    if (!re.pairs.empty()) EXPECT_EQ(rs.pairs.size(), 1u) << "a pair inside the band must be reported";
    if (rs.pairs.empty()) continue;
    const PairDistance s = rs.pairs[0];  // a copy: rs is reused below
    if (!re.pairs.empty()) {
      ++compared;
      EXPECT_LE(s.distance_m, re.pairs[0].distance_m + 1e-9);
    }
    if (!(s.distance_m > 1e-3)) continue;
    EXPECT_NEAR((s.p_WB - s.p_WA).norm(), s.distance_m, 1e-12);
    EXPECT_NEAR(s.nhat_AB_W.norm(), 1.0, 1e-12);
    EXPECT_GT(s.round_a_m, 0.0);
    EXPECT_GT(s.round_b_m, 0.0);
    // Witness model: the core point of B fixed in B, d ~ nhat . (core_B - core_A) - r_A - r_B.
    const Eigen::Vector3d core_WA = s.p_WA - s.round_a_m * s.nhat_AB_W, core_WB = s.p_WB + s.round_b_m * s.nhat_AB_W;
    const Eigen::Vector3d core_B1 = X1.inverse() * core_WB;  // in B's frame
    Eigen::Matrix<double, 6, 1> twist;
    for (int k = 0; k < 6; ++k) twist[k] = std::normal_distribution<double>(0.0, 1.0)(rng);
    const auto moved = [&](double h) {
      Eigen::Isometry3d X = X1;
      X.translation() += h * twist.head<3>();
      X.linear() = Eigen::AngleAxisd(h * twist.tail<3>().norm(), twist.tail<3>().normalized()).toRotationMatrix() * X1.linear();
      return X;
    };
    constexpr double h = 1e-6;  // central differences: truncation ~h^2 |d'''|, rounding ~1e-16 / h
    double d[2];
    bool same_pair = true;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Isometry3d X = moved(side == 0 ? h : -h);
      spheres->distances(two_poses(X0, X), request, rs);
      ASSERT_EQ(rs.pairs.size(), 1u);
      const PairDistance& p = rs.pairs[0];
      d[side] = p.distance_m;
      // The nearest element pair must not switch between the two sides (then d has a kink there).
      const Eigen::Vector3d core_b = X.inverse() * (p.p_WB + p.round_b_m * p.nhat_AB_W);
      const Eigen::Vector3d core_a = p.p_WA - p.round_a_m * p.nhat_AB_W;
      same_pair = same_pair && (core_b - core_B1).norm() < 1e-9 && (core_a - core_WA).norm() < 1e-9;
    }
    if (!same_pair) continue;
    const Eigen::Vector3d v_core_B = twist.head<3>() + twist.tail<3>().cross(core_WB - X1.translation());
    const double model = s.nhat_AB_W.dot(v_core_B);
    const double fd = (d[0] - d[1]) / (2 * h);
    EXPECT_NEAR(fd, model, 1e-7 * (1.0 + twist.squaredNorm()));  // measured worst 5e-10
    worst_fd = std::max(worst_fd, std::abs(fd - model));
    ++differentiated;
  }
  std::printf("sphere pairs: %d compared with exact, %d gradients checked, worst |fd - model| %.2e\n", compared,
              differentiated, worst_fd);
  EXPECT_GT(compared, 20);
  EXPECT_GT(differentiated, 20);
  // all_pairs (the clearance report) is exact.
  DistanceRequest all;
  all.all_pairs = true;
  Eigen::Isometry3d X1 = Eigen::Isometry3d::Identity();
  X1.translation() = Eigen::Vector3d(0.6, 0.1, 0.2);
  spheres->distances(two_poses(Eigen::Isometry3d::Identity(), X1), all, rs);
  exact->distances(two_poses(Eigen::Isometry3d::Identity(), X1), all, re);
  ASSERT_EQ(rs.pairs.size(), 1u);
  ASSERT_EQ(re.pairs.size(), 1u);
  EXPECT_EQ(rs.pairs[0].distance_m, re.pairs[0].distance_m);
}

// kRefined: the covers only cull (they are conservative, so no pair the exact engine puts inside
// the activation distance is lost), and every reported distance is FCL's exact one.
TEST(MovingCovers, RefinedReportsTheExactPairsAndDistances) {
  SceneModel scene = two_platforms(mesh("meshes/pmb2/base_collision.stl"), beam_mesh());
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), platform(1)}};
  FclWorldOptions o;
  o.moving_distance = FclWorldOptions::MovingDistance::kRefined;
  auto refined = make_fcl_world(scene, pairs, o);
  auto exact = make_fcl_world(scene, pairs);
  std::mt19937 rng(41);
  DistanceRequest request;
  request.activation_distance_m = 0.3;
  DistanceResult a, b;
  int reported = 0, apart = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::Isometry3d X1 = random_pose(rng, Eigen::Vector3d::Zero(), 0.0);
    X1.translation() = std::uniform_real_distribution<double>(0.3, 0.8)(rng) * Eigen::Vector3d(random_rotation(rng).col(0));
    const BodyPoses poses = two_poses(random_pose(rng, Eigen::Vector3d::Zero(), 0.0), X1);
    refined->distances(poses, request, a);
    exact->distances(poses, request, b);
    ASSERT_EQ(a.pairs.size(), b.pairs.size());
    for (std::size_t k = 0; k < a.pairs.size(); ++k) {
      ++reported;
      // The same FCL query; only the temporal-coherence seed may differ (the answer does not).
      EXPECT_NEAR(a.pairs[k].distance_m, b.pairs[k].distance_m, 1e-9);
      if (a.pairs[k].distance_m > 0.0) {  // (contact has no witness pair)
        ++apart;
        EXPECT_NEAR((a.pairs[k].p_WB - a.pairs[k].p_WA).norm(), a.pairs[k].distance_m, 1e-9);
      }
    }
  }
  EXPECT_GT(reported, 10);
  EXPECT_GT(apart, 5);
}

// Two capsules keep the closed form under kSpheres: the same answer as the default world.
TEST(MovingCovers, PrimitivePairsKeepTheirClosedForms) {
  SceneModel scene = two_platforms(capsule(0.05, 0.3), box(0.2, 0.3, 0.4));
  const std::vector<std::pair<BodyId, BodyId>> pairs = {{platform(0), platform(1)}};
  FclWorldOptions o;
  o.moving_distance = FclWorldOptions::MovingDistance::kSpheres;
  auto spheres = make_fcl_world(scene, pairs, o);
  auto exact = make_fcl_world(scene, pairs);
  std::mt19937 rng(8);
  DistanceRequest request;
  request.activation_distance_m = 1.0;
  DistanceResult a, b;
  for (int trial = 0; trial < 10; ++trial) {
    const BodyPoses poses = two_poses(random_pose(rng, Eigen::Vector3d::Zero(), 0.2),
                                      random_pose(rng, Eigen::Vector3d(0.5, 0, 0), 0.2));
    spheres->distances(poses, request, a);
    exact->distances(poses, request, b);
    ASSERT_EQ(a.pairs.size(), b.pairs.size());
    for (std::size_t k = 0; k < a.pairs.size(); ++k) EXPECT_EQ(a.pairs[k].distance_m, b.pairs[k].distance_m);
  }
}


// scenes/paper-meshes.yaml with `static_distance: field` and `moving_distance: spheres`: the
// penalties see the field and the covers (make_planning_world), the plan converges and the exact
// clearance report (make_scene_world) gives the exact plan's verdict. Reference: the scene as it
// is (every pair exact) keeps min clearance 0.06664 m (leader/link2 - column, docs/PERFORMANCE.md,
// "Moving pairs through sphere covers"); the issue asks for the same verdict within 5 mm. The
// report runs on every 4th output sample (25 Hz; the arm moves well under 1 cm between them) and
// on the last one, where the minimum lies.
TEST(MovingCovers, PaperMeshesPlansWithCoversAndKeepsTheExactVerdict) {
  SceneModel scene = load_scene(repo_file("scenes/paper-meshes.yaml"));
  scene.collision.static_distance = CollisionSettings::StaticDistance::kField;
  scene.collision.moving_distance = CollisionSettings::MovingDistance::kSpheres;
  scene.generator.wall_time_limit_s = 900.0;  // sanitizer builds
  PlanResult r;
  const ClearanceReport c = plan_and_exact_clearance(scene, r);
  ASSERT_TRUE(r.converged);
  std::printf("paper-meshes with field + covers: min clearance %.5f m (exact report), T %.4f s, %ld right-hand sides\n",
              c.min_clearance_m, r.final_time_s, r.rhs_evaluations);
  EXPECT_GE(c.min_clearance_m, scene.collision.delta_m);
  EXPECT_EQ(c.violations(), 0);
  constexpr double kExactPlanClearance = 0.06664;  // the exact plan's, measured (see above)
  EXPECT_NEAR(c.min_clearance_m, kExactPlanClearance, 0.005);
}

}  // namespace
}  // namespace tandem
