#pragma once
// Scenes for the route tests: the paper's formation from scenes/paper-case1.yaml, with obstacles
// placed in code.

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include <tandem/io/scene.hpp>
#include <tandem/model/system_model.hpp>
#include <tandem/route/route.hpp>

#include "support/source_dir.hpp"

namespace tandem::test {

/// scenes/paper-case1.yaml as loaded (support/paper_system.hpp has the same formation built in code).
inline SceneModel paper_scene_file() { return load_scene(kSourceDir + "/scenes/paper-case1.yaml"); }

/// A box obstacle standing on the ground: centre (x, y) in W, full extents, turned by yaw.
inline ObstacleSpec box_obstacle(const std::string& name, double x, double y, double size_x, double size_y,
                                 double height = 1.0, double yaw = 0.0) {
  ObstacleSpec o;
  o.name = name;
  o.type = ObstacleSpec::Type::kGeometry;
  o.geometry.type = GeometrySpec::Type::kBox;
  o.geometry.size_m = Eigen::Vector3d(size_x, size_y, height);
  o.geometry.X_BG = Eigen::Translation3d(x, y, 0.5 * height) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return o;
}

/// Exact distance from p to the rectangle of a box obstacle (2D, its projection).
inline double rectangle_distance(const ObstacleSpec& box, const Eigen::Vector2d& p) {
  const Eigen::Vector3d local = box.geometry.X_BG.inverse() * Eigen::Vector3d(p.x(), p.y(), box.geometry.X_BG.translation().z());
  const Eigen::Vector2d half = 0.5 * box.geometry.size_m.head<2>();
  const Eigen::Vector2d outside = (local.head<2>().cwiseAbs() - half).cwiseMax(0.0);
  return outside.norm();
}

/// The paper formation of case 1 with its start and goal moved: the object at `start` in W.
/// Every robot's start configuration is moved rigidly with the object.
inline SceneModel paper_scene_at(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  SceneModel s = paper_scene_file();
  const Eigen::Vector3d p0 = route_start_pose(s);
  const double turn = start.z() - p0.z(), c = std::cos(turn), sn = std::sin(turn);
  for (RobotModel& r : s.robots) {
    const double dx = r.initial_q[0] - p0.x(), dy = r.initial_q[1] - p0.y();
    r.initial_q[0] = start.x() + c * dx - sn * dy;
    r.initial_q[1] = start.y() + sn * dx + c * dy;
    r.initial_q[2] += turn;
  }
  s.task.expected_start.reset();
  s.task.goal = goal;
  return s;
}

}  // namespace tandem::test
