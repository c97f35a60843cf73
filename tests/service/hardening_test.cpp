// Issue 9 at the HTTP level: a worker that crashes fails its plan only (a real SIGABRT in the
// worker process, through the test-only switch); the clearance report runs under the plan's
// time limit (D4); mesh files reached through `..` are fine when they resolve under a data root
// (D9); slow clients cannot starve /healthz (D6); the listen backlog is raised (D5); bearer
// tokens guard every route but /healthz.

#include "service_fixture.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <atomic>
#include <cstdio>

namespace tandem::service_test {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// Submits `body` and waits for the plan's final state.
json plan_and_wait(httplib::Client& c, const std::string& body, double timeout_s = 300.0) {
  const Reply posted = post_json(c, body);
  EXPECT_EQ(posted.status, 202) << posted.body;
  if (posted.status != 202) return json();
  return wait_until_finished(c, posted.parsed()["id"], timeout_s);
}

TEST(ServiceIsolation, AWorkerThatCrashesFailsItsPlanOnly) {
  const SceneRootFolder folder("crash");
  std::ofstream(folder.root / "crash-me.yaml") << edited(case1_text(), "name: paper-case1", "name: crash-me");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.workers = 2;
  config.abort_worker_for_scene = "crash-me";  // the worker process of this scene calls abort()
  const RunningServer server(config);
  const auto c = server.client();
  // A plan running in the other worker while the crash happens, and plans after it.
  const Reply slow = post_json(*c, json{{"scene_yaml", slow_case1_text()}}.dump());
  ASSERT_EQ(slow.status, 202);
  const json crashed = plan_and_wait(*c, R"({"scene": "crash-me"})");
  EXPECT_EQ(crashed["state"], "failed") << crashed.dump();
  EXPECT_EQ(crashed["error"]["code"], "worker_crashed");
  const std::string message = crashed["error"]["message"];
  EXPECT_NE(message.find("SIGABRT"), std::string::npos) << message;
  EXPECT_EQ(get(*c, "/v1/plans/" + crashed["id"].get<std::string>() + "/trajectory").status, 409);
  const json after = plan_and_wait(*c, R"({"scene": "paper-case1"})");
  EXPECT_EQ(after["state"], "done") << after.dump();
  EXPECT_EQ(get(*c, "/v1/plans/" + slow.parsed()["id"].get<std::string>()).parsed()["state"], "running");
  EXPECT_EQ(as_reply(c->Delete(("/v1/plans/" + slow.parsed()["id"].get<std::string>()).c_str())).status, 202);
  const json health = get(*c, "/healthz").parsed();
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(health["workers_crashed"], 1);
  EXPECT_GT(health["worker_peak_rss_kb"].get<long>(), 0);
}

TEST(ServiceIsolation, EachPlanRunsInAFreshProgram) {
  // A child of the multithreaded service that went on planning after fork() could deadlock on a
  // lock another thread held at the fork (CI: plans stuck at t = 0 until the plan time limit).
  // The worker is a fresh exec of ServiceConfig::worker_executable: a program that cannot be
  // started fails the plan with the exec's exit status 127, which a fork-only worker would not.
  const SceneRootFolder folder("fresh");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.worker_executable = (folder.base / "no-such-tandem").string();
  const RunningServer server(config);
  const auto c = server.client();
  const json failed = plan_and_wait(*c, R"({"scene": "paper-case1"})");
  EXPECT_EQ(failed["state"], "failed") << failed.dump();
  EXPECT_EQ(failed["error"]["code"], "worker_crashed");
  const std::string message = failed["error"]["message"];
  EXPECT_NE(message.find("status 127"), std::string::npos) << message;
}

TEST(ServiceIsolation, AHugeMeshScaleIsRefusedBeforeAnyWorkerRuns) {
  // D1: 202 and then an FCL assertion took the whole service down.
  const SceneRootFolder folder("huge_scale");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  const RunningServer server(config);
  const auto c = server.client();
  const std::string scene =
      edited(case1_text(), "    box: {size_m: [1.69, 0.08, 0.08]}", "    mesh: {file: meshes/tetra.stl, scale: 1e300}");
  const Reply r = post_json(*c, json{{"scene_yaml", with_collisions_enabled(scene)}}.dump());
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(error_code(r), "invalid_scene");
  EXPECT_NE(error_message(r).find("scene_yaml: object.geometry.mesh.scale: expected a scale in [0.0001, 10000], got 1e300"),
            std::string::npos)
      << r.body;
  EXPECT_EQ(get(*c, "/healthz").status, 200);
}

TEST(ServiceBoundedWork, TheClearanceReportRunsUnderThePlanTimeLimit) {
  // D4: 1000 boxes plan in a fraction of a second; their clearance report took ~118 s and
  // ended `done` under --max-plan-time 5.
  const SceneRootFolder folder("bounded");
  std::string obstacles = "obstacles:\n";
  for (int k = 0; k < 1000; ++k)
    obstacles += "  - {name: b" + std::to_string(k) + ", box: {size_m: [0.1, 0.1, 0.1]}, origin: {xyz_m: [" +
                 std::to_string(20 + k % 40) + ", " + std::to_string(20 + k / 40) + ", 0.05]}}\n";
  const std::string scene = edited(with_collisions_enabled(case1_text()), "\ncollision:", "\n" + obstacles + "collision:");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.max_body_bytes = 1 << 20;
  config.max_plan_time_s = 2.0;
  const RunningServer server(config);
  const auto c = server.client();
  const Clock::time_point start = Clock::now();
  const json status = plan_and_wait(*c, json{{"scene_yaml", scene}}.dump(), 60.0);
  EXPECT_EQ(status["state"], "failed") << status.dump();
  EXPECT_EQ(status["error"]["code"], "plan_time_limit");
  // Deadline, not a timing check: the worker stops itself at 2 s or is killed 2 s later.
  EXPECT_LT(seconds_since(start), 30.0);
}

TEST(ServiceRoots, MeshesReachedThroughDotDotAreServedWhenUnderADataRoot) {
  // D9: `tandem serve --scene-root scenes` refused the bundled mesh scenes on the spelling `..`.
  const SceneRootFolder folder("data_root");
  fs::create_directories(folder.base / "meshes");
  fs::copy_file(folder.root / "meshes/tetra.stl", folder.base / "meshes/tetra.stl");
  const std::string scene =
      edited(case1_text(), "    box: {size_m: [1.69, 0.08, 0.08]}", "    mesh: {file: ../meshes/tetra.stl, scale: 0.1}");
  std::ofstream(folder.root / "uses-data.yaml") << scene;
  ServiceConfig config;
  config.scene_root = folder.root.string();
  {
    const RunningServer without(config);
    const auto c = without.client();
    const Reply refused = post_json(*c, R"({"scene": "uses-data"})");
    EXPECT_EQ(refused.status, 403);
    EXPECT_NE(error_message(refused).find("object.geometry.mesh.file"), std::string::npos) << refused.body;
    EXPECT_NE(error_message(refused).find("--data-root"), std::string::npos) << refused.body;
  }
  config.data_roots = {(folder.base / "meshes").string()};
  const RunningServer server(config);
  const auto c = server.client();
  EXPECT_EQ(plan_and_wait(*c, R"({"scene": "uses-data"})")["state"], "done");
  // Still refused: a path that resolves elsewhere, however it is spelt.
  const Reply outside = post_json(*c, json{{"scene_yaml", edited(scene, "../meshes/tetra.stl", "../outside/tetra.stl")}}.dump());
  EXPECT_EQ(outside.status, 403) << outside.body;
}

/// A TCP connection to the server that sends `request_line` and then one header line every
/// `interval`, never finishing its headers (slowloris).
struct SlowClient {
  int sock = -1;
  explicit SlowClient(int port) {
    sock = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n");
  }
  ~SlowClient() { ::close(sock); }
  bool send_text(const std::string& text) { return ::send(sock, text.data(), text.size(), MSG_NOSIGNAL) > 0; }
  /// What the server sent before closing (waits at most `timeout_s`).
  std::string read_all(double timeout_s) {
    timeval tv{static_cast<long>(timeout_s), 0};
    ::setsockopt(sock, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = ::recv(sock, buffer, sizeof buffer, 0)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
    return text;
  }
};

TEST(ServiceSlowClients, HealthzAnswersWhileSixteenSlowClientsAreConnected) {
  // D6: 16 connections trickling one header line a second held every connection thread.
  const SceneRootFolder folder("slow");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.header_timeout_s = 3.0;
  const RunningServer server(config);
  std::vector<std::unique_ptr<SlowClient>> slow;
  for (int k = 0; k < 16; ++k) slow.push_back(std::make_unique<SlowClient>(server.port));
  std::atomic<bool> trickling{true};
  std::thread trickle([&] {
    for (int line = 0; trickling && line < 20; ++line) {
      for (auto& s : slow) s->send_text("X-Line-" + std::to_string(line) + ": 1\r\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  });
  const auto c = server.client();
  for (int k = 0; k < 3; ++k) {
    const Clock::time_point start = Clock::now();
    EXPECT_EQ(get(*c, "/healthz").status, 200);
    // The issue's bound. The answer takes milliseconds; the slow clients do not queue it.
    EXPECT_LT(seconds_since(start), 1.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  // --header-timeout ends each slow client with a 408 (deadline: well within the trickle's 10 s).
  const std::string answer = slow.front()->read_all(8.0);
  trickling = false;
  trickle.join();
  EXPECT_EQ(answer.rfind("HTTP/1.1 408", 0), 0u) << answer;
  EXPECT_NE(answer.find("request_timeout"), std::string::npos) << answer;
}

TEST(ServiceSlowClients, ConnectionsBeyondTheLimitAreRefusedAtOnce) {
  const SceneRootFolder folder("limit");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.max_connections = 4;
  const RunningServer server(config);
  std::vector<std::unique_ptr<SlowClient>> slow;
  for (int k = 0; k < 4; ++k) slow.push_back(std::make_unique<SlowClient>(server.port));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // all four are being served
  const Reply refused = get(*server.client(), "/healthz");
  EXPECT_EQ(refused.status, 503);
  EXPECT_EQ(error_code(refused), "too_many_connections");
}

TEST(ServiceSlowClients, TheListenBacklogIsRaised) {
  // D5: httplib listens with a backlog of 5; 16 clients overflowed it (SYN retransmits, resets).
  const SceneRootFolder folder("backlog");
  ServiceConfig config;
  config.scene_root = folder.root.string();
  const RunningServer server(config);
  const std::string command = "ss -ltnH 'sport = :" + std::to_string(server.port) + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char line[512] = "";
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  ::pclose(pipe);
  ASSERT_TRUE(read) << command;
  std::istringstream fields(line);
  std::string state;
  long queued = 0, backlog = 0;
  fields >> state >> queued >> backlog;  // LISTEN Recv-Q Send-Q: Send-Q is the backlog of a listener
  EXPECT_GE(backlog, 128) << line;
}

TEST(ServiceAuth, EveryRouteButHealthzNeedsTheBearerToken) {
  const SceneRootFolder folder("auth");
  const fs::path token_file = folder.base / "token";
  const std::string token = "s3cret-token-0123456789";
  std::ofstream(token_file) << token << "\n";
  ServiceConfig config;
  config.scene_root = folder.root.string();
  config.auth_token_file = token_file.string();
  const RunningServer server(config);
  const auto c = server.client();
  EXPECT_EQ(get(*c, "/healthz").status, 200);
  const Reply none = get(*c, "/v1/scenes");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(error_code(none), "unauthorized");
  const Reply post = post_json(*c, R"({"scene": "paper-case1"})");
  EXPECT_EQ(post.status, 401);
  c->set_bearer_token_auth("wrong-token-0123456789");
  const Reply wrong = get(*c, "/v1/scenes");
  EXPECT_EQ(wrong.status, 401);
  EXPECT_EQ(wrong.body.find(token), std::string::npos);
  EXPECT_NE(error_message(wrong).find("not valid"), std::string::npos) << wrong.body;
  c->set_bearer_token_auth(token);
  EXPECT_EQ(get(*c, "/v1/scenes").status, 200);
  EXPECT_EQ(plan_and_wait(*c, R"({"scene": "paper-case1"})")["state"], "done");
  // A short token is refused when the server is made.
  std::ofstream(token_file) << "short\n";
  EXPECT_THROW(PlanningServer{config}, Error);
}

}  // namespace
}  // namespace tandem::service_test
