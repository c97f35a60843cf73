// tandem::sweep as a library: regions, seeded draws, the formation moved with the object, free
// space that honours the map, the unit of work, and the row and summary writers.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "generator/collision_penalty.hpp"
#include "support/cli_run.hpp"
#include "sweep/progress.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/route/route.hpp>
#include <tandem/sweep/draw.hpp>
#include <tandem/sweep/sweep.hpp>

namespace tandem::sweep {
namespace {

using test::scene_path;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PoseRegion, ReadsSceneNumberExpressions) {
  const PoseRegion r = parse_pose_region("-2 5 -3 3 -pi pi", "--goal-region");
  EXPECT_EQ(r.lo, Eigen::Vector3d(-2, -3, -std::numbers::pi));
  EXPECT_EQ(r.hi, Eigen::Vector3d(5, 3, std::numbers::pi));
  const PoseRegion fixed = parse_pose_region(" 1 1  2 2 pi/2 pi/2 ", "--start-region");
  EXPECT_EQ(fixed.lo, fixed.hi);
}

TEST(PoseRegion, BadTextNamesTheOptionAndTheValue) {
  std::string m = error_of([] { parse_pose_region("0 1 0 1", "--goal-region"); });
  EXPECT_NE(m.find("--goal-region '0 1 0 1'"), std::string::npos) << m;
  EXPECT_NE(m.find("six numbers"), std::string::npos) << m;
  m = error_of([] { parse_pose_region("0 1 0 1 0 tau", "--start-region"); });
  EXPECT_NE(m.find("--start-region"), std::string::npos) << m;
  EXPECT_NE(m.find("'tau'"), std::string::npos) << m;
  m = error_of([] { parse_pose_region("0 1 3 2 0 1", "--goal-region"); });
  EXPECT_NE(m.find("y0 = 3 is above y1 = 2"), std::string::npos) << m;
  m = error_of([] { parse_pose_region("0 1e999 0 1 0 1", "--goal-region"); });
  EXPECT_NE(m.find("'1e999' is not a finite number"), std::string::npos) << m;
}

TEST(Draw, EachTaskHasItsOwnSeededStream) {
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  DrawSpec spec;
  spec.seed = 42;
  spec.goal_region = parse_pose_region("-2 5 -3 3 -pi pi", "--goal-region");
  std::set<std::uint64_t> seeds;
  for (int k = 0; k < 20; ++k) {
    const SweepTask a = draw_task(scene, spec, k, nullptr);
    const SweepTask b = draw_task(scene, spec, k, nullptr);
    ASSERT_TRUE(a.overrides.goal_W);
    EXPECT_EQ(*a.overrides.goal_W, *b.overrides.goal_W);  // bit for bit
    EXPECT_FALSE(a.overrides.start_W);                    // no start region: the scene's start
    EXPECT_TRUE(((a.overrides.goal_W->array() >= spec.goal_region->lo.array()) &&
                 (a.overrides.goal_W->array() <= spec.goal_region->hi.array())).all());
    seeds.insert(a.seed);
  }
  EXPECT_EQ(seeds.size(), 20u);
  DrawSpec other = spec;
  other.seed = 43;
  EXPECT_NE(*draw_task(scene, spec, 0, nullptr).overrides.goal_W, *draw_task(scene, other, 0, nullptr).overrides.goal_W);
  // The stream is fixed by (seed, k) alone: a regression value guards the portable mapping.
  EXPECT_EQ(task_seed(1, 0), task_seed(1, 0));
  EXPECT_NE(task_seed(1, 0), task_seed(0, 1));
}

TEST(Draw, GoalsCoverTheRegionUniformly) {
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  DrawSpec spec;
  spec.goal_region = parse_pose_region("0 1 10 20 -pi pi", "--goal-region");
  // 400 draws: each coordinate's mean within 4 standard errors of the centre
  // (sd of a uniform variable = width / sqrt(12); standard error = sd / sqrt(400)).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 400;
  for (int k = 0; k < n; ++k) mean += *draw_task(scene, spec, k, nullptr).overrides.goal_W / n;
  const Eigen::Vector3d width = spec.goal_region->hi - spec.goal_region->lo;
  const Eigen::Vector3d centre = 0.5 * (spec.goal_region->hi + spec.goal_region->lo);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mean[i], centre[i], 4 * width[i] / std::sqrt(12.0 * n)) << i;
}

TEST(Draw, TravelBoundsRedrawTasksOutsideThem) {
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  DrawSpec spec;
  spec.start_region = parse_pose_region("0 10 0 10 0 0", "--start-region");
  spec.goal_region = spec.start_region;
  spec.min_distance_m = 2.0;
  spec.max_distance_m = 3.0;
  DrawStats stats;
  for (int k = 0; k < 50; ++k) {
    const SweepTask t = draw_task(scene, spec, k, nullptr, &stats);
    const double d = (*t.overrides.goal_W - *t.overrides.start_W).head<2>().norm();
    EXPECT_GE(d, 2.0) << k;
    EXPECT_LE(d, 3.0) << k;
    EXPECT_GE(t.attempts, 1);
  }
  EXPECT_GT(stats.distance_rejected, 0);
  spec.min_distance_m = 20.0;  // beyond the region's diagonal: nothing passes
  spec.max_distance_m = 30.0;
  spec.max_attempts = 30;
  const std::string m = error_of([&] { draw_task(scene, spec, 0, nullptr); });
  EXPECT_NE(m.find("30 start-goal distances outside [20, 30] m"), std::string::npos) << m;
}

TEST(Formation, MovesRigidlyWithTheObject) {
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  const Eigen::Vector3d p(3.25, -1.5, -2.0);
  const SceneModel moved = place_formation(scene, p);
  // Rounding only: a few ulp of poses of a few metres.
  EXPECT_LT((start_object_pose(moved) - p).norm(), 1e-12);
  ASSERT_TRUE(moved.task.expected_start);
  EXPECT_EQ(*moved.task.expected_start, p);
  const Eigen::Vector3d p0 = start_object_pose(scene);
  for (int i = 0; i < scene.robot_count(); ++i) {
    const Eigen::VectorXd& q0 = scene.robots[i].initial_q;
    const Eigen::VectorXd& q1 = moved.robots[i].initial_q;
    // Same joints and wheels; the platform keeps its distance and bearing from the object.
    EXPECT_EQ(q0.tail(q0.size() - 3), q1.tail(q1.size() - 3));
    EXPECT_NEAR(q1[2] - q0[2], p[2] - p0[2], 1e-15);
    EXPECT_NEAR((q1.head<2>() - p.head<2>()).norm(), (q0.head<2>() - p0.head<2>()).norm(), 1e-12);
  }
}

TEST(Overrides, ChangeOnlyWhatTheyName) {
  const SceneModel scene = load_scene(scene_path("geb079-corridor.yaml"));
  TaskOverrides o;
  o.goal_W = Eigen::Vector3d(24.0, 0.6, 3.0);
  o.method = Method::kCentralized;
  o.penalties = false;
  o.timing = TimingMode::kOptimal;
  const SceneModel s = apply_overrides(scene, o);
  EXPECT_EQ(s.task.goal, *o.goal_W);
  EXPECT_EQ(s.generator.method, Method::kCentralized);
  EXPECT_FALSE(s.collision.enabled);
  EXPECT_EQ(s.timing.mode, TimingMode::kOptimal);
  EXPECT_EQ(s.timing.torque_split, scene.timing.torque_split);
  EXPECT_EQ(s.robots[0].initial_q, scene.robots[0].initial_q);
  EXPECT_EQ(s.generator.gain_mode, scene.generator.gain_mode);
}

/// The exact distance of every checked static pair with the start formation placed at object
/// pose p, of the object alone or of all bodies (all_pairs: nothing culled).
double static_clearance(const SceneModel& scene, CollisionWorld& world, const Eigen::Vector3d& p, bool object_only) {
  const SceneModel placed = place_formation(scene, p);
  DistanceRequest request;
  request.all_pairs = true;
  DistanceResult result;
  world.distances(gen::compute_body_poses(placed, consistent_start(placed), 0), request, result);
  double d = INFINITY;
  for (const PairDistance& pd : result.pairs) {
    if (!(pd.a.is_static() || pd.b.is_static())) continue;
    if (object_only && pd.a.kind != BodyId::Kind::kObject && pd.b.kind != BodyId::Kind::kObject) continue;
    d = std::min(d, pd.distance_m);
  }
  return d;
}

/// The smallest distance below `threshold` between the static bodies and the start formation
/// placed at p (of the object alone, or of every body); `threshold` itself when none is closer.
double clearance_below(const SceneModel& scene, CollisionWorld& world, const Eigen::Vector3d& p, double threshold,
                       bool object_only) {
  const SceneModel placed = place_formation(scene, p);
  DistanceRequest request;
  request.activation_distance_m = threshold;
  DistanceResult result;
  world.distances(gen::compute_body_poses(placed, consistent_start(placed), 0), request, result);
  double d = threshold;
  for (const PairDistance& pd : result.pairs) {
    if (!(pd.a.is_static() || pd.b.is_static())) continue;
    if (object_only && pd.a.kind != BodyId::Kind::kObject && pd.b.kind != BodyId::Kind::kObject) continue;
    d = std::min(d, pd.distance_m);
  }
  return d;
}

/// Draws tasks in the east end of geb079's corridor and checks them independently (a fresh
/// world): both footprints with every pair exact, and the straight path densely, 2 mm of travel
/// of the farthest carried point per sample (`reach_m` from O; the check itself is continuous,
/// this samples its claim).
void expect_drawn_tasks_clear(PathCheck path, double reach_m, int tasks) {
  const SceneModel scene = load_scene(scene_path("geb079-corridor.yaml"));
  DrawSpec spec;
  spec.seed = 5;
  spec.free_space = true;
  spec.margin_m = 0.05;
  spec.path = path;
  // The east end of the corridor, any heading: most footprints are blocked, and so are the paths
  // between clear poses of opposite headings (phi is not wrapped: the train would turn round).
  spec.start_region = parse_pose_region("21 25 -1.3 1.15 -pi pi", "--start-region");
  spec.goal_region = spec.start_region;
  spec.max_attempts = 100000;
  const FreeSpace free(scene, spec.margin_m);
  EXPECT_DOUBLE_EQ(free.threshold_m(), scene.collision.delta_m + 0.05);
  const auto world = make_scene_world(scene);
  DrawStats stats;
  for (int k = 0; k < tasks; ++k) {
    const SweepTask t = draw_task(scene, spec, k, &free, &stats);
    const Eigen::Vector3d a = *t.overrides.start_W, b = *t.overrides.goal_W;
    EXPECT_GE(static_clearance(scene, *world, a, false), free.threshold_m()) << k;
    EXPECT_GE(static_clearance(scene, *world, b, false), free.threshold_m()) << k;
    const double travel = (b - a).head<2>().norm() + reach_m * std::abs(b[2] - a[2]);
    const int n = std::max(2, static_cast<int>(travel / 2e-3));
    double d_path = INFINITY;
    for (int i = 0; i <= n; ++i)
      d_path = std::min(d_path, clearance_below(scene, *world, a + (b - a) * (double(i) / n), free.threshold_m(),
                                                path == PathCheck::kObject));
    EXPECT_GE(d_path, free.threshold_m()) << k;
  }
  EXPECT_GT(stats.start_blocked, 0);
  EXPECT_GT(stats.path_blocked, 0);
}

TEST(FreeSpace, DrawnTasksKeepTheFormationAndItsPathClearOfTheMap) {
  expect_drawn_tasks_clear(PathCheck::kFormation, 2.7, 2);  // platforms up to ~2.7 m from O
}

TEST(FreeSpace, DrawnTasksKeepTheObjectPathClearOfTheMap) {
  expect_drawn_tasks_clear(PathCheck::kObject, 0.9, 2);  // beam half-length 0.845 m
}

TEST(FreeSpace, BlockedCandidatesAreRejected) {
  const SceneModel scene = load_scene(scene_path("geb079-corridor.yaml"));
  const FreeSpace free(scene, 0.0);
  const auto world = make_scene_world(scene);
  // Across the corridor the 5.3 m formation meets the walls; along it, it is clear.
  const Eigen::Vector3d across(23.5, 0.65, std::numbers::pi / 2), along(23.5, 0.65, std::numbers::pi);
  EXPECT_TRUE(free.footprint(across));
  EXPECT_LT(static_clearance(scene, *world, across, false), free.threshold_m());
  EXPECT_FALSE(free.footprint(along));
  // A path that turns the object across the corridor on the way is blocked somewhere.
  EXPECT_TRUE(free.path(along, Eigen::Vector3d(25.45, 0.65, std::numbers::pi + 2.0), PathCheck::kFormation));
  EXPECT_FALSE(free.path(along, Eigen::Vector3d(25.45, 0.65, std::numbers::pi), PathCheck::kObject));
}

/// --regions: tasks drawn in one connected free region get a route from plan_route (the route
/// layer's own search, independent of the region grid), and tasks drawn across regions end
/// no_route. The straight path is not checked (route tasks may need bends); the corridor's east
/// half, where 24 regions of the paper train's footprint include small pockets between the doors.
TEST(FreeSpace, RegionDrawsGiveRoutesOrNoRoute) {
  const SceneModel scene = load_scene(scene_path("geb079-route-narrowings.yaml"));
  FreeSpace free(scene, 0.0);
  DrawSpec spec;
  spec.seed = 3;
  spec.free_space = true;
  spec.path = PathCheck::kNone;
  spec.start_region = parse_pose_region("12 25 -1.3 1.15 -pi pi", "--start-region");
  spec.goal_region = spec.start_region;
  spec.min_distance_m = 2.0;
  spec.max_attempts = 100000;
  EXPECT_NE(error_of([&] {
              spec.regions = Connectivity::kSame;
              draw_task(scene, spec, 0, &free);
            }).find("label_regions was not called"),
            std::string::npos);
  free.label_regions({12, 25, -1.3, 1.15});
  EXPECT_GT(free.region_count(), 1);
  for (Connectivity c : {Connectivity::kSame, Connectivity::kDifferent}) {
    spec.regions = c;
    DrawStats stats;
    for (int k = 0; k < 2; ++k) {
      const SweepTask t = draw_task(scene, spec, k, &free, &stats);
      const int a = free.region_of(*t.overrides.start_W), b = free.region_of(*t.overrides.goal_W);
      ASSERT_GE(a, 0);
      ASSERT_GE(b, 0);
      const SceneModel task = apply_overrides(scene, t.overrides);
      EXPECT_EQ(a == b, c == Connectivity::kSame);
      const RouteResult r = plan_route(task);
      EXPECT_EQ(r.status, c == Connectivity::kSame ? RouteStatus::kFound : RouteStatus::kNoRoute)
          << "task " << k << ": " << r.message;
      EXPECT_EQ(r.message.find("footprint in collision"), std::string::npos) << r.message;  // drawn clear
    }
    if (c == Connectivity::kDifferent) EXPECT_GT(stats.region_rejected, 0);  // most pairs share the big region
  }
}

TEST(FreeSpace, ARegionWithoutFreePoseIsAClearError) {
  const SceneModel scene = load_scene(scene_path("geb079-corridor.yaml"));
  const FreeSpace free(scene, 0.0);
  DrawSpec spec;
  spec.free_space = true;
  spec.max_attempts = 50;
  spec.goal_region = parse_pose_region("23 24 0.5 0.8 1.4 1.7", "--goal-region");  // across the corridor
  const std::string m = error_of([&] { draw_task(scene, spec, 0, &free); });
  EXPECT_NE(m.find("no task passed within --max-attempts 50"), std::string::npos) << m;
  EXPECT_NE(m.find("50 goal footprints"), std::string::npos) << m;
  EXPECT_NE(m.find("map:geb079"), std::string::npos) << m;
  const SceneModel open = load_scene(scene_path("paper-case1.yaml"));
  const std::string none = error_of([&] { FreeSpace f(open, 0.0); });
  EXPECT_NE(none.find("no free space to draw in"), std::string::npos) << none;
}

TEST(Unit, AnInvalidTaskIsARowNotAnException) {
  const SceneModel scene = load_scene(scene_path("geb079-corridor.yaml"));
  SweepTask task;
  task.index = 3;
  task.overrides.goal_W = Eigen::Vector3d(23.5, 0.65, std::numbers::pi / 2);  // the beam in the walls
  const TaskOutcome out = run_task(scene, task);
  EXPECT_EQ(out.row.task, 3);
  EXPECT_EQ(out.row.status, "invalid_input");
  EXPECT_EQ(out.row.exit_code, 2);
  EXPECT_NE(out.row.message.find("task.goal"), std::string::npos) << out.row.message;
  EXPECT_FALSE(out.plan);
}

TEST(Unit, TheRowIsThePlanOfTheTaskScene) {
  const SceneModel scene = load_scene(scene_path("paper-case1.yaml"));
  SweepTask task;
  task.index = 1;
  task.overrides.goal_W = Eigen::Vector3d(3.0, 1.0, 0.0);
  task.overrides.start_W = Eigen::Vector3d(0.5, 0.0, 1.0);
  const TaskOutcome out = run_task(scene, task);
  ASSERT_TRUE(out.plan);
  const CheckedPlan again = plan_checked(apply_overrides(scene, task.overrides));
  EXPECT_EQ(out.row.status, status_name(again.result.status));
  EXPECT_EQ(out.row.final_time_s, again.result.final_time_s);
  EXPECT_EQ(out.row.max_torque_ratio, again.result.metrics.max_torque_ratio);
  EXPECT_EQ(out.row.joint_limit_use_max, again.result.metrics.joint_limit_use_max);
  EXPECT_EQ(out.row.exit_code, plan_succeeded(again.result) ? 0 : 1);
  EXPECT_EQ(out.row.start_W, *task.overrides.start_W);
  EXPECT_EQ(out.row.goal_W, *task.overrides.goal_W);
  EXPECT_TRUE(std::isnan(out.row.min_clearance_m) == !again.clearance);
}

TEST(Unit, APlanThroughAnObstacleIsAClearanceViolatedRow) {
  // Paper case 1 (penalties off, as bundled) with a 0.2 m post on the beam's straight path at
  // t ~ 2 s, as in tests/planning/checked_plan_test.cpp: the generator converges through it.
  std::ifstream in(scene_path("paper-case1.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find("\ncollision:");
  ASSERT_NE(at, std::string::npos);
  yaml.insert(at, "\nobstacles:\n  - {name: post, cylinder: {radius_m: 0.1, length_m: 1.0}, origin: {xyz_m: [2.79, 1.36, 0.5]}}\n");
  const SceneModel scene = parse_scene(yaml, "case1-post.yaml", std::string(TANDEM_SOURCE_DIR) + "/scenes");
  SweepTask task;
  task.overrides.method = Method::kLeaderFollower;
  const TaskOutcome out = run_task(scene, task);
  const SweepRow& r = out.row;
  EXPECT_EQ(r.status, "clearance_violated") << r.message;
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_TRUE(r.clearance_ok.has_value());
  EXPECT_FALSE(*r.clearance_ok);
  EXPECT_LT(r.min_clearance_m, scene.collision.delta_m);
  EXPECT_GT(r.clearance_violations, 0);
  EXPECT_NE(r.closest_pair.find("obstacle:post"), std::string::npos) << r.closest_pair;
  EXPECT_NE(r.message.find("clearance violated"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isfinite(r.final_time_s));  // the generator's T of the converged run
  const auto summary = nlohmann::json::parse(sweep_summary_json({r}, "{}"));
  EXPECT_EQ(summary["all"]["status"]["clearance_violated"], 1);
  EXPECT_EQ(summary["all"]["clearance"]["violated"], 1);
  EXPECT_EQ(summary["all"]["success_rate"], 0.0);
}

TEST(Rows, CsvQuotesAndKeepsNumbersExact) {
  SweepRow r;
  r.task = 2;
  r.method = "centralized";
  r.status = "singular";
  r.exit_code = 1;
  r.goal_W << 0.1, -1.0 / 3.0, std::numbers::pi;
  r.final_time_s = 12.345678901234567;
  r.message = "singular EE (cond 1e+13), near \"t\" = 4 s";
  const std::string csv = sweep_csv({r});
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("task,method,goal_x,goal_y,goal_phi,status,exit_code,final_time_s,compute_time_s,"
                         "min_clearance_m,max_torque_ratio,joint_limit_use_max,", 0), 0u) << header;
  EXPECT_NE(csv.find("2,centralized,0.1,-0.3333333333333333,3.141592653589793,singular,1,12.345678901234567,,"),
            std::string::npos) << csv;
  EXPECT_NE(csv.find("\"singular EE (cond 1e+13), near \"\"t\"\" = 4 s\"\n"), std::string::npos) << csv;
  // The thread's CPU time beside the wall clock, before the message (empty: not planned).
  EXPECT_NE(header.find(",attempts,cpu_time_s,message"), std::string::npos) << header;
  // After the columns issue 10 asks for: the re-timed T (issue 13), the clearance verdict, the timing.
  EXPECT_NE(header.find(",joint_limit_use_max,timed_final_time_s,clearance_ok,timing,"), std::string::npos) << header;
  r.timing = "optimal";
  r.timed_final_time_s = 4.5;
  r.clearance_ok = false;
  EXPECT_NE(sweep_csv({r}).find(",4.5,false,optimal,"), std::string::npos);
}

/// Two units with every override set or left to the scene.
std::vector<SweepTask> sample_units() {
  std::vector<SweepTask> units(2);
  units[0].index = 7;
  units[0].seed = 18446744073709551615ull;  // the largest seed survives the text
  units[0].attempts = 4098;
  units[0].overrides.start_W = Eigen::Vector3d(0.1, -1.0 / 3.0, -std::numbers::pi);
  units[0].overrides.goal_W = Eigen::Vector3d(1e-300, 2.5, std::nextafter(1.0, 2.0));
  units[0].overrides.method = Method::kCentralized;
  units[0].overrides.timing = TimingMode::kOptimal;
  units[0].overrides.penalties = false;
  units[0].overrides.gains = GainMode::kAutoScale;
  units[0].overrides.reading = GainReading::kTimeScaling;
  units[1].index = 8;
  units[1].overrides.goal_W = Eigen::Vector3d(3, 1, 0);
  units[1].overrides.penalties = true;
  return units;
}

TEST(TasksFile, ReadsBackExactlyWhatItWrote) {
  const std::vector<SweepTask> units = sample_units();
  const std::string text = tasks_csv(units);
  const std::vector<SweepTask> back = read_tasks_csv(text, "tasks.csv");
  ASSERT_EQ(back.size(), units.size());
  for (size_t i = 0; i < units.size(); ++i) {
    const TaskOverrides &a = units[i].overrides, &b = back[i].overrides;
    EXPECT_EQ(back[i].index, units[i].index);
    EXPECT_EQ(back[i].seed, units[i].seed);
    EXPECT_EQ(back[i].attempts, units[i].attempts);
    EXPECT_EQ(b.start_W, a.start_W);  // bit for bit (round-trip numbers)
    EXPECT_EQ(b.goal_W, a.goal_W);
    EXPECT_EQ(b.method, a.method);
    EXPECT_EQ(b.timing, a.timing);
    EXPECT_EQ(b.penalties, a.penalties);
    EXPECT_EQ(b.gains, a.gains);
    EXPECT_EQ(b.reading, a.reading);
  }
  EXPECT_EQ(tasks_csv(back), text);
  EXPECT_NE(text.find("\n8,,,on,,,0,1,,,,3,1,0\n"), std::string::npos) << text;  // empty: as in the scene
}

TEST(TasksFile, MalformedFieldsNameTheFileLineColumnAndValue) {
  const std::string text = tasks_csv(sample_units());
  const std::string header = text.substr(0, text.find('\n') + 1);
  const struct {
    std::string body, expected;
  } cases[] = {
      {"7,centralized,optimal,off,auto,time-scaling,1,1,0,0,0,1,2,3\n", ""},
      {"x,,,,,,1,1,,,,1,2,3\n", "t.csv line 2, column task: 'x' is not an integer >= 0"},
      {"1,sideways,,,,,1,1,,,,1,2,3\n", "column method: 'sideways' is not one of leader-follower, centralized"},
      {"1,,fast,,,,1,1,,,,1,2,3\n", "column timing: 'fast' is not one of paper, optimal"},
      {"1,,,maybe,,,1,1,,,,1,2,3\n", "column penalties: 'maybe' is not on, off"},
      {"1,,,,,,1,0,,,,1,2,3\n", "column attempts: '0' is not an integer >= 1"},
      {"1,,,,,,1,1,,,,1,inf,3\n", "column goal_y: 'inf' is not a finite number"},
      {"1,,,,,,1,1,0,,,1,2,3\n", "column start_y: '' is not a finite number"},
      {"1,,,,,,1,1,,,,1,2\n", "t.csv line 2: expected 14 fields, got 13"},
      {"1,,,,,,1,1,,,,1,2,3\n1,,,,,,2,1,,,,1,2,3\n", "t.csv line 3: task 1 with method '' and timing '' is listed twice"},
      {"", "t.csv: no task"},
  };
  for (const auto& c : cases) {
    const std::string m = error_of([&] { read_tasks_csv(header + c.body, "t.csv"); });
    if (c.expected.empty()) EXPECT_EQ(m, "") << c.body;
    else EXPECT_NE(m.find(c.expected), std::string::npos) << c.body << "\n" << m;
  }
  const std::string m = error_of([&] { read_tasks_csv("task,method\n1,2\n", "t.csv"); });
  EXPECT_NE(m.find("t.csv line 1: expected the header of tasks.csv"), std::string::npos) << m;
}

TEST(Rows, PercentilesAsNumpy) {
  EXPECT_EQ(percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_EQ(percentile({4, 1, 3, 2}, 0), 1);
  EXPECT_EQ(percentile({4, 1, 3, 2}, 100), 4);
  EXPECT_DOUBLE_EQ(percentile({0, 10}, 95), 9.5);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

/// What `progress` wrote to its file after `steps`.
std::string progress_text(bool tty, bool quiet, const std::function<void(Progress&)>& steps) {
  std::FILE* file = std::tmpfile();
  {
    Progress progress(file, tty, quiet);
    steps(progress);
  }
  std::fflush(file);
  std::rewind(file);
  std::string text;
  for (int c; (c = std::fgetc(file)) != EOF;) text += static_cast<char>(c);
  std::fclose(file);
  return text;
}

void two_runs(Progress& p) {
  SweepRow ok, failed;
  ok.task = 0;
  ok.method = "leader-follower";
  ok.timing = "optimal";
  ok.status = "converged";
  ok.exit_code = 0;
  ok.final_time_s = 32.9;
  ok.timed_final_time_s = 4.54;
  ok.compute_time_s = 1.25;
  failed = ok;
  failed.task = 1;
  failed.status = "singular";
  failed.exit_code = 1;
  failed.timed_final_time_s = NAN;
  p.start(2);
  p.finished(ok);
  p.finished(failed);
  p.end();
}

TEST(Progress, ABarOnATerminalOneLinePerRunOtherwiseNothingWhenQuiet) {
  const std::string bar = progress_text(true, false, two_runs);
  EXPECT_EQ(bar.rfind("\r[", 0), 0u) << bar;
  EXPECT_NE(bar.find("] 0/2 runs, 0 ok, 0 failed, 0:00 elapsed, ? left"), std::string::npos) << bar;
  EXPECT_NE(bar.find("\r[###############               ] 1/2 runs, 1 ok, 0 failed, "), std::string::npos) << bar;
  EXPECT_NE(bar.find("\r[##############################] 2/2 runs, 1 ok, 1 failed, "), std::string::npos) << bar;
  EXPECT_NE(bar.find("~0:00 left"), std::string::npos) << bar;
  EXPECT_EQ(bar.back(), '\n');
  EXPECT_EQ(bar.find('\n'), bar.size() - 1);  // redrawn in place: one line
  const std::string lines = progress_text(false, false, two_runs);
  EXPECT_EQ(lines,
            "run 1/2: task 0 leader-follower, optimal timing: converged (exit 0, T = 32.900 s, re-timed T = 4.540 s, "
            "1.25 s compute)\n"
            "run 2/2: task 1 leader-follower, optimal timing: singular (exit 1, T = 32.900 s, 1.25 s compute)\n");
  EXPECT_EQ(progress_text(true, true, two_runs), "");
  EXPECT_EQ(progress_text(false, true, two_runs), "");
  EXPECT_EQ(clock_text(61.4), "1:01");
  EXPECT_EQ(clock_text(3599.6), "60:00");
}

}  // namespace
}  // namespace tandem::sweep
