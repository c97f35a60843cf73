// Request parsing and the scene root without HTTP: every refusal names the problem, paths never
// leave the scene root, and the service's trajectory CSV is trajectory.csv byte for byte.

#include "service_fixture.hpp"

#include "service/plan_request.hpp"
#include "service/outcome_spool.hpp"
#include "service/request_error.hpp"
#include "service/responses.hpp"
#include "service/scene_root.hpp"
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>

namespace tandem::service_test {
namespace {

using service::RequestError;

/// The RequestError parse_plan_request throws for `body` (fails the test when none is thrown).
RequestError refusal(const std::string& body, const service::SceneRoot& root) {
  try {
    service::parse_plan_request(body, root);
  } catch (const RequestError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << body.substr(0, 200);
  return RequestError(0, "", "");
}

std::string inline_yaml(const std::string& text) { return json{{"scene_yaml", text}}.dump(); }

/// case 1 with the object's box replaced by a mesh at `file`.
std::string with_object_mesh(const std::string& file) {
  return edited(case1_text(), "    box: {size_m: [1.69, 0.08, 0.08]}", "    mesh: {file: " + file + "}");
}

/// Nine levels of aliases, each nine times the last: 9^9 nodes once expanded.
std::string billion_laughs() {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    const std::string previous = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) text += (k ? ", " : "") + previous;
    text += "]\n";
  }
  return text;
}

TEST(ServiceSceneRoot, SceneNamesStayUnderTheRoot) {
  const SceneRootFolder folder("names");
  const service::SceneRoot root(folder.root.string());
  EXPECT_EQ(root.scene_file("paper-case1"), folder.root / "paper-case1.yaml");
  EXPECT_EQ(root.scene_file("paper-case1.yaml"), folder.root / "paper-case1.yaml");
  const auto status_of = [&](const std::string& name) {
    try {
      root.scene_file(name);
    } catch (const RequestError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      return e.status();
    }
    return 200;
  };
  EXPECT_EQ(status_of("../outside/paper-case1"), 403);
  EXPECT_EQ(status_of("meshes/../../outside/paper-case1"), 403);
  EXPECT_EQ(status_of((folder.outside / "paper-case1").string()), 403);
  EXPECT_EQ(status_of("escape"), 403);                 // a link to a file outside
  EXPECT_EQ(status_of("elsewhere/paper-case1"), 403);  // through a link to a folder outside
  EXPECT_EQ(status_of("missing"), 404);
  EXPECT_EQ(status_of("a b"), 400);
  const std::vector<std::string> names = root.scene_names();
  EXPECT_EQ(names, (std::vector<std::string>{"bad-value", "paper-case1"}));
}

TEST(ServiceRequest, InlineScenesMayNotNameFilesOutsideTheRoot) {
  const SceneRootFolder folder("inline_files");
  const service::SceneRoot root(folder.root.string());
  EXPECT_NO_THROW(service::parse_plan_request(inline_yaml(with_object_mesh("meshes/tetra.stl")), root));
  const std::string outside_mesh = (folder.outside / "tetra.stl").string();
  for (const std::string& file : {std::string("../outside/tetra.stl"), outside_mesh, std::string("meshes/link.stl"),
                                  std::string("elsewhere/tetra.stl")}) {
    const RequestError e = refusal(inline_yaml(with_object_mesh(file)), root);
    EXPECT_EQ(e.status(), 403) << file;
    EXPECT_EQ(e.code(), "path_outside_scene_root");
    EXPECT_NE(std::string(e.what()).find("object.geometry.mesh.file"), std::string::npos) << e.what();
  }
}

TEST(ServiceRequest, BadRequestsNameTheProblem) {
  const SceneRootFolder folder("bad_requests");
  const service::SceneRoot root(folder.root.string());
  const struct {
    std::string body, code, named;
  } cases[] = {
      {"{", "invalid_json", "not valid JSON"},
      {"[1, 2]", "invalid_request", "expected a JSON object"},
      {R"({"scene": "paper-case1", "priority": 3})", "invalid_request", "'priority'"},
      {R"({})", "invalid_request", "exactly one of scene"},
      {R"({"scene": "paper-case1", "scene_yaml": "x"})", "invalid_request", "got 2"},
      {R"({"scene": 7})", "invalid_request", "scene: expected a string"},
      {R"({"scene_json": "text"})", "invalid_request", "scene_json: expected a JSON object"},
      {R"({"scene": "paper-case1", "method": "fastest"})", "invalid_override", "'fastest'"},
      {R"({"scene": "paper-case1", "gains": "max"})", "invalid_override", "gains"},
      {R"({"scene": "paper-case1", "task": {"goal": [1, 2]}})", "invalid_override", "task.goal"},
      {R"({"scene": "paper-case1", "task": {"goal": [1, 2, "pi"]}})", "invalid_override", "task.goal[2]"},
      {R"({"scene": "paper-case1", "task": {"speed": 1}})", "invalid_override", "'speed'"},
      {R"({"scene": "paper-case1", "route": "sideways"})", "invalid_override", "'sideways'"},
      {R"({"scene": "paper-case1", "route": "waypoints"})", "invalid_override", "task.route.waypoints"},
      {R"({"scene": "bad-value"})", "invalid_scene", "generator.gains.lambda_L"},
      {inline_yaml("format: tandem-scene/1\nrobots: [\n"), "invalid_scene", "scene_yaml"},
      {inline_yaml(edited(case1_text(), "name: paper-case1", "name: paper-case1\ncolour: red")), "invalid_scene", "colour"},
      {inline_yaml(billion_laughs()), "invalid_scene", "YAML nodes"},
      {std::string(R"({"scene": "paper-case1", "x": )") + std::string(200, '[') + std::string(200, ']') + "}",
       "invalid_request", "nesting"},
  };
  for (const auto& c : cases) {
    const RequestError e = refusal(c.body, root);
    EXPECT_EQ(e.code(), c.code) << c.body.substr(0, 100) << ": " << e.what();
    EXPECT_GE(e.status(), 400);
    EXPECT_LT(e.status(), 500);
    EXPECT_NE(std::string(e.what()).find(c.named), std::string::npos) << e.what();
  }
}

TEST(ServiceRequest, OverridesAreTheCliOnes) {
  const SceneRootFolder folder("overrides");
  const service::SceneRoot root(folder.root.string());
  const service::PlanRequest r = service::parse_plan_request(
      R"({"scene": "paper-case1", "method": "centralized", "reading": "time-scaling", "gains": "auto",
          "route": "auto", "task": {"goal": [4.0, 2.5, -1.5]}})",
      root);
  EXPECT_EQ(r.scene->generator.method, Method::kCentralized);
  EXPECT_EQ(r.scene->task.route.mode, RouteSettings::Mode::kAuto);
  EXPECT_EQ(r.scene->generator.reading, GainReading::kTimeScaling);
  EXPECT_EQ(r.scene->generator.gain_mode, GainMode::kAutoScale);
  EXPECT_EQ(r.scene->task.goal, Eigen::Vector3d(4.0, 2.5, -1.5));
  EXPECT_EQ(r.scene->source_file, "paper-case1.yaml");
}

TEST(ServiceRequest, InlineJsonSceneIsTheYamlScene) {
  const SceneRootFolder folder("inline_json");
  const service::SceneRoot root(folder.root.string());
  const json body = {{"scene_json", yaml_to_json(YAML::Load(case1_text()))}};
  const service::PlanRequest from_json = service::parse_plan_request(body.dump(), root);
  const SceneModel from_yaml = load_scene((folder.root / "paper-case1.yaml").string());
  EXPECT_EQ(from_json.scene->robots[0].arm.links[0].upper_limit_rad, from_yaml.robots[0].arm.links[0].upper_limit_rad);
  EXPECT_EQ(from_json.scene->task.goal, from_yaml.task.goal);
  EXPECT_EQ(from_json.scene->generator.rel_tol, from_yaml.generator.rel_tol);
}

TEST(ServiceResponses, TrajectoryCsvIsTrajectoryCsvByteForByte) {
  const SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml");
  const PlanResult result = plan(scene);
  const fs::path file = fs::temp_directory_path() / ("tandem_service_csv_" + std::to_string(::getpid()) + ".csv");
  write_trajectory_csv(scene, result, file.string());
  EXPECT_EQ(trajectory_csv(scene, result), read_file(file));
  fs::remove(file);
  const json j = json::parse(service::trajectory_json(scene, result));
  EXPECT_EQ(j["columns"], json(trajectory_columns(scene)));
  ASSERT_EQ(j["rows"].size(), result.samples.size());
  EXPECT_EQ(j["rows"][5].get<std::vector<double>>(), trajectory_row(scene, result.samples[5]));
}

}  // namespace
}  // namespace tandem::service_test

namespace tandem::service_test {
namespace {

TEST(ServiceSpool, AWorkerReportComesBackBitForBit) {
  // What a worker process hands back must be what an in-process plan gives: the service's
  // trajectory, summary and clearance answers are made from it.
  const SceneModel scene = parse_scene(with_collisions_enabled(case1_text()), "c.yaml", std::string(TANDEM_SOURCE_DIR) + "/scenes");
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  ASSERT_NE(world, nullptr);
  PlanOptions options;
  options.world = world.get();
  service::WorkerReport report;
  report.end = service::WorkerReport::End::kDone;
  report.result = plan(scene, options);
  report.clearance = compute_clearance(scene, *world, report.result.samples);
  report.clearance->warnings = {"the mesh of a surrounds the centre of b", "a second warning"};  // carried too
  const std::string bytes = service::encode_report(report);
  const service::WorkerReport back = service::decode_report(bytes);
  ASSERT_EQ(back.end, service::WorkerReport::End::kDone);
  EXPECT_EQ(trajectory_csv(scene, back.result), trajectory_csv(scene, report.result));
  EXPECT_EQ(summary_json(scene, back.result), summary_json(scene, report.result));
  ASSERT_TRUE(back.clearance);
  EXPECT_EQ(clearance_json(scene, *back.clearance), clearance_json(scene, *report.clearance));
  EXPECT_EQ(back.clearance->warnings, report.clearance->warnings);
  EXPECT_EQ(clearance_csv(*back.clearance), clearance_csv(*report.clearance));
  ASSERT_EQ(back.result.samples.size(), report.result.samples.size());
  for (std::size_t k = 0; k < report.result.samples.size(); ++k) {
    EXPECT_EQ(back.result.samples[k].qdd, report.result.samples[k].qdd);
    EXPECT_EQ(back.result.samples[k].u, report.result.samples[k].u);
  }
  EXPECT_EQ(back.result.metrics.max_abs_torque, report.result.metrics.max_abs_torque);
  EXPECT_EQ(back.result.gain_search, report.result.gain_search);
  // Truncated or foreign bytes are refused, never read past their end.
  for (const std::size_t keep : {std::size_t{0}, std::size_t{7}, std::size_t{100}, bytes.size() - 1})
    EXPECT_THROW(service::decode_report(bytes.substr(0, keep)), std::runtime_error) << keep;
  service::WorkerReport error;
  error.error_code = "invalid_scene";
  error.error_message = "c.yaml: start in collision";
  const service::WorkerReport error_back = service::decode_report(service::encode_report(error));
  EXPECT_EQ(error_back.end, service::WorkerReport::End::kError);
  EXPECT_EQ(error_back.error_message, error.error_message);
}

// A plan along a route keeps its ref.* columns and the summary's route section through the spool.
TEST(ServiceSpool, ARoutePlanComesBackWithItsRoute) {
  SceneModel scene = parse_scene(case1_text(), "c.yaml", std::string(TANDEM_SOURCE_DIR) + "/scenes");
  scene.task.route.mode = RouteSettings::Mode::kAuto;
  service::WorkerReport report;
  report.end = service::WorkerReport::End::kDone;
  report.result = plan(scene);
  ASSERT_TRUE(report.result.route);
  const service::WorkerReport back = service::decode_report(service::encode_report(report));
  ASSERT_TRUE(back.result.route);
  EXPECT_EQ(trajectory_csv(scene, back.result), trajectory_csv(scene, report.result));
  EXPECT_NE(trajectory_csv(scene, back.result).find("ref.phi"), std::string::npos);
  EXPECT_EQ(summary_json(scene, back.result), summary_json(scene, report.result));
}

}  // namespace
}  // namespace tandem::service_test
