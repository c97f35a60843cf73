#pragma once
/// @file
/// Collision-clearance reports for any trajectory in the trajectory.csv format, and the collision
/// world a scene asks for.
///
/// `clearance.json`: `delta_m`, `epsilon_m`, `min_clearance_m` (over all pairs and samples), and
/// `pairs`: one entry per checked pair with `a`, `b`, `class`, `min_distance_m`, `t_min_s`,
/// `witness_a` and `witness_b` (world frame, m, at the minimum), `time_below_activation_s`
/// (time with d < delta + epsilon) and `violations` (samples with d < delta); `warnings`: a list
/// of texts (ClearanceReport::warnings).
/// `clearance.csv`: `t`, then the minimum distance per pair class (`robot-robot`, `robot-object`,
/// `robot-map`, `object-map`, `robot-self`) at each sample; empty where a class has no pair.

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tandem/collision/collision_world.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

/// Every body of the scene that has collision geometry (moving bodies, obstacles, maps).
std::vector<BodyId> bodies_with_geometry(const SceneModel& scene);

/// The FCL world of the scene's geometry with its default checked pairs (edited by the scene);
/// null when no pair can be checked.
/// @throws Error for unusable mesh or map files and unknown pair names.
std::unique_ptr<CollisionWorld> make_scene_world(const SceneModel& scene);

/// The world the generator's penalties query: make_scene_world() unless the scene asks for
/// `collision.static_distance: field` or `collision.moving_distance: spheres | refined`, then the
/// same pairs with moving-static pairs answered from distance fields (docs/design.md, "Static
/// distance field") and/or moving-moving pairs from sphere covers (docs/design.md, "Moving pairs
/// through sphere covers"). Clearance reports and the plan's verdict use make_scene_world()
/// (exact) either way.
std::unique_ptr<CollisionWorld> make_planning_world(const SceneModel& scene);

struct PairClearance {
  BodyId a, b;
  double min_distance_m = std::numeric_limits<double>::infinity();
  double t_min_s = 0.0;
  Eigen::Vector3d witness_a = Eigen::Vector3d::Zero(), witness_b = Eigen::Vector3d::Zero();
  double time_below_activation_s = 0.0;
  long violations = 0;
};

/// How far compute_clearance got: every sample, or stopped by its ClearanceLimits.
enum class ClearanceStatus { kComplete, kTimeLimit, kCancelled };

struct ClearanceReport {
  ClearanceStatus status = ClearanceStatus::kComplete;  ///< not kComplete: t holds the samples checked
  double delta_m = 0.0, epsilon_m = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::vector<PairClearance> pairs;
  std::vector<double> t;                      ///< sample times
  std::vector<std::array<double, 5>> class_min;  ///< per sample, per PairClass (inf: no pair)
  /// Doubts about the distances, e.g. a mesh that surrounds another body of a checked pair at
  /// the first or last sample (FCL measures a mesh by its surface, so the body inside looks
  /// clear; a platform mesh scaled by mistake does this). Each names both bodies and the key.
  std::vector<std::string> warnings;
  long violations() const;
};

/// Bounds of one clearance computation, checked before each sample: the work is one exact
/// distance query of every checked pair per sample (a scene of 1000 obstacles takes tens of ms
/// a sample), so it runs under the plan's time limit and can be cancelled.
struct ClearanceLimits {
  /// Steady-clock instant after which the report stops with ClearanceStatus::kTimeLimit.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Asked before each sample; true stops the report with ClearanceStatus::kCancelled.
  std::function<bool()> cancelled;
};

/// Distances of every checked pair at every sample (the object placed by robot 1), until the
/// samples end or `limits` stop it (then `status` says why, and only the samples checked count).
/// Exact queries are skipped where a bound on the bodies' motion since an exactly measured sample
/// (CollisionWorld::reach_m) proves that they change no figure of the report: every pair's
/// minimum, its time and witnesses, violations and time below activation, and each sample's
/// class minima are those of querying everything (docs/design.md, "The clearance report's
/// culling"); a world whose reach is unknown is queried in full. A report cut by `limits` is
/// only good for its sample count.
ClearanceReport compute_clearance(const SceneModel& scene, CollisionWorld& world,
                                  const std::vector<TrajectorySample>& samples, const ClearanceLimits& limits = {});

std::string clearance_json(const SceneModel& scene, const ClearanceReport& report);
std::string clearance_csv(const ClearanceReport& report);
/// Writes DIR/clearance.json and DIR/clearance.csv (each whole or not at all).
void write_clearance(const SceneModel& scene, const ClearanceReport& report, const std::string& dir);

}  // namespace tandem
