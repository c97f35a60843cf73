#pragma once
// The inputs of the report (a plan's output folder) read and checked once; the figure builders
// only see this plain data.

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tandem::report {

inline constexpr int kPairClassCount = 5;
inline constexpr std::array<const char*, kPairClassCount> kPairClassNames = {
    "robot-robot", "robot-object", "robot-map", "object-map", "robot-self"};

/// A rectangle of half extents (hx, hy) centred on (cx, cy) in a body frame, rotated by yaw.
struct Rect2 {
  double cx = 0.0, cy = 0.0, hx = 0.25, hy = 0.25, yaw = 0.0;
};

struct RobotTrack {
  std::string name;
  double base_offset_m = 0.0;                       ///< l0
  std::vector<double> link_lengths_m;               ///< l1..lK
  std::vector<std::array<double, 2>> joint_limits;  ///< per joint [lower, upper] (NaN: none)
  std::vector<double> torque_limits;                ///< per control (NaN: none); empty: none
  Rect2 platform;                                   ///< footprint in the platform frame P
  // samples
  std::vector<double> x, y, theta, w;
  std::vector<std::vector<double>> q;  ///< per joint
  std::vector<std::vector<double>> u;  ///< per control (wheels first)
  int joint_count() const { return static_cast<int>(link_lengths_m.size()); }
};

/// A static obstacle projected on the ground plane, world frame.
struct Shape2 {
  enum class Kind { kRect, kCircle, kPolygon };
  Kind kind = Kind::kRect;
  std::string name;
  Rect2 rect;                                   ///< kRect (in W)
  double cx = 0.0, cy = 0.0, r = 0.0;           ///< kCircle
  std::vector<std::array<double, 2>> polygon;   ///< kPolygon (convex hull)
};

/// Occupied map cells in the plan's height band, projected on the ground plane.
struct MapSlice {
  std::string name, file;
  double z_lo = 0.0, z_hi = 0.0;                 ///< the height band, m
  std::vector<std::array<double, 3>> squares;    ///< (cx, cy, edge), world frame, deduplicated
  long voxels_in_band = 0;                       ///< before deduplication and cropping
};

struct ClearanceData {
  bool present = false;
  std::vector<double> t;
  std::array<std::vector<double>, kPairClassCount> d;  ///< NaN: no pair of that class
  std::array<bool, kPairClassCount> has_class{};
  double delta_m = 0.0, epsilon_m = 0.0;
  nlohmann::json json;                                 ///< clearance.json (null when absent)
};

struct ReportData {
  std::string dir;
  nlohmann::json summary;
  std::vector<double> t;
  std::vector<RobotTrack> robots;
  std::vector<double> w_total, obj_x, obj_y, obj_phi;
  double beam_length_m = 1.69;
  double beam_offset_x = 0.0, beam_offset_y = 0.0;  ///< beam centre in the object frame O
  std::vector<Shape2> obstacles;
  std::vector<MapSlice> maps;
  ClearanceData clearance;
  std::vector<std::string> notes;  ///< things the report could not show exactly
};

/// Reads and checks `dir`. @throws Error naming the file (and the row, column or key).
ReportData load_report_data(const std::string& dir);

}  // namespace tandem::report
