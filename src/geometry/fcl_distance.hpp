#pragma once
// Seeded FCL distance with the witness points put back in the caller's order (design.md
// section 7: FCL swaps the pair for octree and primitive-vs-mesh queries).

#include <fcl/geometry/collision_geometry.h>

#include <limits>
#include <optional>

#include "geometry/convex_distance.hpp"

namespace tandem::geometry_detail {

/// Distance between geometry a at X_WA and b at X_WB, if it is below `seed_m` (pass infinity
/// for an unbounded query). p_FA is on a and p_FB on b, in W. Contact gives distance 0.
/// `both_solvers`: run the libccd and the independent GJK solvers and keep the smaller answer
/// (a guard against GJK overestimates for primitive pairs).
std::optional<Witness> fcl_distance(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_WA,
                                    const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& X_WB,
                                    double seed_m, bool both_solvers);

}  // namespace tandem::geometry_detail
