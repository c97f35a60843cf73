// Scene loader, part 3: collision, generator and output settings.

#include <algorithm>
#include <set>

#include "io/scene_parts.hpp"

namespace tandem::io_detail {
namespace {

/// Entries of collision.extra_pairs and of collision.skip_pairs: each listed pair is matched
/// against every candidate body pair when the checked set is built (collision_world.cpp), a cost
/// of bodies x obstacles x listed pairs. 256 is more than one pair per body of 16 robots (145
/// bodies), and the groups (`<robot>`, `robots`, `obstacles`) name many bodies in one pair.
constexpr size_t kMaxListedPairs = 256;

/// Samples of one plan's trajectory: the planner keeps every sample in memory until it is
/// written, about 0.7 kB a sample for two 3-link robots and 6.5 kB for 16 robots of 8 links, so
/// this bounds it to about 1.3 GB at worst. The paper scenes take about 12000 (120 s at 100 Hz).
constexpr double kMaxTrajectorySamples = 200000;

/// Grid points of timing: optimal: each holds a few vectors over the actuators (16 robots of 8
/// links: 160), about 4 kB, so this bounds the grid to about 400 MB at worst.
constexpr long long kMaxGridPoints = 100000;

/// The planner samples at rate_hz up to the step that passes time_limit_s, which ends at most
/// max_step_s later: at most rate_hz (time_limit_s + max_step_s) + 2 samples.
void check_sample_count(const YamlReader& root, const std::optional<YamlReader>& rate, double rate_hz,
                        const GeneratorSettings& g) {
  const double horizon_s = g.time_limit_s + g.max_step_s;
  if (rate_hz * horizon_s <= kMaxTrajectorySamples) return;
  const std::string expected = "at most " + format_number(kMaxTrajectorySamples / horizon_s) + " Hz (" +
                               format_number(kMaxTrajectorySamples) +
                               " samples over generator.stop.time_limit_s + generator.integrator.max_step_s = " +
                               format_number(horizon_s) + " s)";
  if (rate) rate->fail(expected);
  root.fail_at("output.rate_hz", expected, format_number(rate_hz) + " (the default)");
}

/// Every name a collision pair may use (collision_world.hpp: body_name and the wildcards).
std::set<std::string> body_pair_names(const SceneModel& scene) {
  std::set<std::string> names = {"object", "robots", "obstacles"};
  for (const RobotModel& robot : scene.robots) {
    names.insert(robot.name);
    names.insert(robot.name + "/platform");
    for (int k = 1; k <= robot.joint_count(); ++k) names.insert(robot.name + "/link" + std::to_string(k));
  }
  for (const ObstacleSpec& o : scene.obstacles)
    names.insert((o.type == ObstacleSpec::Type::kOctomap ? "map:" : "obstacle:") + o.name);
  return names;
}

std::vector<BodyPairSpec> read_pairs(YamlReader& collision, const std::string& key, const std::set<std::string>& names) {
  std::vector<BodyPairSpec> pairs;
  const std::optional<YamlReader> list = collision.optional(key);
  if (!list) return pairs;
  for (const YamlReader& pair : list->as_list(0, kMaxListedPairs)) {
    std::vector<std::string> ends;
    for (const YamlReader& end : pair.as_list(2, 2)) {
      const std::string name = end.as_string();
      if (names.count(name) == 0) {
        end.fail("a body name ('<robot>/platform', '<robot>/link<k>' with k from 1, 'object', 'obstacle:<name>', "
                 "'map:<name>') or a group ('<robot>', 'robots', 'obstacles') of this scene");
      }
      ends.push_back(name);
    }
    pairs.push_back({ends[0], ends[1]});
  }
  return pairs;
}

void read_gains(YamlReader& generator, GeneratorSettings& s) {
  std::optional<YamlReader> gains = generator.optional_map("gains");
  if (!gains) return;
  if (std::optional<YamlReader> mode = gains->optional("mode")) {
    s.gain_mode = mode->as_choice(kGainModeNames);
  }
  s.lambda_L = gains->number_or("lambda_L", s.lambda_L, kPositive);
  s.lambda_V_ratio = gains->number_or("lambda_V_ratio", s.lambda_V_ratio, kPositive);
  s.lambda_II = gains->number_or("lambda_II", s.lambda_II, kPositive);
  if (std::optional<YamlReader> reading = gains->optional("reading")) {
    s.reading = reading->as_choice(kGainReadingNames);
  }
  s.follower_lambda_L = gains->number_or("follower_lambda_L", s.follower_lambda_L, kPositive);
  gains->finish();
}

void read_stop_and_integrator(YamlReader& generator, GeneratorSettings& s) {
  if (std::optional<YamlReader> stop = generator.optional_map("stop")) {
    s.e_p = stop->number_or("e_p", s.e_p, kPositive);
    s.e_v = stop->number_or("e_v", s.e_v, kPositive);
    s.time_limit_s = stop->number_or("time_limit_s", s.time_limit_s, kPositive);
    s.wall_time_limit_s = stop->number_or("wall_time_limit_s", s.wall_time_limit_s, kPositive);
    stop->finish();
  }
  if (std::optional<YamlReader> integrator = generator.optional_map("integrator")) {
    if (std::optional<YamlReader> method = integrator->optional("method")) s.integrator = method->as_choice(kIntegratorMethodNames);
    s.rel_tol = integrator->number_or("rel_tol", s.rel_tol, kPositive);
    s.abs_tol = integrator->number_or("abs_tol", s.abs_tol, kPositive);
    s.max_step_s = integrator->number_or("max_step_s", s.max_step_s, kPositive);
    constexpr NumberRule kAboveOne{1.0, false, "a number greater than 1"};
    s.singular_condition = integrator->number_or("singular_condition", s.singular_condition, kAboveOne);
    integrator->finish();
  }
}

/// free_joints: K - 1 distinct arm joint indices in 0..K-1 for every robot (K links). Absent:
/// the struct default when it fits (K = 3), else the last K - 1 joints.
void read_free_joints(YamlReader& generator, const SceneModel& scene, GeneratorSettings& s) {
  const int links = scene.robots.front().joint_count();  // equal for all robots (checked earlier)
  const std::string expected = "exactly " + std::to_string(links - 1) +
                               " distinct arm joint indices (0-based), one fewer than the " + std::to_string(links) +
                               " links of each robot";
  const std::optional<YamlReader> list = generator.optional("free_joints");
  if (!list) {
    if (static_cast<int>(s.free_joints.size()) != links - 1) {
      s.free_joints.clear();
      for (int k = 1; k < links; ++k) s.free_joints.push_back(k);
    }
    return;
  }
  if (!list->node().IsSequence() || static_cast<int>(list->node().size()) != links - 1) {
    list->fail(expected, describe_with_size(list->node()));
  }
  s.free_joints.clear();
  for (const YamlReader& entry : list->as_list()) {
    const long long k = entry.as_integer();
    if (k < 0 || k >= links) entry.fail("an arm joint index from 0 to " + std::to_string(links - 1));
    if (std::find(s.free_joints.begin(), s.free_joints.end(), k) != s.free_joints.end()) {
      entry.fail("an index not listed before in free_joints");
    }
    s.free_joints.push_back(static_cast<int>(k));
  }
}

}  // namespace

CollisionSettings read_collision(YamlReader& root, const SceneModel& scene) {
  CollisionSettings c;
  std::optional<YamlReader> collision = root.optional_map("collision");
  if (!collision) return c;
  c.enabled = collision->bool_or("enabled", c.enabled);
  c.delta_m = collision->number_or("delta_m", c.delta_m, kNonNegative);
  c.epsilon_m = collision->number_or("epsilon_m", c.epsilon_m, kPositive);
  c.rho_c = collision->number_or("rho_c", c.rho_c, kNonNegative);
  if (std::optional<YamlReader> penalty = collision->optional("penalty")) {
    c.shape = penalty->as_choice(kPenaltyShapeNames);
  }
  if (std::optional<YamlReader> tracking = collision->optional("tracking")) {
    c.tracking = tracking->as_choice(kPenaltyTrackingNames);
  }
  if (std::optional<YamlReader> mode = collision->optional("static_distance")) {
    c.static_distance = mode->as_choice(kStaticDistanceNames);
  }
  if (std::optional<YamlReader> mode = collision->optional("moving_distance")) {
    c.moving_distance = mode->as_choice(kMovingDistanceNames);
  }
  if (std::optional<YamlReader> res = collision->optional("field_resolution_m")) {
    c.field_resolution_m = res->as_number();
    if (!(c.field_resolution_m >= 0.005 && c.field_resolution_m <= 1.0)) res->fail("a number from 0.005 to 1 (m)");
  }
  if (std::optional<YamlReader> d = collision->optional("field_max_distance_m")) {
    c.field_max_distance_m = d->as_number();
    if (!(c.field_max_distance_m > 0.0 && c.field_max_distance_m <= 10.0)) d->fail("a number > 0 and <= 10 (m)");
  }
  if (std::optional<YamlReader> cell = collision->optional("sphere_cell_m")) {
    c.sphere_cell_m = cell->as_number();
    if (!(c.sphere_cell_m >= 0.005 && c.sphere_cell_m <= 1.0)) cell->fail("a number from 0.005 to 1 (m)");
  }
  if (std::optional<YamlReader> soft = collision->optional("cover_softness")) {
    c.cover_softness = soft->as_number();
    if (!(c.cover_softness >= 0.0 && c.cover_softness <= 1.0)) soft->fail("a number from 0 to 1");
  }
  if (std::optional<YamlReader> fade = collision->optional("fade_in_s")) {
    c.fade_in_s = fade->as_number();
    if (!(c.fade_in_s >= 0.0 && c.fade_in_s <= 60.0)) fade->fail("a number from 0 to 60 (s)");
  }
  const std::set<std::string> names = body_pair_names(scene);
  c.extra_pairs = read_pairs(*collision, "extra_pairs", names);
  c.skip_pairs = read_pairs(*collision, "skip_pairs", names);
  collision->finish();
  return c;
}

GeneratorSettings read_generator(YamlReader& root, const SceneModel& scene) {
  GeneratorSettings s;
  std::optional<YamlReader> generator = root.optional_map("generator");
  if (!generator) {
    YamlReader empty(YAML::Node(YAML::NodeType::Map), root.source());
    read_free_joints(empty, scene, s);
    return s;
  }
  if (std::optional<YamlReader> method = generator->optional("method")) {
    s.method = method->as_choice(kMethodNames);
  }
  read_gains(*generator, s);
  s.sigma = generator->number_or("sigma", s.sigma, kPositive);
  s.rho_m = generator->number_or("rho_m", s.rho_m, kNonNegative);
  if (std::optional<YamlReader> measure = generator->optional("manipulability")) {
    s.manipulability = measure->as_choice(kManipulabilityNames);
  }
  read_free_joints(*generator, scene, s);
  if (std::optional<YamlReader> floor = generator->optional_map("hessian_floor")) {
    s.hessian_floor.absolute = floor->number_or("absolute", s.hessian_floor.absolute, kNonNegative);
    s.hessian_floor.penalty_relative = floor->number_or("penalty_relative", s.hessian_floor.penalty_relative, kNonNegative);
    s.hessian_floor.saddle_relative = floor->number_or("saddle_relative", s.hessian_floor.saddle_relative, kNonNegative);
    floor->finish();
  }
  if (std::optional<YamlReader> steering = generator->optional_map("steering")) {
    s.steering.heading = steering->number_or("heading", s.steering.heading, kNonNegative);
    s.steering.speed_scale_m_s = steering->number_or("speed_scale_m_s", s.steering.speed_scale_m_s, kPositive);
    s.steering.backing_length_m = steering->number_or("backing_length_m", s.steering.backing_length_m, kPositive);
    s.steering.fade_in_s = steering->number_or("fade_in_s", s.steering.fade_in_s, kNonNegative);
    s.steering.reach_rad = steering->number_or("reach_rad", s.steering.reach_rad, kNonNegative);
    s.steering.backing_only = steering->bool_or("backing_only", s.steering.backing_only);
    s.steering.lateral_scale_m = steering->number_or("lateral_scale_m", s.steering.lateral_scale_m, kNonNegative);
    s.steering.retry = steering->bool_or("retry", s.steering.retry);
    steering->finish();
  }
  s.project_follower_start = generator->bool_or("project_follower_start", s.project_follower_start);
  read_stop_and_integrator(*generator, s);
  generator->finish();
  return s;
}

TimingSettings read_timing(YamlReader& root) {
  TimingSettings t;
  std::optional<YamlReader> timing = root.optional("timing");
  if (!timing) return t;
  const auto read_mode = [](const YamlReader& value) {
    return value.as_choice(kTimingModeNames);
  };
  if (!timing->is_mapping()) {
    t.mode = read_mode(*timing);
    return t;
  }
  if (std::optional<YamlReader> mode = timing->optional("mode")) t.mode = read_mode(*mode);
  if (std::optional<YamlReader> split = timing->optional("torque_split")) {
    t.torque_split = split->as_choice(kTorqueSplitNames);
  }
  t.grid_tolerance = timing->number_or("grid_tolerance", t.grid_tolerance, kPositive);
  if (std::optional<YamlReader> points = timing->optional("max_grid_points")) {
    const long long n = points->as_integer();
    if (n < 2 || n > kMaxGridPoints) points->fail("an integer from 2 to " + std::to_string(kMaxGridPoints));
    t.max_grid_points = static_cast<int>(n);
  }
  timing->finish();
  return t;
}

OutputSettings read_output(YamlReader& root, const GeneratorSettings& generator) {
  OutputSettings o;
  std::optional<YamlReader> output = root.optional_map("output");
  std::optional<YamlReader> rate = output ? output->optional("rate_hz") : std::nullopt;
  if (rate) o.rate_hz = rate->as_number(kPositive);
  if (output) output->finish();
  check_sample_count(root, rate, o.rate_hz, generator);
  return o;
}

}  // namespace tandem::io_detail
