#pragma once
/// @file
/// The boundary between the trajectory generator and the geometry: the generator hands the
/// world-frame poses of every moving body at one instant and receives, for each checked pair
/// that comes within the activation distance, the distance and the witness points
/// (hpp-fcl/coal convention: `nhat_AB_W = (p_WB - p_WA) / distance`). The generator turns them
/// into penalties with the witness-point derivative model (docs/design.md, "Collision penalties").
///
/// Implementations: SphereCollisionWorld (analytic, in the core, for tests and for scenes
/// without meshes) and the FCL backend in tandem/geometry.

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace tandem {

struct SceneModel;

/// A body of the system. Moving bodies: each robot's platform and links, the carried object.
/// Static bodies: each obstacle of the scene (primitive or mesh) and the OctoMap(s).
struct BodyId {
  enum class Kind { kPlatform, kLink, kObject, kObstacle, kMap };
  Kind kind = Kind::kObject;
  int robot = -1;  ///< robot index for kPlatform and kLink, else -1
  int index = -1;  ///< link index (0-based) for kLink, obstacle index for kObstacle / kMap

  bool is_static() const { return kind == Kind::kObstacle || kind == Kind::kMap; }
  bool operator==(const BodyId&) const = default;
};

/// Name of a body as scenes, reports and error messages use it:
/// "<robot>/platform", "<robot>/link<k>" (k from 1), "object", "obstacle:<name>", "map:<name>".
std::string body_name(const SceneModel& scene, const BodyId& body);

/// The four classes the clearance report summarises.
enum class PairClass { kRobotRobot, kRobotObject, kRobotMap, kObjectMap, kRobotSelf };
PairClass classify_pair(const BodyId& a, const BodyId& b);
const char* pair_class_name(PairClass c);

/// World poses of all moving bodies at one instant.
struct BodyPoses {
  std::vector<Eigen::Isometry3d> X_WP;                ///< per robot: platform frame P
  std::vector<std::vector<Eigen::Isometry3d>> X_WL;   ///< per robot, per link: frame L_k
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object frame O

  const Eigen::Isometry3d& pose(const BodyId& body) const;  ///< throws for static bodies
};

/// Distance of one checked pair (a, b), in the world frame W.
struct PairDistance {
  BodyId a;
  BodyId b;
  double distance_m = 0.0;          ///< >= 0; 0 means contact (no normal is defined then)
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< nearest point on a
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< nearest point on b
  Eigen::Vector3d nhat_AB_W = Eigen::Vector3d::Zero();  ///< (p_WB - p_WA)/distance_m, unit
  /// When the witness lies on a rounded body (a sphere or capsule, or a proxy inflated by a
  /// radius), that radius: the witness is then its core point (p_WA - round_a_m nhat_AB_W) pushed
  /// out along the normal (p_WB + round_b_m nhat_AB_W on b). 0 for a witness on a mesh, box or voxel.
  double round_a_m = 0.0;
  double round_b_m = 0.0;
  /// A soft minimum over sphere covers (docs/design.md, "A soft minimum over the cover spheres"):
  /// when term_count > 0, distance_m is D = -k log sum_i exp(-d_i / k) over the witness pairs
  /// DistanceResult::terms[first_term, first_term + term_count), k = soft_min_temperature_m
  /// (D <= min d_i: conservative), and the witness fields above are the nearest term's. The
  /// generator then differentiates D through every term's witness model.
  int first_term = 0;
  int term_count = 0;
  double soft_min_temperature_m = 0.0;
};

/// One witness pair of a soft-minimum pair, in the fields' meaning of PairDistance.
struct WitnessTerm {
  double distance_m = 0.0;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d nhat_AB_W = Eigen::Vector3d::Zero();
  double round_a_m = 0.0;
  double round_b_m = 0.0;
};

struct DistanceRequest {
  /// Pairs whose distance is at least this are not reported (and cost next to nothing).
  double activation_distance_m = 0.15;
  /// Report every checked pair with its exact distance, however far (clearance reports).
  bool all_pairs = false;
  /// When set (one entry per checked_pairs() entry), only the pairs whose entry is nonzero are
  /// computed; a world may report others besides. Null: every pair.
  const std::vector<char>* pair_mask = nullptr;
};

struct DistanceResult {
  std::vector<PairDistance> pairs;  ///< reported pairs, in checked_pairs() order
  std::vector<WitnessTerm> terms;   ///< the soft-minimum pairs' terms (PairDistance::first_term)
  long narrow_phase_queries = 0;    ///< pairs that needed an exact distance
  long culled_pairs = 0;            ///< pairs dismissed by bounding volumes
};

/// A collision world built once from a scene.
class CollisionWorld {
 public:
  virtual ~CollisionWorld() = default;
  /// The pairs this world checks (defaults of docs/design.md, "Collision penalties", edited by the scene).
  virtual const std::vector<std::pair<BodyId, BodyId>>& checked_pairs() const = 0;
  /// Fills `result` for the poses; may keep caches between calls (temporal coherence), hence
  /// non-const. Not thread-safe: one world per planning thread.
  virtual void distances(const BodyPoses& poses, const DistanceRequest& request,
                         DistanceResult& result) = 0;
  /// An upper bound of the distance from the origin of the moving `body`'s frame
  /// (BodyPoses::pose) to every point of the body that its pairs' distances in all_pairs
  /// requests depend on (its geometry, or the convex proxy that stands for it), m. Moving the body from (R1, t1) to
  /// (R2, t2) then moves none of those points farther than |t2 - t1| + ||R2 - R1|| reach_m, so a
  /// pair's distance changes by at most both bodies' moves: compute_clearance() culls exact
  /// queries with it. Infinity (the default) promises nothing and culls nothing.
  virtual double reach_m(const BodyId& body) const {
    (void)body;
    return std::numeric_limits<double>::infinity();
  }
};

/// The default checked pairs of docs/design.md, "Collision penalties", then `extra_pairs` added and `skip_pairs`
/// removed (CollisionSettings). `has_geometry(body)` tells which bodies have collision geometry.
/// @throws Error when a pair names an unknown body.
std::vector<std::pair<BodyId, BodyId>> default_checked_pairs(
    const SceneModel& scene, const std::vector<BodyId>& bodies_with_geometry);

}  // namespace tandem
