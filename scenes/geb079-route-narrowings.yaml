# geb079-route-narrowings: the compact formation of geb079-route-doorway.yaml carried 17.5 m along
# the corridor of the real OctoMap geb079.bt (meshes/maps/geb079.bt, see meshes/ATTRIBUTION.md)
# past its narrowings (task.route.mode: auto): clutter on the north side at x = 1.5-2.4 m and
# 5.9-6.3 m, a cabinet on the south side at x = 3.1-3.9 m, and at x = 11.3-11.7 m a pillar that
# leaves 0.84 m to the clutter opposite. The straight line at y = 0.75 m runs into the north
# clutter; the route dips to y = -0.3 m and back.
#
# The paper's train cannot do this: its footprint (0.8 m of platform disc) does not pass the
# pillar (tests/route/bundled_routes_test.cpp), and west of the pillar it gets stuck at the
# cabinet with the north clutter opposite (its free region ends at x = 4.9 m: tandem's
# FreeRegions on a 0.05 m x 5 degree grid; still at 6.0 m with platform slack 0.05 m).
format: tandem-scene/1
name: geb079-route-narrowings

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
    initial: {x_m: -2.7939, y_m: 0.6439, theta_rad: pi, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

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
    initial: {x_m: -4.2061, y_m: 0.6439, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, pi/4, -pi/4]}

object:
  name: bar
  mass_kg: 0.3
  inertia_zz_kgm2: 0.3*0.6*0.6/12
  plane_height_m: 0.3
  geometry:
    box: {size_m: [0.6, 0.04, 0.04]}

obstacles:
  - name: geb079
    octomap: {file: ../meshes/maps/geb079.bt, z_range_m: [0.0, 3.0]}

collision:
  enabled: true
  delta_m: 0.03
  epsilon_m: 0.15
  rho_c: 5
  penalty: cubic-c3

task:
  start: [-3.5, 0.75, pi]
  start_tolerance_m: 0.01
  goal: [14.0, 0.75, pi]
  route:
    mode: auto
    # When the generator cannot track the free route, Reeds-Shepp routes too (the object moves
    # along its axis, turning radius 2 m, then 1 m and 1.5 m): docs/design.md "Routes along the object's axis".
    # Attempts after the first are screened at rel_tol 1e-5 (docs/robustness.md, "Cheaper route
    # attempts": the same screen outcome as at 1e-6 in all 353 screens of 23 slow tasks).
    planner: {reeds_shepp: retry, turning_radius_m: 2.0, retry_radii_m: [1.0, 1.5], screen_rel_tol: 1e-5}
    footprint: {platform_slack_m: 0.06, arm_slack_m: 0.02}

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  # The reach-limited steering term, on the second try of each route (retry): docs/design.md
  # "Steering the pushed platform"; without it every route the leader is driven back along ends
  # with its arm pinned.
  steering: {heading: 1, fade_in_s: 1, reach_rad: 0.8, backing_only: true, retry: true}
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
