// Bodies inside a mesh (issue 9, item 2): FCL measures a mesh by its surface, so the clearance
// report needs its own test of "inside". The test is exact ray-triangle geometry, so the cases
// below are decided with margins of centimetres on unit-sized meshes; no tolerance is involved.

#include <gtest/gtest.h>

#include "geometry/enclosure.hpp"

namespace tandem::geometry_detail {
namespace {

/// A closed axis-aligned cube of edge `a` about the origin (12 triangles, outward winding).
TriangleMesh cube(double a) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * a, (i & 2 ? 0.5 : -0.5) * a, (i & 4 ? 0.5 : -0.5) * a);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(Enclosure, AClosedCubeSurroundsPointsInsideItOnly) {
  const TriangleMesh m = cube(1.0);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(mesh_surrounds_point(m, I, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(mesh_surrounds_point(m, I, Eigen::Vector3d(0.45, -0.45, 0.4)));
  EXPECT_FALSE(mesh_surrounds_point(m, I, Eigen::Vector3d(0.55, 0.0, 0.0)));
  EXPECT_FALSE(mesh_surrounds_point(m, I, Eigen::Vector3d(0.0, 0.0, -2.0)));
}

TEST(Enclosure, TheMeshPoseIsApplied) {
  const TriangleMesh m = cube(1.0);
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = Eigen::Vector3d(5.0, -2.0, 1.0);
  X_WG.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_TRUE(mesh_surrounds_point(m, X_WG, X_WG * Eigen::Vector3d(0.3, 0.2, -0.3)));
  EXPECT_FALSE(mesh_surrounds_point(m, X_WG, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(mesh_surrounds_point(m, X_WG, X_WG * Eigen::Vector3d(0.0, 0.6, 0.0)));
}

TEST(Enclosure, ACoverOpenBelowSurroundsButAnOpenShellDoesNot) {
  // A cover open below (a platform hull like PAL's PMB2 base) still surrounds its inside; a
  // desk or a shelf open at both ends does not.
  TriangleMesh cover = cube(1.0);
  cover.triangles.erase(cover.triangles.begin(), cover.triangles.begin() + 2);  // the z = -a/2 face
  EXPECT_TRUE(mesh_surrounds_point(cover, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero()));
  TriangleMesh shell = cover;
  shell.triangles.erase(shell.triangles.begin(), shell.triangles.begin() + 2);  // and the z = +a/2 face
  EXPECT_FALSE(mesh_surrounds_point(shell, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero()));
}

}  // namespace
}  // namespace tandem::geometry_detail
