#include "report/report_data.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <tandem/core/error.hpp>
#include <tandem/geometry/mesh.hpp>
#include <tandem/geometry/octomap.hpp>
#include <tandem/model/geometry_spec.hpp>

namespace tandem::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxMapSquares = 30000;

std::string read_text(const std::string& file) {
  std::error_code ec;
  throw_unless(fs::is_regular_file(file, ec), file + ": missing (no such file; run `tandem plan --out DIR` first)");
  std::ifstream in(file, std::ios::binary);
  throw_unless(static_cast<bool>(in), file + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  throw_unless(!in.bad(), file + ": read failed");
  return text.str();
}

// ---- CSV --------------------------------------------------------------------

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  ///< column-major
  std::map<std::string, int> index;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// Reads a numeric CSV with a header row. Empty cells are NaN when `allow_empty`.
Csv read_csv(const std::string& file, bool allow_empty) {
  const std::string text = read_text(file);
  std::istringstream in(text);
  std::string line;
  Csv csv;
  throw_unless(static_cast<bool>(std::getline(in, line)) && !trim(line).empty(), file + ": empty file (expected a header row)");
  for (const std::string& c : split(line)) csv.columns.push_back(trim(c));
  for (int c = 0; c < static_cast<int>(csv.columns.size()); ++c) {
    throw_unless(!csv.columns[c].empty(), file + ": header: column " + std::to_string(c + 1) + " has no name");
    throw_unless(csv.index.emplace(csv.columns[c], c).second, file + ": header: column '" + csv.columns[c] + "' appears twice");
  }
  csv.values.resize(csv.columns.size());
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (trim(line).empty()) continue;
    const std::vector<std::string> cells = split(line);
    throw_unless(cells.size() == csv.columns.size(), file + ": row " + std::to_string(row) + ": expected " +
                                                         std::to_string(csv.columns.size()) + " cells, got " +
                                                         std::to_string(cells.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string cell = trim(cells[c]);
      double v = kNaN;
      if (cell.empty()) {
        throw_unless(allow_empty, file + ": row " + std::to_string(row) + ", column '" + csv.columns[c] +
                                      "': expected a number, got an empty cell");
      } else {
        const char* end = cell.data() + cell.size();
        auto [ptr, ec] = std::from_chars(cell.data(), end, v);
        throw_unless(ec == std::errc() && ptr == end && std::isfinite(v),
                     file + ": row " + std::to_string(row) + ", column '" + csv.columns[c] +
                         "': expected a finite number, got '" + cell + "'");
      }
      csv.values[c].push_back(v);
    }
  }
  throw_unless(!csv.values.empty() && !csv.values[0].empty(), file + ": no data rows after the header");
  return csv;
}

const std::vector<double>& column(const Csv& csv, const std::string& file, const std::string& name) {
  const auto it = csv.index.find(name);
  throw_unless(it != csv.index.end(), file + ": missing column '" + name + "'");
  return csv.values[it->second];
}

// ---- JSON -------------------------------------------------------------------

json read_json(const std::string& file) {
  const std::string text = read_text(file);
  try {
    json j = json::parse(text);
    throw_unless(j.is_object(), file + ": expected a JSON object at the top level");
    return j;
  } catch (const json::exception& e) {
    throw Error(file + ": not valid JSON: " + e.what());
  }
}

/// Checked access to JSON values; errors name the file and the key path.
struct JsonAt {
  const json& j;
  std::string file, path;

  [[noreturn]] void fail(const std::string& expected) const {
    throw Error(file + ": " + (path.empty() ? std::string("(top level)") : path) + ": expected " + expected +
                ", got " + (j.is_null() ? std::string("nothing") : j.dump().substr(0, 60)));
  }
  bool has(const std::string& key) const { return j.is_object() && j.contains(key) && !j.at(key).is_null(); }
  JsonAt at(const std::string& key, const std::string& expected = "a value") const {
    if (!j.is_object()) fail("an object");
    if (!j.contains(key)) {
      const std::string p = path.empty() ? key : path + "." + key;
      throw Error(file + ": " + p + ": missing (expected " + expected + ")");
    }
    return {j.at(key), file, path.empty() ? key : path + "." + key};
  }
  JsonAt at(std::size_t k) const { return {j.at(k), file, path + "[" + std::to_string(k) + "]"}; }
  double number() const {
    if (!j.is_number()) fail("a number");
    return j.get<double>();
  }
  double number_or_nan() const { return j.is_null() ? kNaN : number(); }
  std::string string() const {
    if (!j.is_string()) fail("a string");
    return j.get<std::string>();
  }
  std::size_t array(std::size_t min_size = 0) const {
    if (!j.is_array() || j.size() < min_size)
      fail(min_size ? "a list of at least " + std::to_string(min_size) + " entries" : std::string("a list"));
    return j.size();
  }
  std::vector<double> numbers(std::size_t size) const {
    if (!j.is_array() || j.size() != size) fail("a list of " + std::to_string(size) + " numbers");
    std::vector<double> v;
    for (std::size_t k = 0; k < size; ++k) v.push_back(at(k).number());
    return v;
  }
};

/// Geometry pose in its body frame: translation, yaw (from origin_rpy_rad when echoed).
Eigen::Vector3d origin_of(const JsonAt& g) {
  if (!g.has("origin_xyz_m")) return Eigen::Vector3d::Zero();
  const auto v = g.at("origin_xyz_m").numbers(3);
  return {v[0], v[1], v[2]};
}
double yaw_of(const JsonAt& g) { return g.has("origin_rpy_rad") ? g.at("origin_rpy_rad").numbers(3)[2] : 0.0; }

/// Half height of a geometry along its body z axis (axis of cylinders and capsules).
double half_height(const JsonAt& g) {
  const std::string type = g.at("type", "a geometry type").string();
  if (type == "box") return 0.5 * g.at("size_m").numbers(3)[2];
  if (type == "cylinder") return 0.5 * g.at("length_m").number();
  if (type == "capsule") return 0.5 * g.at("length_m").number() + g.at("radius_m").number();
  if (type == "sphere") return g.at("radius_m").number();
  if (type == "mesh") return 0.1;  // unknown without loading it: the band gets a margin
  return -1.0;                      // none
}

struct Band {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(const JsonAt& g, double plane_height) {
    if (!g.has("type")) return;
    const double h = half_height(g);
    if (h < 0) return;
    const double z = plane_height + origin_of(g).z();
    lo = std::min(lo, z - h);
    hi = std::max(hi, z + h);
  }
};

std::vector<std::array<double, 2>> convex_hull(std::vector<std::array<double, 2>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

struct Box2 {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity(), y1 = -std::numeric_limits<double>::infinity();
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
};

MapSlice map_slice(const std::string& name, const ObstacleSpec& spec, const Band& band, const Box2& crop,
                   std::vector<std::string>& notes) {
  const OccupiedVoxels v = load_occupied_voxels(spec);
  MapSlice slice;
  slice.name = name;
  slice.file = spec.octomap_file;
  slice.z_lo = band.lo;
  slice.z_hi = band.hi;
  // Keys on a grid of half the finest voxel: cube centres of every level land on it.
  using Key = std::tuple<long long, long long, long long>;
  std::set<Key> seen;
  const double q = 0.5 * v.resolution_m;
  for (std::size_t i = 0; i < v.centres_M.size(); ++i) {
    const Eigen::Vector3d c = v.X_WM * v.centres_M[i];
    const double h = 0.5 * v.sizes_m[i];
    if (c.z() + h <= band.lo || c.z() - h >= band.hi) continue;
    ++slice.voxels_in_band;
    if (c.x() + h < crop.x0 || c.x() - h > crop.x1 || c.y() + h < crop.y0 || c.y() - h > crop.y1) continue;
    if (seen.emplace(std::llround(c.x() / q), std::llround(c.y() / q), std::llround(v.sizes_m[i] / q)).second)
      slice.squares.push_back({c.x(), c.y(), v.sizes_m[i]});
  }
  // Very dense maps: merge into coarser cells so the SVG stays small.
  double cell = v.resolution_m;
  while (slice.squares.size() > kMaxMapSquares) {
    cell *= 2.0;
    std::set<std::pair<long long, long long>> cells;
    for (const auto& s : slice.squares) {
      const long long i0 = std::llround(std::floor((s[0] - 0.5 * s[2]) / cell + 1e-9));
      const long long i1 = std::llround(std::floor((s[0] + 0.5 * s[2]) / cell - 1e-9));
      const long long j0 = std::llround(std::floor((s[1] - 0.5 * s[2]) / cell + 1e-9));
      const long long j1 = std::llround(std::floor((s[1] + 0.5 * s[2]) / cell - 1e-9));
      for (long long i = i0; i <= i1; ++i)
        for (long long j = j0; j <= j1; ++j) cells.emplace(i, j);
    }
    slice.squares.clear();
    for (const auto& [i, j] : cells) slice.squares.push_back({(i + 0.5) * cell, (j + 0.5) * cell, cell});
  }
  if (cell > v.resolution_m) {
    std::ostringstream n;
    n << "map '" << name << "' drawn on a " << cell << " m grid (finest voxel " << v.resolution_m << " m)";
    notes.push_back(n.str());
  }
  return slice;
}

}  // namespace

ReportData load_report_data(const std::string& dir) {
  ReportData data;
  data.dir = dir;
  const std::string summary_file = (fs::path(dir) / "summary.json").string();
  const std::string trajectory_file = (fs::path(dir) / "trajectory.csv").string();
  data.summary = read_json(summary_file);
  const JsonAt summary{data.summary, summary_file, ""};
  summary.at("status", "a string").string();
  summary.at("final_time_s", "a number").number();
  const JsonAt params = summary.at("parameters", "the scene echo");
  const JsonAt robots = params.at("robots", "a list of robots");
  const std::size_t robot_count = robots.array(1);

  const Csv csv = read_csv(trajectory_file, false);
  data.t = column(csv, trajectory_file, "t");
  Band band;
  for (std::size_t i = 0; i < robot_count; ++i) {
    const JsonAt r = robots.at(i);
    RobotTrack track;
    track.name = r.has("name") ? r.at("name").string() : "robot " + std::to_string(i + 1);
    const JsonAt arm = r.at("arm", "the arm");
    track.base_offset_m = arm.at("base_offset_m", "a number").number();
    const double arm_plane = arm.has("plane_height_m") ? arm.at("plane_height_m").number() : 0.0;
    const JsonAt links = arm.at("links", "a list of links");
    for (std::size_t k = 0; k < links.array(1); ++k) {
      const JsonAt link = links.at(k);
      track.link_lengths_m.push_back(link.at("length_m", "a number").number());
      if (link.has("limits_rad")) {
        const JsonAt lim = link.at("limits_rad");
        if (lim.array() != 2) lim.fail("a list [lower, upper]");
        track.joint_limits.push_back({lim.at(0).number_or_nan(), lim.at(1).number_or_nan()});
      } else {
        track.joint_limits.push_back({kNaN, kNaN});
      }
      if (link.has("geometry")) band.add(link.at("geometry"), arm_plane);
    }
    const int K = track.joint_count(), nu = K + 2;
    if (r.has("torque_limits_Nm")) {
      const JsonAt lim = r.at("torque_limits_Nm");
      const std::size_t n = lim.array();
      if (n != 0 && n != static_cast<std::size_t>(nu)) lim.fail("an empty list or " + std::to_string(nu) + " limits");
      for (std::size_t k = 0; k < n; ++k) track.torque_limits.push_back(lim.at(k).number_or_nan());
    }
    if (r.has("platform") && r.at("platform").has("geometry")) {
      const JsonAt g = r.at("platform").at("geometry");
      band.add(g, 0.0);
      if (g.has("type") && g.at("type").string() == "box") {
        const auto size = g.at("size_m").numbers(3);
        const Eigen::Vector3d o = origin_of(g);
        track.platform = {o.x(), o.y(), 0.5 * size[0], 0.5 * size[1], yaw_of(g)};
      }
    }
    const std::string p = "r" + std::to_string(i + 1) + ".";
    track.x = column(csv, trajectory_file, p + "x");
    track.y = column(csv, trajectory_file, p + "y");
    track.theta = column(csv, trajectory_file, p + "theta");
    track.w = column(csv, trajectory_file, p + "w");
    for (int k = 1; k <= K; ++k) track.q.push_back(column(csv, trajectory_file, p + "q" + std::to_string(k)));
    for (int k = 1; k <= nu; ++k) track.u.push_back(column(csv, trajectory_file, p + "u" + std::to_string(k)));
    data.robots.push_back(std::move(track));
  }
  throw_unless(!csv.index.count("r" + std::to_string(robot_count + 1) + ".x"),
               trajectory_file + ": has columns of robot " + std::to_string(robot_count + 1) + " but " + summary_file +
                   " describes " + std::to_string(robot_count) + " robots");
  data.w_total = column(csv, trajectory_file, "w_total");
  data.obj_x = column(csv, trajectory_file, "obj.x");
  data.obj_y = column(csv, trajectory_file, "obj.y");
  data.obj_phi = column(csv, trajectory_file, "obj.phi");

  if (params.has("object")) {
    const JsonAt object = params.at("object");
    const double plane = object.has("plane_height_m") ? object.at("plane_height_m").number() : 0.0;
    if (object.has("geometry")) {
      const JsonAt g = object.at("geometry");
      band.add(g, plane);
      if (g.has("type") && g.at("type").string() == "box") {
        data.beam_length_m = g.at("size_m").numbers(3)[0];
        const Eigen::Vector3d o = origin_of(g);
        data.beam_offset_x = o.x();
        data.beam_offset_y = o.y();
      } else {
        data.notes.push_back("the object has no box geometry: the beam is drawn 1.69 m long");
      }
    }
  }
  if (!(band.lo <= band.hi)) band.lo = 0.0, band.hi = 1.0;

  // Region the plan covers (platforms with their arms' reach, the object), for cropping maps.
  Box2 crop;
  double reach = 0.0;
  for (const RobotTrack& r : data.robots) {
    double l = r.base_offset_m + std::hypot(r.platform.hx, r.platform.hy);
    for (double k : r.link_lengths_m) l += k;
    reach = std::max(reach, l);
    for (std::size_t s = 0; s < r.x.size(); ++s) crop.add(r.x[s], r.y[s]);
  }
  for (std::size_t s = 0; s < data.obj_x.size(); ++s) crop.add(data.obj_x[s], data.obj_y[s]);
  const double margin = reach + 0.5 * data.beam_length_m + 1.0;
  crop.x0 -= margin, crop.x1 += margin, crop.y0 -= margin, crop.y1 += margin;

  if (params.has("obstacles")) {
    const JsonAt obstacles = params.at("obstacles");
    for (std::size_t o = 0; o < obstacles.array(); ++o) {
      const JsonAt entry = obstacles.at(o);
      const std::string name = entry.has("name") ? entry.at("name").string() : "obstacle " + std::to_string(o + 1);
      if (entry.has("octomap")) {
        const JsonAt m = entry.at("octomap");
        ObstacleSpec spec;
        spec.type = ObstacleSpec::Type::kOctomap;
        spec.name = name;
        spec.octomap_file = m.at("file", "the map file").string();
        if (m.has("occupancy_threshold")) spec.occupancy_threshold = m.at("occupancy_threshold").number();
        if (m.has("z_range_m")) {  // the height band kept (scene_to_json writes it when set)
          const JsonAt band_m = m.at("z_range_m");
          spec.occupancy_min_z_m = band_m.at(0).number();
          spec.occupancy_max_z_m = band_m.at(1).number();
        }
        spec.X_WM.translation() = origin_of(entry);
        spec.X_WM.linear() = Eigen::AngleAxisd(yaw_of(entry), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        data.maps.push_back(map_slice(name, spec, band, crop, data.notes));
        continue;
      }
      const JsonAt g = entry.at("geometry", "geometry or octomap");
      const std::string type = g.at("type", "a geometry type").string();
      const Eigen::Vector3d origin = origin_of(g);
      const double yaw = yaw_of(g);
      Shape2 shape;
      shape.name = name;
      if (type == "box") {
        const auto size = g.at("size_m").numbers(3);
        shape.rect = {origin.x(), origin.y(), 0.5 * size[0], 0.5 * size[1], yaw};
      } else if (type == "cylinder" || type == "capsule" || type == "sphere") {
        shape.kind = Shape2::Kind::kCircle;
        shape.cx = origin.x(), shape.cy = origin.y(), shape.r = g.at("radius_m").number();
      } else if (type == "mesh") {
        shape.kind = Shape2::Kind::kPolygon;
        const auto scale = g.has("scale") ? g.at("scale").numbers(3) : std::vector<double>{1, 1, 1};
        const TriangleMesh mesh = load_mesh(g.at("file", "the mesh file").string(), {scale[0], scale[1], scale[2]});
        const Eigen::Rotation2Dd R(yaw);
        std::vector<std::array<double, 2>> points;
        for (const Eigen::Vector3d& v : mesh.vertices) {
          const Eigen::Vector2d p = R * v.head<2>() + origin.head<2>();
          points.push_back({p.x(), p.y()});
        }
        shape.polygon = convex_hull(points);
      } else {
        continue;
      }
      data.obstacles.push_back(shape);
    }
  }

  // Clearance (optional).
  ClearanceData& c = data.clearance;
  if (params.has("collision")) {
    const JsonAt col = params.at("collision");
    if (col.has("delta_m")) c.delta_m = col.at("delta_m").number();
    if (col.has("epsilon_m")) c.epsilon_m = col.at("epsilon_m").number();
  }
  const std::string cjson = (fs::path(dir) / "clearance.json").string();
  const std::string ccsv = (fs::path(dir) / "clearance.csv").string();
  std::error_code ec;
  if (fs::exists(cjson, ec)) {
    c.json = read_json(cjson);
    const JsonAt j{c.json, cjson, ""};
    if (j.has("delta_m")) c.delta_m = j.at("delta_m").number();
    if (j.has("epsilon_m")) c.epsilon_m = j.at("epsilon_m").number();
    if (j.has("min_clearance_m")) j.at("min_clearance_m").number();
    if (j.has("pairs")) {
      const JsonAt pairs = j.at("pairs");
      for (std::size_t k = 0; k < pairs.array(); ++k) {
        const JsonAt p = pairs.at(k);
        p.at("a", "a body name").string();
        p.at("b", "a body name").string();
        p.at("min_distance_m", "a number or null").number_or_nan();
      }
    }
  }
  if (fs::exists(ccsv, ec)) {
    const Csv cl = read_csv(ccsv, true);
    throw_unless(cl.columns[0] == "t", ccsv + ": header: expected 't' as the first column, got '" + cl.columns[0] + "'");
    for (std::size_t k = 1; k < cl.columns.size(); ++k) {
      const auto it = std::find(kPairClassNames.begin(), kPairClassNames.end(), cl.columns[k]);
      throw_unless(it != kPairClassNames.end(), ccsv + ": header: unknown pair class '" + cl.columns[k] +
                                                    "' (expected robot-robot, robot-object, robot-map, object-map, robot-self)");
    }
    c.present = true;
    c.t = cl.values[0];
    for (std::size_t s = 0; s < c.t.size(); ++s)
      throw_unless(std::isfinite(c.t[s]), ccsv + ": row " + std::to_string(s + 2) + ", column 't': expected a number, got an empty cell");
    for (int k = 0; k < kPairClassCount; ++k) {
      const auto it = cl.index.find(kPairClassNames[k]);
      c.d[k] = it == cl.index.end() ? std::vector<double>(c.t.size(), kNaN) : cl.values[it->second];
      c.has_class[k] = std::any_of(c.d[k].begin(), c.d[k].end(), [](double v) { return std::isfinite(v); });
    }
  }
  return data;
}

}  // namespace tandem::report
