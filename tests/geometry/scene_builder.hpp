#pragma once
// Small scenes for the distance-engine tests: two robots without arms (their platforms carry
// the geometries under test), an optional object, obstacles and maps.

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tandem/collision/collision_world.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/model/system_model.hpp>

namespace tandem::testing {

inline std::string repo_file(const std::string& relative) {
  return std::string(TANDEM_SOURCE_DIR) + "/" + relative;
}

inline GeometrySpec box(double x, double y, double z) {
  GeometrySpec g;
  g.type = GeometrySpec::Type::kBox;
  g.size_m = Eigen::Vector3d(x, y, z);
  return g;
}
inline GeometrySpec sphere(double r) {
  GeometrySpec g;
  g.type = GeometrySpec::Type::kSphere;
  g.radius_m = r;
  return g;
}
inline GeometrySpec capsule(double r, double length) {
  GeometrySpec g;
  g.type = GeometrySpec::Type::kCapsule;
  g.radius_m = r;
  g.length_m = length;
  return g;
}
inline GeometrySpec cylinder(double r, double length) {
  GeometrySpec g = capsule(r, length);
  g.type = GeometrySpec::Type::kCylinder;
  return g;
}
inline GeometrySpec mesh(const std::string& relative, double scale = 1.0) {
  GeometrySpec g;
  g.type = GeometrySpec::Type::kMesh;
  g.mesh_file = repo_file(relative);
  g.mesh_scale.setConstant(scale);
  return g;
}
inline ObstacleSpec octomap(const std::string& relative, const std::string& name = "map") {
  ObstacleSpec o;
  o.type = ObstacleSpec::Type::kOctomap;
  o.name = name;
  o.octomap_file = repo_file(relative);
  return o;
}

/// The meshed 2x4 post (meshes/objects/2x4x48.dae, 1.2 m tall) standing with its centre at (x, y).
inline ObstacleSpec post_obstacle(double x, double y) {
  ObstacleSpec post;
  post.name = "post";
  post.geometry = mesh("meshes/objects/2x4x48.dae");
  post.geometry.X_BG.translation() = Eigen::Vector3d(x, y, 0.5);
  return post;
}

inline SceneModel two_platforms(const GeometrySpec& first, const GeometrySpec& second) {
  SceneModel scene;
  scene.name = "geometry-test";
  scene.robots.resize(2);
  scene.robots[0].name = "leader";
  scene.robots[1].name = "follower";
  scene.robots[0].platform.geometry = first;
  scene.robots[1].platform.geometry = second;
  return scene;
}

inline BodyId platform(int robot) { return {BodyId::Kind::kPlatform, robot, -1}; }
inline BodyId map_body(int obstacle) { return {BodyId::Kind::kMap, -1, obstacle}; }
inline BodyId obstacle_body(int obstacle) { return {BodyId::Kind::kObstacle, -1, obstacle}; }

inline BodyPoses two_poses(const Eigen::Isometry3d& X_WP0, const Eigen::Isometry3d& X_WP1) {
  BodyPoses poses;
  poses.X_WP = {X_WP0, X_WP1};
  poses.X_WL = {{}, {}};
  return poses;
}

// Uniform random rotation from `rng` (Eigen's UnitRandom uses std::rand, not our seed).
inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

inline Eigen::Isometry3d random_pose(std::mt19937& rng, const Eigen::Vector3d& centre, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = random_rotation(rng);
  X.translation() = centre + Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

/// The scene planned with its planning world (make_planning_world: the field or covers the scene
/// asks for), asserted converged within its limits, and the exact clearance report (the scene's
/// exact world) of every 4th output sample plus the last (25 Hz: the arms move well under 1 cm
/// between them; the minimum lies at the end in the scenes that use it). The plan into `result`.
inline ClearanceReport plan_and_exact_clearance(const SceneModel& scene, PlanResult& result) {
  const auto world = make_planning_world(scene);
  EXPECT_TRUE(world);
  PlanOptions options;
  options.world = world.get();
  result = plan(scene, options);
  EXPECT_TRUE(result.converged) << result.message;
  EXPECT_TRUE(result.limits_satisfied);
  std::vector<TrajectorySample> every_fourth;
  for (std::size_t i = 0; i < result.samples.size(); i += 4) every_fourth.push_back(result.samples[i]);
  if (!result.samples.empty()) every_fourth.push_back(result.samples.back());
  const auto exact = make_scene_world(scene);
  return compute_clearance(scene, *exact, every_fourth);
}

}  // namespace tandem::testing
