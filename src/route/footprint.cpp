// The formation's footprint in the object frame (footprint.hpp).

#include <tandem/route/footprint.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "geometry/body_geometry.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem {
namespace {

using geometry_detail::SweptPrimitive;

/// A convex body as points in its body frame B, inflated by a radius.
struct PointHull {
  std::vector<Eigen::Vector3d> p_B;
  double radius_m = 0.0;
};

PointHull point_hull(const GeometrySpec& spec, const std::string& owner) {
  const geometry_detail::BodyGeometry g = geometry_detail::make_body_geometry(spec, owner);
  PointHull hull;
  if (g.mesh) {  // the vertices themselves: tighter than the proxy box
    for (const Eigen::Vector3d& v : g.mesh->vertices) hull.p_B.push_back(spec.X_BG * v);
    return hull;
  }
  const SweptPrimitive& p = g.proxy_G;
  hull.radius_m = p.radius;
  switch (p.core) {
    case SweptPrimitive::Core::kPoint: hull.p_B = {spec.X_BG * p.p0_F}; break;
    case SweptPrimitive::Core::kSegment: hull.p_B = {spec.X_BG * p.p0_F, spec.X_BG * p.p1_F}; break;
    case SweptPrimitive::Core::kBox:
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1) ? p.box.half.x() : -p.box.half.x(), (k & 2) ? p.box.half.y() : -p.box.half.y(),
                                     (k & 4) ? p.box.half.z() : -p.box.half.z());
        hull.p_B.push_back(spec.X_BG * (p.box.X_FB * corner));
      }
      break;
  }
  return hull;
}

/// A planar body frame in O: origin, heading and height of B.
struct PlanarPose {
  Eigen::Vector2d origin_O;
  double heading_O = 0.0;
  double height_m = 0.0;
  Eigen::Vector2d apply(const Eigen::Vector3d& p_B) const {
    const double c = std::cos(heading_O), s = std::sin(heading_O);
    return origin_O + Eigen::Vector2d(c * p_B.x() - s * p_B.y(), s * p_B.x() + c * p_B.y());
  }
};

void set_heights(const PointHull& hull, double height_m, FootprintElement& e) {
  e.z_min_m = std::numeric_limits<double>::infinity();
  e.z_max_m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : hull.p_B) {
    e.z_min_m = std::min(e.z_min_m, height_m + p.z() - hull.radius_m);
    e.z_max_m = std::max(e.z_max_m, height_m + p.z() + hull.radius_m);
  }
}

/// Extent of `points` along the unit axis u and its normal v: [u0, u1] x [v0, v1].
Eigen::Vector4d extent_along(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& u) {
  const Eigen::Vector2d v(-u.y(), u.x());
  Eigen::Vector4d e(1e300, -1e300, 1e300, -1e300);
  for (const Eigen::Vector2d& p : points) {
    e[0] = std::min(e[0], p.dot(u));
    e[1] = std::max(e[1], p.dot(u));
    e[2] = std::min(e[2], p.dot(v));
    e[3] = std::max(e[3], p.dot(v));
  }
  return e;
}

/// The smaller of a capsule and a disc that covers the bounding rectangle of `points` (O frame)
/// along the body's x axis or along the points' principal axis, inflated by `radius`.
void cover_points(const std::vector<Eigen::Vector2d>& points, double body_heading_O, double radius, FootprintElement& e) {
  std::vector<Eigen::Vector2d> axes = {Eigen::Vector2d(std::cos(body_heading_O), std::sin(body_heading_O))};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  if (points.size() > 2 && scatter.norm() > 0.0) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
    axes.push_back(eig.eigenvectors().col(1).normalized());
  }
  double best_area = 1e300;
  for (const Eigen::Vector2d& u : axes) {
    const Eigen::Vector4d x = extent_along(points, u);
    const Eigen::Vector2d v(-u.y(), u.x());
    double length = x[1] - x[0], width = x[3] - x[2];
    Eigen::Vector2d along = u, across = v;
    double a0 = x[0], a1 = x[1], mid = 0.5 * (x[2] + x[3]);
    if (width > length) {  // the capsule runs along the longer side
      std::swap(length, width);
      along = v;
      across = -u;
      a0 = x[2];
      a1 = x[3];
      mid = -0.5 * (x[0] + x[1]);
    }
    const double capsule_area = length * width + M_PI * 0.25 * width * width;
    const double disc_area = M_PI * 0.25 * (length * length + width * width);
    const Eigen::Vector2d centre = along * 0.5 * (a0 + a1) + across * mid;
    if (std::min(capsule_area, disc_area) >= best_area) continue;
    best_area = std::min(capsule_area, disc_area);
    if (capsule_area <= disc_area) {
      e.p0_O = along * a0 + across * mid;
      e.p1_O = along * a1 + across * mid;
      e.radius_m = 0.5 * width + radius;
    } else {
      e.p0_O = e.p1_O = centre;
      e.radius_m = 0.5 * std::hypot(length, width) + radius;
    }
  }
}

FootprintElement body_element(const std::string& name, const GeometrySpec& spec, const PlanarPose& pose, double slack_m) {
  const PointHull hull = point_hull(spec, name);
  FootprintElement e;
  e.body = name;
  set_heights(hull, pose.height_m, e);
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector3d& p : hull.p_B) points.push_back(pose.apply(p));
  cover_points(points, pose.heading_O, hull.radius_m + slack_m, e);
  return e;
}

/// The platform turns about P: a disc about P through its farthest point, plus the slack.
FootprintElement platform_element(const std::string& name, const GeometrySpec& spec, const PlanarPose& pose,
                                  double slack_m) {
  const PointHull hull = point_hull(spec, name);
  FootprintElement e;
  e.body = name;
  set_heights(hull, pose.height_m, e);
  double r = 0.0;
  for (const Eigen::Vector3d& p : hull.p_B) r = std::max(r, std::hypot(p.x(), p.y()));
  e.p0_O = e.p1_O = pose.origin_O;
  e.radius_m = r + hull.radius_m + slack_m;
  return e;
}

/// Frame (origin, heading) of the world frame `f` in O, whose pose in W is `object`.
template <class Frame>
PlanarPose in_object_frame(const Frame& f, const Frame& object, double height_m) {
  const double c = std::cos(object.heading), s = std::sin(object.heading);
  const double dx = f.origin.x - object.origin.x, dy = f.origin.y - object.origin.y;
  return {Eigen::Vector2d(c * dx + s * dy, -s * dx + c * dy), f.heading - object.heading, height_m};
}

}  // namespace

double footprint_displacement(const Footprint& footprint, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(b.x() - a.x(), b.y() - a.y()) + footprint.reach_m * std::fabs(b.z() - a.z());
}

Footprint formation_footprint(const SceneModel& scene) {
  const RouteSettings& route = scene.task.route;
  Footprint fp;
  const auto object = kin::chain_frames(scene.robots.front(), scene.robots.front().initial_q.data()).object;
  if (scene.object.geometry.type != GeometrySpec::Type::kNone) {
    const PlanarPose identity{Eigen::Vector2d::Zero(), 0.0, scene.object.plane_height_m};
    fp.elements.push_back(body_element("object", scene.object.geometry, identity, 0.0));
  }
  for (const RobotModel& robot : scene.robots) {
    const auto frames = kin::chain_frames(robot, robot.initial_q.data());
    if (robot.platform.geometry.type != GeometrySpec::Type::kNone)
      fp.elements.push_back(platform_element(robot.name + "/platform", robot.platform.geometry,
                                             in_object_frame(frames.platform, object, 0.0), route.platform_slack_m));
    for (int k = 0; k < robot.joint_count(); ++k) {
      const GeometrySpec& g = robot.arm.links[k].geometry;
      if (g.type == GeometrySpec::Type::kNone) continue;
      fp.elements.push_back(body_element(robot.name + "/link" + std::to_string(k + 1), g,
                                         in_object_frame(frames.link[k], object, robot.arm.plane_height_m),
                                         route.arm_slack_m));
    }
  }
  fp.smallest_feature_m = fp.elements.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const FootprintElement& e : fp.elements) {
    fp.reach_m = std::max({fp.reach_m, e.p0_O.norm() + e.radius_m, e.p1_O.norm() + e.radius_m});
    fp.smallest_feature_m = std::min(fp.smallest_feature_m, e.radius_m);
  }
  return fp;
}

}  // namespace tandem
