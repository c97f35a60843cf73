// The formation's free space: footprints and straight object paths against the static bodies.

#include <tandem/sweep/draw.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "generator/collision_penalty.hpp"
#include "geometry/body_geometry.hpp"
#include "route/route_parts.hpp"
#include <tandem/core/error.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>
#include <tandem/route/footprint.hpp>
#include <tandem/route/footprint_field.hpp>
#include <tandem/route/free_regions.hpp>

namespace tandem::sweep {
namespace {

/// Extra reach of a path query beyond the threshold, m: larger steps for a few more pairs.
constexpr double kLookahead_m = 0.25;
/// Advancement stalls when the distance is this close above the threshold, m.
constexpr double kStall_m = 1e-3;

/// Largest distance of any point of the body's collision geometry (its convex proxy, which
/// contains it) from the body frame's origin, m; 0 for no geometry.
double geometry_radius(const GeometrySpec& spec, const std::string& owner) {
  if (spec.type == GeometrySpec::Type::kNone) return 0.0;
  using geometry_detail::SweptPrimitive;
  const SweptPrimitive p = geometry_detail::make_body_geometry(spec, owner).proxy_G;
  const Eigen::Isometry3d& X_BG = spec.X_BG;
  if (p.core == SweptPrimitive::Core::kBox)
    return (X_BG * p.box.X_FB.translation()).norm() + p.box.half.norm() + p.radius;
  return std::max((X_BG * p.p0_F).norm(), (X_BG * p.p1_F).norm()) + p.radius;
}

bool involves_static(const PairDistance& d) { return d.a.is_static() || d.b.is_static(); }
bool involves_object(const PairDistance& d) {
  return d.a.kind == BodyId::Kind::kObject || d.b.kind == BodyId::Kind::kObject;
}

/// The rigid planar motion that takes object pose a to object pose p, in 3D (about z).
Eigen::Isometry3d planar_motion(const Eigen::Vector3d& a_W, const Eigen::Vector3d& p_W) {
  const auto frame = [](const Eigen::Vector3d& v) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() << v[0], v[1], 0.0;
    return X;
  };
  return frame(p_W) * frame(a_W).inverse();
}

BodyPoses moved(const BodyPoses& poses, const Eigen::Isometry3d& T) {
  BodyPoses out = poses;
  for (auto& X : out.X_WP) X = T * X;
  for (auto& links : out.X_WL)
    for (auto& X : links) X = T * X;
  out.X_WO = T * out.X_WO;
  return out;
}

std::string describe(const SceneModel& scene, const PairDistance& d) {
  std::ostringstream s;
  s << body_name(scene, d.a) << " - " << body_name(scene, d.b) << " " << d.distance_m << " m";
  return s.str();
}

}  // namespace

FreeSpace::FreeSpace(const SceneModel& scene, double margin_m)
    : scene_(scene), world_(make_scene_world(scene)), threshold_m_(scene.collision.delta_m + margin_m) {
  const bool has_static = world_ && std::any_of(world_->checked_pairs().begin(), world_->checked_pairs().end(),
                                                [](const auto& p) { return p.first.is_static() || p.second.is_static(); });
  throw_unless(has_static, scene.source_file + ": no checked pair has an obstacle or map: there is no free space to draw in");
  throw_unless(std::isfinite(margin_m) && margin_m >= 0.0,
               "free-space margin: expected a number >= 0, got " + std::to_string(margin_m));
}

FreeSpace::~FreeSpace() = default;

void FreeSpace::label_regions(const Eigen::Vector4d& bounds_m, Connectivity connectivity) {
  if (!footprint_field_) footprint_field_ = std::make_unique<FootprintField>(scene_, formation_footprint(scene_));
  FreeRegionOptions options;
  options.min_clearance_m = scene_.task.route.min_clearance_m;
  Eigen::Vector4d box = bounds_m;
  if (connectivity == Connectivity::kDifferent) {
    // The claim "no route" holds only over every state the route planner may visit, and only on
    // a grid relaxed by what its snapping and the field's bound can hide (free_regions.hpp).
    box = route_detail::planner_bounds(scene_, *footprint_field_, bounds_m);
    options.min_clearance_m -= FreeRegions::separation_margin(*footprint_field_, options);
  }
  regions_ = std::make_unique<FreeRegions>(*footprint_field_, box, options);
}

int FreeSpace::region_of(const Eigen::Vector3d& p_W) const {
  throw_unless(regions_ != nullptr, "FreeSpace::region_of: label_regions was not called");
  // The pose itself, not only its nearest grid state, must keep the route footprint clear: the
  // route planner refuses a start or goal that does not.
  if (!footprint_field_->clear(p_W, scene_.task.route.min_clearance_m)) return -1;
  return regions_->region_of(p_W);
}

long FreeSpace::region_count() const { return regions_ ? regions_->region_count() : 0; }

std::optional<Blocker> FreeSpace::footprint(const Eigen::Vector3d& p_W) const {
  const SceneModel placed = place_formation(scene_, p_W);
  const BodyPoses poses = gen::compute_body_poses(placed, consistent_start(placed), 0);
  DistanceRequest request;
  request.activation_distance_m = threshold_m_;
  DistanceResult result;
  world_->distances(poses, request, result);
  const PairDistance* worst = nullptr;
  for (const PairDistance& d : result.pairs)
    if (involves_static(d) && d.distance_m < threshold_m_ && (!worst || d.distance_m < worst->distance_m)) worst = &d;
  if (!worst) return std::nullopt;
  return Blocker{describe(scene_, *worst)};
}

std::optional<Blocker> FreeSpace::path(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, PathCheck which) const {
  if (which == PathCheck::kNone) return std::nullopt;
  const bool object_only = which == PathCheck::kObject;
  const SceneModel placed = place_formation(scene_, a_W);
  const BodyPoses start = gen::compute_body_poses(placed, consistent_start(placed), 0);
  // r: how far a carried point can be from the vertical axis through the object's origin.
  double r = geometry_radius(placed.object.geometry, "object");
  for (int i = 0; !object_only && i < placed.robot_count(); ++i) {
    const RobotModel& robot = placed.robots[i];
    const auto reach = [&](const Eigen::Isometry3d& X_WB, const GeometrySpec& g) {
      r = std::max(r, (X_WB.translation() - start.X_WO.translation()).head<2>().norm() + geometry_radius(g, robot.name));
    };
    reach(start.X_WP[i], robot.platform.geometry);
    for (int k = 0; k < robot.joint_count(); ++k) reach(start.X_WL[i][k], robot.arm.links[k].geometry);
  }
  // Any carried point moves at most |dp| + r |dphi| per unit of the path parameter s.
  const double rate = (b_W - a_W).head<2>().norm() + r * std::abs(b_W[2] - a_W[2]);
  DistanceRequest request;
  request.activation_distance_m = threshold_m_ + kLookahead_m;
  DistanceResult result;
  for (double s = 0.0;;) {
    const Eigen::Vector3d p_W = a_W + s * (b_W - a_W);
    world_->distances(moved(start, planar_motion(a_W, p_W)), request, result);
    double d_min = request.activation_distance_m;
    for (const PairDistance& d : result.pairs) {
      if (!involves_static(d) || (object_only && !involves_object(d))) continue;
      d_min = std::min(d_min, d.distance_m);
      if (d.distance_m < threshold_m_ + kStall_m) {
        std::ostringstream m;
        m << "path at (" << p_W.transpose() << "): " << describe(scene_, d);
        return Blocker{m.str()};
      }
    }
    if (s >= 1.0 || rate <= 0.0) return std::nullopt;
    s = std::min(1.0, s + (d_min - threshold_m_) / rate);
  }
}

}  // namespace tandem::sweep
