#include <tandem/planning/clearance.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "generator/collision_penalty.hpp"
#include "geometry/enclosure.hpp"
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

/// The entry of `pairs` for the reported pair `d`, searched from `cursor` on (result pairs come in
/// checked_pairs() order, so the search is one step: a search from the start for every pair
/// made the report quadratic in the pairs, ~118 s for a scene of 1000 obstacles); null if absent.
PairClearance* find_pair(std::vector<PairClearance>& pairs, const PairDistance& d, size_t& cursor) {
  for (size_t step = 0; step < pairs.size(); ++step) {
    const size_t i = (cursor + step) % pairs.size();
    if (pairs[i].a == d.a && pairs[i].b == d.b) {
      cursor = i + 1;
      return &pairs[i];
    }
  }
  return nullptr;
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
  for (const auto& [a, b] : world.checked_pairs()) report.pairs.push_back({a, b});
  DistanceRequest request;
  request.all_pairs = true;
  DistanceResult result;
  for (size_t k = 0; k < samples.size(); ++k) {
    if (limits.cancelled && limits.cancelled()) {
      report.status = ClearanceStatus::kCancelled;
      break;
    }
    if (std::chrono::steady_clock::now() > limits.deadline) {
      report.status = ClearanceStatus::kTimeLimit;
      break;
    }
    const TrajectorySample& s = samples[k];
    world.distances(gen::compute_body_poses(scene, s.q, 0), request, result);
    std::array<double, 5> class_min;
    class_min.fill(std::numeric_limits<double>::infinity());
    size_t cursor = 0;
    for (const PairDistance& d : result.pairs) {
      if (PairClearance* p = find_pair(report.pairs, d, cursor)) {
        if (d.distance_m < p->min_distance_m) {
          p->min_distance_m = d.distance_m;
          p->t_min_s = s.t;
          p->witness_a = d.p_WA;
          p->witness_b = d.p_WB;
        }
        if (d.distance_m < report.delta_m + report.epsilon_m) p->time_below_activation_s += sample_interval(samples, k);
        if (d.distance_m < report.delta_m) ++p->violations;
      }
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
