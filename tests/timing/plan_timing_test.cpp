// The timing stage on tandem's own dynamics: a robot driving a straight line (the bang-bang
// time in closed form), the refused inputs, and the paper's case 2 re-timed (issue 13).

#include <gtest/gtest.h>

#include <cmath>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/timing/plan_timing.hpp>
#include <tandem/timing/topp.hpp>

#include "support/paper_system.hpp"

namespace tandem {
namespace {

/// One paper robot with its arm straight along the heading, holding the beam alone.
SceneModel solo_scene() {
  SceneModel s = test::paper_scene();
  s.robots.resize(1);
  s.robots[0].initial_q.setZero(8);
  s.robots[0].torque_limits = (Eigen::VectorXd(5) << 5, 5, 1, 1, 1).finished();
  s.timing.mode = TimingMode::kOptimal;
  return s;
}

/// A "generator result" driving x from 0 to L along the heading at unit speed, wheels rolling.
PlanResult straight_line(const SceneModel& scene, double L) {
  PlanResult r;
  r.status = PlanStatus::kConverged;
  r.converged = true;
  r.final_time_s = L;
  const double radius = scene.robots[0].platform.wheel_radius_m;
  for (int k = 0; k <= 100; ++k) {
    TrajectorySample s;
    s.t = L * k / 100;
    s.q = (Eigen::VectorXd(8) << s.t, 0, 0, s.t / radius, s.t / radius, 0, 0, 0).finished();
    s.qd = (Eigen::VectorXd(8) << 1, 0, 0, 1 / radius, 1 / radius, 0, 0, 0).finished();
    s.qdd = Eigen::VectorXd::Zero(8);
    r.samples.push_back(s);
  }
  return r;
}

/// Mass seen along the line: body 20 + wheels 2 x 0.2 + links 5.5 + the beam 2, and each
/// wheel's spin inertia I turning at xdot / r adds 2 I / r^2 = 0.2 kg. Each wheel pushes with
/// u / r; the minimum-norm split shares the force equally, the joints carry nothing (every body
/// accelerates along its own axis through the joints).
double max_acceleration(const SceneModel& scene) {
  const RobotModel& r = scene.robots[0];
  const double radius = r.platform.wheel_radius_m;
  double mass = r.platform.mass_kg + 2 * r.platform.wheel_mass_kg + scene.object.mass_kg;
  for (const LinkModel& l : r.arm.links) mass += l.mass_kg;
  mass += 2 * r.platform.wheel_spin_inertia_kgm2 / (radius * radius);
  return 2 * r.torque_limits[0] / (radius * mass);  // 2 wheels x u_max / r = m a
}

TEST(PlanTiming, StraightLineTakesTheBangBangTime) {
  const SceneModel scene = solo_scene();
  const double L = 1.0, a = max_acceleration(scene);
  const PlanResult r = timing::retime_plan(scene, straight_line(scene, L));
  ASSERT_TRUE(r.timing);
  // 0.948 s: accelerate to L/2 at a, brake at a; the stage's LPs use the limits shrunk by the
  // margin 5e-4 (topp.hpp), i.e. a (1 - 5e-4). The grid has L/2: exact to rounding otherwise.
  const double T = 2 * std::sqrt(L / (a * (1 - timing::ToppSettings{}.limit_margin)));
  EXPECT_NEAR(r.final_time_s, T, 1e-9 * T);
  EXPECT_TRUE(r.limits_satisfied);
  EXPECT_NEAR(r.metrics.max_torque_ratio, 1 - 5e-4, 1e-9);  // the wheels at their (shrunk) limit
  EXPECT_NEAR(r.metrics.torque_ratio[0][0], 1 - 5e-4, 1e-9);
  EXPECT_LT(r.metrics.torque_ratio[0].tail(3).maxCoeff(), 1e-9);  // joints: nothing
  EXPECT_NEAR(r.samples.front().u[0], 5.0 * (1 - 5e-4), 1e-8);
  EXPECT_NEAR(r.samples.back().u[0], -5.0 * (1 - 5e-4), 1e-8);
  EXPECT_NEAR(r.samples.back().q[0], L, 1e-12);
  EXPECT_EQ(r.samples.back().qd.norm(), 0.0);
  for (const std::string& b : r.timing->binding) EXPECT_TRUE(b == "leader/u1" || b == "leader/u2") << b;
}

TEST(PlanTiming, WheelRateLimitGivesTheTrapezoid) {
  SceneModel scene = solo_scene();
  scene.robots[0].velocity_limits = (Eigen::VectorXd(5) << 10, 10, 1, 1, 1).finished();  // 0.8 m/s
  const double L = 1.0, a = max_acceleration(scene), v = 10 * scene.robots[0].platform.wheel_radius_m;
  const PlanResult r = timing::retime_plan(scene, straight_line(scene, L));
  const double shrink = 1 - timing::ToppSettings{}.limit_margin;  // the LPs' limits (topp.hpp)
  const double T = L / (v * shrink) + v * shrink / (a * shrink);   // v^2 / a = 0.14 m < L: cruise at v
  // The two switching points fall inside intervals of the 32-interval grid (a straight line has
  // no curvature to refine on), where the discrete x profile cuts the corner: measured 1.3e-3
  // relative, longer than T (the profile stays inside the feasible set).
  EXPECT_GE(r.final_time_s, T);
  EXPECT_LT(r.final_time_s, T * (1 + 3e-3));
  EXPECT_TRUE(r.limits_satisfied);
  EXPECT_LE(r.timing->max_velocity_ratio, 1.0);
  EXPECT_GT(r.timing->max_velocity_ratio, 0.999);  // 1 - 5e-4 at the cruise
}

TEST(PlanTiming, RefusesFrictionAndScenesWithoutLimits) {
  SceneModel scene = solo_scene();
  scene.source_file = "x.yaml";
  scene.robots[0].arm.links[1].viscous_friction_Nms = 0.1;
  try {
    timing::check_timing_input(scene);
    FAIL() << "friction accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml: robots[0].arm.links[1].viscous_friction_Nms"), std::string::npos)
        << e.what();
  }
  scene.robots[0].arm.links[1].viscous_friction_Nms = 0;
  scene.robots[0].torque_limits.resize(0);
  EXPECT_THROW(timing::check_timing_input(scene), Error);
  scene.timing.mode = TimingMode::kPaper;
  EXPECT_NO_THROW(timing::check_timing_input(scene));
}

TEST(PlanTiming, ResultsThatDidNotConvergePassUnchanged) {
  const SceneModel scene = solo_scene();
  PlanResult failed = straight_line(scene, 1.0);
  failed.converged = false;
  failed.status = PlanStatus::kSingular;
  const PlanResult r = timing::retime_plan(scene, failed);
  EXPECT_FALSE(r.timing);
  EXPECT_EQ(r.final_time_s, 1.0);
  EXPECT_NE(r.message.find("timing: optimal not applied"), std::string::npos);
}

}  // namespace
}  // namespace tandem
