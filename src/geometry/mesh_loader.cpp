// Mesh files through assimp (docs/design.md, "FCL, OctoMap and assimp": flags, COLLADA units and up axis).

#include <tandem/core/error.hpp>
#include <tandem/geometry/mesh.hpp>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace tandem {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return out;
}

// Appends the triangles of `node` and its children, with X_RN the node's pose in the root frame
// R (a general affine map: COLLADA units come through it as a scale).
void append_node(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_RParent,
                 TriangleMesh& out) {
  const Eigen::Matrix4d X_RN = X_RParent * to_eigen(node.mTransformation);
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;  // points and lines
    const int first = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector4d p_R = X_RN * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      out.vertices.emplace_back(p_R.head<3>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // SortByPType leaves mixed meshes only if asked
      out.triangles.emplace_back(first + static_cast<int>(face.mIndices[0]),
                                 first + static_cast<int>(face.mIndices[1]),
                                 first + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    append_node(scene, *node.mChildren[c], X_RN, out);
}

// Keeps only the vertices the triangles use (a mesh with lines has vertices of its own).
void drop_unused_vertices(TriangleMesh& mesh) {
  std::vector<int> new_index(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  for (auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      int& n = new_index[static_cast<std::size_t>(t[i])];
      if (n < 0) {
        n = static_cast<int>(kept.size());
        kept.push_back(mesh.vertices[static_cast<std::size_t>(t[i])]);
      }
      t[i] = n;
    }
  mesh.vertices = std::move(kept);
}

}  // namespace

MeshBounds mesh_bounds(const TriangleMesh& mesh) {
  const double inf = std::numeric_limits<double>::infinity();
  MeshBounds b{Eigen::Vector3d::Constant(inf), Eigen::Vector3d::Constant(-inf)};
  for (const auto& v : mesh.vertices) {
    b.min_G = b.min_G.cwiseMin(v);
    b.max_G = b.max_G.cwiseMax(v);
  }
  return b;
}

TriangleMesh load_mesh(const std::string& file, const Eigen::Vector3d& scale) {
  namespace fs = std::filesystem;
  throw_unless(scale.allFinite() && (scale.array() != 0.0).all(),
               file + ": mesh scale: expected three non-zero finite numbers, got (" +
                   std::to_string(scale.x()) + ", " + std::to_string(scale.y()) + ", " +
                   std::to_string(scale.z()) + ")");
  std::error_code ec;
  throw_unless(fs::is_regular_file(file, ec), file + ": mesh file not found");
  throw_unless(fs::file_size(file, ec) > 0 && !ec, file + ": mesh file is empty");

  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Points and lines are removed by SortByPType + this setting, so no mesh is only lines.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    const std::string reason = importer.GetErrorString();
    // SortByPType removed every mesh: the file had only points and lines.
    throw_unless(reason.find("No meshes remaining") == std::string::npos,
                 file + ": mesh has no triangles (only points or lines)");
    throw Error(file + ": cannot read mesh: " + reason);
  }

  TriangleMesh mesh;
  append_node(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), mesh);
  throw_unless(!mesh.triangles.empty(), file + ": mesh has no triangles");
  drop_unused_vertices(mesh);

  for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
  if (scale.prod() < 0.0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  for (const auto& v : mesh.vertices)
    throw_unless(v.allFinite(), file + ": mesh has a non-finite vertex coordinate");
  return mesh;
}

}  // namespace tandem
