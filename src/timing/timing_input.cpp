// The input check of `timing: optimal`, apart from the stage so that the service's request
// parsing (and its fuzzer) can run it without the dynamics.

#include <sstream>
#include <string>

#include <tandem/core/error.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::timing {
namespace {

void fail_at(const SceneModel& scene, const std::string& key, const std::string& expected, const std::string& got) {
  throw Error(scene.source_file + ": " + key + ": expected " + expected + ", got " + got);
}

std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

void check_timing_input(const SceneModel& scene) {
  if (scene.timing.mode != TimingMode::kOptimal) return;
  const std::string why = "0 with timing: optimal (TOPP-RA here holds torques quadratic in s_dot; viscous "
                          "friction is linear in it: set 0 or use timing: paper)";
  bool limited = false;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& r = scene.robots[i];
    const std::string at = "robots[" + std::to_string(i) + "].";
    if (r.platform.wheel_viscous_friction_Nms != 0)
      fail_at(scene, at + "platform.wheel.viscous_friction_Nms", why, number(r.platform.wheel_viscous_friction_Nms));
    for (int k = 0; k < r.joint_count(); ++k)
      if (r.arm.links[k].viscous_friction_Nms != 0)
        fail_at(scene, at + "arm.links[" + std::to_string(k) + "].viscous_friction_Nms", why,
                number(r.arm.links[k].viscous_friction_Nms));
    limited = limited || r.torque_limits.size() || r.velocity_limits.size();
  }
  if (!limited)
    fail_at(scene, "timing", "torque_limits_Nm or velocity_limits_rad_s on some robot with timing: optimal",
            "no limits");
}

}  // namespace tandem::timing
