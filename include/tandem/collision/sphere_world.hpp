#pragma once
/// @file
/// An analytic collision world: every body is a union of spheres fixed in its body frame (the
/// "discretisation of the mobile manipulator" of the paper's reference [21]); static bodies hold
/// spheres fixed in the world. Distances in closed form, exact, without FCL. Used by tests and by
/// scenes that only need coarse bodies.

#include <Eigen/Core>
#include <vector>

#include <tandem/collision/collision_world.hpp>

namespace tandem {

struct SphereSet {
  BodyId body;
  std::vector<Eigen::Vector3d> centres;  ///< in the body frame (static bodies: world frame)
  std::vector<double> radii_m;
};

class SphereCollisionWorld final : public CollisionWorld {
 public:
  /// @throws Error when a pair names a body without spheres or a radius is not positive.
  SphereCollisionWorld(std::vector<SphereSet> bodies, std::vector<std::pair<BodyId, BodyId>> pairs);
  const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const override { return pairs_; }
  void distances(const BodyPoses& poses, const DistanceRequest& request, DistanceResult& result) override;
  /// The farthest sphere surface from the body's origin.
  double reach_m(const BodyId& body) const override;

 private:
  const SphereSet& set_of(const BodyId& body) const;
  std::vector<SphereSet> bodies_;
  std::vector<std::pair<BodyId, BodyId>> pairs_;
};

}  // namespace tandem
