// The service over HTTP on a loopback port. The load test: 300 requests from 16 concurrent
// clients, about 30% of them malformed in many ways (bad JSON, overflowing numbers, bytes that
// are not UTF-8, wrong types, path escapes, symbolic links out of the root, oversized bodies,
// bogus ids, wrong methods and media types, absurd values); no answer is a 5xx, no connection is
// reset, every malformed request gets a 4xx naming the problem, every plan equals the CLI's and
// the server stays up. Then the limits: queue length (429), cancellation, plan time, results kept.

#include "support/cli_path.hpp"
#include "service_fixture.hpp"

#include <atomic>
#include <functional>
#include <random>

#include "service/responses.hpp"
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem::service_test {
namespace {

/// What a good request must give back, computed without the service.
struct Expected {
  double final_time_s = 0.0;
  std::vector<std::vector<double>> rows;
  std::string csv;
  std::optional<double> min_clearance_m;
};

/// `tandem plan FILE ARGS --out DIR` (exit 0), and DIR/NAME read back.
std::string cli_output(const fs::path& file, const std::string& args, const fs::path& out, const std::string& name) {
  const std::string command = std::string(tandem::test::cli_path()) + " plan " + file.string() + " " + args + " --out " + out.string() + " --quiet";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return read_file(out / name);
}

/// The plan as `tandem plan` runs it (plan_command.cpp).
Expected reference_plan(const SceneModel& scene) {
  const std::unique_ptr<CollisionWorld> world = make_scene_world(scene);
  PlanOptions options;
  options.world = scene.collision.enabled ? world.get() : nullptr;
  const PlanResult result = plan(scene, options);
  Expected e;
  e.final_time_s = result.final_time_s;
  for (const TrajectorySample& s : result.samples) e.rows.push_back(trajectory_row(scene, s));
  e.csv = trajectory_csv(scene, result);
  if (world) e.min_clearance_m = compute_clearance(scene, *world, result.samples).min_clearance_m;
  return e;
}

std::string with_collisions(const std::string& text) {
  return edited(text, "enabled: false", "enabled: true");
}

/// Submits `body`, waits for the plan and checks its summary, trajectory and clearance.
void check_good_plan(httplib::Client& c, const std::string& body, const Expected& expected, bool also_report) {
  const Reply posted = post_json(c, body);
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::string id = posted.parsed()["id"];
  const json status = wait_until_finished(c, id);
  ASSERT_EQ(status.value("state", ""), "done") << status.dump();
  const Reply summary = get(c, "/v1/plans/" + id + "/summary");
  ASSERT_EQ(summary.status, 200);
  EXPECT_EQ(summary.parsed()["final_time_s"].get<double>(), expected.final_time_s);
  const Reply trajectory = get(c, "/v1/plans/" + id + "/trajectory");
  ASSERT_EQ(trajectory.status, 200);
  EXPECT_EQ(trajectory.parsed()["rows"].get<std::vector<std::vector<double>>>(), expected.rows);
  EXPECT_EQ(get(c, "/v1/plans/" + id + "/trajectory?format=csv").body, expected.csv);  // trajectory.csv of the CLI
  if (also_report) {
    const Reply report = get(c, "/v1/plans/" + id + "/report");  // the same page as `tandem report`
    ASSERT_EQ(report.status, 200) << report.body.substr(0, 300);
    for (const char* figure : {"fig-motion", "fig-joints", "fig-torques", "fig-manipulability", "fig-clearance", "fig-playback"})
      EXPECT_NE(report.body.find(std::string("id=\"") + figure + "\""), std::string::npos) << figure;
  }
  const Reply clearance = get(c, "/v1/plans/" + id + "/clearance");
  if (expected.min_clearance_m) {
    ASSERT_EQ(clearance.status, 200) << clearance.body;
    EXPECT_EQ(clearance.parsed()["min_clearance_m"].get<double>(), *expected.min_clearance_m);
  } else {
    EXPECT_EQ(clearance.status, 404);
    EXPECT_EQ(error_code(clearance), "no_clearance");
  }
}

struct Malformed {
  std::function<Reply(httplib::Client&)> send;
  int status;
  std::string code, named;
};

std::vector<Malformed> malformed_requests(const SceneRootFolder& folder) {
  const auto post = [](std::string body) { return [body](httplib::Client& c) { return post_json(c, body); }; };
  const auto inline_yaml = [](const std::string& text) { return json{{"scene_yaml", text}}.dump(); };
  const auto object_mesh = [&](const std::string& file) {
    return inline_yaml(edited(case1_text(), "    box: {size_m: [1.69, 0.08, 0.08]}", "    mesh: {file: " + file + "}"));
  };
  const std::string absolute_scene = (folder.outside / "paper-case1").string();
  const std::string absolute_mesh = (folder.outside / "tetra.stl").string();
  return {
      {post(inline_yaml("format: tandem-scene/1\nrobots: [\n")), 400, "invalid_scene", "scene_yaml"},
      {post(inline_yaml(edited(case1_text(), "name: paper-case1", "name: paper-case1\ncolour: red"))), 400, "invalid_scene", "colour"},
      {post(R"({"scene": "../outside/paper-case1"})"), 403, "path_outside_scene_root", "../outside/paper-case1"},
      {post(json{{"scene", absolute_scene}}.dump()), 403, "path_outside_scene_root", "outside/paper-case1"},
      {post(R"({"scene": "escape"})"), 403, "path_outside_scene_root", "escape"},
      {post(R"({"scene": "elsewhere/paper-case1"})"), 403, "path_outside_scene_root", "elsewhere"},
      {post(object_mesh("../outside/tetra.stl")), 403, "path_outside_scene_root", "object.geometry.mesh.file"},
      {post(object_mesh(absolute_mesh)), 403, "path_outside_scene_root", "absolute path"},
      {post(object_mesh("meshes/link.stl")), 403, "path_outside_scene_root", "meshes/link.stl"},
      {post(json{{"scene_yaml", std::string(100 * 1024, '#')}}.dump()), 413, "payload_too_large", "larger than the limit"},
      {post(R"({"scene": "paper-case1", "method": "fastest"})"), 400, "invalid_override", "fastest"},
      {post(R"({"scene": "paper-case1", "task": {"goal": [4, 2]}})"), 400, "invalid_override", "task.goal"},
      {post(R"({"scene": "paper-case1", "priority": 1})"), 400, "invalid_request", "priority"},
      {post(R"({"scene": "paper-case1")"), 400, "invalid_json", "not valid JSON"},
      {post(R"({"scene": "bad-value"})"), 400, "invalid_scene", "lambda_L"},
      {[](httplib::Client& c) { return as_reply(c.Post("/v1/plans", R"({"scene": "paper-case1"})", "text/plain")); },
       415, "unsupported_media_type", "text/plain"},
      {[](httplib::Client& c) { return get(c, "/v1/plans/0123456789abcdef"); }, 404, "plan_not_found", "0123456789abcdef"},
      {[](httplib::Client& c) { return get(c, "/v1/nothing"); }, 404, "not_found", "/v1/nothing"},
      // Issue 9: D2 numbers past a double, D3 bytes that are not UTF-8, D7 a multipart body, D1
      // an absurd scale, wrong methods, wrong types, bogus ids.
      {post(R"({"scene": "paper-case1", "x": -1e400})"), 400, "invalid_json", "out of the range of a double"},
      {post(R"({"scene": "paper-case1", "task": {"goal": [1e999, 0, 0]}})"), 400, "invalid_json", "out of the range"},
      {post("{\"scene\": \"paper\xFF\"}"), 400, "invalid_json", "UTF-8"},
      {post(R"({"scene": "\ud800"})"), 400, "invalid_json", "surrogate"},
      {post(inline_yaml(edited(case1_text(), "name: paper-case1", "name: [" + std::string(40, 'x') + ", \xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9]"))),
       400, "invalid_scene", "name"},
      {[](httplib::Client& c) {
         return as_reply(c.Post("/v1/plans", "--x\r\nContent-Disposition: form-data; name=\"scene\"\r\n\r\npaper-case1\r\n--x--\r\n",
                                "multipart/form-data; boundary=x"));
       },
       415, "unsupported_media_type", "multipart/form-data"},
      {post(object_mesh("meshes/tetra.stl, scale: 1e300")), 400, "invalid_scene", "object.geometry.mesh.scale"},
      {post(R"({"scene": "paper-case1", "method": 3})"), 400, "invalid_request", "method: expected a string"},
      {post(R"({"scene": ["paper-case1"]})"), 400, "invalid_request", "scene: expected a string"},
      {[](httplib::Client& c) { return as_reply(c.Put("/v1/plans", R"({"scene": "paper-case1"})", "application/json")); },
       405, "method_not_allowed", "PUT /v1/plans"},
      {[](httplib::Client& c) { return as_reply(c.Delete("/healthz")); }, 405, "method_not_allowed", "DELETE /healthz"},
      {[](httplib::Client& c) { return get(c, "/v1/plans/not-an-id/summary"); }, 404, "plan_not_found", "not-an-id"},
      {[](httplib::Client& c) { return get(c, "/v1/plans/0123456789abcdef/everything"); }, 404, "not_found", "everything"},
      {[](httplib::Client& c) { return as_reply(c.Delete("/v1/plans/0123456789abcdef")); }, 404, "plan_not_found", "0123456789abcdef"},
  };
}

void check_malformed(httplib::Client& c, const Malformed& m) {
  const Reply r = m.send(c);
  ASSERT_NE(r.status, 0) << "no answer (connection reset or timed out): " << m.code;
  EXPECT_EQ(r.status, m.status) << r.body;
  EXPECT_EQ(error_code(r), m.code) << r.body;
  EXPECT_NE(error_message(r).find(m.named), std::string::npos) << m.named << " not in " << r.body;
}

void check_cheap(httplib::Client& c, int kind) {
  if (kind == 0) {
    const Reply r = get(c, "/v1/scenes");
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(r.parsed()["scenes"], json({"bad-value", "paper-case1"}));
  } else if (kind == 1) {
    EXPECT_EQ(get(c, "/healthz").status, 200);
  } else {
    const Reply r = get(c, "/v1/plans/0123456789abcdef/report");
    EXPECT_EQ(r.status, 404);
    EXPECT_EQ(error_code(r), "plan_not_found");
  }
}

TEST(ServiceLoad, ThreeHundredRequestsFromSixteenClients) {
  const SceneRootFolder folder("load");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.workers = 2;
  config.max_body_bytes = 64 * 1024;
  const RunningServer server(config);

  const std::string case1 = case1_text();
  std::ofstream(folder.base / "collisions.yaml") << with_collisions(case1);  // for the CLI only
  const SceneModel scene = parse_scene(case1, "case1", folder.root.string());
  SceneModel centralized = scene;
  centralized.generator.method = Method::kCentralized;
  const SceneModel colliding = parse_scene(with_collisions(case1), "case1-collisions", folder.root.string());
  std::vector<std::pair<std::string, Expected>> good = {
      {R"({"scene": "paper-case1"})", reference_plan(scene)},
      {json{{"scene_yaml", case1}, {"method", "centralized"}}.dump(), reference_plan(centralized)},
      {json{{"scene_json", yaml_to_json(YAML::Load(case1))}, {"gains", "constant"}}.dump(), reference_plan(scene)},
      {json{{"scene_yaml", with_collisions(case1)}}.dump(), reference_plan(colliding)},
  };
  // The CLI's own files for the same four plans: the service answers them byte for byte.
  const fs::path out = folder.base / "cli";
  const fs::path case1_file = folder.root / "paper-case1.yaml", collisions_file = folder.base / "collisions.yaml";
  good[0].second.csv = cli_output(case1_file, "", out / "lf", "trajectory.csv");
  good[1].second.csv = cli_output(case1_file, "--method centralized", out / "c", "trajectory.csv");
  good[2].second.csv = good[0].second.csv;
  good[3].second.csv = cli_output(collisions_file, "", out / "coll", "trajectory.csv");
  const std::string cli_clearance = read_file(out / "coll" / "clearance.json");
  const std::vector<Malformed> malformed = malformed_requests(folder);

  // 300 requests: 28 plans, 90 malformed (30%), 182 cheap good ones, in a fixed random order.
  std::vector<std::function<void(httplib::Client&)>> requests;
  for (int i = 0; i < 28; ++i)
    requests.push_back([&, i](httplib::Client& c) {
      const auto& [body, expected] = good[i % 4];
      check_good_plan(c, body, expected, i < 4);
      if (i % 4 == 3) {
        const Reply posted = post_json(c, body);  // the clearance report is clearance.json byte for byte
        ASSERT_EQ(posted.status, 202);
        const std::string id = posted.parsed()["id"];
        ASSERT_EQ(wait_until_finished(c, id)["state"], "done");
        EXPECT_EQ(get(c, "/v1/plans/" + id + "/clearance").body, cli_clearance);
      }
    });
  for (int i = 0; i < 90; ++i) requests.push_back([&, i](httplib::Client& c) { check_malformed(c, malformed[i % malformed.size()]); });
  for (int i = 0; i < 182; ++i) requests.push_back([i](httplib::Client& c) { check_cheap(c, i % 3); });
  std::shuffle(requests.begin(), requests.end(), std::mt19937(20240601));

  constexpr int kClients = 16, kBatch = 60;
  const auto health = server.client();
  for (int begin = 0; begin < static_cast<int>(requests.size()); begin += kBatch) {
    std::atomic<int> next{begin};
    std::vector<std::thread> clients;
    for (int k = 0; k < kClients; ++k)
      clients.emplace_back([&] {
        const auto c = server.client();
        for (int i = next++; i < begin + kBatch; i = next++) requests[i](*c);
      });
    for (std::thread& t : clients) t.join();
    const Reply alive = get(*health, "/healthz");
    ASSERT_EQ(alive.status, 200) << "after request " << begin + kBatch;
    EXPECT_EQ(alive.parsed()["running"], 0);
    EXPECT_EQ(alive.parsed()["workers_crashed"], 0);
  }
}

TEST(ServiceHttp, PlanEqualsTheCliPlan) {
  const SceneRootFolder folder("cli");
  const fs::path out = folder.base / "cli-out";
  const std::string command = std::string(tandem::test::cli_path()) + " plan " + (folder.root / "paper-case1.yaml").string() +
                              " --out " + out.string() + " --quiet";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ServiceConfig config;
  config.scene_root = folder.root.string();
  const RunningServer server(config);
  const auto c = server.client();
  const Reply posted = post_json(*c, R"({"scene": "paper-case1"})");
  ASSERT_EQ(posted.status, 202);
  const std::string id = posted.parsed()["id"];
  ASSERT_EQ(wait_until_finished(*c, id)["state"], "done");
  EXPECT_EQ(get(*c, "/v1/plans/" + id + "/trajectory?format=csv").body, read_file(out / "trajectory.csv"));
  const json cli_summary = json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(get(*c, "/v1/plans/" + id + "/summary").parsed()["final_time_s"], cli_summary["final_time_s"]);
}

TEST(ServiceHttp, FullQueueAnswers429AndDeleteCancels) {
  const SceneRootFolder folder("queue");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.workers = 1;
  config.max_queue = 2;
  const RunningServer server(config);
  const auto c = server.client();
  const std::string slow = json{{"scene_yaml", slow_case1_text()}}.dump();
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    const Reply r = post_json(*c, slow);
    ASSERT_EQ(r.status, 202) << r.body;
    ids.push_back(r.parsed()["id"]);
    if (i == 0)  // the first must be running before the queue fills
      for (int wait = 0; wait < 500 && get(*c, "/v1/plans/" + ids[0]).parsed()["state"] != "running"; ++wait)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const Reply full = post_json(*c, slow);
  EXPECT_EQ(full.status, 429);
  EXPECT_EQ(error_code(full), "queue_full");
  const Reply queued = as_reply(c->Delete(("/v1/plans/" + ids[2]).c_str()));
  EXPECT_EQ(queued.status, 200);
  EXPECT_EQ(queued.parsed()["state"], "cancelled");
  const Reply running = as_reply(c->Delete(("/v1/plans/" + ids[0]).c_str()));
  EXPECT_EQ(running.status, 202);
  EXPECT_EQ(running.parsed()["cancel_requested"], true);
  EXPECT_EQ(wait_until_finished(*c, ids[0], 10.0)["state"], "cancelled");
  EXPECT_EQ(wait_until_finished(*c, ids[1], 1.0)["state"], "running");  // the next one started
  EXPECT_EQ(as_reply(c->Delete(("/v1/plans/" + ids[1]).c_str())).status, 202);
  EXPECT_EQ(wait_until_finished(*c, ids[1], 10.0)["state"], "cancelled");
  const Reply again = as_reply(c->Delete(("/v1/plans/" + ids[1]).c_str()));
  EXPECT_EQ(again.status, 409);
  EXPECT_EQ(error_code(again), "plan_finished");
  const Reply results = get(*c, "/v1/plans/" + ids[1] + "/trajectory");
  EXPECT_EQ(results.status, 409);
  EXPECT_EQ(error_code(results), "plan_not_done");
}

TEST(ServiceHttp, PlanTimeLimitStopsAPlan) {
  const SceneRootFolder folder("plan_time");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.max_plan_time_s = 0.3;
  const RunningServer server(config);
  const auto c = server.client();
  const Reply r = post_json(*c, json{{"scene_yaml", slow_case1_text()}}.dump());
  ASSERT_EQ(r.status, 202);
  const json status = wait_until_finished(*c, r.parsed()["id"], 10.0);
  EXPECT_EQ(status["state"], "failed");
  EXPECT_EQ(status["error"]["code"], "plan_time_limit");
  // The worker stops itself at the 0.3 s deadline and is killed 2 s (kWorkerGrace) after it at
  // the latest; 3 s more for a loaded CI machine (ctest -j2 beside a sanitizer build), where
  // 2.35 s was seen for a bound of 2 s. A plan without a limit takes 20 s or more here.
  EXPECT_LT(status["running_s"].get<double>(), 0.3 + 2.0 + 3.0);
}

TEST(ServiceHttp, LeastRecentlyUsedResultsAreDropped) {
  const SceneRootFolder folder("lru");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.max_results = 2;
  const RunningServer server(config);
  const auto c = server.client();
  const auto run_plan = [&] {
    const Reply r = post_json(*c, R"({"scene": "paper-case1"})");
    EXPECT_EQ(r.status, 202);
    const std::string id = r.parsed()["id"];
    EXPECT_EQ(wait_until_finished(*c, id)["state"], "done");
    return id;
  };
  const std::string first = run_plan(), second = run_plan();
  EXPECT_EQ(get(*c, "/v1/plans/" + first).status, 200);  // first is now the most recently used
  const std::string third = run_plan();
  EXPECT_EQ(get(*c, "/v1/plans/" + first + "/summary").status, 200);
  EXPECT_EQ(get(*c, "/v1/plans/" + third + "/summary").status, 200);
  const Reply dropped = get(*c, "/v1/plans/" + second);
  EXPECT_EQ(dropped.status, 404);
  EXPECT_EQ(error_code(dropped), "plan_not_found");
}

TEST(ServiceHttp, BadSettingsAreRefused) {
  const SceneRootFolder folder("settings");
  ServiceConfig config;
  config.scene_root = (folder.base / "missing").string();
  EXPECT_THROW(PlanningServer{config}, Error);
  config.scene_root = folder.root.string();
  config.workers = 0;
  EXPECT_THROW(PlanningServer{config}, Error);
}

}  // namespace
}  // namespace tandem::service_test
