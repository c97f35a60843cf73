#pragma once
/// @file
/// The constant description of a cooperative system (Pajak 2018, Sec. 2 and 7.1): mobile
/// manipulators made of a (2,0) differential-drive platform and a planar revolute arm, holding
/// one rigid object through virtual sticks. Workspaces are sized from it; it never changes
/// during a plan.
///
/// Coordinates of robot i (n_i = 5 + K_i): q_i = (x, y, theta, phi1, phi2, q_1 .. q_K), SI units,
/// radians. Frames: W world (z up); P_i platform (origin at the midpoint of the wheel axle, on
/// the ground, x forward); L_ik link k (origin at joint k on the arm plane, x along the link);
/// G_i gripper (end of the last link); O object (end of the virtual stick, on the object plane).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include <tandem/model/geometry_spec.hpp>

namespace tandem {

/// Number of platform coordinates (x, y, theta, phi1, phi2) of a (2,0) platform.
inline constexpr int kPlatformCoordinates = 5;
/// Number of Pfaffian constraints h_i of a (2,0) platform.
inline constexpr int kPlatformConstraints = 3;
/// Dimension m of the object pose (x, y, phi) in the plane.
inline constexpr int kTaskDimension = 3;

struct PlatformModel {
  double wheel_radius_m = 0.08;          ///< r
  double half_axle_m = 0.2;              ///< a, half the distance between the wheels
  double mass_kg = 20.0;                 ///< body without the two driving wheels
  double com_x_m = 0.0;                  ///< centre of mass along P's x axis
  double inertia_zz_kgm2 = 0.0;          ///< about the vertical axis through the centre of mass
  double wheel_mass_kg = 0.2;            ///< each driving wheel
  double wheel_spin_inertia_kgm2 = 0.0;  ///< each wheel, about its axle
  double wheel_yaw_inertia_kgm2 = 0.0;   ///< each wheel, about the vertical through its centre
  double wheel_viscous_friction_Nms = 0.0;  ///< torque = -c * phidot at each wheel
  GeometrySpec geometry;                 ///< in frame P
};

struct LinkModel {
  double length_m = 0.5;
  double mass_kg = 1.0;
  double com_m = 0.25;                   ///< centre of mass along the link x axis from its joint
  double inertia_zz_kgm2 = 0.0;          ///< about the vertical through the centre of mass
  double lower_limit_rad = -3.14159;
  double upper_limit_rad = 3.14159;
  double viscous_friction_Nms = 0.0;     ///< joint torque = -c * qdot
  GeometrySpec geometry;                 ///< in frame L_k
};

struct ArmModel {
  double base_offset_m = 0.3;            ///< l_0: joint 1 at (l_0, 0) in P
  double plane_height_m = 0.5;           ///< height of the arm plane above the ground (geometry only)
  std::vector<LinkModel> links;
};

/// Pose of the object frame O in the gripper frame G (the virtual stick, Fig. 1).
struct GraspModel {
  double x_m = 0.845;
  double y_m = 0.0;
  double phi_rad = 0.0;
};

struct RobotModel {
  std::string name;
  PlatformModel platform;
  ArmModel arm;
  GraspModel grasp;
  Eigen::VectorXd initial_q;             ///< n_i start coordinates
  Eigen::VectorXd torque_limits;         ///< n_i - h_i limits |u| <= u_max, wheels first; empty: none
  /// n_i - h_i limits |phidot|, |qdot| <= v_max in rad/s of the actuated coordinates (the two
  /// wheels, then the joints); empty: none. Used by `timing: optimal` only.
  Eigen::VectorXd velocity_limits;

  int joint_count() const { return static_cast<int>(arm.links.size()); }
  int coordinate_count() const { return kPlatformCoordinates + joint_count(); }
  int control_count() const { return 2 + joint_count(); }
};

/// The carried rigid object. Its mass and inertia are shared equally by the robots that hold it,
/// each share attached at the object frame O (a documented modelling choice; the paper only says
/// that M_i and F_i contain the object's properties).
struct ObjectModel {
  std::string name = "object";
  double mass_kg = 2.0;
  double inertia_zz_kgm2 = 0.0;          ///< about the vertical through O
  double plane_height_m = 0.5;           ///< height of O above the ground (geometry only)
  GeometrySpec geometry;                 ///< in frame O
};

/// A pair of bodies named as in BodyId::name() ("leader/platform", "leader/link2", "object",
/// "obstacle:shelf", "map"), or a robot name / "robots" / "obstacles" as wildcards.
struct BodyPairSpec {
  std::string a;
  std::string b;
};

struct CollisionSettings {
  bool enabled = true;
  double delta_m = 0.05;                 ///< safety margin delta
  double epsilon_m = 0.10;               ///< activation threshold epsilon on psi = d - delta
  double rho_c = 100.0;                  ///< penalty strength rho_c
  /// paper's rho_c (psi-eps)^2 (C1), rho_c (eps-psi)^3/eps (C2, bounded slope), the C2 barrier
  /// rho_c (eps-psi)^3/psi (unbounded as psi -> 0), or the cubic plus the barrier of the band
  /// eps/4 (docs/design.md, "Why penalties folded the generator"), or the cubic made C3 at eps
  /// (its third derivative ramps in over the outer kC3Blend = 0.8 of the band; the cubic itself below).
  enum class Shape { kQuadratic, kCubic, kBarrier, kCubicBarrier, kCubicC3 };
  Shape shape = Shape::kQuadratic;
  std::vector<BodyPairSpec> extra_pairs; ///< checked in addition to the defaults
  std::vector<BodyPairSpec> skip_pairs;  ///< removed from the checked set
  /// How the penalties enter the Jacobian of the transversality rows (their value and rate are
  /// exact either way): kGaussNewton keeps only kappa'' grad d grad d^T, kExact the whole
  /// second derivative (docs/design.md, "Why penalties folded the generator").
  enum class Tracking { kGaussNewton, kExact };
  Tracking tracking = Tracking::kGaussNewton;
  /// The distances the generator's penalties see between a moving body and a static one (an
  /// obstacle or a map): kExact the FCL engine (docs/design.md, "Collision penalties"), kField a
  /// distance field of each static body queried through sphere covers of the moving bodies
  /// (docs/design.md, "Static distance field"), kAuto (the default) the field for shape and mesh
  /// obstacles (at field_resolution_m, or 0.02 m) while their grids together stay within
  /// kAutoFieldCells, and the exact engine for maps, whose voxel pairs are cheap already and whose
  /// fields cost a build per map. The clearance report and the plan's verdict use the exact
  /// distances either way.
  enum class StaticDistance { kExact, kField, kAuto };
  StaticDistance static_distance = StaticDistance::kAuto;
  /// The distances the penalties see between two moving bodies that are not both primitives:
  /// kExact FCL, kSpheres closed forms on the bodies' round covers (conservative), kRefined the
  /// covers as a cull and FCL inside the activation band (docs/design.md, "Moving pairs through
  /// sphere covers"). The clearance report and the verdict stay exact. kSpheres is the default:
  /// GJK's ~5e-5 m noise between meshes made the integrator chase it (docs/design.md).
  enum class MovingDistance { kExact, kSpheres, kRefined };
  MovingDistance moving_distance = MovingDistance::kSpheres;
  double field_resolution_m = 0.0;    ///< 0: the first map's resolution, or 0.02 m without a map
  double field_max_distance_m = 1.0;  ///< the field resolves distances up to this
  double sphere_cell_m = 0.05;        ///< cell of the sphere covers of boxes and meshes
  /// The temperature of the soft minimum over the cover spheres of a field pair, in units of the
  /// moving body's largest cover sphere radius (0: the exact minimum; docs/design.md, "A soft
  /// minimum over the cover spheres").
  double cover_softness = 0.1;
  /// The penalties enter over this time from the plan's start, multiplied by a quintic ramp r(t)
  /// (0: at full strength from t = 0; docs/design.md, "Penalties that start in the band").
  double fade_in_s = 0.0;
  /// The penalties read exact distances (the verdict's own world) rather than fields or covers.
  bool exact_distances() const {
    return static_distance == StaticDistance::kExact && moving_distance == MovingDistance::kExact;
  }
};

/// `task.route` (docs/scene-format.md): how the object travels from its start pose to the goal.
/// The route module (tandem/route) plans it in SE(2) against a conservative footprint of the
/// formation and turns it into a smooth timed reference p_d(t) of the object pose.
struct RouteSettings {
  enum class Mode {
    kStraight,   ///< the paper: the task rows drive the object straight to the goal (no route)
    kAuto,       ///< a route planned around the obstacles (OMPL RRT-Connect), smoothed and timed
    kWaypoints,  ///< through the given object waypoints, smoothed and timed
  };
  Mode mode = Mode::kStraight;
  /// kWaypoints: object poses (x, y, phi) in W between the start and the goal; phi as written
  /// (not wrapped: the user chooses the turning direction).
  std::vector<Eigen::Vector3d> waypoints;

  // ---- planner (kAuto) ----
  unsigned seed = 1;                     ///< seed of the route's random numbers (OMPL local seeds)
  long max_iterations = 20000;           ///< RRT-Connect samples: the deterministic budget
  double time_budget_s = 60.0;           ///< wall-clock safety net over the searches, s (not a budget: max_iterations is)
  /// Reeds-Shepp routes (design.md "Routes along the object's axis"): the object moves along its
  /// own x axis only (forward or backward, cusps between), turning at most 1 / turning_radius_m
  /// per metre. kOff: free motion in SE(2) only (straight motions may rotate and slide); kOnly:
  /// every route is a Reeds-Shepp route; kRetry: free routes first, and when the generator cannot
  /// track one, a Reeds-Shepp route too (plan()'s alternatives).
  enum class ReedsShepp { kOff, kOnly, kRetry };
  ReedsShepp reeds_shepp = ReedsShepp::kOff;
  double turning_radius_m = 1.0;
  /// kRetry: further turning radii whose Reeds-Shepp routes plan() tries after those of
  /// turning_radius_m (variants 0 and 1 of each, in order).
  std::vector<double> retry_radii_m;
  /// plan()'s attempts after the first are screened (design.md "Screened attempts"): integrated
  /// without output samples at this relative tolerance (the absolute one loosened alike; never
  /// tighter than the generator's own), and only an attempt whose screen converges is planned
  /// again at full accuracy. 0: no screens (every attempt a full plan).
  double screen_rel_tol = 1e-6;

  // ---- footprint ----
  double platform_slack_m = 0.15;        ///< platform disc radius beyond its geometry: the arm's give
  double arm_slack_m = 0.05;             ///< added to every arm link's footprint radius
  double min_clearance_m = 0.05;         ///< footprint clearance every route state keeps (default: collision.delta_m)
  double preferred_clearance_m = 0.3;    ///< clearance term: route cost grows below this clearance
  bool unknown_is_free = false;          ///< unknown map space is free (default: occupied)
  double cell_m = 0.04;                  ///< cell of the 2D distance fields
  std::optional<Eigen::Vector4d> bounds_m;  ///< (x0, x1, y0, y1) of the object's position; default: the map

  // ---- smoothing and timing of the reference ----
  double corner_m = 0.4;                 ///< length along each edge over which a corner is rounded
  double max_speed_mps = 0.3;            ///< |d(x, y)/dt| of the object
  double max_acceleration_mps2 = 0.3;
  double max_jerk_mps3 = 1.0;
  double max_angular_speed_radps = 0.4;  ///< |dphi/dt|
  double max_angular_acceleration_radps2 = 0.4;
  double max_angular_jerk_radps3 = 1.5;
};

struct TaskModel {
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();   ///< p_f = (x, y, phi)
  std::optional<Eigen::Vector3d> expected_start;    ///< p_0 as stated by the user, checked
  double expected_start_tolerance_m = 0.01;
  RouteSettings route;                              ///< task.route
};

enum class Method { kLeaderFollower, kCentralized };

/// How the scaled gains are read (docs/design.md, "Choices where the paper is silent or wrong").
enum class GainReading {
  kLiteral,      ///< Lambda_L = lambda I, Lambda_V = ratio * Lambda_L (the paper as printed)
  kTimeScaling,  ///< Lambda_L = alpha^2 I, Lambda_V = ratio * alpha I with alpha^2 = lambda
};

enum class GainMode {
  kConstant,     ///< use lambda_L as given
  kAutoScale,    ///< search the largest lambda_L (in the chosen reading) that keeps |u| <= u_max
};

/// The integration scheme of the generator's ODE (generator.integrator.method).
enum class IntegratorMethod {
  kDormandPrince54,  ///< Dormand-Prince 5(4) with its dense output (the default; the paper runs)
  kFehlberg78,       ///< Fehlberg 7(8), quintic Hermite dense output on q, qd, qdd at the step ends
};

enum class ManipulabilityMeasure {
  kFull,     ///< eq. (22)/(55) with the full m x n_i Jacobian, as printed
  kArmOnly,  ///< the same with the m x K arm Jacobian only
};

/// The smallest eigenvalue that the posture tracking lets the reduced Hessian of the index have
/// (docs/design.md, "The reduced Hessian's floor"): where the symmetric part of Hr = T_q Z falls
/// below max(absolute, penalty_relative * |Z^T H_pen Z|, saddle_relative * max(0, -lambda_min(Hr_exact))),
/// T_q's free columns are lifted by the difference (a Levenberg-Marquardt step), so EE stays regular
/// where the index folds. H_pen = sum of kappa'' grad d grad d^T over the block's active penalty
/// pairs, kappa'' counted up to 6 rho_c (the cubic's largest: a barrier's unbounded tail does not
/// raise the level); Hr_exact the reduced Hessian with the penalties' whole curvature. All 0: off.
struct HessianFloor {
  double absolute = 0.0;
  double penalty_relative = 0.0;
  /// The floor as a multiple of the depth of the exact reduced Hessian's negative eigenvalue
  /// (the saddle the penalties' gradient makes through the constraints' curvature, which
  /// Gauss-Newton tracking leaves out of T_q): bounds the rate at which the posture leaves it.
  double saddle_relative = 0.0;
  bool enabled() const { return absolute > 0.0 || penalty_relative > 0.0 || saddle_relative > 0.0; }
};

/// The steering term of a platform that its arm pushes (docs/design.md, "The pushed platform
/// turns around"): I_s = heading/2 D^2 per robot, D = sin of the angle between the platform's
/// heading and the line along which the object carries its arm base. Off (0) by default.
struct SteeringSettings {
  double heading = 0.0;              ///< K, index units (D is dimensionless)
  double speed_scale_m_s = 1e-4;     ///< D = (h x w) / sqrt(|w|^2 + speed_scale^2)
  double backing_length_m = 0.1;     ///< the coupling C = heading / (2 b + this), b the arm base offset
  /// The term is multiplied by a quintic ramp r(t) from 0 at t = 0 to 1 at t = fade_in_s (0: no
  /// ramp, r = 1), so that a start misaligned with the object's first motion does not jump T.
  double fade_in_s = 0.0;
  /// The arm's reach (rad): the target line is the base path's line turned towards the start
  /// posture's heading on the object until it is at most about this far from it; 0: the base
  /// path's line itself (no limit).
  double reach_rad = 0.0;
  /// With reach_rad > 0: the term acts only on a platform whose start heading on the object points
  /// against the base's path (c0 < 0: it is driven backward), with the weight c0^4 for c0 < 0, 0 else.
  bool backing_only = false;
  /// With reach_rad > 0: y in the coupling is saturated, y / sqrt(1 + (y / this)^2), so that the
  /// offset a long route builds up on the object pulls the heading by at most C times this (m;
  /// 0: y as it is).
  double lateral_scale_m = 0.0;
  /// Route modes: the generator tracks each route first without the term and, when that fails,
  /// once more with it (plan()'s alternatives); straight mode: the term as without retry.
  bool retry = false;
  bool enabled() const { return heading > 0.0; }
};

struct GeneratorSettings {
  Method method = Method::kLeaderFollower;
  double lambda_L = 1.0;                 ///< Lambda_L^I = lambda_L * I (before the reading)
  double lambda_V_ratio = 2.1;           ///< Lambda_V^I = ratio * (Lambda_L or alpha)
  double lambda_II = 1.0;                ///< Lambda_L^II = lambda_II * I
  double follower_lambda_L = 1.0;        ///< followers' Lambda_L^I (literal reading; not scaled)
  GainReading reading = GainReading::kLiteral;
  GainMode gain_mode = GainMode::kConstant;
  double sigma = 0.01;                   ///< I~ = 1/(sigma + w)
  double rho_m = 0.01;                   ///< joint-limit penalty rho_m / psi
  ManipulabilityMeasure manipulability = ManipulabilityMeasure::kFull;
  /// Free columns F of the Jacobian split (eq. 27, 60), per robot, as arm joint indices
  /// (0-based). Default: the last two joints. R holds all other coordinates.
  std::vector<int> free_joints = {1, 2};
  bool project_follower_start = true;    ///< project robots 2.. onto the closed chain at t = 0
  double e_p = 0.01;                     ///< stop: ||f_1 - p_f|| < e_p  (eq. 78)
  double e_v = 0.01;                     ///< stop: ||qdot_i|| < e_v for every robot
  double time_limit_s = 120.0;           ///< motion time after which the plan is "not converged"
  double wall_time_limit_s = 60.0;       ///< compute time limit
  IntegratorMethod integrator = IntegratorMethod::kDormandPrince54;  ///< integration scheme
  double rel_tol = 1e-8;                 ///< integrator relative tolerance
  double abs_tol = 1e-10;                ///< integrator absolute tolerance
  double max_step_s = 0.05;              ///< largest integrator step
  double singular_condition = 1e12;      ///< cond(E) above which E counts as singular
  HessianFloor hessian_floor{0.05, 0.03, 2.0};
  SteeringSettings steering;
};

/// The stage after the generator that sets the timing along its path (docs/design.md, "Timing").
enum class TimingMode {
  kPaper,    ///< the generator's own timing, as in the paper
  kOptimal,  ///< the time-optimal timing of the generator's path under the torque and velocity limits (TOPP-RA)
};

/// How `timing: optimal` splits the torques of the over-actuated chain.
enum class TorqueSplit {
  kMinimumNorm,  ///< the paper's minimum-norm solution of eq. (14)
  kOptimized,    ///< any split that produces the motion, chosen inside each LP of the timing
};

struct TimingSettings {
  TimingMode mode = TimingMode::kPaper;
  TorqueSplit torque_split = TorqueSplit::kMinimumNorm;
  double grid_tolerance = 1e-4;          ///< largest deviation of the path from a grid chord (rad or m)
  int max_grid_points = 20000;
};

struct OutputSettings {
  double rate_hz = 100.0;
};

/// A whole scene: what `tandem plan SCENE` reads.
struct SceneModel {
  std::string name;
  std::string source_file;               ///< the YAML file it came from ("" if built in code)
  std::vector<RobotModel> robots;        ///< robot 0 is the leader in leader-follower mode
  ObjectModel object;
  std::vector<ObstacleSpec> obstacles;
  CollisionSettings collision;
  TaskModel task;
  GeneratorSettings generator;
  TimingSettings timing;
  OutputSettings output;

  int robot_count() const { return static_cast<int>(robots.size()); }
  /// Coordinates of all robots, stacked q = [q_1; q_2; ...].
  int coordinate_count() const { return coordinate_offset(robot_count()); }
  /// Controls of all robots, stacked u = [u_1; u_2; ...].
  int control_count() const { return control_offset(robot_count()); }
  /// Where robot i's coordinates start in the stacked q (i = robot_count(): their number).
  int coordinate_offset(int i) const {
    int n = 0;
    for (int k = 0; k < i; ++k) n += robots[k].coordinate_count();
    return n;
  }
  /// Where robot i's controls start in the stacked u (i = robot_count(): their number).
  int control_offset(int i) const {
    int n = 0;
    for (int k = 0; k < i; ++k) n += robots[k].control_count();
    return n;
  }
};

}  // namespace tandem
