#include "io/scene_json.hpp"

namespace tandem::io {
namespace {

using nlohmann::json;

json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

json geometry(const GeometrySpec& g) {
  static const char* names[] = {"none", "box", "cylinder", "capsule", "sphere", "mesh"};
  json j = {{"type", names[static_cast<int>(g.type)]}};
  if (g.type == GeometrySpec::Type::kBox) j["size_m"] = vec(g.size_m);
  if (g.type == GeometrySpec::Type::kCylinder || g.type == GeometrySpec::Type::kCapsule) j["length_m"] = g.length_m;
  if (g.type != GeometrySpec::Type::kBox && g.type != GeometrySpec::Type::kMesh && g.type != GeometrySpec::Type::kNone)
    j["radius_m"] = g.radius_m;
  if (g.type == GeometrySpec::Type::kMesh) {
    j["file"] = g.mesh_file;
    j["scale"] = vec(g.mesh_scale);
  }
  j["origin_xyz_m"] = vec(g.X_BG.translation());
  if (g.type == GeometrySpec::Type::kMesh || g.type == GeometrySpec::Type::kCylinder)
    j["proxy"] = g.proxy == GeometrySpec::Proxy::kSphere ? "sphere" : "box";
  return j;
}

json robot(const RobotModel& r) {
  json links = json::array();
  for (const LinkModel& l : r.arm.links)
    links.push_back({{"length_m", l.length_m}, {"mass_kg", l.mass_kg}, {"com_m", l.com_m},
                     {"inertia_zz_kgm2", l.inertia_zz_kgm2}, {"limits_rad", {l.lower_limit_rad, l.upper_limit_rad}},
                     {"viscous_friction_Nms", l.viscous_friction_Nms}, {"geometry", geometry(l.geometry)}});
  const PlatformModel& p = r.platform;
  return {{"name", r.name},
          {"platform",
           {{"wheel_radius_m", p.wheel_radius_m}, {"half_axle_m", p.half_axle_m}, {"mass_kg", p.mass_kg},
            {"com_x_m", p.com_x_m}, {"inertia_zz_kgm2", p.inertia_zz_kgm2},
            {"wheel",
             {{"mass_kg", p.wheel_mass_kg}, {"spin_inertia_kgm2", p.wheel_spin_inertia_kgm2},
              {"yaw_inertia_kgm2", p.wheel_yaw_inertia_kgm2}, {"viscous_friction_Nms", p.wheel_viscous_friction_Nms}}},
            {"geometry", geometry(p.geometry)}}},
          {"arm", {{"base_offset_m", r.arm.base_offset_m}, {"plane_height_m", r.arm.plane_height_m}, {"links", links}}},
          {"grasp", {{"x_m", r.grasp.x_m}, {"y_m", r.grasp.y_m}, {"phi_rad", r.grasp.phi_rad}}},
          {"initial_q", vec(r.initial_q)},
          {"torque_limits_Nm", vec(r.torque_limits)}};
}

json generator(const GeneratorSettings& g) {
  return {{"method", g.method == Method::kLeaderFollower ? "leader-follower" : "centralized"},
          {"gains",
           {{"mode", g.gain_mode == GainMode::kConstant ? "constant" : "auto"},
            {"lambda_L", g.lambda_L},
            {"lambda_V_ratio", g.lambda_V_ratio},
            {"lambda_II", g.lambda_II},
            {"follower_lambda_L", g.follower_lambda_L},
            {"reading", g.reading == GainReading::kLiteral ? "literal" : "time-scaling"}}},
          {"sigma", g.sigma},
          {"rho_m", g.rho_m},
          {"manipulability", g.manipulability == ManipulabilityMeasure::kFull ? "full" : "arm"},
          {"free_joints", g.free_joints},
          {"project_follower_start", g.project_follower_start},
          {"stop", {{"e_p", g.e_p}, {"e_v", g.e_v}, {"time_limit_s", g.time_limit_s}, {"wall_time_limit_s", g.wall_time_limit_s}}},
          {"integrator",
           {{"rel_tol", g.rel_tol}, {"abs_tol", g.abs_tol}, {"max_step_s", g.max_step_s},
            {"singular_condition", g.singular_condition}}}};
}

}  // namespace

nlohmann::json scene_to_json(const SceneModel& s) {
  json robots = json::array();
  for (const RobotModel& r : s.robots) robots.push_back(robot(r));
  json obstacles = json::array();
  for (const ObstacleSpec& o : s.obstacles) {
    json j = {{"name", o.name}};
    if (o.type == ObstacleSpec::Type::kOctomap) {
      j["octomap"] = {{"file", o.octomap_file}, {"occupancy_threshold", o.occupancy_threshold}};
      if (o.has_height_band())
        j["octomap"]["z_range_m"] = {o.occupancy_min_z_m, o.occupancy_max_z_m};
      j["origin_xyz_m"] = vec(o.X_WM.translation());
    } else {
      j["geometry"] = geometry(o.geometry);
    }
    obstacles.push_back(j);
  }
  const CollisionSettings& c = s.collision;
  json pairs_extra = json::array(), pairs_skip = json::array();
  for (const auto& p : c.extra_pairs) pairs_extra.push_back({p.a, p.b});
  for (const auto& p : c.skip_pairs) pairs_skip.push_back({p.a, p.b});
  json task = {{"goal", vec(s.task.goal)}};
  if (s.task.expected_start) task["start"] = vec(*s.task.expected_start);
  return {{"name", s.name},
          {"source_file", s.source_file},
          {"robots", robots},
          {"object",
           {{"name", s.object.name}, {"mass_kg", s.object.mass_kg}, {"inertia_zz_kgm2", s.object.inertia_zz_kgm2},
            {"plane_height_m", s.object.plane_height_m}, {"geometry", geometry(s.object.geometry)}}},
          {"obstacles", obstacles},
          {"collision",
           {{"enabled", c.enabled}, {"delta_m", c.delta_m}, {"epsilon_m", c.epsilon_m}, {"rho_c", c.rho_c},
            {"penalty", c.shape == CollisionSettings::Shape::kQuadratic ? "quadratic" : "cubic"},
            {"extra_pairs", pairs_extra}, {"skip_pairs", pairs_skip}}},
          {"task", task},
          {"generator", generator(s.generator)},
          {"output", {{"rate_hz", s.output.rate_hz}}}};
}

}  // namespace tandem::io
