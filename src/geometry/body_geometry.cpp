// FCL geometry for GeometrySpec, with a process-wide mesh/BVH cache.

#include "geometry/body_geometry.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include <tandem/core/error.hpp>

namespace tandem::geometry_detail {
namespace {

struct CachedMesh {
  std::shared_ptr<const TriangleMesh> mesh;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh;
  Obb obb_G;
};

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh_of(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel(static_cast<int>(mesh.triangles.size()), static_cast<int>(mesh.vertices.size()));
  for (const auto& t : mesh.triangles)
    bvh->addTriangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

std::shared_ptr<const CachedMesh> load_cached_mesh(const std::string& file,
                                                   const Eigen::Vector3d& scale) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, double, double, double>, std::weak_ptr<const CachedMesh>>
      cache;
  const auto key = std::make_tuple(std::filesystem::absolute(file).lexically_normal().string(),
                                   scale.x(), scale.y(), scale.z());
  std::lock_guard lock(mutex);
  if (auto hit = cache[key].lock()) return hit;
  auto entry = std::make_shared<CachedMesh>();
  auto mesh = std::make_shared<TriangleMesh>(load_mesh(file, scale));
  entry->bvh = bvh_of(*mesh);
  entry->obb_G = bounding_obb(*mesh);
  entry->mesh = std::move(mesh);
  cache[key] = entry;
  return entry;
}

Obb box_along(const TriangleMesh& mesh, const Eigen::Matrix3d& R_GA) {
  Eigen::AlignedBox3d b;
  for (const auto& v : mesh.vertices) b.extend(R_GA.transpose() * v);
  Obb obb;
  obb.X_FB.linear() = R_GA;
  obb.X_FB.translation() = R_GA * b.center();
  obb.half = 0.5 * b.sizes();
  return obb;
}

void require_positive(double value, const std::string& owner, const std::string& field) {
  throw_unless(std::isfinite(value) && value > 0.0,
               owner + ": geometry." + field + ": expected a positive number, got " +
                   std::to_string(value));
}

SweptPrimitive sphere_around(const Eigen::Vector3d& centre, double radius) {
  SweptPrimitive s;
  s.core = SweptPrimitive::Core::kPoint;
  s.p0_F = s.p1_F = centre;
  s.radius = radius * (1.0 + 1e-12) + 1e-9;  // rounding: keep every point inside
  return s;
}

// A sphere about the centre of the bounding box that holds every vertex (at most sqrt(3) times
// the smallest enclosing sphere; for the round, symmetric bases it is meant for, close to it).
SweptPrimitive bounding_sphere(const TriangleMesh& mesh, const Obb& obb) {
  const Eigen::Vector3d centre = obb.X_FB.translation();
  double radius = 0.0;
  for (const auto& v : mesh.vertices) radius = std::max(radius, (v - centre).norm());
  return sphere_around(centre, radius);
}

}  // namespace

TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(0.5 * Eigen::Vector3d((k & 1) ? size.x() : -size.x(),
                                                  (k & 2) ? size.y() : -size.y(),
                                                  (k & 4) ? size.z() : -size.z()));
  // Two triangles per face, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}


Obb bounding_obb(const TriangleMesh& mesh) {
  Obb best = box_along(mesh, Eigen::Matrix3d::Identity());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) mean += v;
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) covariance += (v - mean) * (v - mean).transpose();
  Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Obb principal = box_along(mesh, axes);
  if (principal.half.prod() < best.half.prod()) best = principal;
  best.half.array() += 1e-9;  // rounding of R^T v: keep every vertex inside
  return best;
}

BodyGeometry make_body_geometry(const GeometrySpec& spec, const std::string& owner) {
  using Type = GeometrySpec::Type;
  using Core = SweptPrimitive::Core;
  BodyGeometry g;
  g.spec = spec;
  SweptPrimitive& p = g.proxy_G;
  switch (spec.type) {
    case Type::kBox:
      for (int i = 0; i < 3; ++i) require_positive(spec.size_m[i], owner, "size_m");
      g.fcl_geometry = std::make_shared<fcl::Boxd>(spec.size_m);
      g.fcl_as_mesh = bvh_of(box_mesh(spec.size_m));
      p.core = Core::kBox;
      p.box.half = 0.5 * spec.size_m;
      g.proxy_is_exact = true;
      break;
    case Type::kSphere:
      require_positive(spec.radius_m, owner, "radius_m");
      g.fcl_geometry = std::make_shared<fcl::Sphered>(spec.radius_m);
      p.core = Core::kPoint;
      p.radius = spec.radius_m;
      g.proxy_is_exact = true;
      break;
    case Type::kCapsule:
      require_positive(spec.radius_m, owner, "radius_m");
      require_positive(spec.length_m, owner, "length_m");
      g.fcl_geometry = std::make_shared<fcl::Capsuled>(spec.radius_m, spec.length_m);
      p.core = Core::kSegment;
      p.p0_F = Eigen::Vector3d(0, 0, -0.5 * spec.length_m);
      p.p1_F = Eigen::Vector3d(0, 0, 0.5 * spec.length_m);
      p.radius = spec.radius_m;
      g.proxy_is_exact = true;
      break;
    case Type::kCylinder:
      require_positive(spec.radius_m, owner, "radius_m");
      require_positive(spec.length_m, owner, "length_m");
      g.fcl_geometry = std::make_shared<fcl::Cylinderd>(spec.radius_m, spec.length_m);
      p.core = Core::kBox;
      p.box.half = Eigen::Vector3d(spec.radius_m, spec.radius_m, 0.5 * spec.length_m);
      if (spec.proxy == GeometrySpec::Proxy::kSphere) p = sphere_around(Eigen::Vector3d::Zero(), p.box.half.norm());
      break;
    case Type::kMesh: {
      const auto cached = load_cached_mesh(spec.mesh_file, spec.mesh_scale);
      // Aliasing pointers keep the cache entry alive as long as a world uses it.
      g.fcl_geometry = std::shared_ptr<fcl::CollisionGeometryd>(cached, cached->bvh.get());
      g.mesh = std::shared_ptr<const TriangleMesh>(cached, cached->mesh.get());
      p.core = Core::kBox;
      p.box = cached->obb_G;
      if (spec.proxy == GeometrySpec::Proxy::kSphere) p = bounding_sphere(*cached->mesh, cached->obb_G);
      break;
    }
    case Type::kNone:
      throw Error(owner + ": geometry: expected a box, cylinder, capsule, sphere or mesh, got none");
  }
  if (spec.type != Type::kMesh) g.fcl_geometry->computeLocalAABB();  // the BVH is shared: done once
  return g;
}

}  // namespace tandem::geometry_detail
