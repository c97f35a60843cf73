#pragma once
// Bodies inside a mesh: FCL measures a mesh by its surface, so a body wholly inside a closed mesh
// (a platform mesh scaled by mistake to engulf the others, an arm reaching into a hollow shell)
// gets a positive distance and looks clear. The clearance report warns of such pairs.

#include <utility>
#include <vector>

#include <tandem/collision/collision_world.hpp>
#include <tandem/geometry/mesh.hpp>

namespace tandem::geometry_detail {

/// Whether `mesh`, placed at X_WG, surrounds the point p_W: of six rays from the point, along
/// the axis directions of W (each tilted by about a degree), at most one leaves without meeting a
/// triangle. One free direction is allowed because collision hulls are often covers open below
/// (PAL's PMB2 base is); a desk or a shelf open at both ends leaves two or more.
bool mesh_surrounds_point(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& p_W);

/// A checked pair whose `outer` body is a mesh that surrounds the centre of the `inner` body.
struct Enclosure {
  BodyId outer;
  BodyId inner;
};

/// The enclosures among `pairs` at `poses` (maps take no part: their voxels are solid).
/// @throws Error for a body without geometry or an unreadable mesh.
std::vector<Enclosure> find_enclosures(const SceneModel& scene, const std::vector<std::pair<BodyId, BodyId>>& pairs,
                                       const BodyPoses& poses);

}  // namespace tandem::geometry_detail
