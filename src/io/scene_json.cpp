// The scene echo, key by key the inverse of the scene parser (scene_loader.cpp,
// scene_geometry.cpp, scene_settings.cpp; the format is docs/scene-format.md).

#include "io/scene_json.hpp"

#include <filesystem>

#include <tandem/model/names.hpp>

#include "io/origin.hpp"

namespace tandem::io {
namespace {

using json = nlohmann::ordered_json;

json numbers(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
json numbers(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// A file path as the parser resolved it, made absolute (against the folder the scene was read
/// from, which is the current folder of the process that read it).
std::string absolute_path(const std::string& file) {
  return std::filesystem::absolute(file).lexically_normal().string();
}

json origin(const Eigen::Isometry3d& X) {
  const std::array<double, 3> rpy = io_detail::rpy_from_rotation(X.linear());
  return {{"xyz_m", numbers(Eigen::Vector3d(X.translation()))}, {"rpy_rad", {rpy[0], rpy[1], rpy[2]}}};
}

const char* shape_kind(GeometrySpec::Type type) {
  switch (type) {
    case GeometrySpec::Type::kBox: return "box";
    case GeometrySpec::Type::kCylinder: return "cylinder";
    case GeometrySpec::Type::kCapsule: return "capsule";
    case GeometrySpec::Type::kSphere: return "sphere";
    case GeometrySpec::Type::kMesh: return "mesh";
    case GeometrySpec::Type::kNone: break;
  }
  return "none";
}

/// The shape mapping (`{size_m: ...}`, `{radius_m, length_m}`, `{file, scale}`).
json shape(const GeometrySpec& g) {
  switch (g.type) {
    case GeometrySpec::Type::kBox: return {{"size_m", numbers(g.size_m)}};
    case GeometrySpec::Type::kCylinder:
    case GeometrySpec::Type::kCapsule: return {{"radius_m", g.radius_m}, {"length_m", g.length_m}};
    case GeometrySpec::Type::kSphere: return {{"radius_m", g.radius_m}};
    case GeometrySpec::Type::kMesh: return {{"file", absolute_path(g.mesh_file)}, {"scale", numbers(g.mesh_scale)}};
    case GeometrySpec::Type::kNone: break;
  }
  return json::object();
}

/// A body's `geometry` mapping; adds nothing for a body without geometry.
void add_geometry(json& body, const GeometrySpec& g) {
  if (g.type == GeometrySpec::Type::kNone) return;
  json j = {{shape_kind(g.type), shape(g)}, {"origin", origin(g.X_BG)}};
  if (g.type == GeometrySpec::Type::kMesh || g.type == GeometrySpec::Type::kCylinder)
    j["proxy"] = g.proxy == GeometrySpec::Proxy::kSphere ? "sphere" : "box";
  body["geometry"] = j;
}

json platform(const PlatformModel& p) {
  json j = {{"wheel_radius_m", p.wheel_radius_m},
            {"half_axle_m", p.half_axle_m},
            {"mass_kg", p.mass_kg},
            {"com_x_m", p.com_x_m},
            {"inertia_zz_kgm2", p.inertia_zz_kgm2},
            {"wheel",
             {{"mass_kg", p.wheel_mass_kg},
              {"spin_inertia_kgm2", p.wheel_spin_inertia_kgm2},
              {"yaw_inertia_kgm2", p.wheel_yaw_inertia_kgm2},
              {"viscous_friction_Nms", p.wheel_viscous_friction_Nms}}}};
  add_geometry(j, p.geometry);
  return j;
}

json arm(const ArmModel& a) {
  json links = json::array();
  for (const LinkModel& l : a.links) {
    json link = {{"length_m", l.length_m},
                 {"mass_kg", l.mass_kg},
                 {"com_m", l.com_m},
                 {"inertia_zz_kgm2", l.inertia_zz_kgm2},
                 {"limits_rad", {l.lower_limit_rad, l.upper_limit_rad}},
                 {"viscous_friction_Nms", l.viscous_friction_Nms}};
    add_geometry(link, l.geometry);
    links.push_back(link);
  }
  return {{"base_offset_m", a.base_offset_m}, {"plane_height_m", a.plane_height_m}, {"links", links}};
}

json robot(const RobotModel& r) {
  const Eigen::VectorXd& q = r.initial_q;
  json joints = json::array();
  for (int k = 0; k < r.joint_count(); ++k) joints.push_back(q[kPlatformCoordinates + k]);
  json j = {{"name", r.name},
            {"platform", platform(r.platform)},
            {"arm", arm(r.arm)},
            {"grasp", {{"x_m", r.grasp.x_m}, {"y_m", r.grasp.y_m}, {"phi_rad", r.grasp.phi_rad}}},
            {"initial", {{"x_m", q[0]}, {"y_m", q[1]}, {"theta_rad", q[2]}, {"wheels_rad", {q[3], q[4]}}, {"joints_rad", joints}}}};
  if (r.torque_limits.size() > 0) j["torque_limits_Nm"] = numbers(r.torque_limits);
  if (r.velocity_limits.size() > 0) j["velocity_limits_rad_s"] = numbers(r.velocity_limits);
  return j;
}

json object(const ObjectModel& o) {
  json j = {{"name", o.name}, {"mass_kg", o.mass_kg}, {"inertia_zz_kgm2", o.inertia_zz_kgm2}, {"plane_height_m", o.plane_height_m}};
  add_geometry(j, o.geometry);
  return j;
}

json obstacle(const ObstacleSpec& o) {
  json j = {{"name", o.name}};
  if (o.type == ObstacleSpec::Type::kOctomap) {
    json map = {{"file", absolute_path(o.octomap_file)}, {"occupancy_threshold", o.occupancy_threshold}};
    if (o.has_height_band()) map["z_range_m"] = {o.occupancy_min_z_m, o.occupancy_max_z_m};
    j["octomap"] = map;
    j["origin"] = origin(o.X_WM);
  } else {
    // An obstacle's geometry has its shape and origin at the entry's level, and no proxy key.
    j[shape_kind(o.geometry.type)] = shape(o.geometry);
    j["origin"] = origin(o.geometry.X_BG);
  }
  return j;
}

json pairs(const std::vector<BodyPairSpec>& list) {
  json j = json::array();
  for (const BodyPairSpec& p : list) j.push_back({p.a, p.b});
  return j;
}

json collision(const CollisionSettings& c) {
  json j = {{"enabled", c.enabled},
          {"delta_m", c.delta_m},
          {"epsilon_m", c.epsilon_m},
          {"rho_c", c.rho_c},
          {"penalty", penalty_shape_name(c.shape)},
          {"tracking", penalty_tracking_name(c.tracking)},
          {"extra_pairs", pairs(c.extra_pairs)},
          {"skip_pairs", pairs(c.skip_pairs)}};
  // Each written only when it differs from its default, so that the outputs of scenes without
  // them keep their bytes.
  const CollisionSettings defaults;
  if (c.static_distance != defaults.static_distance) j["static_distance"] = static_distance_name(c.static_distance);
  if (c.field_resolution_m != defaults.field_resolution_m) j["field_resolution_m"] = c.field_resolution_m;
  if (c.field_max_distance_m != defaults.field_max_distance_m) j["field_max_distance_m"] = c.field_max_distance_m;
  if (c.sphere_cell_m != defaults.sphere_cell_m) j["sphere_cell_m"] = c.sphere_cell_m;
  if (c.cover_softness != defaults.cover_softness) j["cover_softness"] = c.cover_softness;
  if (c.fade_in_s != defaults.fade_in_s) j["fade_in_s"] = c.fade_in_s;
  if (c.moving_distance != defaults.moving_distance) j["moving_distance"] = moving_distance_name(c.moving_distance);
  return j;
}

const char* route_mode(RouteSettings::Mode mode) {
  switch (mode) {
    case RouteSettings::Mode::kAuto: return "auto";
    case RouteSettings::Mode::kWaypoints: return "waypoints";
    case RouteSettings::Mode::kStraight: break;
  }
  return "straight";
}

json route(const RouteSettings& r) {
  json j = {{"mode", route_mode(r.mode)}};
  if (r.mode == RouteSettings::Mode::kWaypoints) {  // the parser takes waypoints in this mode only
    json waypoints = json::array();
    for (const Eigen::Vector3d& w : r.waypoints) waypoints.push_back(numbers(w));
    j["waypoints"] = waypoints;
  }
  j["planner"] = {{"seed", r.seed}, {"max_iterations", r.max_iterations}, {"time_budget_s", r.time_budget_s}};
  if (r.reeds_shepp != RouteSettings::ReedsShepp::kOff) {  // echoed when on (older echoes stay as they were)
    j["planner"]["reeds_shepp"] = r.reeds_shepp == RouteSettings::ReedsShepp::kOnly ? "only" : "retry";
    j["planner"]["turning_radius_m"] = r.turning_radius_m;
    if (!r.retry_radii_m.empty()) j["planner"]["retry_radii_m"] = r.retry_radii_m;
  }
  if (r.screen_rel_tol != RouteSettings{}.screen_rel_tol) j["planner"]["screen_rel_tol"] = r.screen_rel_tol;
  j["footprint"] = {{"platform_slack_m", r.platform_slack_m},
                    {"arm_slack_m", r.arm_slack_m},
                    {"min_clearance_m", r.min_clearance_m},
                    {"preferred_clearance_m", r.preferred_clearance_m},
                    {"unknown", r.unknown_is_free ? "free" : "occupied"},
                    {"cell_m", r.cell_m}};
  if (r.bounds_m) j["bounds_m"] = {(*r.bounds_m)[0], (*r.bounds_m)[1], (*r.bounds_m)[2], (*r.bounds_m)[3]};
  j["corner_m"] = r.corner_m;
  j["reference"] = {{"max_speed_mps", r.max_speed_mps},
                    {"max_acceleration_mps2", r.max_acceleration_mps2},
                    {"max_jerk_mps3", r.max_jerk_mps3},
                    {"max_angular_speed_radps", r.max_angular_speed_radps},
                    {"max_angular_acceleration_radps2", r.max_angular_acceleration_radps2},
                    {"max_angular_jerk_radps3", r.max_angular_jerk_radps3}};
  return j;
}

json task(const TaskModel& t) {
  json j = json::object();
  if (t.expected_start) j["start"] = numbers(*t.expected_start);
  j["start_tolerance_m"] = t.expected_start_tolerance_m;
  j["goal"] = numbers(t.goal);
  j["route"] = route(t.route);
  return j;
}

json generator(const GeneratorSettings& g) {
  json j = {{"method", method_name(g.method)},
          {"gains",
           {{"mode", gain_mode_name(g.gain_mode)},
            {"lambda_L", g.lambda_L},
            {"lambda_V_ratio", g.lambda_V_ratio},
            {"lambda_II", g.lambda_II},
            {"reading", gain_reading_name(g.reading)},
            {"follower_lambda_L", g.follower_lambda_L}}},
          {"sigma", g.sigma},
          {"rho_m", g.rho_m},
          {"manipulability", manipulability_name(g.manipulability)},
          {"free_joints", g.free_joints},
          {"hessian_floor", {{"absolute", g.hessian_floor.absolute}, {"penalty_relative", g.hessian_floor.penalty_relative},
                             {"saddle_relative", g.hessian_floor.saddle_relative}}},
          {"steering", {{"heading", g.steering.heading}, {"speed_scale_m_s", g.steering.speed_scale_m_s},
                          {"backing_length_m", g.steering.backing_length_m},
                          {"fade_in_s", g.steering.fade_in_s}, {"reach_rad", g.steering.reach_rad},
                          {"backing_only", g.steering.backing_only}, {"lateral_scale_m", g.steering.lateral_scale_m}}},
          {"project_follower_start", g.project_follower_start},
          {"stop", {{"e_p", g.e_p}, {"e_v", g.e_v}, {"time_limit_s", g.time_limit_s}, {"wall_time_limit_s", g.wall_time_limit_s}}},
          {"integrator",
           {{"method", integrator_method_name(g.integrator)}, {"rel_tol", g.rel_tol}, {"abs_tol", g.abs_tol}, {"max_step_s", g.max_step_s},
            {"singular_condition", g.singular_condition}}}};
  if (g.steering.retry) j["steering"]["retry"] = true;  // echoed when on (older echoes stay as they were)
  return j;
}

json timing(const TimingSettings& t) {
  return {{"mode", timing_mode_name(t.mode)},
          {"torque_split", torque_split_name(t.torque_split)},
          {"grid_tolerance", t.grid_tolerance},
          {"max_grid_points", t.max_grid_points}};
}

}  // namespace

nlohmann::ordered_json scene_to_json(const SceneModel& s) {
  json robots = json::array();
  for (const RobotModel& r : s.robots) robots.push_back(robot(r));
  json obstacles = json::array();
  for (const ObstacleSpec& o : s.obstacles) obstacles.push_back(obstacle(o));
  return {{"format", "tandem-scene/1"},
          {"name", s.name},
          {"robots", robots},
          {"object", object(s.object)},
          {"obstacles", obstacles},
          {"collision", collision(s.collision)},
          {"task", task(s.task)},
          {"generator", generator(s.generator)},
          {"timing", timing(s.timing)},
          {"output", {{"rate_hz", s.output.rate_hz}}}};
}

}  // namespace tandem::io
