#pragma once
/// @file
/// Drawing the tasks of a sweep: object start and goal poses, uniform in boxes of (x, y, phi),
/// optionally by rejection in a map's free space (the formation's footprint and the straight
/// object path clear of every static obstacle, checked with the scene's exact collision world).
/// Task k is drawn from its own random stream (seed, k): the same whatever else is drawn, in
/// whatever order, on whatever machine (a 64-bit Mersenne twister with a portable mapping to
/// [0, 1), no std:: distributions).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <tandem/model/system_model.hpp>
#include <tandem/sweep/sweep.hpp>

namespace tandem {
class CollisionWorld;
class FootprintField;
class FreeRegions;
}

namespace tandem::sweep {

/// A box of object poses in W: lo <= (x, y, phi) <= hi (m, m, rad).
struct PoseRegion {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

/// Reads "x0 x1 y0 y1 phi0 phi1": six numbers in the scene files' number language (`pi`,
/// `-pi/2`, `1e-3`, ...), separated by spaces, each lower bound <= its upper bound.
/// @throws Error naming `option` and the text.
PoseRegion parse_pose_region(const std::string& text, const std::string& option);

/// Which moving bodies the straight-path check carries along the line.
enum class PathCheck {
  kNone,       ///< no path check
  kObject,     ///< the object alone
  kFormation,  ///< the whole start formation, rigidly (platforms, links, object)
};

/// Which start-goal pairs a free-space draw keeps, by the connected free regions of the
/// formation's route footprint (FreeSpace::label_regions).
enum class Connectivity {
  kAny,        ///< no region check
  kSame,       ///< start and goal in one region: some route joins them
  kDifferent,  ///< in two different regions of the relaxed grid: no route at all (no_route tasks)
};

struct DrawSpec {
  std::uint64_t seed = 1;
  std::optional<PoseRegion> start_region;  ///< unset: the scene's start
  std::optional<PoseRegion> goal_region;   ///< unset: the scene's goal
  bool free_space = false;                 ///< reject poses and paths that are not clear
  double margin_m = 0.0;                   ///< clear means distance >= delta + margin
  PathCheck path = PathCheck::kFormation;  ///< with free_space
  /// Bounds of the object's travel |goal - start| in (x, y), m: candidates outside are redrawn.
  double min_distance_m = 0.0;
  double max_distance_m = std::numeric_limits<double>::infinity();
  int max_attempts = 1000;                 ///< draws per task before giving up
  /// With free_space: keep tasks by their regions (the FreeSpace must have labelled them).
  Connectivity regions = Connectivity::kAny;
};

/// Why a candidate was rejected, or nothing.
struct Blocker {
  std::string what;  ///< e.g. "goal footprint: leader/platform - map:geb079 0.012 m"
};

/// The formation's free space in a scene: footprints and straight paths against its static
/// obstacles and maps. Owns a collision world (not thread-safe: one per thread).
class FreeSpace {
 public:
  /// @throws Error when the scene has no static obstacle with collision geometry to check.
  FreeSpace(const SceneModel& scene, double margin_m);
  ~FreeSpace();
  FreeSpace(const FreeSpace&) = delete;
  FreeSpace& operator=(const FreeSpace&) = delete;

  /// The distance a pose or path must keep from every static body: delta + margin, m.
  double threshold_m() const { return threshold_m_; }

  /// The start formation placed at object pose `p_W` (place_formation) against the static
  /// bodies: a blocker when a checked pair comes closer than threshold_m().
  std::optional<Blocker> footprint(const Eigen::Vector3d& p_W) const;

  /// The straight line from `a_W` to `b_W` in (x, y, phi), phi unwrapped as the task rows drive
  /// it, with the bodies of `which` carried rigidly from a_W. Checked by conservative
  /// advancement: from each checked pose the next is as far as the smallest distance minus the
  /// threshold allows (bounding every point's displacement by |dp| + r |dphi|), so no pose in
  /// between can come closer than the threshold. A blocker where a distance falls below the
  /// threshold (or within 1 mm of it, where advancement would stall).
  std::optional<Blocker> path(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, PathCheck which) const;

  /// Labels the connected free regions of the formation's route footprint (route/footprint.hpp,
  /// the route's conservative discs and object outline) on the grid of FreeRegionOptions'
  /// defaults (0.1 m x 72 headings). After it, region_of answers. For kSame: object positions in
  /// `bounds_m` (x0, x1, y0, y1) at clearance task.route.min_clearance_m, so one region means a
  /// route (a chain of grid states). For kDifferent: the route planner's whole state space (the
  /// scene's task.route.bounds_m or its maps' extent; else `bounds_m` widened by the footprint's
  /// reach) at that clearance less FreeRegions::separation_margin, so two regions mean that no
  /// route the planner could accept exists (a route cannot slip through a gap the grid closed).
  /// @throws Error as FreeRegions (too many grid states).
  void label_regions(const Eigen::Vector4d& bounds_m, Connectivity connectivity = Connectivity::kSame);
  /// The labelled free region of object pose `p_W`, or -1 where the pose's route footprint is not
  /// clear or its nearest grid state is not free (or lies outside the bounds).
  /// @throws Error before label_regions.
  int region_of(const Eigen::Vector3d& p_W) const;
  /// Grid states and regions labelled (0 before label_regions).
  long region_count() const;

 private:
  SceneModel scene_;
  std::unique_ptr<CollisionWorld> world_;
  double threshold_m_ = 0.0;
  std::unique_ptr<FootprintField> footprint_field_;
  std::unique_ptr<FreeRegions> regions_;
};

/// Counts of rejected candidates, by reason.
struct DrawStats {
  long distance_rejected = 0, start_blocked = 0, goal_blocked = 0, path_blocked = 0, region_rejected = 0;
};

/// Task k of a sweep: poses drawn from stream (seed, k), by rejection (the travel bounds, and with
/// spec.free_space the footprints and the path: then `free` must be given). Method and the other
/// overrides are left unset.
/// @throws Error when no candidate passes within spec.max_attempts, naming the regions and the
///         reasons of the rejections.
SweepTask draw_task(const SceneModel& scene, const DrawSpec& spec, int k, const FreeSpace* free,
                    DrawStats* stats = nullptr);

/// The seed of task k's stream (splitmix64 of seed and k).
std::uint64_t task_seed(std::uint64_t seed, int k);

}  // namespace tandem::sweep
