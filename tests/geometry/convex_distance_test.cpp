// Closed-form swept-primitive distances, checked by an exact certificate: for disjoint convex
// sets, witness points p_A in A and p_B in B with separating slab {n.p_A <= n.x <= n.p_B},
// n = (p_B - p_A)/d, prove that d is the distance (every path from A to B crosses the slab).

#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <memory>
#include <random>

#include "geometry/convex_distance.hpp"
#include "geometry/scene_builder.hpp"

namespace tandem::geometry_detail {
namespace {

using Eigen::Vector3d;
using Core = SweptPrimitive::Core;

// Support value max_{x in S} n.x of a swept primitive.
double support(const SweptPrimitive& s, const Vector3d& n) {
  double core = 0.0;
  if (s.core == Core::kBox) {
    const Vector3d n_B = s.box.X_FB.linear().transpose() * n;
    core = n.dot(s.box.X_FB.translation()) + s.box.half.dot(n_B.cwiseAbs());
  } else {
    core = std::max(n.dot(s.p0_F), n.dot(s.p1_F));
  }
  return core + s.radius * n.norm();
}

// Distance from a point to the swept primitive (0 inside).
double point_distance(const SweptPrimitive& s, const Vector3d& p) {
  const double core = s.core == Core::kBox ? point_box_distance(p, s.box).distance
                                           : segment_segment_distance(s.p0_F, s.p1_F, p, p).distance;
  return std::max(0.0, core - s.radius);
}

SweptPrimitive random_primitive(std::mt19937& rng, Core core) {
  std::uniform_real_distribution<double> size(0.02, 0.6), position(-0.8, 0.8);
  SweptPrimitive s;
  s.core = core;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = testing::random_rotation(rng);
  // Every fourth primitive is axis-aligned: the face-parallel cases where GJK fails.
  std::uniform_int_distribution<int> quarter(0, 3);
  if (quarter(rng) == 0) X.linear().setIdentity();
  X.translation() = Vector3d(position(rng), position(rng), position(rng));
  if (core == Core::kBox) {
    s.box.X_FB = X;
    s.box.half = Vector3d(size(rng), size(rng), size(rng));
  } else {
    const double half_length = core == Core::kSegment ? size(rng) : 0.0;
    s.p0_F = X * Vector3d(0, 0, -half_length);
    s.p1_F = X * Vector3d(0, 0, half_length);
    s.radius = size(rng) * 0.5;
  }
  return s;
}

void check_certificate(const SweptPrimitive& a, const SweptPrimitive& b, const Witness& w) {
  // Rounding of inputs of a few metres: 1e-9 m is far above double precision, far below any
  // geometric error of interest.
  constexpr double kTol = 1e-9;
  EXPECT_GE(w.distance, 0.0);
  if (w.distance <= 0.0) return;  // contact: checked by expect_overlap
  EXPECT_NEAR(point_distance(a, w.p_FA), 0.0, kTol);
  EXPECT_NEAR(point_distance(b, w.p_FB), 0.0, kTol);
  EXPECT_NEAR((w.p_FB - w.p_FA).norm(), w.distance, kTol);
  const Vector3d n = (w.p_FB - w.p_FA) / w.distance;
  EXPECT_LE(support(a, n), n.dot(w.p_FA) + kTol);
  EXPECT_LE(support(b, -n), -n.dot(w.p_FB) + kTol);
}

std::shared_ptr<fcl::CollisionGeometryd> to_fcl(const SweptPrimitive& s, Eigen::Isometry3d& X_FG) {
  X_FG.setIdentity();
  if (s.core == Core::kBox) {
    X_FG = s.box.X_FB;
    return std::make_shared<fcl::Boxd>(2.0 * s.box.half);
  }
  const Vector3d axis = s.p1_F - s.p0_F;
  X_FG.translation() = 0.5 * (s.p0_F + s.p1_F);
  if (axis.norm() < 1e-12) return std::make_shared<fcl::Sphered>(s.radius);
  X_FG.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis).toRotationMatrix();
  return std::make_shared<fcl::Capsuled>(s.radius, axis.norm());
}

// An overlap claim, checked independently: for point/segment cores a point of both sets on the
// line of the core witnesses; for boxes FCL's collision test (its own box SAT / GJK), allowing
// grazing contacts that FCL measures within 1e-6 m.
void expect_overlap(const SweptPrimitive& a, const SweptPrimitive& b) {
  if (a.core != Core::kBox && b.core != Core::kBox) {
    const Witness core = segment_segment_distance(a.p0_F, a.p1_F, b.p0_F, b.p1_F);
    ASSERT_LE(core.distance, a.radius + b.radius + 1e-12);
    const double t = a.radius + b.radius > 0 ? a.radius / (a.radius + b.radius) : 0.0;
    const Vector3d m = core.p_FA + t * (core.p_FB - core.p_FA);
    EXPECT_LE(point_distance(a, m), 1e-9);
    EXPECT_LE(point_distance(b, m), 1e-9);
    return;
  }
  Eigen::Isometry3d X_a, X_b;
  const auto ga = to_fcl(a, X_a), gb = to_fcl(b, X_b);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  if (fcl::collide(ga.get(), X_a, gb.get(), X_b, request, result) > 0) return;
  fcl::DistanceRequestd drequest;
  drequest.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd dresult;
  fcl::distance(ga.get(), X_a, gb.get(), X_b, drequest, dresult);
  EXPECT_LT(dresult.min_distance, 1e-6) << "closed form says overlap, FCL says apart";
}

const char* core_name(Core c) {
  return c == Core::kPoint ? "point" : c == Core::kSegment ? "segment" : "box";
}

class SweptPairs : public ::testing::TestWithParam<std::pair<Core, Core>> {};

TEST_P(SweptPairs, ExactByCertificateAndOrderIndependent) {
  std::mt19937 rng(20240611);
  int separated = 0, touching = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const SweptPrimitive a = random_primitive(rng, GetParam().first);
    const SweptPrimitive b = random_primitive(rng, GetParam().second);
    const Witness ab = swept_distance(a, b);
    const Witness ba = swept_distance(b, a);
    check_certificate(a, b, ab);
    check_certificate(b, a, ba);  // swapped order: its points are a valid witness pair too
    EXPECT_NEAR(ab.distance, ba.distance, 1e-12);
    if (ab.distance > 0.0) {
      ++separated;
      // The witness points need not be the same: parallel edges and faces (a quarter of the
      // primitives are axis-aligned) have a whole set of closest pairs. Both are certified above;
      // their normals agree, since the closest-pair direction of convex sets is unique.
      EXPECT_LE((ab.p_FB - ab.p_FA).normalized().dot((ba.p_FA - ba.p_FB).normalized()), 1.0 + 1e-12);
      EXPECT_GE((ab.p_FB - ab.p_FA).normalized().dot((ba.p_FA - ba.p_FB).normalized()), 1.0 - 1e-9);
    } else {
      ++touching;
      expect_overlap(a, b);
    }
  }
  // The random scene must exercise both outcomes, or the test proves nothing.
  EXPECT_GT(separated, 200);
  EXPECT_GT(touching, 50);
}

INSTANTIATE_TEST_SUITE_P(
    AllCores, SweptPairs,
    ::testing::Values(std::pair{Core::kPoint, Core::kPoint}, std::pair{Core::kPoint, Core::kSegment},
                      std::pair{Core::kSegment, Core::kSegment}, std::pair{Core::kPoint, Core::kBox},
                      std::pair{Core::kSegment, Core::kBox}, std::pair{Core::kBox, Core::kBox}),
    [](const auto& info) {
      return std::string(core_name(info.param.first)) + "_" + core_name(info.param.second);
    });

TEST(BoxBox, FaceParallelBoxesOverFloor) {
  // A platform-like box 2 cm above a floor slab, both axis-aligned and offset: the fcl#508 case
  // where GJK overestimates by up to 1.5 cm.
  Obb platform, floor;
  platform.half = Vector3d(0.4, 0.3, 0.1);
  platform.X_FB.translation() = Vector3d(0.13, -0.07, 0.14);
  floor.half = Vector3d(2.0, 2.0, 0.02);
  const Witness w = box_box_distance(platform, floor);
  EXPECT_NEAR(w.distance, 0.02, 1e-12);
  EXPECT_NEAR(w.p_FA.z(), 0.04, 1e-12);
  EXPECT_NEAR(w.p_FB.z(), 0.02, 1e-12);
}

}  // namespace
}  // namespace tandem::geometry_detail
