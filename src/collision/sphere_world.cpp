#include <tandem/collision/sphere_world.hpp>

#include <algorithm>

#include <tandem/core/error.hpp>

namespace tandem {
namespace {

Eigen::Vector3d to_world(const BodyPoses& poses, const BodyId& body, const Eigen::Vector3d& c) {
  return body.is_static() ? c : Eigen::Vector3d(poses.pose(body) * c);
}

}  // namespace

SphereCollisionWorld::SphereCollisionWorld(std::vector<SphereSet> bodies, std::vector<std::pair<BodyId, BodyId>> pairs)
    : bodies_(std::move(bodies)), pairs_(std::move(pairs)) {
  for (const SphereSet& s : bodies_) {
    throw_unless(s.centres.size() == s.radii_m.size() && !s.centres.empty(),
                 "SphereCollisionWorld: a body needs as many radii as centres, and at least one sphere");
    for (double r : s.radii_m) throw_unless(r > 0.0, "SphereCollisionWorld: radius must be positive, got " + std::to_string(r));
  }
  for (const auto& [a, b] : pairs_) {
    set_of(a);
    set_of(b);
  }
}

const SphereSet& SphereCollisionWorld::set_of(const BodyId& body) const {
  const auto it = std::find_if(bodies_.begin(), bodies_.end(), [&](const SphereSet& s) { return s.body == body; });
  throw_unless(it != bodies_.end(), "SphereCollisionWorld: a checked pair names a body without spheres");
  return *it;
}

void SphereCollisionWorld::distances(const BodyPoses& poses, const DistanceRequest& request, DistanceResult& result) {
  result.pairs.clear();
  result.terms.clear();
  for (size_t k = 0; k < pairs_.size(); ++k) {
    if (request.pair_mask && !(*request.pair_mask)[k]) continue;
    const auto& [a, b] = pairs_[k];
    const SphereSet &sa = set_of(a), &sb = set_of(b);
    PairDistance best;
    best.a = a;
    best.b = b;
    best.distance_m = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < sa.centres.size(); ++i)
      for (size_t j = 0; j < sb.centres.size(); ++j) {
        const Eigen::Vector3d ca = to_world(poses, a, sa.centres[i]), cb = to_world(poses, b, sb.centres[j]);
        const double gap = (cb - ca).norm();
        const double d = gap - sa.radii_m[i] - sb.radii_m[j];
        if (d >= best.distance_m) continue;
        const Eigen::Vector3d n = gap > 0.0 ? Eigen::Vector3d((cb - ca) / gap) : Eigen::Vector3d::UnitX();
        best.distance_m = std::max(d, 0.0);
        best.p_WA = ca + sa.radii_m[i] * n;
        best.p_WB = cb - sb.radii_m[j] * n;
        best.nhat_AB_W = d > 0.0 ? n : Eigen::Vector3d::Zero();
        best.round_a_m = sa.radii_m[i];
        best.round_b_m = sb.radii_m[j];
      }
    ++result.narrow_phase_queries;
    if (request.all_pairs || best.distance_m < request.activation_distance_m) result.pairs.push_back(best);
  }
}

double SphereCollisionWorld::reach_m(const BodyId& body) const {
  const SphereSet& s = set_of(body);
  double reach = 0.0;
  for (size_t i = 0; i < s.centres.size(); ++i) reach = std::max(reach, s.centres[i].norm() + s.radii_m[i]);
  return reach;
}

}  // namespace tandem
