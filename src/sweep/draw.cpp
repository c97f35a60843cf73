// Drawing the tasks of a sweep: seeded, one random stream per task, rejection in free space.

#include <tandem/sweep/draw.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include "io/number_expression.hpp"
#include <tandem/core/error.hpp>

namespace tandem::sweep {
namespace {

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// A uniform double in [0, 1) from the top 53 bits (the same on every platform).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Eigen::Vector3d draw_in(const PoseRegion& region, std::mt19937_64& rng) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = region.lo[i] + (region.hi[i] - region.lo[i]) * unit(rng);
  return p;
}

std::string region_text(const PoseRegion& r) {
  std::ostringstream s;
  s << "x [" << r.lo[0] << ", " << r.hi[0] << "] m, y [" << r.lo[1] << ", " << r.hi[1] << "] m, phi [" << r.lo[2]
    << ", " << r.hi[2] << "] rad";
  return s.str();
}

/// A fixed pose (the scene's own start or goal) must be clear once and for all.
void require_clear(const FreeSpace& free, const Eigen::Vector3d& p_W, const std::string& what) {
  if (auto b = free.footprint(p_W)) {
    std::ostringstream s;
    s << what << " (" << p_W.transpose() << ") is not in free space: " << b->what << " (below "
      << free.threshold_m() << " m)";
    throw Error(s.str());
  }
}

}  // namespace

PoseRegion parse_pose_region(const std::string& text, const std::string& option) {
  const auto w = words(text);
  const std::string where = option + " '" + text + "'";
  throw_unless(w.size() == 6, where + ": expected six numbers \"x0 x1 y0 y1 phi0 phi1\", got " +
                                  std::to_string(w.size()));
  double v[6];
  for (int i = 0; i < 6; ++i) {
    const auto value = io_detail::parse_number_expression(w[i]);
    throw_unless(value && std::isfinite(*value), where + ": '" + w[i] + "' is not a finite number (numbers as in " +
                                                     "scene files: 1.5, -2, pi, -pi/2, 1e-3)");
    v[i] = *value;
  }
  PoseRegion r;
  r.lo << v[0], v[2], v[4];
  r.hi << v[1], v[3], v[5];
  static const char* names[] = {"x", "y", "phi"};
  for (int i = 0; i < 3; ++i)
    throw_unless(r.lo[i] <= r.hi[i], where + ": " + names[i] + "0 = " + w[2 * i] + " is above " + names[i] +
                                         "1 = " + w[2 * i + 1]);
  return r;
}

std::uint64_t task_seed(std::uint64_t seed, int k) {
  // splitmix64 (Steele, Lea, Flood 2014) of the k-th point of the seed's Weyl sequence.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(k) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Why the candidate (start, goal) is rejected (its counter incremented), or "" when it is kept.
std::string rejection(const DrawSpec& spec, const FreeSpace* free, const Eigen::Vector3d& start,
                      const Eigen::Vector3d& goal, DrawStats& stats) {
  const double distance = (goal - start).head<2>().norm();
  if (distance < spec.min_distance_m || distance > spec.max_distance_m) {
    ++stats.distance_rejected;
    std::ostringstream s;
    s << "start-goal distance " << distance << " m";
    return s.str();
  }
  if (!spec.free_space) return "";
  if (spec.start_region)
    if (auto b = free->footprint(start)) {
      ++stats.start_blocked;
      return "start footprint: " + b->what;
    }
  if (spec.goal_region)
    if (auto b = free->footprint(goal)) {
      ++stats.goal_blocked;
      return "goal footprint: " + b->what;
    }
  if (auto b = free->path(start, goal, spec.path)) {
    ++stats.path_blocked;
    return b->what;
  }
  if (spec.regions == Connectivity::kAny) return "";
  const int a = free->region_of(start), b = free->region_of(goal);
  if (a >= 0 && b >= 0 && (a == b) == (spec.regions == Connectivity::kSame)) return "";
  ++stats.region_rejected;
  std::ostringstream s;
  s << "free regions of start and goal: " << a << " and " << b << " (-1: not free on the grid), wanted "
    << (spec.regions == Connectivity::kSame ? "the same" : "different ones");
  return s.str();
}

SweepTask draw_task(const SceneModel& scene, const DrawSpec& spec, int k, const FreeSpace* free, DrawStats* stats) {
  SweepTask task;
  task.index = k;
  task.seed = task_seed(spec.seed, k);
  std::mt19937_64 rng(task.seed);
  const Eigen::Vector3d scene_start = start_object_pose(scene);
  const Eigen::Vector3d scene_goal = scene.task.goal;
  throw_unless(!spec.free_space || free, "draw_task: free-space drawing needs a FreeSpace");
  throw_unless(spec.regions == Connectivity::kAny || spec.free_space,
               "draw_task: a region check (--regions) needs the free-space draw (--free-space)");
  throw_unless(spec.max_attempts >= 1, "--max-attempts: expected a positive number, got " +
                                           std::to_string(spec.max_attempts));
  if (spec.free_space && !spec.start_region) require_clear(*free, scene_start, scene.source_file + ": the scene's start");
  if (spec.free_space && !spec.goal_region) require_clear(*free, scene_goal, scene.source_file + ": task.goal");
  DrawStats local;
  // Without a region every draw is the same candidate: one look decides.
  const int attempts = spec.start_region || spec.goal_region ? spec.max_attempts : 1;
  for (int attempt = 1;; ++attempt) {
    const Eigen::Vector3d start = spec.start_region ? draw_in(*spec.start_region, rng) : scene_start;
    const Eigen::Vector3d goal = spec.goal_region ? draw_in(*spec.goal_region, rng) : scene_goal;
    const std::string why = rejection(spec, free, start, goal, local);
    if (why.empty()) {
      if (spec.start_region) task.overrides.start_W = start;
      if (spec.goal_region) task.overrides.goal_W = goal;
      task.attempts = attempt;
      break;
    }
    if (attempt == attempts) {
      std::ostringstream s;
      s << "no task passed within --max-attempts " << attempts << " (task " << k << "; start "
        << (spec.start_region ? region_text(*spec.start_region) : "the scene's") << ", goal "
        << (spec.goal_region ? region_text(*spec.goal_region) : "the scene's") << "): " << local.distance_rejected
        << " start-goal distances outside [" << spec.min_distance_m << ", " << spec.max_distance_m << "] m, "
        << local.start_blocked << " start footprints, " << local.goal_blocked << " goal footprints and "
        << local.path_blocked << " straight paths blocked, " << local.region_rejected
        << " start-goal pairs in the wrong free regions; the last: " << why;
      throw Error(s.str());
    }
  }
  if (stats) {
    stats->distance_rejected += local.distance_rejected;
    stats->start_blocked += local.start_blocked;
    stats->goal_blocked += local.goal_blocked;
    stats->path_blocked += local.path_blocked;
    stats->region_rejected += local.region_rejected;
  }
  return task;
}

}  // namespace tandem::sweep
