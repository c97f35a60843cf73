# Test fixture (tests/generator/steering_test.cpp): scenes/geb079-route-doorway.yaml as it was
# before its formation was changed (docs/scenes.md, "The doorway"): the compact train, both
# robots facing the bar, which every motion along the train drives one of backward. Kept for the
# steering term's test bed, which measures the backed platform turning round.
#
# geb079-route-doorway: a compact formation turns from the corridor of the real OctoMap geb079.bt
# (meshes/maps/geb079.bt, see meshes/ATTRIBUTION.md) into the doorway at x = 17 m on its north side
# and carries its object into the room behind it (task.route.mode: auto).
#
# The doorway leaves 0.64-0.70 m at platform height. The paper's 1.69 m train does not fit into
# the room at all: no pose of its footprint with the object in x [16.3, 18.6], y [1.4, 4.4] is free
# (0 of the 0.05 m x 5 degree grid states; tests/route/bundled_routes_test.cpp keeps that case
# as a no_route test). This formation is chosen to fit: TurtleBot-sized platforms (0.24 m round
# hull, modelled as a cylinder), arms of 0.15 + 0.15 + 0.1 m at 0.3 m, a 0.6 m bar; footprint
# 1.9 m x 0.45 m with platform slack 0.06 m and arm slack 0.02 m (the paper formation's 0.15 and
# 0.05 scaled with the arm length). Joints (0, -+pi/4, +-pi/4) put each platform 0.7061 m along
# the train from the bar's centre and 0.1061 m to its south. Dynamics scaled to the size (masses
# about a twentieth of the paper's); gains as in the paper.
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
        - {length_m: 0.15, mass_kg: 0.15, com_m: 0.075, inertia_zz_kgm2: 0.15*0.15*0.15/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.11}, origin: {xyz_m: [0.075, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.1, mass_kg: 0.1, com_m: 0.05, inertia_zz_kgm2: 0.1*0.1*0.1/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.06}, origin: {xyz_m: [0.05, 0, 0], rpy_rad: [0, pi/2, 0]}}}
    grasp: {x_m: 0.3, y_m: 0, phi_rad: 0}
    initial: {x_m: 15.2061, y_m: 0.1939, theta_rad: pi, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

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
        - {length_m: 0.15, mass_kg: 0.15, com_m: 0.075, inertia_zz_kgm2: 0.15*0.15*0.15/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.11}, origin: {xyz_m: [0.075, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.1, mass_kg: 0.1, com_m: 0.05, inertia_zz_kgm2: 0.1*0.1*0.1/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.02, length_m: 0.06}, origin: {xyz_m: [0.05, 0, 0], rpy_rad: [0, pi/2, 0]}}}
    grasp: {x_m: 0.3, y_m: 0, phi_rad: pi}
    initial: {x_m: 13.7939, y_m: 0.1939, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, pi/4, -pi/4]}

object:
  name: bar
  mass_kg: 0.3
  inertia_zz_kgm2: 0.3*0.6*0.6/12
  plane_height_m: 0.3
  geometry:
    box: {size_m: [0.6, 0.04, 0.04]}

obstacles:
  - name: geb079
    octomap: {file: ../../meshes/maps/geb079.bt, z_range_m: [0.0, 3.0]}

collision:
  enabled: true
  delta_m: 0.03
  epsilon_m: 0.15
  rho_c: 5
  penalty: cubic

task:
  start: [14.5, 0.3, pi]
  start_tolerance_m: 0.01
  goal: [16.85, 2.5, -1.35]
  route:
    mode: auto
    footprint: {platform_slack_m: 0.06, arm_slack_m: 0.02}

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
