// Example 1: load a scene, plan it, write the outputs.
//
//   01_plan_scene SCENE.yaml OUT_DIR
//
// Reads the scene (tandem::load_scene), plans its task (tandem::plan: the leader-follower or
// centralized generator of Pajak 2018, with the scene's gains), and writes OUT_DIR/trajectory.csv
// and OUT_DIR/summary.json as `tandem plan` does. Exit 0 when the plan converged within the
// torque limits, 1 when it did not, 2 for invalid input.

#include <cstdio>
#include <filesystem>

#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENE.yaml OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const tandem::SceneModel scene = tandem::load_scene(argv[1]);
    const tandem::PlanResult result = tandem::plan(scene);

    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    tandem::write_trajectory_csv(scene, result, (out / "trajectory.csv").string());
    tandem::write_summary_json(scene, result, (out / "summary.json").string());

    // The object's pose at the end (f_1(q_1), eq. 3) against the goal p_f.
    const tandem::TrajectorySample& last = result.samples.back();
    std::printf("%s: %s after %.2f s of motion, %zu samples\n", scene.name.c_str(), tandem::status_name(result.status),
                result.final_time_s, result.samples.size());
    std::printf("object at (%.4f, %.4f, %.4f), goal (%.4f, %.4f, %.4f)\n", last.object_pose.x(), last.object_pose.y(),
                last.object_pose.z(), scene.task.goal.x(), scene.task.goal.y(), scene.task.goal.z());
    std::printf("closed-chain residual max %.2e m, peak |u|/u_max %.3f\n", result.metrics.closed_chain_residual_max_m,
                result.metrics.max_torque_ratio);
    return result.converged && result.limits_satisfied ? 0 : 1;
  } catch (const tandem::Error& e) {  // invalid input: the message names the file, key and value
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
