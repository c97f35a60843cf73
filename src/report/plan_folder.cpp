// `tandem report DIR`: a plan folder read back into the model (the scene echo of summary.json,
// trajectory.csv, clearance.json and clearance.csv, timing.json, route.json), nothing more.

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <tandem/io/outputs.hpp>
#include <tandem/report/report.hpp>
#include <tandem/route/route.hpp>
#include <tandem/timing/plan_timing.hpp>

#include "io/json_access.hpp"
#include "core/numbers.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using io_detail::JsonAt;
constexpr std::size_t kClasses = std::tuple_size_v<decltype(ClearanceReport::class_min)::value_type>;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',') cells.emplace_back();
    else if (c != '\r') cells.back() += c;
  }
  return cells;
}

/// A cell of clearance.csv: a finite number, or empty (no pair of that class: infinity).
double cell_value(const std::string& file, long row, const std::string& column, const std::string& text) {
  if (text.empty() && column != "t") return kInfinity;
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  throw_unless(error == std::errc() && end == text.data() + text.size() && std::isfinite(v),
               file + ": row " + std::to_string(row) + ", column '" + column + "': expected a finite number, got '" +
                   text + "'");
  return v;
}

/// clearance.csv: `t`, then the minimum distance per pair class, in pair_class_name order.
void read_class_minima(const std::string& file, ClearanceReport& report) {
  std::ifstream in(file, std::ios::binary);
  throw_unless(static_cast<bool>(in), file + ": cannot open for reading");
  std::string line;
  std::vector<std::string> expected = {"t"};
  for (std::size_t c = 0; c < kClasses; ++c) expected.push_back(pair_class_name(static_cast<PairClass>(c)));
  throw_unless(static_cast<bool>(std::getline(in, line)), file + ": empty file (expected a header row)");
  const std::vector<std::string> header = split(line);
  if (header != expected) {
    std::string want;
    for (const std::string& c : expected) want += (want.empty() ? "" : ",") + c;
    throw Error(file + ": header: expected '" + want + "', got '" + line + "'");
  }
  for (long row = 2; std::getline(in, line); ++row) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    throw_unless(cells.size() == header.size(), file + ": row " + std::to_string(row) + ": expected " +
                                                    std::to_string(header.size()) + " cells, got " +
                                                    std::to_string(cells.size()));
    report.t.push_back(cell_value(file, row, "t", cells[0]));
    std::array<double, kClasses> minima{};
    for (std::size_t c = 0; c < kClasses; ++c) minima[c] = cell_value(file, row, header[c + 1], cells[c + 1]);
    report.class_min.push_back(minima);
  }
}

Eigen::Vector3d point(const JsonAt& list) {
  const std::vector<double> p = list.numbers(3);
  return {p[0], p[1], p[2]};
}

/// clearance.json: the settings and the per-pair table; bodies by their names in the scene.
ClearanceReport read_clearance(const SceneModel& scene, const std::string& file) {
  std::map<std::string, BodyId> bodies;
  for (const BodyId& body : bodies_with_geometry(scene)) bodies[body_name(scene, body)] = body;
  const nlohmann::json j = io_detail::read_json_object(file);
  const JsonAt c(j, file);
  ClearanceReport report;
  report.delta_m = c.at("delta_m", "a number").number();
  report.epsilon_m = c.at("epsilon_m", "a number").number();
  report.min_clearance_m = c.at("min_clearance_m", "a number or null").number_or(kInfinity);
  if (c.has("warnings"))
    for (const JsonAt& w : c.at("warnings", "a list of texts").list()) report.warnings.push_back(w.string());
  for (const JsonAt& p : c.at("pairs", "a list of pairs").list()) {
    PairClearance pair;
    for (auto [key, id] : {std::pair{"a", &pair.a}, std::pair{"b", &pair.b}}) {
      const JsonAt name = p.at(key, "a body name");
      const auto found = bodies.find(name.string());
      if (found == bodies.end()) name.fail("a body with collision geometry of the scene in summary.json");
      *id = found->second;
    }
    pair.min_distance_m = p.at("min_distance_m", "a number or null").number_or(kInfinity);
    pair.t_min_s = p.at("t_min_s", "a number").number();
    pair.witness_a = point(p.at("witness_a", "a point [x, y, z]"));
    pair.witness_b = point(p.at("witness_b", "a point [x, y, z]"));
    pair.time_below_activation_s = p.at("time_below_activation_s", "a number").number();
    pair.violations = static_cast<long>(p.at("violations", "an integer").integer());
    report.pairs.push_back(pair);
  }
  return report;
}

/// route.json (route/route_json.cpp): what the report draws of the route, its status, waypoints
/// and footprint elements.
std::shared_ptr<const RouteResult> read_route(const std::string& file) {
  const nlohmann::json j = io_detail::read_json_object(file);
  const JsonAt r(j, file);
  auto route = std::make_shared<RouteResult>();
  const JsonAt status = r.at("status", "straight, found or no_route");
  const std::string name = status.string();
  if (name == "found") route->status = RouteStatus::kFound;
  else if (name == "no_route") route->status = RouteStatus::kNoRoute;
  else if (name == "straight") route->status = RouteStatus::kStraight;
  else status.fail("straight, found or no_route");
  for (const JsonAt& w : r.at("waypoints", "a list of poses [x, y, phi]").list()) route->waypoints.push_back(point(w));
  for (const JsonAt& e : r.at("footprint", "the route's footprint").at("elements", "a list of footprint elements").list()) {
    FootprintElement element;
    element.body = e.at("body", "a body name").string();
    const std::vector<double> p0 = e.at("p0_O_m", "a point [x, y]").numbers(2), p1 = e.at("p1_O_m", "a point [x, y]").numbers(2);
    element.p0_O = {p0[0], p0[1]};
    element.p1_O = {p1[0], p1[1]};
    element.radius_m = e.at("radius_m", "a number").number();
    route->footprint.elements.push_back(element);
  }
  return route;
}

}  // namespace

PlanFolder read_plan_folder(const std::string& dir) {
  const fs::path folder(dir);
  PlanSummary summary = read_summary_json((folder / "summary.json").string());
  PlanFolder plan{std::move(summary.scene), std::move(summary.result), std::nullopt};
  const std::string trajectory = (folder / "trajectory.csv").string();
  std::error_code ec;
  throw_unless(fs::is_regular_file(trajectory, ec), trajectory + ": missing (no such file)");
  plan.result.samples = read_trajectory_csv(plan.scene, trajectory);
  const fs::path json = folder / "clearance.json", csv = folder / "clearance.csv";
  const bool has_json = fs::exists(json, ec), has_csv = fs::exists(csv, ec);
  throw_unless(has_json == has_csv, (has_json ? csv : json).string() + ": missing (" +
                                        (has_json ? json : csv).filename().string() + " is there; both or neither)");
  if (has_json) {
    plan.clearance = read_clearance(plan.scene, json.string());
    read_class_minima(csv.string(), *plan.clearance);
  }
  const fs::path route = folder / "route.json";
  if (fs::exists(route, ec)) plan.result.route = read_route(route.string());
  const fs::path timing = folder / "timing.json";
  if (fs::exists(timing, ec))
    plan.result.timing = std::make_shared<timing::TimingReport>(timing::read_timing_json(timing.string()));
  return plan;
}

}  // namespace tandem
