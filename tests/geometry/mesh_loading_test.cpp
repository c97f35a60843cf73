// Mesh loading on the real files of meshes/ (SOURCES.md traps) and on small generated files.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <tandem/core/error.hpp>
#include <tandem/geometry/mesh.hpp>

#include <string>

namespace tandem {
namespace {

std::string repo_file(const std::string& relative) {
  return std::string(TANDEM_SOURCE_DIR) + "/" + relative;
}

// SOURCES.md rounds bounding boxes to the printed digits; 1 mm (or 1e-4 m for the small r200
// camera) covers that rounding.
void expect_bounds(const MeshBounds& b, const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                   double tolerance) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.min_G[i], min[i], tolerance) << "axis " << i;
    EXPECT_NEAR(b.max_G[i], max[i], tolerance) << "axis " << i;
  }
}

TEST(MeshLoading, MillimetreStlWithScale) {
  const TriangleMesh m =
      load_mesh(repo_file("meshes/open_manipulator_x/link2.stl"), Eigen::Vector3d::Constant(0.001));
  EXPECT_EQ(m.triangles.size(), 7866u);
  expect_bounds(mesh_bounds(m), {-0.0235, -0.019, 0.0}, {0.0235, 0.0234, 0.06383}, 1e-4);
}

TEST(MeshLoading, PerAxisScaleAndMirror) {
  const std::string file = repo_file("meshes/open_manipulator_x/link2.stl");
  const TriangleMesh m = load_mesh(file, Eigen::Vector3d(0.001, -0.002, 0.003));
  expect_bounds(mesh_bounds(m), {-0.0235, -0.0468, 0.0}, {0.0235, 0.038, 0.19149}, 3e-4);
}

// Signed volume of a closed mesh: positive when the triangles wind counter-clockwise seen from
// outside.
double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

TEST(MeshLoading, MirrorScaleKeepsOutwardWinding) {
  const std::string file = repo_file("tests/data/tetra_ascii.stl");
  EXPECT_NEAR(signed_volume(load_mesh(file, Eigen::Vector3d::Ones())), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(signed_volume(load_mesh(file, Eigen::Vector3d(-2, 1, 1))), 2.0 / 6.0, 1e-12);
}

TEST(MeshLoading, BinaryStlWhoseHeaderSaysSolidMatchesDae) {
  const TriangleMesh stl = load_mesh(repo_file("meshes/husky/base_link.stl"), Eigen::Vector3d::Ones());
  const TriangleMesh dae = load_mesh(repo_file("meshes/husky/base_link.dae"), Eigen::Vector3d::Ones());
  EXPECT_EQ(stl.triangles.size(), 8164u);
  EXPECT_EQ(dae.triangles.size(), 7260u);
  const Eigen::Vector3d min(-0.4044, -0.2855, -0.0032), max(0.4044, 0.2855, 0.2243);
  expect_bounds(mesh_bounds(stl), min, max, 1e-3);
  expect_bounds(mesh_bounds(dae), min, max, 1e-3);
}

TEST(MeshLoading, ColladaTenthInchUnitAndSkippedLines) {
  const TriangleMesh m = load_mesh(repo_file("meshes/turtlebot3/r200.dae"), Eigen::Vector3d::Ones());
  EXPECT_EQ(m.triangles.size(), 1572u);
  const Eigen::Vector3d size = mesh_bounds(m).size();
  EXPECT_NEAR(size.x(), 0.130, 1e-4);
  EXPECT_NEAR(size.y(), 0.020, 1e-4);
  // SOURCES.md gives 0.0078 m, but that box includes the vertices of the 4 <lines> primitives
  // (z up to 2.83 file units); the triangles alone reach z = 2.244, i.e. (2.244 + 0.242) *
  // 0.00254 = 0.00631 m (checked with a separate XML parse of the file).
  EXPECT_NEAR(size.z(), 0.00631, 1e-4);
  EXPECT_LT(size.z(), 0.0078 - 1e-3);  // the line vertices were dropped
}

TEST(MeshLoading, ColladaInchUnitAndNodeHierarchy) {
  const TriangleMesh m = load_mesh(repo_file("meshes/objects/2x4x48.dae"), Eigen::Vector3d::Ones());
  EXPECT_EQ(m.triangles.size(), 152u);
  // Centred on the origin only if the instance_node translation is followed.
  expect_bounds(mesh_bounds(m), {-0.6096, -0.0198, -0.0452}, {0.6096, 0.0198, 0.0452}, 1e-3);
}

TEST(MeshLoading, ColladaYUpLabelIsIgnored) {
  const TriangleMesh m =
      load_mesh(repo_file("meshes/pmb2/base_collision.dae"), Eigen::Vector3d::Ones());
  EXPECT_EQ(m.triangles.size(), 380u);
  expect_bounds(mesh_bounds(m), {-0.2686, -0.2689, -0.095}, {0.269, 0.2689, 0.2}, 1e-3);
}

TEST(MeshLoading, AsciiStlObjAndPly) {
  const TriangleMesh tetra = load_mesh(repo_file("tests/data/tetra_ascii.stl"), Eigen::Vector3d::Ones());
  EXPECT_EQ(tetra.triangles.size(), 4u);
  // STL gives one normal per facet, so JoinIdenticalVertices keeps corners with different
  // normals apart: 12 vertices, not 4. Distances only need the triangles.
  EXPECT_EQ(tetra.vertices.size(), 12u);
  expect_bounds(mesh_bounds(tetra), {0, 0, 0}, {1, 1, 1}, 1e-12);

  const TriangleMesh quad = load_mesh(repo_file("tests/data/quad.obj"), Eigen::Vector3d::Ones());
  EXPECT_EQ(quad.triangles.size(), 2u);  // triangulated
  expect_bounds(mesh_bounds(quad), {0, 0, 0}, {2, 1, 0}, 1e-12);

  const TriangleMesh cube = load_mesh(repo_file("tests/data/cube.ply"), Eigen::Vector3d::Constant(2));
  EXPECT_EQ(cube.triangles.size(), 12u);
  expect_bounds(mesh_bounds(cube), {-1, -1, -1}, {1, 1, 1}, 1e-12);
}

void expect_error_mentioning(const std::string& file, const std::string& what,
                             const Eigen::Vector3d& scale = Eigen::Vector3d::Ones()) {
  try {
    load_mesh(file, scale);
    ADD_FAILURE() << "no error for " << file;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(MeshLoading, BadFilesThrowNamingTheFile) {
  expect_error_mentioning(repo_file("tests/data/does_not_exist.stl"), "not found");
  expect_error_mentioning(repo_file("tests/data/empty.stl"), "empty");
  expect_error_mentioning(repo_file("tests/data/corrupt_binary.stl"), "cannot read mesh");
  expect_error_mentioning(repo_file("tests/data/garbage_ascii.stl"), "mesh");
  expect_error_mentioning(repo_file("tests/data/lines_only.obj"), "no triangles");
  expect_error_mentioning(repo_file("tests/data/tetra_ascii.stl"), "scale",
                          Eigen::Vector3d(1, 0, 1));
}

}  // namespace
}  // namespace tandem
