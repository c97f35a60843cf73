# geb079-route-doorway: two small robots carry a bar from the corridor of the real OctoMap
# geb079.bt (meshes/maps/geb079.bt, see meshes/ATTRIBUTION.md) through the doorway at x = 17 m on
# its north side into the room behind it (task.route.mode: auto).
#
# The doorway leaves 0.64 m at platform height (x 16.68-17.32 m at its frame). The paper's 1.69 m
# train does not fit into the room at all: no pose of its footprint with the object in
# x [16.3, 18.6], y [1.4, 4.4] is free (tests/route/bundled_routes_test.cpp keeps that case as a
# no_route test). Nor does a compact train whose robots face the bar (this scene before, kept in
# tests/data/compact-train-doorway.yaml): every motion along a train drives one of its robots
# backward, and that platform turns round within half a metre (docs/design.md, "The pushed
# platform turns around"). This formation drives forward: both robots stand on the bar's right,
# one behind the other, facing along it (heading = the object's phi), and each arm reaches left
# to the bar (joints (0, 0.7, pi/2 - 0.7): the gripper across the bar, 0.197 m left of the
# arm's base). TurtleBot-sized platforms (0.24 m round hull, a cylinder), arms of 0.15 + 0.15 +
# 0.1 m at 0.3 m (joints 2 and 3 within +-pi/2), an 0.8 m bar gripped 0.3 m either side of its
# centre; footprint 1.22 m x 0.41 m with platform slack 0.02 m and arm slack 0.02 m (its route
# keeps 0.051 m of footprint clearance; with the train's 0.06 m, 0.030 m). Dynamics scaled to
# the size (masses about a twentieth of the paper's); gains as in the paper.
#
# Penalty band epsilon 0.05 m: link 2 of each arm stays 0.07 m from the bar by the grasp's
# geometry, and with the band of 0.15 m it and the arms' self pairs sat in the band for the whole
# motion (62572 steps, the 60 s compute limit after 18 s of motion). rho_m 0.1 (10x the paper's
# joint-limit term): with 0.01 the centralized follower stretched its arm (q2 to 1.21 rad) in the
# first 7 s and its platform, 0.14 m farther out, touched the door frame at 65.7 s. Measured in
# docs/scenes.md.
format: tandem-scene/1
name: geb079-route-doorway

robots:
  - name: leader
    platform:
      wheel_radius_m: 0.035
      half_axle_m: 0.08
      mass_kg: 1.0
      com_x_m: 0
      inertia_zz_kgm2: 0.0096
      wheel: {mass_kg: 0.05, spin_inertia_kgm2: 0.05*0.035*0.035/2, yaw_inertia_kgm2: 0.05*0.035*0.035/4, viscous_friction_Nms: 0}
      geometry:
        cylinder: {radius_m: 0.12, length_m: 0.18}
        origin: {xyz_m: [0, 0, 0.09]}
    arm:
      base_offset_m: 0.05
      plane_height_m: 0.3
      links:
        - {length_m: 0.15, mass_kg: 0.2, com_m: 0.075, inertia_zz_kgm2: 0.2*0.15*0.15/12, limits_rad: [-2*pi/5, 2*pi/5],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.11}, origin: {xyz_m: [0.075, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.15, mass_kg: 0.15, com_m: 0.075, inertia_zz_kgm2: 0.15*0.15*0.15/12, limits_rad: [-pi/2, pi/2],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.11}, origin: {xyz_m: [0.075, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.1, mass_kg: 0.1, com_m: 0.05, inertia_zz_kgm2: 0.1*0.1*0.1/12, limits_rad: [-pi/2, pi/2],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.06}, origin: {xyz_m: [0.05, 0, 0], rpy_rad: [0, pi/2, 0]}}}
    grasp: {x_m: 0, y_m: 0.3, phi_rad: -pi/2}
    initial: {x_m: 14.485274, y_m: -0.596633, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, 0.7, 0.870796327]}

  - name: follower
    platform:
      wheel_radius_m: 0.035
      half_axle_m: 0.08
      mass_kg: 1.0
      com_x_m: 0
      inertia_zz_kgm2: 0.0096
      wheel: {mass_kg: 0.05, spin_inertia_kgm2: 0.05*0.035*0.035/2, yaw_inertia_kgm2: 0.05*0.035*0.035/4, viscous_friction_Nms: 0}
      geometry:
        cylinder: {radius_m: 0.12, length_m: 0.18}
        origin: {xyz_m: [0, 0, 0.09]}
    arm:
      base_offset_m: 0.05
      plane_height_m: 0.3
      links:
        - {length_m: 0.15, mass_kg: 0.2, com_m: 0.075, inertia_zz_kgm2: 0.2*0.15*0.15/12, limits_rad: [-2*pi/5, 2*pi/5],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.11}, origin: {xyz_m: [0.075, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.15, mass_kg: 0.15, com_m: 0.075, inertia_zz_kgm2: 0.15*0.15*0.15/12, limits_rad: [-pi/2, pi/2],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.11}, origin: {xyz_m: [0.075, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.1, mass_kg: 0.1, com_m: 0.05, inertia_zz_kgm2: 0.1*0.1*0.1/12, limits_rad: [-pi/2, pi/2],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.06}, origin: {xyz_m: [0.05, 0, 0], rpy_rad: [0, pi/2, 0]}}}
    grasp: {x_m: 0, y_m: -0.3, phi_rad: -pi/2}
    initial: {x_m: 13.885274, y_m: -0.596633, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, 0.7, 0.870796327]}

object:
  name: bar
  mass_kg: 0.3
  inertia_zz_kgm2: 0.3*0.8*0.8/12
  plane_height_m: 0.3
  geometry:
    box: {size_m: [0.8, 0.04, 0.04]}

obstacles:
  - name: geb079
    octomap: {file: ../meshes/maps/geb079.bt, z_range_m: [0.0, 3.0]}

collision:
  enabled: true
  delta_m: 0.03
  epsilon_m: 0.05
  rho_c: 5
  penalty: cubic-c3

task:
  start: [14.5, -0.4, 0]
  start_tolerance_m: 0.01
  goal: [16.83, 3.0, pi/2]
  route:
    mode: auto
    footprint: {platform_slack_m: 0.02, arm_slack_m: 0.02}

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.1
  manipulability: full
  free_joints: [1, 2]
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
