#pragma once
/// @file
/// The FCL 0.7 distance engine behind tandem::CollisionWorld (docs/design.md, "Collision penalties" and "FCL, OctoMap and assimp").
///
/// Per checked pair (A, B), every call of distances():
/// 1. Cull: each body's geometry is enclosed in a convex proxy (the primitive itself for
///    spheres, capsules and boxes; for meshes and cylinders an oriented bounding box, or with
///    GeometrySpec::Proxy::kSphere the bounding sphere about the box centre). The exact
///    proxy-proxy distance is a lower bound of the true distance; a pair whose bound is at least
///    the activation distance is culled (unless all_pairs). A map pair counts as culled when no
///    voxel comes within the activation distance (the voxels' bounds dismissed them all).
/// 2. Narrow phase, geometry pairs:
///    - sphere/capsule/box pairs: closed form (exact to ~1e-12 m; FCL's GJK is not used, it is
///      off by up to centimetres for face-parallel boxes and capsule-box pairs);
///    - pairs with a mesh or a cylinder: FCL, seeded with `min_distance = activation distance`
///      (unbounded for all_pairs), nearest points assigned through result.o1/o2. A box against
///      a mesh goes as a 12-triangle mesh (FCL's exact, pruned triangle-triangle path); pairs
///      without a mesh take the smaller answer of the libccd and the independent GJK solvers.
///      Temporal coherence: the last witness points of the pair, kept in the geometry frames,
///      bound the new distance from above and tighten the seed (the answer is unchanged).
///    Accuracy (tests/geometry/fcl_world_test.cpp): closed forms, mesh-mesh and mesh-box within
///    1e-9 m; GJK pairs (cylinders, sphere/capsule against meshes) within 5e-5 m.
/// 3. Narrow phase, map pairs (MapQuery::kConvexProxy, the default): the body's proxy against
///    the occupied voxels (cubes) near it, in closed form, with a local voxel cache per pair
///    that is refilled only when the body leaves it. Accuracy: exact for sphere/capsule/box
///    bodies (FCL too treats occupied leaves as cubes); for mesh and cylinder bodies the answer
///    is the distance of the proxy (bounding box or sphere), hence never larger than the true distance
///    (conservative), and smaller by at most the gap between the box and the mesh in the
///    direction of the nearest voxel (measured on geb079: <= 1 mm for the 2x4 beam, <= 5 cm for
///    the Husky chassis; for a round base whose nearest voxel is diagonal up to (sqrt 2 - 1) r).
///    p_WA then lies on the box, not on the mesh: still a point fixed in the body, as the
///    witness-point derivative model needs, and consistent with the reported distance.
///    Cost: ~12 us per body-map pair when the body moves a little per call, ~30 us when it jumps.
///    MapQuery::kExactOctree runs FCL's octree traversal on the true geometry instead (seeded at
///    the activation distance; 3.6 ms per mesh-map pair, 300x slower).
///    all_pairs for a map pair searches within the largest of all_pairs_map_seeds_m: the proxy
///    query visits the voxel buckets ring by ring outward and stops when no nearer cube can
///    remain (exact, its cost grows with the distance found, not with the radius); the exact
///    octree query tries the radii in turn. If no voxel lies within the largest radius, the pair
///    is reported with distance = that radius (a lower bound), p_WA = p_WB = a point of body A and
///    nhat_AB_W = 0.
///
/// Contact (distance <= 0) is reported as distance 0 with a zero normal (docs/design.md, "Collision penalties").

#include <memory>
#include <utility>
#include <vector>

#include <tandem/collision/collision_world.hpp>

namespace tandem {

struct FclWorldOptions {
  enum class MapQuery { kConvexProxy, kExactOctree };
  MapQuery map_query = MapQuery::kConvexProxy;
  /// Search radii, m, for map pairs in all_pairs mode (increasing; the proxy query uses the last).
  std::vector<double> all_pairs_map_seeds_m = {0.25, 1.0, 4.0};
  /// kField: pairs of a moving and a static body (obstacle or map) are answered, outside
  /// all_pairs requests, from a distance field of the static body (built once per world; map
  /// fields shared per process while a world holds them) queried at the spheres that cover the
  /// moving body (docs/design.md, "Static distance field"). The pair's distance is the smallest
  /// field distance of a sphere centre minus its radius: never more than the field's resolution
  /// above the exact distance; p_WA lies on that sphere (round_a_m = its radius), the normal is
  /// minus the normalised field gradient, p_WB = centre + field distance * normal. all_pairs
  /// requests (clearance reports) stay exact. kObstacleField: the same for obstacles only (their
  /// fields at field_resolution_m, or 0.02 m, whatever the maps' resolution), when their grids
  /// together have at most kAutoFieldCells nodes (else every static pair stays exact); map pairs
  /// exact.
  enum class StaticDistance { kExact, kField, kObstacleField };
  StaticDistance static_distance = StaticDistance::kExact;
  /// kObstacleField's budget: about 160 MB of float nodes, several times the bundled scenes' needs.
  static constexpr double kAutoFieldCells = 40e6;
  double field_resolution_m = 0.0;    ///< 0: a map's own resolution; obstacles the first map's, or 0.02 m
                                      ///< (kObstacleField: 0.02 m)
  double field_max_distance_m = 1.0;  ///< distances the fields resolve (an activation distance plus a
                                      ///< sphere radius beyond it is an error)
  double sphere_cell_m = 0.05;        ///< cell size of the sphere covers of boxes and meshes
  /// Field pairs: the pair's distance is the soft minimum -k log sum exp(-d_i / k) over its
  /// spheres' distances d_i rather than their minimum, k = cover_softness * the largest cover
  /// sphere radius of the moving body; 0 the minimum. Never above the minimum (so as
  /// conservative), at most k ln(n) below it, n the terms within kSoftMinWindow k of the minimum,
  /// which it keeps and reports (PairDistance::term_count; docs/design.md, "A soft minimum over
  /// the cover spheres"). Pairs of two covers keep the minimum.
  double cover_softness = 0.0;
  /// Terms farther than this many temperatures above the minimum are dropped (weight < e^-12).
  static constexpr double kSoftMinWindow = 12.0;
  /// Pairs of two moving bodies (platforms, links, the object) that are not both spheres,
  /// capsules or boxes (those keep their closed forms), outside all_pairs requests:
  /// kExact FCL as above; kSpheres the closed-form distance of the bodies' round covers (a sphere
  /// or capsule is its own segment, a mesh, cylinder or box the spheres that cover its surface at
  /// sphere_cell_m), never above the true distance and at most 2 (r_A + r_B) below it (r the
  /// largest cover sphere radius, 0 for a capsule); witnesses on the two elements (round_a_m,
  /// round_b_m their radii). kRefined: the cover distance culls, and a pair inside the activation
  /// distance gets the exact FCL answer (docs/design.md, "Moving pairs through sphere covers").
  enum class MovingDistance { kExact, kSpheres, kRefined };
  MovingDistance moving_distance = MovingDistance::kExact;
};

/// Builds the world: one FCL geometry per body that appears in `checked_pairs` (meshes and
/// OctoMaps loaded once per process and shared), static obstacles and maps placed once.
/// `checked_pairs` is taken as given (the core computes it).
/// @throws Error when a pair names a body that does not exist or has no geometry, when a pair
///         joins two maps, or when a mesh or map file cannot be used (the message names it).
std::unique_ptr<CollisionWorld> make_fcl_world(
    const SceneModel& scene, const std::vector<std::pair<BodyId, BodyId>>& checked_pairs,
    const FclWorldOptions& options = {});

/// The options a scene asks for (collision.static_distance and its field settings,
/// collision.moving_distance).
FclWorldOptions fcl_world_options(const SceneModel& scene);

}  // namespace tandem
