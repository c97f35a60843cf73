#include <tandem/planning/clearance.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "generator/collision_penalty.hpp"
#include "geometry/enclosure.hpp"
#include <tandem/core/error.hpp>
#include <tandem/geometry/fcl_world.hpp>
#include <tandem/io/outputs.hpp>
#include "io/json_write.hpp"

namespace tandem {
namespace {

bool has(const GeometrySpec& g) { return g.type != GeometrySpec::Type::kNone; }

double sample_interval(const std::vector<TrajectorySample>& samples, size_t k) {
  if (samples.size() < 2) return 0.0;
  if (k + 1 < samples.size()) return samples[k + 1].t - samples[k].t;
  return 0.0;
}

/// The scene key of a body's geometry (an obstacle is its own geometry).
std::string geometry_key(const BodyId& b) {
  switch (b.kind) {
    case BodyId::Kind::kPlatform: return "robots[" + std::to_string(b.robot) + "].platform.geometry";
    case BodyId::Kind::kLink:
      return "robots[" + std::to_string(b.robot) + "].arm.links[" + std::to_string(b.index) + "].geometry";
    case BodyId::Kind::kObject: return "object.geometry";
    case BodyId::Kind::kObstacle:
    case BodyId::Kind::kMap: return "obstacles[" + std::to_string(b.index) + "]";
  }
  return "?";
}

std::string enclosure_warning(const SceneModel& scene, const geometry_detail::Enclosure& e, double t_s) {
  std::ostringstream text;
  text << "the mesh of " << body_name(scene, e.outer) << " surrounds the centre of " << body_name(scene, e.inner)
       << " at t = " << t_s << " s: FCL measures a mesh by its surface, so the distances of this pair say nothing "
       << "about a body inside it; unless that is meant, check " << geometry_key(e.outer) << ".mesh.scale";
  return text.str();
}

/// Warnings of the meshes that surround another body of a checked pair at the first and at
/// the last sample (once per pair). Each sample is taken only within `limits`, as the distances
/// are; a limit that stops it sets `status`.
std::vector<std::string> enclosure_warnings(const SceneModel& scene, const CollisionWorld& world,
                                            const std::vector<TrajectorySample>& samples, const ClearanceLimits& limits,
                                            ClearanceStatus& status) {
  std::vector<std::string> warnings;
  std::vector<std::pair<BodyId, BodyId>> seen;
  std::vector<size_t> checked;
  if (!samples.empty()) checked.push_back(0);
  if (samples.size() > 1) checked.push_back(samples.size() - 1);
  for (size_t k : checked) {
    if (limits.cancelled && limits.cancelled()) {
      status = ClearanceStatus::kCancelled;
      break;
    }
    if (std::chrono::steady_clock::now() > limits.deadline) {
      status = ClearanceStatus::kTimeLimit;
      break;
    }
    const BodyPoses poses = gen::compute_body_poses(scene, samples[k].q, 0);
    for (const auto& e : geometry_detail::find_enclosures(scene, world.checked_pairs(), poses)) {
      if (std::find(seen.begin(), seen.end(), std::pair{e.outer, e.inner}) != seen.end()) continue;
      seen.emplace_back(e.outer, e.inner);
      warnings.push_back(enclosure_warning(scene, e, samples[k].t));
    }
  }
  return warnings;
}

nlohmann::json point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

/// Bounds of how far each checked pair's distance can change between two samples: the sum of
/// both bodies' moves, each |t2 - t1| + ||R2 - R1|| reach (CollisionWorld::reach_m; static bodies
/// do not move). ||R2 - R1|| (spectral) is 2 sin(theta / 2) = sqrt(3 - trace(R2 R1^T)) for the
/// rotation by theta between them.
class ClearanceCull {
 public:
  /// Every pair is measured exactly at every kAnchorStride-th sample (and the last).
  static constexpr size_t kAnchorStride = 32;

  ClearanceCull(const CollisionWorld& world, const std::vector<BodyPoses>& poses) : poses_(poses) {
    for (const auto& [a, b] : world.checked_pairs()) {
      std::array<int, 2> ends{-1, -1};
      int e = 0;
      for (const BodyId& body : {a, b}) {
        if (body.is_static()) continue;
        const auto it = std::find(bodies_.begin(), bodies_.end(), body);
        ends[e++] = static_cast<int>(it - bodies_.begin());
        if (it == bodies_.end()) {
          bodies_.push_back(body);
          reach_.push_back(world.reach_m(body));
        }
      }
      pair_bodies_.push_back(ends);
    }
  }

  /// The most by which pair `pair`'s distance at sample k can differ from its distance at j, m
  /// (infinite when a body's reach is unknown).
  double move_bound(size_t pair, size_t j, size_t k) const {
    double bound = 0.0;
    for (int body : pair_bodies_[pair]) {
      if (body < 0) continue;
      const double reach = reach_[body];
      if (!std::isfinite(reach)) return std::numeric_limits<double>::infinity();
      const Eigen::Isometry3d& X1 = poses_[j].pose(bodies_[body]);
      const Eigen::Isometry3d& X2 = poses_[k].pose(bodies_[body]);
      const double trace = (X2.linear() * X1.linear().transpose()).trace();
      // Rounding of the trace (~1e-15) moves the square root by up to ~3e-8: covered by the margin.
      const double turn = std::sqrt(std::max(0.0, 3.0 - trace)) + 1e-7;
      bound += (X2.translation() - X1.translation()).norm() + turn * reach;
    }
    return bound * (1.0 + 1e-9) + 1e-9;  // and the distances' own rounding (FCL: ~1e-12 m)
  }

 private:
  const std::vector<BodyPoses>& poses_;
  std::vector<BodyId> bodies_;
  std::vector<double> reach_;
  std::vector<std::array<int, 2>> pair_bodies_;  ///< moving bodies of each pair (-1: static)
};


}  // namespace

std::vector<BodyId> bodies_with_geometry(const SceneModel& scene) {
  std::vector<BodyId> bodies;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& r = scene.robots[i];
    if (has(r.platform.geometry)) bodies.push_back({BodyId::Kind::kPlatform, i, -1});
    for (int k = 0; k < r.joint_count(); ++k)
      if (has(r.arm.links[k].geometry)) bodies.push_back({BodyId::Kind::kLink, i, k});
  }
  if (has(scene.object.geometry)) bodies.push_back({BodyId::Kind::kObject, -1, -1});
  for (int o = 0; o < static_cast<int>(scene.obstacles.size()); ++o)
    bodies.push_back({scene.obstacles[o].type == ObstacleSpec::Type::kOctomap ? BodyId::Kind::kMap
                                                                            : BodyId::Kind::kObstacle,
                      -1, o});
  return bodies;
}

std::unique_ptr<CollisionWorld> make_scene_world(const SceneModel& scene) {
  const auto pairs = default_checked_pairs(scene, bodies_with_geometry(scene));
  if (pairs.empty()) return nullptr;
  return make_fcl_world(scene, pairs);
}

std::unique_ptr<CollisionWorld> make_planning_world(const SceneModel& scene) {
  if (scene.collision.exact_distances()) return make_scene_world(scene);
  const auto pairs = default_checked_pairs(scene, bodies_with_geometry(scene));
  if (pairs.empty()) return nullptr;
  return make_fcl_world(scene, pairs, fcl_world_options(scene));
}

long ClearanceReport::violations() const {
  long v = 0;
  for (const auto& p : pairs) v += p.violations;
  return v;
}

ClearanceReport compute_clearance(const SceneModel& scene, CollisionWorld& world,
                                  const std::vector<TrajectorySample>& samples, const ClearanceLimits& limits) {
  ClearanceReport report;
  report.delta_m = scene.collision.delta_m;
  report.epsilon_m = scene.collision.epsilon_m;
  const std::vector<std::pair<BodyId, BodyId>>& checked = world.checked_pairs();
  for (const auto& [a, b] : checked) report.pairs.push_back({a, b});
  const size_t pair_count = checked.size();
  std::vector<int> pair_class(pair_count);
  for (size_t i = 0; i < pair_count; ++i) pair_class[i] = static_cast<int>(classify_pair(checked[i].first, checked[i].second));
  const auto stopped = [&] {
    if (limits.cancelled && limits.cancelled()) {
      report.status = ClearanceStatus::kCancelled;
      return true;
    }
    if (std::chrono::steady_clock::now() > limits.deadline) {
      report.status = ClearanceStatus::kTimeLimit;
      return true;
    }
    return false;
  };
  std::vector<BodyPoses> poses;
  poses.reserve(samples.size());
  for (const TrajectorySample& s : samples) poses.push_back(gen::compute_body_poses(scene, s.q, 0));
  const ClearanceCull cull(world, poses);
  DistanceRequest request;
  request.all_pairs = true;
  std::vector<char> mask(pair_count, 0);
  request.pair_mask = &mask;
  DistanceResult result;
  // The exact distances of the masked pairs at sample k, into `exact` (by pair index).
  std::vector<std::optional<PairDistance>> exact(pair_count);
  const auto query = [&](size_t k) {
    world.distances(poses[k], request, result);
    size_t cursor = 0;
    for (const PairDistance& d : result.pairs) {
      for (size_t step = 0; step < pair_count; ++step) {  // results come in checked_pairs() order
        const size_t i = (cursor + step) % pair_count;
        if (checked[i].first == d.a && checked[i].second == d.b) {
          cursor = i + 1;
          if (!exact[i]) exact[i] = d;
          break;
        }
      }
    }
  };
  // Anchors: every pair exactly at every kAnchorStride-th sample and the last. Their least
  // distance per pair bounds the pair's minimum from above, and each anchor bounds the samples
  // around it from below (ClearanceCull).
  const double activation = report.delta_m + report.epsilon_m;
  std::vector<size_t> anchors;
  for (size_t k = 0; k < samples.size(); k += ClearanceCull::kAnchorStride) anchors.push_back(k);
  if (!samples.empty() && anchors.back() != samples.size() - 1) anchors.push_back(samples.size() - 1);
  std::vector<std::vector<PairDistance>> at_anchor;  // [anchor][pair]
  std::vector<double> upper(pair_count, std::numeric_limits<double>::infinity());
  std::fill(mask.begin(), mask.end(), 1);
  for (size_t k : anchors) {
    if (stopped()) return report;
    std::fill(exact.begin(), exact.end(), std::nullopt);
    query(k);
    std::vector<PairDistance> row(pair_count);
    for (size_t i = 0; i < pair_count; ++i) {
      throw_unless(exact[i].has_value(), "compute_clearance: the collision world did not report a checked pair");
      row[i] = *exact[i];
      upper[i] = std::min(upper[i], row[i].distance_m);
    }
    at_anchor.push_back(std::move(row));
  }
  // Each pair's last exactly measured sample (its distance there) bounds the next ones from below.
  std::vector<long> last_sample(pair_count, -1);
  std::vector<double> last_distance(pair_count, 0.0);
  size_t next_anchor = 0;  // index into anchors of the first anchor >= k
  std::vector<double> bound(pair_count);
  // An upper bound of each pair's distance at k, as `bound` is a lower one (read for the pairs
  // left unmeasured between anchors).
  std::vector<double> bound_above(pair_count, std::numeric_limits<double>::infinity());
  for (size_t k = 0; k < samples.size(); ++k) {
    if (stopped()) break;
    const TrajectorySample& s = samples[k];
    while (next_anchor < anchors.size() && anchors[next_anchor] < k) ++next_anchor;
    std::fill(exact.begin(), exact.end(), std::nullopt);
    if (next_anchor < anchors.size() && anchors[next_anchor] == k) {
      for (size_t i = 0; i < pair_count; ++i) exact[i] = at_anchor[next_anchor][i];
    } else {
      // Bounds of every pair's distance at k, and the pairs that must be measured: those whose
      // bounds leave open whether they count (activation, violation), those that may be the
      // pair's minimum, and those that may be their class's minimum at this sample (after the
      // first ones are known).
      std::fill(mask.begin(), mask.end(), 0);
      bool any = false;
      for (size_t i = 0; i < pair_count; ++i) {
        double b = -std::numeric_limits<double>::infinity();
        double u = std::numeric_limits<double>::infinity();
        if (last_sample[i] >= 0) {
          const double move = cull.move_bound(i, static_cast<size_t>(last_sample[i]), k);
          b = last_distance[i] - move;
          u = last_distance[i] + move;
        }
        if (next_anchor < anchors.size()) {
          const double move = cull.move_bound(i, anchors[next_anchor], k);
          b = std::max(b, at_anchor[next_anchor][i].distance_m - move);
          u = std::min(u, at_anchor[next_anchor][i].distance_m + move);
        }
        bound[i] = b;
        bound_above[i] = u;
        const double least = std::min(upper[i], report.pairs[i].min_distance_m);
        const auto decided = [&](double threshold) { return b >= threshold || u < threshold; };
        if (!decided(activation) || !decided(report.delta_m) || b <= least) {
          mask[i] = 1;
          any = true;
        }
      }
      if (any) query(k);
      std::array<double, 5> known;
      known.fill(std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < pair_count; ++i)
        if (exact[i]) {
          double& m = known[pair_class[i]];
          m = std::min(m, exact[i]->distance_m);
        }
      // Per class, the unmeasured pair of least bound, if that bound is below the class's least
      // measured distance; then every unmeasured pair whose bound is still below it. The others'
      // bounds are then at or above the class minimum. (Two queries, not one per pair: a scene
      // of many obstacles has thousands of pairs.)
      for (int round = 0; round < 2; ++round) {
        std::array<long, 5> least;
        least.fill(-1);
        std::fill(mask.begin(), mask.end(), 0);
        any = false;
        for (size_t i = 0; i < pair_count; ++i) {
          if (exact[i]) continue;
          const int c = pair_class[i];
          if (!(bound[i] < known[c])) continue;
          if (round == 1) {
            mask[i] = 1;
            any = true;
          } else if (least[c] < 0 || bound[i] < bound[static_cast<size_t>(least[c])]) {
            least[c] = static_cast<long>(i);
          }
        }
        if (round == 0)
          for (long i : least)
            if (i >= 0) {
              mask[static_cast<size_t>(i)] = 1;
              any = true;
            }
        if (!any) break;
        query(k);
        for (size_t i = 0; i < pair_count; ++i)
          if (mask[i]) {
            throw_unless(exact[i].has_value(), "compute_clearance: the collision world did not report a checked pair");
            double& m = known[pair_class[i]];
            m = std::min(m, exact[i]->distance_m);
          }
      }
    }
    std::array<double, 5> class_min;
    class_min.fill(std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < pair_count; ++i) {
      if (!exact[i]) {  // not measured: its bounds decided whether it counts
        if (bound_above[i] < activation) report.pairs[i].time_below_activation_s += sample_interval(samples, k);
        if (bound_above[i] < report.delta_m) ++report.pairs[i].violations;
        continue;
      }
      const PairDistance& d = *exact[i];
      last_sample[i] = static_cast<long>(k);
      last_distance[i] = d.distance_m;
      PairClearance& p = report.pairs[i];
      if (d.distance_m < p.min_distance_m) {
        p.min_distance_m = d.distance_m;
        p.t_min_s = s.t;
        p.witness_a = d.p_WA;
        p.witness_b = d.p_WB;
      }
      if (d.distance_m < activation) p.time_below_activation_s += sample_interval(samples, k);
      if (d.distance_m < report.delta_m) ++p.violations;
      double& m = class_min[static_cast<int>(classify_pair(d.a, d.b))];
      m = std::min(m, d.distance_m);
      report.min_clearance_m = std::min(report.min_clearance_m, d.distance_m);
    }
    report.t.push_back(s.t);
    report.class_min.push_back(class_min);
  }
  if (report.status == ClearanceStatus::kComplete)
    report.warnings = enclosure_warnings(scene, world, samples, limits, report.status);
  return report;
}

std::string clearance_json(const SceneModel& scene, const ClearanceReport& r) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const PairClearance& p : r.pairs)
    pairs.push_back({{"a", body_name(scene, p.a)},
                     {"b", body_name(scene, p.b)},
                     {"class", pair_class_name(classify_pair(p.a, p.b))},
                     {"min_distance_m", io_detail::finite_or_null<nlohmann::json>(p.min_distance_m)},
                     {"t_min_s", p.t_min_s},
                     {"witness_a", point(p.witness_a)},
                     {"witness_b", point(p.witness_b)},
                     {"time_below_activation_s", p.time_below_activation_s},
                     {"violations", p.violations}});
  const nlohmann::json j = {{"delta_m", r.delta_m},
                            {"epsilon_m", r.epsilon_m},
                            {"min_clearance_m", io_detail::finite_or_null<nlohmann::json>(r.min_clearance_m)},
                            {"violations", r.violations()},
                            {"samples", r.t.size()},
                            {"pairs", pairs},
                            {"warnings", r.warnings}};
  return j.dump(2) + "\n";
}

std::string clearance_csv(const ClearanceReport& r) {
  std::ostringstream out;
  out << std::setprecision(10) << "t";
  for (int c = 0; c < 5; ++c) out << ',' << pair_class_name(static_cast<PairClass>(c));
  out << '\n';
  for (size_t k = 0; k < r.t.size(); ++k) {
    out << r.t[k];
    for (double v : r.class_min[k]) {
      out << ',';
      if (std::isfinite(v)) out << v;
    }
    out << '\n';
  }
  return out.str();
}

void write_clearance(const SceneModel& scene, const ClearanceReport& report, const std::string& dir) {
  write_file_atomically(dir + "/clearance.json", clearance_json(scene, report));
  write_file_atomically(dir + "/clearance.csv", clearance_csv(report));
}

}  // namespace tandem
