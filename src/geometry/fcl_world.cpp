// The FCL distance engine (see the file comment of tandem/geometry/fcl_world.hpp).

#include <tandem/geometry/fcl_world.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>

#include <tandem/core/error.hpp>
#include <tandem/model/system_model.hpp>

#include "geometry/body_geometry.hpp"
#include "geometry/distance_field.hpp"
#include "geometry/fcl_distance.hpp"
#include "geometry/sphere_pairs.hpp"
#include "geometry/sphere_set.hpp"
#include "geometry/voxel_map.hpp"

namespace tandem {
namespace {

using geometry_detail::BodyGeometry;
using geometry_detail::CoverSphere;
using geometry_detail::DistanceField;
using geometry_detail::SweptPrimitive;
using geometry_detail::VoxelMap;
using geometry_detail::VoxelQueryCache;
using geometry_detail::apply_pose;
using geometry_detail::Witness;
using geometry_detail::spec_of;

// Body names as body_name() gives them, but safe for the unknown bodies error messages name.
std::string describe(const SceneModel& scene, const BodyId& b) {
  const auto robot = [&] {
    return b.robot >= 0 && b.robot < scene.robot_count() ? scene.robots[b.robot].name
                                                          : "robot" + std::to_string(b.robot);
  };
  const auto obstacle = [&] {
    return b.index >= 0 && b.index < static_cast<int>(scene.obstacles.size())
               ? scene.obstacles[b.index].name
               : std::to_string(b.index);
  };
  switch (b.kind) {
    case BodyId::Kind::kPlatform: return robot() + "/platform";
    case BodyId::Kind::kLink: return robot() + "/link" + std::to_string(b.index + 1);
    case BodyId::Kind::kObject: return "object";
    case BodyId::Kind::kObstacle: return "obstacle:" + obstacle();
    case BodyId::Kind::kMap: return "map:" + obstacle();
  }
  return "?";
}

/// The unit normal from A's witness point to B's, where the pair is apart and the points are
/// (left zero otherwise: contact, or a lower bound without witnesses).
void set_normal_from_witnesses(PairDistance& out) {
  const double gap = (out.p_WB - out.p_WA).norm();
  if (out.distance_m > 0.0 && gap > 1e-12) out.nhat_AB_W = (out.p_WB - out.p_WA) / gap;
}

}  // namespace

const GeometrySpec& geometry_detail::spec_of(const SceneModel& scene, const BodyId& b) {
  const std::string name = describe(scene, b);
  const bool robot_ok = b.robot >= 0 && b.robot < scene.robot_count();
  const bool obstacle_ok = b.index >= 0 && b.index < static_cast<int>(scene.obstacles.size());
  switch (b.kind) {
    case BodyId::Kind::kPlatform:
      throw_unless(robot_ok, "checked pair: unknown body " + name);
      return scene.robots[b.robot].platform.geometry;
    case BodyId::Kind::kLink:
      throw_unless(robot_ok && b.index >= 0 && b.index < scene.robots[b.robot].joint_count(),
                   "checked pair: unknown body " + name);
      return scene.robots[b.robot].arm.links[b.index].geometry;
    case BodyId::Kind::kObject: return scene.object.geometry;
    case BodyId::Kind::kObstacle:
      throw_unless(obstacle_ok &&
                       scene.obstacles[b.index].type == ObstacleSpec::Type::kGeometry,
                   "checked pair: unknown obstacle body " + name);
      return scene.obstacles[b.index].geometry;
    case BodyId::Kind::kMap: break;
  }
  throw Error("checked pair: " + name + " is not a geometry body");
}

namespace {

struct Body {
  BodyId id;
  BodyGeometry geometry;                // for non-map bodies
  std::shared_ptr<const VoxelMap> map;  // for maps
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // current pose of the geometry
  SweptPrimitive proxy_W;               // current proxy in W
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  // of the bounding sphere
  double bounding_radius = 0.0;         // of the proxy about centre_W
  // StaticDistance::kField: the field of a static body (frame F) ...
  std::shared_ptr<const DistanceField> field;
  Eigen::Isometry3d X_FW = Eigen::Isometry3d::Identity();
  // ... and the sphere cover of a moving body (frame G), with its bounding sphere, grouped into
  // clusters of neighbouring spheres (each a range of `spheres` and its bounding sphere).
  std::vector<CoverSphere> spheres;
  std::vector<geometry_detail::CoverCluster> clusters;
  std::vector<double> sphere_reach;  // per sphere: |c_G - its cluster's centre| + its radius
  Eigen::Vector3d cover_centre_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d cover_centre_W = Eigen::Vector3d::Zero();  // at the current pose (place)
  double cover_radius = 0.0;
  double cover_max_radius = 0.0;  // the largest sphere radius of the cover
  // MovingDistance::kSpheres / kRefined: the round cover of a moving body (geometry frame G).
  std::shared_ptr<const geometry_detail::RoundCover> round_cover;
};

struct PairState {
  int a = -1, b = -1;  // indices into bodies_; for map pairs b is the map (flipped: A was the map)
  bool map_pair = false;
  bool flipped = false;
  // StaticDistance::kField pairs of a moving and a static body (indices into bodies_).
  bool field_pair = false;
  int moving = -1, fixed = -1;
  bool moving_first = true;  // the moving body is the pair's first
  // MovingDistance::kSpheres / kRefined pairs of two moving bodies (not both primitives).
  bool cover_pair = false;
  geometry_detail::CoverPairWorkspace cover_workspace;
  VoxelQueryCache cache;
  // Field pairs' temporal coherence, per sphere of the moving body's cover: a point p_F where f
  // was answered and a lower bound of f there (f itself, or the tight bound). f falls by at most
  // axis_slope_bound() |p' - p_F|_1 from there, which bounds the sphere at its next centre p'
  // before the field is read (docs/PERFORMANCE.md, "The bundled meshed scenes, fifth round").
  struct SphereMemo {
    Eigen::Vector3d p_F = Eigen::Vector3d::Zero();
    double bound = -std::numeric_limits<double>::infinity();  // -inf: none yet
  };
  std::vector<SphereMemo> field_memo;
  // Temporal coherence for FCL pairs: the last witness points, fixed in the geometry frames.
  // At new poses their distance bounds the true distance from above and seeds FCL tighter.
  bool has_witness = false;
  Eigen::Vector3d p_GA = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_GB = Eigen::Vector3d::Zero();
};

class FclWorld final : public CollisionWorld {
 public:
  FclWorld(const SceneModel& scene, std::vector<std::pair<BodyId, BodyId>> checked_pairs,
           FclWorldOptions options);
  const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const override { return pairs_; }
  void distances(const BodyPoses& poses, const DistanceRequest& request,
                 DistanceResult& result) override;
  /// The farthest point of the body's proxy (which holds its geometry, and which map pairs
  /// measure) from the body's origin.
  double reach_m(const BodyId& body) const override;

 private:
  int add_body(const SceneModel& scene, const BodyId& id);
  void place(Body& body, const Eigen::Isometry3d& X_WB);
  std::optional<Witness> geometry_pair(const Body& a, const Body& b, PairState& pair, double seed,
                                       bool all_pairs, DistanceResult& result);
  static std::optional<Witness> coherent_fcl_distance(const Body& a, const Body& b,
                                                      PairState& pair, double seed);
  std::optional<Witness> map_pair(const Body& a, const Body& map, PairState& pair, double seed,
                                  bool all_pairs, DistanceResult& result);
  /// The map pair within `seed` of body A, witnesses in W. The convex proxy's query reuses the
  /// pair's voxel `cache` (temporal coherence), or without one searches ring by ring
  /// (VoxelMap::nearest_within: a one-off all-pairs query).
  std::optional<Witness> map_query(const Body& a, const Body& map, double seed, VoxelQueryCache* cache,
                                   int* last_nearest = nullptr) const;
  void prepare_field_pair(const SceneModel& scene, PairState& pair);
  bool obstacle_fields_fit(const SceneModel& scene);
  std::optional<PairDistance> field_distance(PairState& pair, double seed, DistanceResult& result) const;
  std::optional<PairDistance> moving_pair_distance(PairState& pair, double seed, DistanceResult& result);

  std::vector<std::pair<BodyId, BodyId>> pairs_;
  FclWorldOptions options_;
  std::vector<Body> bodies_;
  std::vector<PairState> states_;
  // Scratch of field_distance's soft minimum: the spheres within its window.
  struct FieldCandidate {
    const CoverSphere* sphere;
    Eigen::Vector3d c_F;
    geometry_detail::FieldSample sample;
    double distance;
  };
  mutable std::vector<FieldCandidate> field_candidates_;
  mutable std::vector<std::pair<double, int>> cluster_order_;  // (lower bound, cluster)
  mutable std::vector<double> cluster_centre_bound_;           // lower_bound at each centre
};

FclWorld::FclWorld(const SceneModel& scene, std::vector<std::pair<BodyId, BodyId>> checked_pairs,
                   FclWorldOptions options)
    : pairs_(std::move(checked_pairs)), options_(std::move(options)) {
  throw_unless(!options_.all_pairs_map_seeds_m.empty(),
               "FclWorldOptions.all_pairs_map_seeds_m: expected at least one radius, got none");
  const bool obstacle_fields = options_.static_distance == FclWorldOptions::StaticDistance::kObstacleField &&
                               obstacle_fields_fit(scene);
  for (const auto& [a, b] : pairs_) {
    PairState state;
    state.a = add_body(scene, a);
    state.b = add_body(scene, b);
    const bool a_map = a.kind == BodyId::Kind::kMap, b_map = b.kind == BodyId::Kind::kMap;
    throw_unless(!(a_map && b_map), "checked pair (" + describe(scene, a) + ", " +
                                        describe(scene, b) + "): two maps cannot be checked");
    state.map_pair = a_map || b_map;
    state.flipped = a_map;
    if (a_map) std::swap(state.a, state.b);
    const bool field = options_.static_distance == FclWorldOptions::StaticDistance::kField ||
                       (obstacle_fields && !state.map_pair);
    if (field && a.is_static() != b.is_static()) prepare_field_pair(scene, state);
    state.moving_first = !a.is_static();
    const bool primitives = bodies_[state.a].geometry.proxy_is_exact && bodies_[state.b].geometry.proxy_is_exact;
    if (options_.moving_distance != FclWorldOptions::MovingDistance::kExact && !a.is_static() && !b.is_static() &&
        !primitives) {
      state.cover_pair = true;
      for (const int body : {state.a, state.b})
        if (!bodies_[body].round_cover)
          bodies_[body].round_cover = std::make_shared<const geometry_detail::RoundCover>(
              geometry_detail::make_round_cover(bodies_[body].geometry, options_.sphere_cell_m));
    }
    states_.push_back(std::move(state));
  }
}

int FclWorld::add_body(const SceneModel& scene, const BodyId& id) {
  for (int i = 0; i < static_cast<int>(bodies_.size()); ++i)
    if (bodies_[i].id == id) return i;
  Body body;
  body.id = id;
  if (id.kind == BodyId::Kind::kMap) {
    throw_unless(id.index >= 0 && id.index < static_cast<int>(scene.obstacles.size()) &&
                     scene.obstacles[id.index].type == ObstacleSpec::Type::kOctomap,
                 "checked pair: unknown map body " + describe(scene, id));
    body.map = geometry_detail::load_voxel_map(scene.obstacles[id.index]);
    body.X_WG = scene.obstacles[id.index].X_WM;
  } else {
    const GeometrySpec& spec = spec_of(scene, id);
    throw_unless(spec.type != GeometrySpec::Type::kNone,
                 "checked pair: " + describe(scene, id) + " has no collision geometry");
    body.geometry = geometry_detail::make_body_geometry(spec, describe(scene, id));
    if (id.is_static()) place(body, Eigen::Isometry3d::Identity());  // X_BG is X_WG
  }
  bodies_.push_back(std::move(body));
  return static_cast<int>(bodies_.size()) - 1;
}

void FclWorld::place(Body& body, const Eigen::Isometry3d& X_WB) {
  body.X_WG = X_WB * body.geometry.spec.X_BG;
  body.cover_centre_W = apply_pose(body.X_WG, body.cover_centre_G);
  body.proxy_W = geometry_detail::transformed(body.geometry.proxy_G, body.X_WG);
  const SweptPrimitive& p = body.proxy_W;
  if (p.core == SweptPrimitive::Core::kBox) {
    body.centre_W = p.box.X_FB.translation();
    body.bounding_radius = p.box.half.norm() + p.radius;
  } else {
    body.centre_W = 0.5 * (p.p0_F + p.p1_F);
    body.bounding_radius = 0.5 * (p.p1_F - p.p0_F).norm() + p.radius;
  }
}

void FclWorld::distances(const BodyPoses& poses, const DistanceRequest& request,
                         DistanceResult& result) {
  if (!(std::isfinite(request.activation_distance_m) && request.activation_distance_m >= 0.0))
    throw Error("DistanceRequest.activation_distance_m: expected a finite number >= 0, got " +
                std::to_string(request.activation_distance_m));
  result.pairs.clear();
  result.terms.clear();
  result.narrow_phase_queries = 0;
  result.culled_pairs = 0;
  for (Body& body : bodies_)
    if (!body.id.is_static()) place(body, poses.pose(body.id));
  const double seed = request.activation_distance_m;
  for (std::size_t k = 0; k < states_.size(); ++k) {
    if (request.pair_mask && !(*request.pair_mask)[k]) continue;
    PairState& pair = states_[k];
    const Body& a = bodies_[pair.a];
    const Body& b = bodies_[pair.b];
    if ((pair.field_pair || pair.cover_pair) && !request.all_pairs) {  // all_pairs stays exact
      std::optional<PairDistance> d =
          pair.field_pair ? field_distance(pair, seed, result) : moving_pair_distance(pair, seed, result);
      if (d) {
        d->a = pairs_[k].first;
        d->b = pairs_[k].second;
        result.pairs.push_back(*d);
      }
      continue;
    }
    std::optional<Witness> w = pair.map_pair
                                   ? map_pair(a, b, pair, seed, request.all_pairs, result)
                                   : geometry_pair(a, b, pair, seed, request.all_pairs, result);
    if (!w) continue;
    PairDistance out;
    if (pair.map_pair) {
      if (options_.map_query != FclWorldOptions::MapQuery::kExactOctree) out.round_a_m = a.proxy_W.radius;
    } else if (a.geometry.proxy_is_exact && b.geometry.proxy_is_exact) {
      out.round_a_m = a.proxy_W.radius;
      out.round_b_m = b.proxy_W.radius;
    }
    if (pair.flipped) {
      std::swap(w->p_FA, w->p_FB);
      std::swap(out.round_a_m, out.round_b_m);
    }
    out.a = pairs_[k].first;
    out.b = pairs_[k].second;
    out.distance_m = w->distance;
    out.p_WA = w->p_FA;
    out.p_WB = w->p_FB;
    set_normal_from_witnesses(out);
    result.pairs.push_back(out);
  }
}

double FclWorld::reach_m(const BodyId& id) const {
  if (id.is_static()) return std::numeric_limits<double>::infinity();  // (never moves)
  for (const Body& body : bodies_) {
    if (!(body.id == id) || body.map) continue;
    // The proxy in the body frame B: X_BG applied to its core, plus its radius.
    const SweptPrimitive proxy_B = geometry_detail::transformed(body.geometry.proxy_G, body.geometry.spec.X_BG);
    double core = 0.0;
    if (proxy_B.core == SweptPrimitive::Core::kBox) {
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
        core = std::max(core, (proxy_B.box.X_FB * Eigen::Vector3d(sign.cwiseProduct(proxy_B.box.half))).norm());
      }
    } else {
      core = std::max(proxy_B.p0_F.norm(), proxy_B.p1_F.norm());
    }
    return core + proxy_B.radius;
  }
  return std::numeric_limits<double>::infinity();
}

std::optional<Witness> FclWorld::geometry_pair(const Body& a, const Body& b, PairState& pair,
                                               double seed, bool all_pairs,
                                               DistanceResult& result) {
  if (!all_pairs && (a.centre_W - b.centre_W).norm() - a.bounding_radius - b.bounding_radius >= seed) {
    ++result.culled_pairs;
    return std::nullopt;
  }
  // The proxies contain the geometries: their distance is a lower bound (exact for primitives).
  const Witness bound = geometry_detail::swept_distance(a.proxy_W, b.proxy_W);
  if (!all_pairs && bound.distance >= seed) {
    ++result.culled_pairs;
    return std::nullopt;
  }
  ++result.narrow_phase_queries;
  if (a.geometry.proxy_is_exact && b.geometry.proxy_is_exact) return bound;
  return coherent_fcl_distance(a, b, pair, all_pairs ? std::numeric_limits<double>::infinity() : seed);
}

// Two moving bodies through their round covers (geometry/sphere_pairs.hpp); kRefined then asks
// FCL for the exact distance of a pair whose cover distance is inside the activation band.
std::optional<PairDistance> FclWorld::moving_pair_distance(PairState& pair, double seed, DistanceResult& result) {
  const Body& a = bodies_[pair.a];
  const Body& b = bodies_[pair.b];
  const auto culled = [&] {
    ++result.culled_pairs;
    return std::nullopt;
  };
  if ((a.centre_W - b.centre_W).norm() - a.bounding_radius - b.bounding_radius >= seed) return culled();
  const std::optional<geometry_detail::CoverWitness> c =
      geometry_detail::cover_distance(*a.round_cover, a.X_WG, *b.round_cover, b.X_WG, seed, pair.cover_workspace);
  if (!c) return culled();
  ++result.narrow_phase_queries;
  PairDistance out;
  if (options_.moving_distance == FclWorldOptions::MovingDistance::kRefined) {
    const std::optional<Witness> w = coherent_fcl_distance(a, b, pair, seed);
    if (!w) return std::nullopt;  // the exact distance is beyond the band
    out.distance_m = w->distance;
    out.p_WA = w->p_FA;
    out.p_WB = w->p_FB;
  } else {
    out.distance_m = c->distance;
    const Eigen::Vector3d gap = c->core_WB - c->core_WA;
    const double length = gap.norm();
    const Eigen::Vector3d n = length > 1e-12 ? Eigen::Vector3d(gap / length) : Eigen::Vector3d::Zero();
    out.p_WA = c->core_WA + c->radius_a * n;
    out.p_WB = c->core_WB - c->radius_b * n;
    if (out.distance_m > 0.0) {
      out.round_a_m = c->radius_a;
      out.round_b_m = c->radius_b;
      out.nhat_AB_W = n;
    }
    return out;
  }
  set_normal_from_witnesses(out);
  return out;
}

std::optional<Witness> FclWorld::coherent_fcl_distance(const Body& a, const Body& b,
                                                       PairState& pair, double seed) {
  std::optional<Witness> previous;
  if (pair.has_witness) {
    const Eigen::Vector3d p_WA = a.X_WG * pair.p_GA, p_WB = b.X_WG * pair.p_GB;
    const double upper = (p_WB - p_WA).norm();
    if (upper < seed) {
      previous = Witness{upper, p_WA, p_WB};
      seed = upper * (1.0 + 1e-12) + 1e-12;  // FCL then finds the true distance <= upper
    }
  }
  const bool a_mesh = a.geometry.mesh != nullptr, b_mesh = b.geometry.mesh != nullptr;
  // A box against a mesh goes as a 12-triangle mesh (see BodyGeometry::fcl_as_mesh).
  const auto& ga = b_mesh && a.geometry.fcl_as_mesh ? a.geometry.fcl_as_mesh : a.geometry.fcl_geometry;
  const auto& gb = a_mesh && b.geometry.fcl_as_mesh ? b.geometry.fcl_as_mesh : b.geometry.fcl_geometry;
  std::optional<Witness> w =
      geometry_detail::fcl_distance(*ga, a.X_WG, *gb, b.X_WG, seed, !a_mesh && !b_mesh);
  if (!w) w = previous;  // rounding at the seed: the previous pair is (within 1e-12) the answer
  pair.has_witness = w && w->distance > 0.0;
  if (pair.has_witness) {
    pair.p_GA = a.X_WG.inverse() * w->p_FA;
    pair.p_GB = b.X_WG.inverse() * w->p_FB;
  }
  return w;
}

std::optional<Witness> FclWorld::map_pair(const Body& a, const Body& map, PairState& pair,
                                          double seed, bool all_pairs, DistanceResult& result) {
  if (!all_pairs) {
    std::optional<Witness> w = map_query(a, map, seed, &pair.cache);
    ++(w ? result.narrow_phase_queries : result.culled_pairs);
    return w;
  }
  ++result.narrow_phase_queries;
  if (options_.map_query == FclWorldOptions::MapQuery::kConvexProxy) {
    if (std::optional<Witness> w = map_query(a, map, options_.all_pairs_map_seeds_m.back(), nullptr,
                                             &pair.cache.last_nearest))
      return w;
  } else {
    for (double radius : options_.all_pairs_map_seeds_m)
      if (std::optional<Witness> w = map_query(a, map, radius, nullptr, &pair.cache.last_nearest)) return w;
  }
  // Nothing within the largest radius: report that radius as a lower bound, without a normal.
  const Eigen::Vector3d p = a.X_WG.translation();
  return Witness{options_.all_pairs_map_seeds_m.back(), p, p};
}

std::optional<Witness> FclWorld::map_query(const Body& a, const Body& map, double seed,
                                           VoxelQueryCache* cache, int* last_nearest) const {
  if (options_.map_query == FclWorldOptions::MapQuery::kExactOctree) {
    return geometry_detail::fcl_distance(*a.geometry.fcl_geometry, a.X_WG, *map.map->fcl_octree(),
                                         map.X_WG, seed, false);
  }
  const Eigen::Isometry3d X_MW = map.X_WG.inverse();
  const SweptPrimitive proxy_M = geometry_detail::transformed(a.proxy_W, X_MW);
  std::optional<Witness> w = cache ? map.map->nearest(proxy_M, seed, *cache) : map.map->nearest_within(proxy_M, seed, last_nearest);
  if (w) {
    w->p_FA = map.X_WG * w->p_FA;
    w->p_FB = map.X_WG * w->p_FB;
  }
  return w;
}


// One field per static body: maps in their frame M, at their own resolution unless the options
// set one; obstacles in their geometry frame G at the options' resolution, else the first map's,
// else 2 cm. Map fields are shared per process (a weak cache, as the voxel maps).
std::shared_ptr<const DistanceField> map_field(const ObstacleSpec& spec, const VoxelMap& map,
                                               const geometry_detail::DistanceFieldOptions& options) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, double, double, double, double, double>,
                  std::weak_ptr<const DistanceField>> cache;
  const auto key = std::make_tuple(std::filesystem::absolute(spec.octomap_file).lexically_normal().string(),
                                   spec.occupancy_threshold, spec.occupancy_min_z_m, spec.occupancy_max_z_m,
                                   options.resolution_m, options.max_distance_m);
  std::lock_guard lock(mutex);
  if (auto hit = cache[key].lock()) return hit;
  auto field = geometry_detail::cached_distance_field(geometry_detail::voxel_shapes(map.voxels()), options);
  cache[key] = field;
  return field;
}

std::vector<geometry_detail::OccupiedShape> obstacle_shapes(const BodyGeometry& g) {
  using geometry_detail::OccupiedShape;
  std::vector<OccupiedShape> shapes;
  OccupiedShape s;
  const GeometrySpec& spec = g.spec;
  switch (spec.type) {
    case GeometrySpec::Type::kBox:
      s.kind = OccupiedShape::Kind::kBox;
      s.box.half = 0.5 * spec.size_m;
      shapes.push_back(s);
      break;
    case GeometrySpec::Type::kSphere:
    case GeometrySpec::Type::kCapsule:
      s.kind = OccupiedShape::Kind::kSegment;
      s.p[0] = Eigen::Vector3d(0, 0, -0.5 * spec.length_m);
      s.p[1] = Eigen::Vector3d(0, 0, 0.5 * spec.length_m);
      if (spec.type == GeometrySpec::Type::kSphere) s.p[0] = s.p[1] = Eigen::Vector3d::Zero();
      s.radius = spec.radius_m;
      shapes.push_back(s);
      break;
    case GeometrySpec::Type::kCylinder:
      s.kind = OccupiedShape::Kind::kCylinder;
      s.radius = spec.radius_m;
      s.half_length = 0.5 * spec.length_m;
      shapes.push_back(s);
      break;
    case GeometrySpec::Type::kMesh:
      s.kind = OccupiedShape::Kind::kTriangle;
      for (const Eigen::Vector3i& t : g.mesh->triangles) {
        for (int c = 0; c < 3; ++c) s.p[c] = g.mesh->vertices[t[c]];
        shapes.push_back(s);
      }
      break;
    case GeometrySpec::Type::kNone: break;
  }
  return shapes;
}

/// An obstacle's field options: the world's max distance; field_resolution_m when set, else,
/// under kField, the first map's (one grid for a map and the shapes on it), else 0.02 m.
geometry_detail::DistanceFieldOptions obstacle_field_options(const SceneModel& scene, const FclWorldOptions& options) {
  geometry_detail::DistanceFieldOptions o;
  o.max_distance_m = options.field_max_distance_m;
  o.resolution_m = 0.02;
  if (options.field_resolution_m > 0.0) {
    o.resolution_m = options.field_resolution_m;
  } else if (options.static_distance == FclWorldOptions::StaticDistance::kField) {
    for (const ObstacleSpec& obstacle : scene.obstacles)
      if (obstacle.type == ObstacleSpec::Type::kOctomap) {
        o.resolution_m = geometry_detail::load_voxel_map(obstacle)->voxels().resolution_m;
        break;
      }
  }
  return o;
}

/// kObstacleField: whether the fields of the obstacles that a checked pair joins to a moving body
/// have at most kAutoFieldCells nodes together (each obstacle counted once).
bool FclWorld::obstacle_fields_fit(const SceneModel& scene) {
  const geometry_detail::DistanceFieldOptions o = obstacle_field_options(scene, options_);
  std::vector<int> counted;
  double cells = 0.0;
  for (const auto& [a, b] : pairs_) {
    if (a.is_static() == b.is_static()) continue;
    const BodyId& obstacle = a.is_static() ? a : b;
    if (obstacle.kind != BodyId::Kind::kObstacle) continue;
    const int body = add_body(scene, obstacle);
    if (std::find(counted.begin(), counted.end(), body) != counted.end()) continue;
    counted.push_back(body);
    cells += geometry_detail::field_grid(obstacle_shapes(bodies_[body].geometry), o).count.prod();
    if (cells > FclWorldOptions::kAutoFieldCells) return false;
  }
  return true;
}

void FclWorld::prepare_field_pair(const SceneModel& scene, PairState& pair) {
  pair.field_pair = true;
  pair.moving = bodies_[pair.a].id.is_static() ? pair.b : pair.a;
  pair.fixed = bodies_[pair.a].id.is_static() ? pair.a : pair.b;
  Body& fixed = bodies_[pair.fixed];
  Body& moving = bodies_[pair.moving];
  if (!fixed.field) {
    if (fixed.map) {
      geometry_detail::DistanceFieldOptions o;
      o.max_distance_m = options_.field_max_distance_m;
      o.resolution_m = options_.field_resolution_m > 0.0 ? options_.field_resolution_m : fixed.map->voxels().resolution_m;
      fixed.field = map_field(scene.obstacles[fixed.id.index], *fixed.map, o);
    } else {
      fixed.field = geometry_detail::cached_distance_field(obstacle_shapes(fixed.geometry),
                                                           obstacle_field_options(scene, options_));
    }
    fixed.X_FW = fixed.X_WG.inverse();
  }
  if (moving.spheres.empty()) {
    moving.spheres = geometry_detail::cover_spheres(moving.geometry, options_.sphere_cell_m);
    Eigen::AlignedBox3d box;
    for (const CoverSphere& c : moving.spheres) box.extend(c.c_G);
    moving.cover_centre_G = box.center();
    for (const CoverSphere& c : moving.spheres) {
      moving.cover_radius = std::max(moving.cover_radius, (c.c_G - moving.cover_centre_G).norm() + c.radius);
      moving.cover_max_radius = std::max(moving.cover_max_radius, c.radius);
    }
    // Clusters: the spheres grouped by the cell of a grid of 4 sphere cells that holds their
    // centre; one bounding sphere per cell culls its spheres together.
    moving.clusters = geometry_detail::cluster_by_cell(
        moving.spheres, 4.0 * options_.sphere_cell_m, [](const CoverSphere& c) { return c.c_G; },
        [](const CoverSphere& c) { return std::array<Eigen::Vector3d, 1>{c.c_G}; },
        [](const CoverSphere& c) { return c.radius; });
    moving.sphere_reach.resize(moving.spheres.size());
    for (const geometry_detail::CoverCluster& cluster : moving.clusters)
      for (int k = cluster.begin; k < cluster.end; ++k)
        moving.sphere_reach[k] = (moving.spheres[k].c_G - cluster.centre_G).norm() + moving.spheres[k].radius;
  }
  pair.field_memo.assign(moving.spheres.size(), PairState::SphereMemo{});
}

std::optional<PairDistance> FclWorld::field_distance(PairState& pair, double seed, DistanceResult& result) const {
  const Body& moving = bodies_[pair.moving];
  const Body& fixed = bodies_[pair.fixed];
  const DistanceField& field = *fixed.field;
  // The soft minimum's temperature and the window of terms it keeps (0: the minimum alone).
  const double temperature = options_.cover_softness * moving.cover_max_radius;
  const double window = FclWorldOptions::kSoftMinWindow * temperature;
  // The pair enters the band where its soft minimum D reaches the activation distance, not
  // where its nearest sphere does: D lies up to k ln n below that sphere's distance, so the
  // penalty would start at kappa(seed - k ln n) > 0, a jump in the right-hand side. The spheres
  // are searched up to a window beyond the seed (k ln n < 12 k for fewer than e^12 terms), and
  // the pair is reported once D < seed (docs/design.md, "A soft minimum over the cover spheres").
  const double reach = seed + window;
  // (The cover's centre through W: the pose product X_FG is formed only for a pair not culled.)
  if (field.tight_lower_bound(apply_pose(fixed.X_FW, moving.cover_centre_W)) - moving.cover_radius >= reach) {
    ++result.culled_pairs;
    return std::nullopt;
  }
  const Eigen::Isometry3d X_FG = fixed.X_FW * moving.X_WG;
  const double slope = field.axis_slope_bound();
  double best = reach;
  const CoverSphere* nearest = nullptr;
  Eigen::Vector3d c_F = Eigen::Vector3d::Zero();
  geometry_detail::FieldSample sample;
  field_candidates_.clear();
  // The clusters nearest first (by the field's lower bound), so that best tightens early and
  // culls the rest.
  cluster_order_.clear();
  cluster_centre_bound_.resize(moving.clusters.size());
  for (int c = 0; c < static_cast<int>(moving.clusters.size()); ++c) {
    const geometry_detail::CoverCluster& cluster = moving.clusters[c];
    // f at the cluster's centre is bounded by the centre's bound; its spheres (at most
    // sphere_reach from the centre, radius included) by that bound minus their reach.
    const double centre_bound = moving.clusters.size() > 1 ? field.lower_bound(apply_pose(X_FG, cluster.centre_G)) : -1e300;
    cluster_centre_bound_[c] = centre_bound;
    const double bound = moving.clusters.size() > 1 ? centre_bound - cluster.radius : -1e300;
    // best never exceeds reach, so the loop below never opens a cluster bounded beyond reach +
    // window: left out of the sort (the others keep their order: the keys are distinct pairs).
    if (bound < reach + window) cluster_order_.push_back({bound, c});
  }
  std::sort(cluster_order_.begin(), cluster_order_.end());
  for (const auto& [bound, c] : cluster_order_) {
   if (bound >= best + window) break;
   const geometry_detail::CoverCluster& cluster = moving.clusters[c];
   for (int s_index = cluster.begin; s_index < cluster.end; ++s_index) {
    const CoverSphere& sphere = moving.spheres[s_index];
    if (cluster_centre_bound_[c] - moving.sphere_reach[s_index] >= best + window) continue;
    const Eigen::Vector3d p_F = apply_pose(X_FG, sphere.c_G);
    // (A sphere bounded beyond the window is neither the nearest nor a term: any true bound
    // gives the same answer, bit for bit; the clusters above keep lower_bound, their order's key.)
    // First the bound carried from the sphere's last centre (no field read), then the field.
    // (A tight bound at p_F culled 1.6% of the spheres that the carried bound leaves, and cost a
    // static-meshes plan more instructions than reading those spheres, docs/PERFORMANCE.md. A sphere
    // read beyond the window changes nothing: it is neither the nearest nor a term. Where the
    // sphere would make the request an error, the tight bound still decides, as it did, whether
    // that sphere is read and the error raised.)
    PairState::SphereMemo& memo = pair.field_memo[s_index];
    if (memo.bound - slope * (p_F - memo.p_F).lpNorm<1>() - sphere.radius >= best + window) continue;
    if (!(seed + sphere.radius < field.covered_m())) {  // (the message is built only when it is thrown)
      const double tight = field.tight_lower_bound(p_F);
      if (tight - sphere.radius >= best + window) {
        if (field.answers(p_F)) memo = {p_F, tight};
        continue;
      }
      throw Error("collision.field_max_distance_m: the distance field resolves " + std::to_string(field.covered_m()) +
                  " m, but the activation distance " + std::to_string(seed) + " m plus a sphere radius of " +
                  std::to_string(sphere.radius) + " m needs more: raise it");
    }
    geometry_detail::FieldSample s;
    if (!field.evaluate(p_F, s)) continue;
    memo = {p_F, s.distance};
    if (s.distance >= field.covered_m()) continue;
    const double d = s.distance - sphere.radius;
    if (window > 0.0 && d < best + window) field_candidates_.push_back({&sphere, p_F, s, d});
    if (d < best) {
      best = d;
      nearest = &sphere;
      c_F = p_F;
      sample = s;
    }
   }
  }
  // The witness pair of one sphere: on the sphere (its radius the rounding) and at the field's
  // distance along the normal (minus the normalised gradient, in W).
  const auto witness = [&](const CoverSphere& sphere, const Eigen::Vector3d& centre_F,
                           const geometry_detail::FieldSample& at, double distance, WitnessTerm& out) {
    const Eigen::Vector3d c_W = apply_pose(fixed.X_WG, centre_F);
    const double g = at.gradient.norm();
    const Eigen::Vector3d n_W = g > 1e-12 ? Eigen::Vector3d(fixed.X_WG.linear() * (-at.gradient / g))
                                          : Eigen::Vector3d::Zero();
    out.distance_m = std::max(distance, 0.0);
    Eigen::Vector3d p_moving = c_W, p_fixed = c_W;
    double round_moving = 0.0;
    if (out.distance_m > 0.0 && g > 1e-12) {
      p_moving = c_W + sphere.radius * n_W;
      p_fixed = c_W + at.distance * n_W;
      round_moving = sphere.radius;
    }
    const bool moving_is_a = pair.moving_first;
    out.p_WA = moving_is_a ? p_moving : p_fixed;
    out.p_WB = moving_is_a ? p_fixed : p_moving;
    out.round_a_m = moving_is_a ? round_moving : 0.0;
    out.round_b_m = moving_is_a ? 0.0 : round_moving;
    const double gap = (out.p_WB - out.p_WA).norm();
    out.nhat_AB_W = out.distance_m > 0.0 && gap > 1e-12 ? Eigen::Vector3d((out.p_WB - out.p_WA) / gap)
                                                        : Eigen::Vector3d::Zero();
  };
  double soft = best;
  if (nearest && window > 0.0) {  // D = best - k log sum exp(-(d_i - best) / k) over the window
    double sum = 0.0;
    for (const FieldCandidate& c : field_candidates_)
      if (c.distance < best + window) sum += std::exp(-(c.distance - best) / temperature);
    soft = best - temperature * std::log(sum);
  }
  if (!nearest || soft >= seed) {
    ++result.culled_pairs;
    return std::nullopt;
  }
  ++result.narrow_phase_queries;
  PairDistance out;
  out.distance_m = std::max(soft, 0.0);
  // The terms' witnesses are written in place; the nearest sphere is one of them (its candidate
  // holds the same centre, sample and distance), so its witness is taken from there.
  WitnessTerm w;
  bool nearest_done = false;
  if (window > 0.0 && out.distance_m > 0.0) {
    out.first_term = static_cast<int>(result.terms.size());
    out.soft_min_temperature_m = temperature;
    for (const FieldCandidate& c : field_candidates_) {
      if (!(c.distance < best + window)) continue;
      WitnessTerm& term = result.terms.emplace_back();
      witness(*c.sphere, c.c_F, c.sample, c.distance, term);
      if (c.sphere == nearest) {
        w = term;
        nearest_done = true;
      }
      if (!(term.distance_m > 0.0) || term.nhat_AB_W.isZero())  // (a sphere in contact stops the plan anyway)
        result.terms.pop_back();
    }
    out.term_count = static_cast<int>(result.terms.size()) - out.first_term;
  }
  if (!nearest_done) witness(*nearest, c_F, sample, best, w);
  out.p_WA = w.p_WA;
  out.p_WB = w.p_WB;
  out.nhat_AB_W = out.distance_m > 0.0 ? w.nhat_AB_W : Eigen::Vector3d::Zero();
  out.round_a_m = w.round_a_m;
  out.round_b_m = w.round_b_m;
  return out;
}

}  // namespace

std::unique_ptr<CollisionWorld> make_fcl_world(
    const SceneModel& scene, const std::vector<std::pair<BodyId, BodyId>>& checked_pairs,
    const FclWorldOptions& options) {
  return std::make_unique<FclWorld>(scene, checked_pairs, options);
}

FclWorldOptions fcl_world_options(const SceneModel& scene) {
  FclWorldOptions o;
  const CollisionSettings& c = scene.collision;
  if (c.static_distance == CollisionSettings::StaticDistance::kField)
    o.static_distance = FclWorldOptions::StaticDistance::kField;
  if (c.static_distance == CollisionSettings::StaticDistance::kAuto)
    o.static_distance = FclWorldOptions::StaticDistance::kObstacleField;
  o.field_resolution_m = c.field_resolution_m;
  o.field_max_distance_m = c.field_max_distance_m;
  o.sphere_cell_m = c.sphere_cell_m;
  o.cover_softness = c.cover_softness;
  if (c.moving_distance == CollisionSettings::MovingDistance::kSpheres)
    o.moving_distance = FclWorldOptions::MovingDistance::kSpheres;
  if (c.moving_distance == CollisionSettings::MovingDistance::kRefined)
    o.moving_distance = FclWorldOptions::MovingDistance::kRefined;
  return o;
}

}  // namespace tandem
