#pragma once
// The paper's Sec. 7 system built in code, for unit tests that must not depend on the scene
// loader. The parameters the paper omits are those of scenes/paper-case1.yaml.

#include <cmath>

#include <tandem/model/system_model.hpp>

namespace tandem::test {

inline RobotModel paper_robot(const std::string& name, double y0, double sign, double grasp_phi) {
  RobotModel r;
  r.name = name;
  r.platform.wheel_radius_m = 0.08;
  r.platform.half_axle_m = 0.2;
  r.platform.mass_kg = 20.0;
  r.platform.inertia_zz_kgm2 = 20.0 * (0.25 + 0.25) / 12.0;
  r.platform.wheel_mass_kg = 0.2;
  r.platform.wheel_spin_inertia_kgm2 = 0.5 * 0.2 * 0.08 * 0.08;
  r.platform.wheel_yaw_inertia_kgm2 = 0.25 * 0.2 * 0.08 * 0.08;
  r.arm.base_offset_m = 0.3;
  const double lengths[3] = {0.5, 0.5, 0.3}, masses[3] = {2.5, 2.0, 1.0};
  const double limits[3] = {2 * M_PI / 5, M_PI / 3, M_PI / 3};
  for (int k = 0; k < 3; ++k) {
    LinkModel l;
    l.length_m = lengths[k];
    l.mass_kg = masses[k];
    l.com_m = lengths[k] / 2;
    l.inertia_zz_kgm2 = masses[k] * lengths[k] * lengths[k] / 12.0;
    l.lower_limit_rad = -limits[k];
    l.upper_limit_rad = limits[k];
    r.arm.links.push_back(l);
  }
  r.grasp = {1.69 / 2, 0.0, grasp_phi};
  r.initial_q.setZero(8);
  r.initial_q << 0, y0, 0, 0, 0, 0, sign * M_PI / 4, sign * M_PI / 4;
  return r;
}

inline SceneModel paper_scene(Method method = Method::kLeaderFollower) {
  SceneModel s;
  s.name = "paper-case1 (in code)";
  s.robots.push_back(paper_robot("leader", -1.0, 1.0, 0.0));
  s.robots.push_back(paper_robot("follower", 2.0, -1.0, M_PI));
  s.object.mass_kg = 2.0;
  s.object.inertia_zz_kgm2 = 2.0 * 1.69 * 1.69 / 12.0;
  s.task.goal << 4.0, 2.0, -M_PI / 2;
  s.task.expected_start = Eigen::Vector3d(1.15, 0.5, M_PI / 2);
  s.collision.enabled = false;
  s.generator.method = method;
  return s;
}

}  // namespace tandem::test
