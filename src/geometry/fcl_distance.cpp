#include "geometry/fcl_distance.hpp"

#include <fcl/narrowphase/distance.h>

namespace tandem::geometry_detail {
namespace {

std::optional<Witness> one_solver(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_WA,
                                  const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& X_WB,
                                  double seed_m, fcl::GJKSolverType solver) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.gjk_solver_type = solver;
  fcl::DistanceResultd result;
  // Seed (docs/design.md, "FCL, OctoMap and assimp"): traversal prunes every bounding volume farther than the seed.
  if (std::isfinite(seed_m)) result.min_distance = seed_m;
  fcl::distance(&a, X_WA, &b, X_WB, request, result);
  if (result.o1 == nullptr && result.o2 == nullptr) return std::nullopt;  // nothing below seed
  if (result.min_distance >= seed_m) return std::nullopt;
  Witness w;
  w.distance = std::max(0.0, result.min_distance);
  // nearest_points[0] belongs to result.o1. Identical geometries (a shared mesh) are never
  // swapped: FCL swaps only to put the octree or the BVH first.
  const bool swapped = (&a != &b) && result.o1 == &b;
  w.p_FA = swapped ? result.nearest_points[1] : result.nearest_points[0];
  w.p_FB = swapped ? result.nearest_points[0] : result.nearest_points[1];
  return w;
}

}  // namespace

std::optional<Witness> fcl_distance(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_WA,
                                    const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& X_WB,
                                    double seed_m, bool both_solvers) {
  auto best = one_solver(a, X_WA, b, X_WB, seed_m, fcl::GST_LIBCCD);
  if (!both_solvers) return best;
  const double seed2 = best ? best->distance : seed_m;
  if (best && best->distance <= 0.0) return best;
  auto other = one_solver(a, X_WA, b, X_WB, seed2, fcl::GST_INDEP);
  return other ? other : best;
}

}  // namespace tandem::geometry_detail
