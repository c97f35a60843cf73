#pragma once
/// @file
/// The formation's conservative footprint in the object frame O (design.md, "Routes"): what the
/// route planner moves through the map instead of the robots themselves.
///
/// The formation is frozen at its nominal posture, the start configuration of the scene:
/// - the object's geometry, exactly as it sits in O;
/// - each platform as a disc about its nominal position P in O, with the radius of its geometry
///   about P (every heading: the platform turns about P) plus `platform_slack_m` (the arm's give:
///   the generator moves the platform relative to the object while it tracks);
/// - each arm link at its nominal joint angles, its geometry widened by `arm_slack_m`.
/// Each element is a 2D capsule (a segment inflated by a radius, a disc when the segment is a
/// point) covering the body's horizontal projection, with the height range the body occupies
/// (2.5D: an obstacle counts against an element only where their heights overlap). Bodies without
/// collision geometry have no element, as the exact clearance check does not see them either.

#include <Eigen/Core>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>

namespace tandem {

/// One footprint element: a 2D capsule in the object frame O.
struct FootprintElement {
  std::string body;                            ///< "leader/platform", "leader/link2", "object"
  Eigen::Vector2d p0_O = Eigen::Vector2d::Zero();  ///< segment start in O, m
  Eigen::Vector2d p1_O = Eigen::Vector2d::Zero();  ///< segment end in O, m (== p0_O for a disc)
  double radius_m = 0.0;                       ///< inflation of the segment, m
  double z_min_m = 0.0;                        ///< lowest point of the body above the ground, m
  double z_max_m = 0.0;                        ///< highest point, m
};

struct Footprint {
  std::vector<FootprintElement> elements;
  /// Largest distance of any footprint point from the origin of O, m: a rotation of the object by
  /// dphi moves no footprint point farther than reach_m |dphi|.
  double reach_m = 0.0;
  /// Smallest element radius, m: the finest feature, which sets the motion-check step.
  double smallest_feature_m = 0.0;
};

/// Moving the object from pose a to pose b (x, y, phi) moves no footprint point farther than
/// |(dx, dy)| + reach_m |dphi|: the displacement metric of the route planner, m.
double footprint_displacement(const Footprint& footprint, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// The footprint of `scene`'s formation at its start configuration (robot 0 carries O), with the
/// slack of `scene.task.route`. Mesh files are loaded (and cached) as for the collision world.
/// @throws Error when a mesh cannot be read or a geometry has an invalid dimension.
Footprint formation_footprint(const SceneModel& scene);

}  // namespace tandem
