#pragma once
// Field-by-field comparison of two SceneModels, Eigen members and strings included, exact (no
// tolerance: the scene echo must give back the very same doubles). scene_differences() names
// every field that differs, so that a failing round trip says where. The static_asserts below
// fail to compile when a model struct gains a field: compare it here, then update the size.

#include <sstream>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>

namespace tandem::testing {

static_assert(sizeof(GeometrySpec) == 256, "GeometrySpec changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(ObstacleSpec) == 496, "ObstacleSpec changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(PlatformModel) == 336, "PlatformModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(LinkModel) == 320, "LinkModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(ArmModel) == 40, "ArmModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(GraspModel) == 24, "GraspModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(RobotModel) == 480, "RobotModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(ObjectModel) == 320, "ObjectModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(BodyPairSpec) == 64, "BodyPairSpec changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(CollisionSettings) == 144, "CollisionSettings changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(RouteSettings) == 272, "RouteSettings changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(TaskModel) == 336, "TaskModel changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(GeneratorSettings) == 264, "GeneratorSettings changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(TimingSettings) == 24, "TimingSettings changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(OutputSettings) == 8, "OutputSettings changed: compare the new field in scene_compare.hpp");
static_assert(sizeof(SceneModel) == 1232, "SceneModel changed: compare the new field in scene_compare.hpp");

class SceneComparison {
 public:
  std::vector<std::string> differences;

  template <class T>
  void field(const std::string& path, const T& a, const T& b) {
    if (!(a == b)) {
      std::ostringstream s;
      s << path << ": " << describe(a) << " != " << describe(b);
      differences.push_back(s.str());
    }
  }
  template <class Derived>
  void eigen(const std::string& path, const Eigen::DenseBase<Derived>& a, const Eigen::DenseBase<Derived>& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || !(a.derived().array() == b.derived().array()).all()) {
      std::ostringstream s;
      s.precision(17);
      s << path << ": [" << a.derived().transpose() << "] != [" << b.derived().transpose() << "]";
      differences.push_back(s.str());
    }
  }
  void isometry(const std::string& path, const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    eigen(path, a.matrix().reshaped().eval(), b.matrix().reshaped().eval());
  }

  void geometry(const std::string& p, const GeometrySpec& a, const GeometrySpec& b) {
    field(p + ".type", static_cast<int>(a.type), static_cast<int>(b.type));
    eigen(p + ".size_m", a.size_m, b.size_m);
    field(p + ".radius_m", a.radius_m, b.radius_m);
    field(p + ".length_m", a.length_m, b.length_m);
    field(p + ".mesh_file", a.mesh_file, b.mesh_file);
    eigen(p + ".mesh_scale", a.mesh_scale, b.mesh_scale);
    isometry(p + ".X_BG", a.X_BG, b.X_BG);
    field(p + ".proxy", static_cast<int>(a.proxy), static_cast<int>(b.proxy));
  }

  void robot(const std::string& p, const RobotModel& a, const RobotModel& b) {
    field(p + ".name", a.name, b.name);
    const PlatformModel &pa = a.platform, &pb = b.platform;
    field(p + ".platform.wheel_radius_m", pa.wheel_radius_m, pb.wheel_radius_m);
    field(p + ".platform.half_axle_m", pa.half_axle_m, pb.half_axle_m);
    field(p + ".platform.mass_kg", pa.mass_kg, pb.mass_kg);
    field(p + ".platform.com_x_m", pa.com_x_m, pb.com_x_m);
    field(p + ".platform.inertia_zz_kgm2", pa.inertia_zz_kgm2, pb.inertia_zz_kgm2);
    field(p + ".platform.wheel_mass_kg", pa.wheel_mass_kg, pb.wheel_mass_kg);
    field(p + ".platform.wheel_spin_inertia_kgm2", pa.wheel_spin_inertia_kgm2, pb.wheel_spin_inertia_kgm2);
    field(p + ".platform.wheel_yaw_inertia_kgm2", pa.wheel_yaw_inertia_kgm2, pb.wheel_yaw_inertia_kgm2);
    field(p + ".platform.wheel_viscous_friction_Nms", pa.wheel_viscous_friction_Nms, pb.wheel_viscous_friction_Nms);
    geometry(p + ".platform.geometry", pa.geometry, pb.geometry);
    field(p + ".arm.base_offset_m", a.arm.base_offset_m, b.arm.base_offset_m);
    field(p + ".arm.plane_height_m", a.arm.plane_height_m, b.arm.plane_height_m);
    field(p + ".arm.links.size", a.arm.links.size(), b.arm.links.size());
    for (size_t k = 0; k < std::min(a.arm.links.size(), b.arm.links.size()); ++k) {
      const LinkModel &la = a.arm.links[k], &lb = b.arm.links[k];
      const std::string l = p + ".arm.links[" + std::to_string(k) + "]";
      field(l + ".length_m", la.length_m, lb.length_m);
      field(l + ".mass_kg", la.mass_kg, lb.mass_kg);
      field(l + ".com_m", la.com_m, lb.com_m);
      field(l + ".inertia_zz_kgm2", la.inertia_zz_kgm2, lb.inertia_zz_kgm2);
      field(l + ".lower_limit_rad", la.lower_limit_rad, lb.lower_limit_rad);
      field(l + ".upper_limit_rad", la.upper_limit_rad, lb.upper_limit_rad);
      field(l + ".viscous_friction_Nms", la.viscous_friction_Nms, lb.viscous_friction_Nms);
      geometry(l + ".geometry", la.geometry, lb.geometry);
    }
    field(p + ".grasp.x_m", a.grasp.x_m, b.grasp.x_m);
    field(p + ".grasp.y_m", a.grasp.y_m, b.grasp.y_m);
    field(p + ".grasp.phi_rad", a.grasp.phi_rad, b.grasp.phi_rad);
    eigen(p + ".initial_q", a.initial_q, b.initial_q);
    eigen(p + ".torque_limits", a.torque_limits, b.torque_limits);
    eigen(p + ".velocity_limits", a.velocity_limits, b.velocity_limits);
  }

  void obstacle(const std::string& p, const ObstacleSpec& a, const ObstacleSpec& b) {
    field(p + ".type", static_cast<int>(a.type), static_cast<int>(b.type));
    field(p + ".name", a.name, b.name);
    geometry(p + ".geometry", a.geometry, b.geometry);
    field(p + ".octomap_file", a.octomap_file, b.octomap_file);
    isometry(p + ".X_WM", a.X_WM, b.X_WM);
    field(p + ".occupancy_threshold", a.occupancy_threshold, b.occupancy_threshold);
    field(p + ".occupancy_min_z_m", a.occupancy_min_z_m, b.occupancy_min_z_m);
    field(p + ".occupancy_max_z_m", a.occupancy_max_z_m, b.occupancy_max_z_m);
  }

  void pairs(const std::string& p, const std::vector<BodyPairSpec>& a, const std::vector<BodyPairSpec>& b) {
    field(p + ".size", a.size(), b.size());
    for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
      field(p + "[" + std::to_string(k) + "].a", a[k].a, b[k].a);
      field(p + "[" + std::to_string(k) + "].b", a[k].b, b[k].b);
    }
  }

  void route(const RouteSettings& a, const RouteSettings& b) {
    field("task.route.mode", static_cast<int>(a.mode), static_cast<int>(b.mode));
    field("task.route.waypoints.size", a.waypoints.size(), b.waypoints.size());
    for (size_t k = 0; k < std::min(a.waypoints.size(), b.waypoints.size()); ++k)
      eigen("task.route.waypoints[" + std::to_string(k) + "]", a.waypoints[k], b.waypoints[k]);
    field("task.route.seed", a.seed, b.seed);
    field("task.route.max_iterations", a.max_iterations, b.max_iterations);
    field("task.route.time_budget_s", a.time_budget_s, b.time_budget_s);
    field("task.route.reeds_shepp", static_cast<int>(a.reeds_shepp), static_cast<int>(b.reeds_shepp));
    if (a.reeds_shepp != RouteSettings::ReedsShepp::kOff) {  // no effect (and not echoed) when off
      field("task.route.turning_radius_m", a.turning_radius_m, b.turning_radius_m);
      field("task.route.retry_radii_m.size", a.retry_radii_m.size(), b.retry_radii_m.size());
      for (size_t k = 0; k < std::min(a.retry_radii_m.size(), b.retry_radii_m.size()); ++k)
        field("task.route.retry_radii_m[" + std::to_string(k) + "]", a.retry_radii_m[k], b.retry_radii_m[k]);
    }
    field("task.route.screen_rel_tol", a.screen_rel_tol, b.screen_rel_tol);
    field("task.route.platform_slack_m", a.platform_slack_m, b.platform_slack_m);
    field("task.route.arm_slack_m", a.arm_slack_m, b.arm_slack_m);
    field("task.route.min_clearance_m", a.min_clearance_m, b.min_clearance_m);
    field("task.route.preferred_clearance_m", a.preferred_clearance_m, b.preferred_clearance_m);
    field("task.route.unknown_is_free", a.unknown_is_free, b.unknown_is_free);
    field("task.route.cell_m", a.cell_m, b.cell_m);
    field("task.route.bounds_m.has_value", a.bounds_m.has_value(), b.bounds_m.has_value());
    if (a.bounds_m && b.bounds_m) eigen("task.route.bounds_m", *a.bounds_m, *b.bounds_m);
    field("task.route.corner_m", a.corner_m, b.corner_m);
    field("task.route.max_speed_mps", a.max_speed_mps, b.max_speed_mps);
    field("task.route.max_acceleration_mps2", a.max_acceleration_mps2, b.max_acceleration_mps2);
    field("task.route.max_jerk_mps3", a.max_jerk_mps3, b.max_jerk_mps3);
    field("task.route.max_angular_speed_radps", a.max_angular_speed_radps, b.max_angular_speed_radps);
    field("task.route.max_angular_acceleration_radps2", a.max_angular_acceleration_radps2, b.max_angular_acceleration_radps2);
    field("task.route.max_angular_jerk_radps3", a.max_angular_jerk_radps3, b.max_angular_jerk_radps3);
  }

  void settings(const SceneModel& a, const SceneModel& b) {
    const CollisionSettings &ca = a.collision, &cb = b.collision;
    field("collision.enabled", ca.enabled, cb.enabled);
    field("collision.delta_m", ca.delta_m, cb.delta_m);
    field("collision.epsilon_m", ca.epsilon_m, cb.epsilon_m);
    field("collision.rho_c", ca.rho_c, cb.rho_c);
    field("collision.shape", static_cast<int>(ca.shape), static_cast<int>(cb.shape));
    field("collision.tracking", static_cast<int>(ca.tracking), static_cast<int>(cb.tracking));
    field("collision.static_distance", static_cast<int>(ca.static_distance), static_cast<int>(cb.static_distance));
    field("collision.field_resolution_m", ca.field_resolution_m, cb.field_resolution_m);
    field("collision.field_max_distance_m", ca.field_max_distance_m, cb.field_max_distance_m);
    field("collision.sphere_cell_m", ca.sphere_cell_m, cb.sphere_cell_m);
    field("collision.cover_softness", ca.cover_softness, cb.cover_softness);
    field("collision.fade_in_s", ca.fade_in_s, cb.fade_in_s);
    field("collision.moving_distance", static_cast<int>(ca.moving_distance), static_cast<int>(cb.moving_distance));
    pairs("collision.extra_pairs", ca.extra_pairs, cb.extra_pairs);
    pairs("collision.skip_pairs", ca.skip_pairs, cb.skip_pairs);
    eigen("task.goal", a.task.goal, b.task.goal);
    field("task.expected_start.has_value", a.task.expected_start.has_value(), b.task.expected_start.has_value());
    if (a.task.expected_start && b.task.expected_start) eigen("task.expected_start", *a.task.expected_start, *b.task.expected_start);
    field("task.expected_start_tolerance_m", a.task.expected_start_tolerance_m, b.task.expected_start_tolerance_m);
    route(a.task.route, b.task.route);
    const GeneratorSettings &ga = a.generator, &gb = b.generator;
    field("generator.method", static_cast<int>(ga.method), static_cast<int>(gb.method));
    field("generator.lambda_L", ga.lambda_L, gb.lambda_L);
    field("generator.lambda_V_ratio", ga.lambda_V_ratio, gb.lambda_V_ratio);
    field("generator.lambda_II", ga.lambda_II, gb.lambda_II);
    field("generator.follower_lambda_L", ga.follower_lambda_L, gb.follower_lambda_L);
    field("generator.reading", static_cast<int>(ga.reading), static_cast<int>(gb.reading));
    field("generator.gain_mode", static_cast<int>(ga.gain_mode), static_cast<int>(gb.gain_mode));
    field("generator.sigma", ga.sigma, gb.sigma);
    field("generator.rho_m", ga.rho_m, gb.rho_m);
    field("generator.manipulability", static_cast<int>(ga.manipulability), static_cast<int>(gb.manipulability));
    field("generator.free_joints", ga.free_joints, gb.free_joints);
    field("generator.project_follower_start", ga.project_follower_start, gb.project_follower_start);
    field("generator.e_p", ga.e_p, gb.e_p);
    field("generator.e_v", ga.e_v, gb.e_v);
    field("generator.time_limit_s", ga.time_limit_s, gb.time_limit_s);
    field("generator.wall_time_limit_s", ga.wall_time_limit_s, gb.wall_time_limit_s);
    field("generator.integrator", static_cast<int>(ga.integrator), static_cast<int>(gb.integrator));
    field("generator.rel_tol", ga.rel_tol, gb.rel_tol);
    field("generator.abs_tol", ga.abs_tol, gb.abs_tol);
    field("generator.max_step_s", ga.max_step_s, gb.max_step_s);
    field("generator.singular_condition", ga.singular_condition, gb.singular_condition);
    field("generator.hessian_floor.absolute", ga.hessian_floor.absolute, gb.hessian_floor.absolute);
    field("generator.hessian_floor.penalty_relative", ga.hessian_floor.penalty_relative, gb.hessian_floor.penalty_relative);
    field("generator.hessian_floor.saddle_relative", ga.hessian_floor.saddle_relative, gb.hessian_floor.saddle_relative);
    field("generator.steering.heading", ga.steering.heading, gb.steering.heading);
    field("generator.steering.speed_scale_m_s", ga.steering.speed_scale_m_s, gb.steering.speed_scale_m_s);
    field("generator.steering.backing_length_m", ga.steering.backing_length_m, gb.steering.backing_length_m);
    field("generator.steering.fade_in_s", ga.steering.fade_in_s, gb.steering.fade_in_s);
    field("generator.steering.reach_rad", ga.steering.reach_rad, gb.steering.reach_rad);
    field("generator.steering.backing_only", ga.steering.backing_only, gb.steering.backing_only);
    field("generator.steering.lateral_scale_m", ga.steering.lateral_scale_m, gb.steering.lateral_scale_m);
    field("generator.steering.retry", ga.steering.retry, gb.steering.retry);
    field("timing.mode", static_cast<int>(a.timing.mode), static_cast<int>(b.timing.mode));
    field("timing.torque_split", static_cast<int>(a.timing.torque_split), static_cast<int>(b.timing.torque_split));
    field("timing.grid_tolerance", a.timing.grid_tolerance, b.timing.grid_tolerance);
    field("timing.max_grid_points", a.timing.max_grid_points, b.timing.max_grid_points);
    field("output.rate_hz", a.output.rate_hz, b.output.rate_hz);
  }

  /// Everything but SceneModel::source_file (where the scene was read from, not what it is).
  void scene(const SceneModel& a, const SceneModel& b) {
    field("name", a.name, b.name);
    field("robots.size", a.robots.size(), b.robots.size());
    for (size_t i = 0; i < std::min(a.robots.size(), b.robots.size()); ++i)
      robot("robots[" + std::to_string(i) + "]", a.robots[i], b.robots[i]);
    field("object.name", a.object.name, b.object.name);
    field("object.mass_kg", a.object.mass_kg, b.object.mass_kg);
    field("object.inertia_zz_kgm2", a.object.inertia_zz_kgm2, b.object.inertia_zz_kgm2);
    field("object.plane_height_m", a.object.plane_height_m, b.object.plane_height_m);
    geometry("object.geometry", a.object.geometry, b.object.geometry);
    field("obstacles.size", a.obstacles.size(), b.obstacles.size());
    for (size_t o = 0; o < std::min(a.obstacles.size(), b.obstacles.size()); ++o)
      obstacle("obstacles[" + std::to_string(o) + "]", a.obstacles[o], b.obstacles[o]);
    settings(a, b);
  }

 private:
  template <class T>
  static std::string describe(const T& v) {
    std::ostringstream s;
    s.precision(17);
    if constexpr (std::is_same_v<T, std::vector<int>>) {
      for (int x : v) s << x << ' ';
    } else {
      s << v;
    }
    return s.str();
  }
};

/// The fields in which `a` and `b` differ (empty: equal), source_file aside.
inline std::vector<std::string> scene_differences(const SceneModel& a, const SceneModel& b) {
  SceneComparison c;
  c.scene(a, b);
  return c.differences;
}

}  // namespace tandem::testing
