#include "report/report_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tandem/core/error.hpp>
#include <tandem/route/route.hpp>

namespace tandem::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The platform's outline in P; a 0.5 m square (the paper's platform) when it has no geometry.
std::vector<P2> platform_footprint(const RobotModel& robot, std::vector<std::string>& notes) {
  const Outline o = outline(robot.platform.geometry, Eigen::Isometry3d::Identity());
  if (!o.empty()) return o.hull;
  notes.push_back("robot '" + robot.name + "' has no platform geometry: drawn as a 0.5 m square");
  return {{0.25, 0.25}, {-0.25, 0.25}, {-0.25, -0.25}, {0.25, -0.25}};
}

/// The series of robot i; `control_offset` < 0: the samples have no torques.
RobotTrack robot_track(const SceneModel& scene, const PlanResult& result, int i, int offset, int control_offset,
                       std::vector<std::string>& notes) {
  const RobotModel& robot = scene.robots[i];
  RobotTrack track;
  track.model = &robot;
  track.offset = offset;
  track.footprint_P = platform_footprint(robot, notes);
  const int K = robot.joint_count(), nu = robot.control_count();
  track.q.resize(K);
  if (control_offset >= 0) track.u.resize(nu);
  for (const TrajectorySample& s : result.samples) {
    track.x.push_back(s.q[offset + kin::kX]);
    track.y.push_back(s.q[offset + kin::kY]);
    track.theta.push_back(s.q[offset + kin::kTheta]);
    track.w.push_back(s.w.size() == scene.robot_count() ? s.w[i] : kNaN);
    for (int k = 0; k < K; ++k) track.q[k].push_back(s.q[offset + kin::kFirstJoint + k]);
    for (int k = 0; k < static_cast<int>(track.u.size()); ++k) track.u[k].push_back(s.u[control_offset + k]);
  }
  return track;
}

void add_obstacles(ReportData& d) {
  for (const ObstacleSpec& o : d.scene->obstacles) {
    if (o.type != ObstacleSpec::Type::kGeometry) continue;
    Shape2 shape;
    shape.name = o.name;
    shape.circle = outline_is_circle(o.geometry, Eigen::Isometry3d::Identity(), shape.centre, shape.radius);
    if (!shape.circle) shape.polygon = outline(o.geometry, Eigen::Isometry3d::Identity()).hull;
    d.obstacles.push_back(std::move(shape));
  }
}

void add_clearance(ReportData& d, const ClearanceReport* report) {
  ClearanceData& c = d.clearance;
  c.report = report;
  if (!report || report->t.empty()) return;
  c.present = true;
  c.t = report->t;
  for (int k = 0; k < kPairClassCount; ++k) {
    for (const auto& per_class : report->class_min) c.d[k].push_back(std::isfinite(per_class[k]) ? per_class[k] : kNaN);
    c.has_class[k] = std::any_of(c.d[k].begin(), c.d[k].end(), [](double v) { return std::isfinite(v); });
  }
}

/// The route of a plan that followed one: its waypoints, the reference p_d at the samples and
/// the route's footprint (empty when the route came without one, e.g. from a service worker).
void add_route(ReportData& d) {
  const std::shared_ptr<const RouteResult>& route = d.result->route;
  if (!route || route->status != RouteStatus::kFound) return;
  RouteDrawing r;
  for (const Eigen::Vector3d& w : route->waypoints) r.waypoints.push_back({w.x(), w.y()});
  for (const TrajectorySample& s : d.result->samples) r.reference.push_back(s.reference_pose);
  r.footprint = route->footprint.elements;
  d.route = std::move(r);
}

}  // namespace

kin::ChainFrames<double> ReportData::frames(std::size_t robot, std::size_t k) const {
  const RobotTrack& r = robots[robot];
  return kin::chain_frames(*r.model, result->samples[k].q.data() + r.offset);
}

ReportData build_report_data(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance) {
  throw_unless(!result.samples.empty(), scene.source_file + ": the plan has no samples to report");
  const int n = scene.coordinate_count();
  for (std::size_t k = 0; k < result.samples.size(); ++k)
    throw_unless(result.samples[k].q.size() == n, scene.source_file + ": sample " + std::to_string(k) + " has " +
                                                      std::to_string(result.samples[k].q.size()) +
                                                      " coordinates, the scene's robots " + std::to_string(n));
  ReportData d;
  d.scene = &scene;
  d.result = &result;
  for (const TrajectorySample& s : result.samples) {
    d.t.push_back(s.t);
    d.w_total.push_back(s.w.size() == scene.robot_count() ? s.w_total : kNaN);
  }
  const bool torques = std::all_of(result.samples.begin(), result.samples.end(),
                                   [&](const TrajectorySample& s) { return s.u.size() == scene.control_count(); });
  if (!torques) d.notes.push_back("the trajectory has no torques: the torque figure is empty");
  for (int i = 0; i < scene.robot_count(); ++i)
    d.robots.push_back(robot_track(scene, result, i, scene.coordinate_offset(i), torques ? scene.control_offset(i) : -1, d.notes));
  d.object_footprint_O = outline(scene.object.geometry, Eigen::Isometry3d::Identity()).hull;
  if (d.object_footprint_O.empty()) d.notes.push_back("the object has no geometry: drawn as its virtual sticks");
  add_obstacles(d);
  add_map_slices(d);
  add_clearance(d, clearance);
  add_route(d);
  return d;
}

}  // namespace tandem::report
