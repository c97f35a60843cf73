// Example 2: plan with a collision world and read the clearance report.
//
//   02_collision_clearance SCENE.yaml OUT_DIR
//
// Loads the scene, adds an obstacle in code (a 0.6 m crate, to show that a SceneModel is plain
// data), switches collision avoidance on, builds the scene's collision world (FCL, from the
// bodies' geometry) and plans with its penalties. Then measures every checked pair along the
// trajectory (tandem::compute_clearance), prints the closest pairs and writes
// OUT_DIR/clearance.json and OUT_DIR/clearance.csv. Exit 0 when the plan converged with no sample
// closer than the safety margin delta, 1 otherwise, 2 for invalid input.

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENE.yaml OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    tandem::SceneModel scene = tandem::load_scene(argv[1]);
    tandem::ObstacleSpec crate;
    crate.name = "crate";
    crate.geometry.type = tandem::GeometrySpec::Type::kBox;
    crate.geometry.size_m = {0.6, 0.6, 1.0};
    crate.geometry.X_BG.translation() = Eigen::Vector3d(3.0, -0.3, 0.5);  // world frame: X_WG
    scene.obstacles.push_back(crate);
    scene.collision.enabled = true;

    // Null when no body has geometry: nothing to check.
    const std::unique_ptr<tandem::CollisionWorld> world = tandem::make_scene_world(scene);
    if (!world) throw tandem::Error(std::string(argv[1]) + ": no body has collision geometry");
    tandem::PlanOptions options;
    options.world = world.get();
    const tandem::PlanResult result = tandem::plan(scene, options);
    std::printf("%s: %s after %.2f s of motion\n", scene.name.c_str(), tandem::status_name(result.status),
                result.final_time_s);

    const tandem::ClearanceReport report = tandem::compute_clearance(scene, *world, result.samples);
    std::vector<tandem::PairClearance> pairs = report.pairs;
    std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.min_distance_m < b.min_distance_m; });
    std::printf("%zu checked pairs, min clearance %.4f m (delta %.3f m), %ld samples below delta\n", pairs.size(),
                report.min_clearance_m, report.delta_m, report.violations());
    for (std::size_t k = 0; k < std::min<std::size_t>(3, pairs.size()); ++k)
      std::printf("  %-18s - %-18s %.4f m at t = %.2f s\n", tandem::body_name(scene, pairs[k].a).c_str(),
                  tandem::body_name(scene, pairs[k].b).c_str(), pairs[k].min_distance_m, pairs[k].t_min_s);

    // The obstacle's closest body (pairs are sorted, so the first one that names it).
    for (const tandem::PairClearance& p : pairs)
      if (p.a.kind == tandem::BodyId::Kind::kObstacle || p.b.kind == tandem::BodyId::Kind::kObstacle) {
        const tandem::BodyId& other = p.a.kind == tandem::BodyId::Kind::kObstacle ? p.b : p.a;
        std::printf("  crate: closest to %s, %.4f m at t = %.2f s\n", tandem::body_name(scene, other).c_str(),
                    p.min_distance_m, p.t_min_s);
        break;
      }

    std::filesystem::create_directories(argv[2]);
    tandem::write_clearance(scene, report, argv[2]);
    return result.converged && report.violations() == 0 ? 0 : 1;
  } catch (const tandem::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
