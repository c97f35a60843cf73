#pragma once
// What the report draws, built once from the model (the scene, the plan's samples, the
// clearance report): time series per robot for the plots, outlines of every body on the ground
// plane, the map slice. The top views place the moving bodies with the kinematics module's frames
// (kin::chain_frames); the figure builders see only this data.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/route/footprint.hpp>

#include "kinematics/planar_kinematics.hpp"
#include "report/footprint.hpp"

namespace tandem::report {

inline constexpr int kPairClassCount = 5;

struct RobotTrack {
  const RobotModel* model = nullptr;
  int offset = 0;                     ///< first coordinate of the robot in the stacked q
  std::vector<P2> footprint_P;        ///< platform outline in its frame P
  std::vector<double> x, y, theta, w;
  std::vector<std::vector<double>> q;  ///< per joint
  std::vector<std::vector<double>> u;  ///< per control (wheels first); empty without torques
  const std::string& name() const { return model->name; }
  int joint_count() const { return model->joint_count(); }
};

/// A static obstacle projected on the ground plane, world frame.
struct Shape2 {
  std::string name;
  bool circle = false;
  P2 centre{};
  double radius = 0.0;        ///< circle
  std::vector<P2> polygon;    ///< otherwise: the outline
};

/// Occupied map cells in the plan's height band, projected on the ground plane.
struct MapSlice {
  std::string name, file;
  double z_lo = 0.0, z_hi = 0.0;                     ///< the height band, m (world)
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  bool axis_aligned = true;                          ///< the map frame's x, y are the world's
  std::vector<std::array<double, 3>> squares;        ///< (cx, cy, edge) in the map frame, deduplicated
};

struct ClearanceData {
  bool present = false;
  std::vector<double> t;
  std::array<std::vector<double>, kPairClassCount> d;  ///< NaN: no pair of that class
  std::array<bool, kPairClassCount> has_class{};
  const ClearanceReport* report = nullptr;
};

/// The route a plan followed (task.route other than straight, a route found).
struct RouteDrawing {
  std::vector<P2> waypoints;                 ///< the simplified polyline, start .. goal (x, y)
  std::vector<Eigen::Vector3d> reference;    ///< p_d at the samples (x, y, phi)
  std::vector<FootprintElement> footprint;   ///< the route's conservative footprint, in O
};

struct ReportData {
  const SceneModel* scene = nullptr;
  const PlanResult* result = nullptr;
  std::vector<double> t;
  std::vector<RobotTrack> robots;
  std::vector<double> w_total;
  std::vector<P2> object_footprint_O;  ///< the object's outline in its frame O (empty: none)
  std::vector<Shape2> obstacles;
  std::vector<MapSlice> maps;
  ClearanceData clearance;
  std::optional<RouteDrawing> route;   ///< the route, when the plan followed one
  std::vector<std::string> notes;      ///< what the report could not show exactly

  /// Frames of robot i at sample k (kin::chain_frames on the sample's q).
  kin::ChainFrames<double> frames(std::size_t robot, std::size_t k) const;
};

/// @throws Error when the scene and the samples do not fit together or a mesh or map file
///         cannot be read.
ReportData build_report_data(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance);

/// The map slices of the scene's OctoMaps (report_maps.cpp): voxels in the height band of the
/// moving bodies, within the region the plan covers.
void add_map_slices(ReportData& data);

}  // namespace tandem::report
