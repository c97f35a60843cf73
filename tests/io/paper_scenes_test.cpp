// The two paper scenes (Pajak 2018, Sec. 7) load, and every value lands in the right field.

#include <gtest/gtest.h>

#include <cmath>

#include "support/paper_system.hpp"
#include <tandem/io/scene.hpp>
#include "support/source_dir.hpp"

namespace tandem {
namespace {

using test::kSourceDir;
constexpr double kExact = 1e-15;

void expect_box(const GeometrySpec& g, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p_BG) {
  EXPECT_EQ(g.type, GeometrySpec::Type::kBox);
  EXPECT_TRUE(g.size_m.isApprox(size_m, kExact)) << g.size_m.transpose();
  EXPECT_TRUE((g.X_BG.translation() - p_BG).isZero(kExact)) << g.X_BG.translation().transpose();
  EXPECT_TRUE(g.X_BG.linear().isIdentity(kExact));
}

/// Sec. 7.1, identical for both robots.
void expect_paper_robot(const RobotModel& r, double y0, double joint_sign, double grasp_phi) {
  EXPECT_EQ(r.platform.wheel_radius_m, 0.08);
  EXPECT_EQ(r.platform.half_axle_m, 0.2);
  EXPECT_EQ(r.platform.mass_kg, 20.0);
  EXPECT_EQ(r.platform.com_x_m, 0.0);
  EXPECT_NEAR(r.platform.inertia_zz_kgm2, 20.0 * (0.25 + 0.25) / 12.0, kExact);
  EXPECT_EQ(r.platform.wheel_mass_kg, 0.2);
  EXPECT_NEAR(r.platform.wheel_spin_inertia_kgm2, 0.00064, kExact);
  EXPECT_NEAR(r.platform.wheel_yaw_inertia_kgm2, 0.00032, kExact);
  EXPECT_EQ(r.platform.wheel_viscous_friction_Nms, 0.0);
  expect_box(r.platform.geometry, {0.5, 0.5, 0.3}, {0, 0, 0.15});

  EXPECT_EQ(r.arm.base_offset_m, 0.3);
  EXPECT_EQ(r.arm.plane_height_m, 0.5);
  ASSERT_EQ(r.joint_count(), 3);
  const double lengths[3] = {0.5, 0.5, 0.3}, masses[3] = {2.5, 2.0, 1.0};
  const double limits[3] = {2 * M_PI / 5, M_PI / 3, M_PI / 3};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("link " + std::to_string(k));
    const LinkModel& l = r.arm.links[k];
    EXPECT_EQ(l.length_m, lengths[k]);
    EXPECT_EQ(l.mass_kg, masses[k]);
    EXPECT_NEAR(l.com_m, lengths[k] / 2, kExact);
    EXPECT_NEAR(l.inertia_zz_kgm2, masses[k] * lengths[k] * lengths[k] / 12, kExact);
    EXPECT_NEAR(l.lower_limit_rad, -limits[k], kExact);
    EXPECT_NEAR(l.upper_limit_rad, limits[k], kExact);
    EXPECT_EQ(l.viscous_friction_Nms, 0.0);
    expect_box(l.geometry, {lengths[k], 0.06, 0.06}, {lengths[k] / 2, 0, 0});
  }
  EXPECT_NEAR(r.grasp.x_m, 0.845, kExact);
  EXPECT_EQ(r.grasp.y_m, 0.0);
  EXPECT_NEAR(r.grasp.phi_rad, grasp_phi, kExact);
  ASSERT_EQ(r.initial_q.size(), 8);
  Eigen::VectorXd q0(8);
  q0 << 0, y0, 0, 0, 0, 0, joint_sign * M_PI / 4, joint_sign * M_PI / 4;
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(r.initial_q[i], q0[i], kExact) << "initial_q[" << i << "]";
}

void expect_paper_system(const SceneModel& s) {
  ASSERT_EQ(s.robot_count(), 2);
  EXPECT_EQ(s.robots[0].name, "leader");
  EXPECT_EQ(s.robots[1].name, "follower");
  {
    SCOPED_TRACE("leader");
    expect_paper_robot(s.robots[0], -1.0, 1.0, 0.0);
  }
  {
    SCOPED_TRACE("follower");
    expect_paper_robot(s.robots[1], 2.0, -1.0, M_PI);
  }
  EXPECT_EQ(s.object.name, "beam");
  EXPECT_EQ(s.object.mass_kg, 2.0);
  EXPECT_NEAR(s.object.inertia_zz_kgm2, 0.47601666666666664, kExact);
  EXPECT_EQ(s.object.plane_height_m, 0.5);
  expect_box(s.object.geometry, {1.69, 0.08, 0.08}, Eigen::Vector3d::Zero());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_FALSE(s.collision.enabled);
  EXPECT_EQ(s.collision.delta_m, 0.05);
  EXPECT_EQ(s.collision.epsilon_m, 0.10);
  EXPECT_EQ(s.collision.rho_c, 100.0);
  EXPECT_EQ(s.collision.shape, CollisionSettings::Shape::kQuadratic);
  ASSERT_TRUE(s.task.expected_start.has_value());
  EXPECT_TRUE(s.task.expected_start->isApprox(Eigen::Vector3d(1.15, 0.5, M_PI / 2), kExact));
  EXPECT_EQ(s.task.expected_start_tolerance_m, 0.01);
  EXPECT_TRUE(s.task.goal.isApprox(Eigen::Vector3d(4.0, 2.0, -M_PI / 2), kExact));
  const GeneratorSettings& g = s.generator;
  EXPECT_EQ(g.method, Method::kLeaderFollower);
  EXPECT_EQ(g.gain_mode, GainMode::kConstant);
  EXPECT_EQ(g.reading, GainReading::kLiteral);
  EXPECT_EQ(g.lambda_V_ratio, 2.1);
  EXPECT_EQ(g.lambda_II, 1.0);
  EXPECT_EQ(g.follower_lambda_L, 1.0);
  EXPECT_EQ(g.sigma, 0.01);
  EXPECT_EQ(g.rho_m, 0.01);
  EXPECT_EQ(g.manipulability, ManipulabilityMeasure::kFull);
  EXPECT_EQ(g.free_joints, (std::vector<int>{1, 2}));
  EXPECT_TRUE(g.project_follower_start);
  EXPECT_EQ(g.e_p, 0.01);
  EXPECT_EQ(g.e_v, 0.01);
  EXPECT_EQ(g.time_limit_s, 120.0);
  EXPECT_EQ(g.wall_time_limit_s, 60.0);
  EXPECT_EQ(g.rel_tol, 1e-8);
  EXPECT_EQ(g.abs_tol, 1e-10);
  EXPECT_EQ(g.max_step_s, 0.2);
  EXPECT_EQ(g.singular_condition, 1e12);
  EXPECT_EQ(s.output.rate_hz, 100.0);
}

TEST(PaperScenes, Case1EveryValueInItsField) {
  const std::string file = kSourceDir + "/scenes/paper-case1.yaml";
  const SceneModel s = load_scene(file);
  EXPECT_EQ(s.name, "paper-case1");
  EXPECT_EQ(s.source_file, file);
  expect_paper_system(s);
  EXPECT_EQ(s.generator.lambda_L, 1.0);
  for (const RobotModel& r : s.robots) EXPECT_EQ(r.torque_limits.size(), 0) << r.name;
}

TEST(PaperScenes, Case2HasTorqueLimitsAndScaledGain) {
  const SceneModel s = load_scene(kSourceDir + "/scenes/paper-case2.yaml");
  EXPECT_EQ(s.name, "paper-case2");
  expect_paper_system(s);
  EXPECT_EQ(s.generator.lambda_L, 0.18);
  for (const RobotModel& r : s.robots) {
    ASSERT_EQ(r.torque_limits.size(), 5) << r.name;
    EXPECT_EQ(r.torque_limits, (Eigen::VectorXd(5) << 5, 5, 1, 1, 1).finished()) << r.name;
  }
}

// The in-code system of the core's tests states the same parameters: the two must not drift.
TEST(PaperScenes, Case1MatchesTheCoreTestFixture) {
  const SceneModel s = load_scene(kSourceDir + "/scenes/paper-case1.yaml");
  const SceneModel f = test::paper_scene();
  ASSERT_EQ(s.robot_count(), f.robot_count());
  for (int i = 0; i < f.robot_count(); ++i) {
    const RobotModel &a = s.robots[i], &b = f.robots[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_NEAR(a.platform.inertia_zz_kgm2, b.platform.inertia_zz_kgm2, kExact);
    EXPECT_NEAR(a.platform.wheel_spin_inertia_kgm2, b.platform.wheel_spin_inertia_kgm2, kExact);
    EXPECT_NEAR(a.platform.wheel_yaw_inertia_kgm2, b.platform.wheel_yaw_inertia_kgm2, kExact);
    EXPECT_EQ(a.platform.mass_kg, b.platform.mass_kg);
    EXPECT_EQ(a.platform.wheel_mass_kg, b.platform.wheel_mass_kg);
    ASSERT_EQ(a.joint_count(), b.joint_count());
    for (int k = 0; k < a.joint_count(); ++k) {
      EXPECT_NEAR(a.arm.links[k].inertia_zz_kgm2, b.arm.links[k].inertia_zz_kgm2, kExact);
      EXPECT_NEAR(a.arm.links[k].lower_limit_rad, b.arm.links[k].lower_limit_rad, kExact);
      EXPECT_NEAR(a.arm.links[k].upper_limit_rad, b.arm.links[k].upper_limit_rad, kExact);
      EXPECT_EQ(a.arm.links[k].com_m, b.arm.links[k].com_m);
    }
    EXPECT_NEAR(a.grasp.phi_rad, b.grasp.phi_rad, kExact);
    EXPECT_TRUE(a.initial_q.isApprox(b.initial_q, kExact));
  }
  EXPECT_NEAR(s.object.inertia_zz_kgm2, f.object.inertia_zz_kgm2, kExact);
  EXPECT_TRUE(s.task.goal.isApprox(f.task.goal, kExact));
  EXPECT_EQ(s.generator.free_joints, f.generator.free_joints);
  EXPECT_EQ(s.generator.sigma, f.generator.sigma);
  EXPECT_EQ(s.generator.rho_m, f.generator.rho_m);
}

}  // namespace
}  // namespace tandem
