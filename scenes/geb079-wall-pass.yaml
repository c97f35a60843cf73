# geb079-wall-pass: the beam carried 3.8 m west along the real building corridor of the OctoMap
# geb079.bt (Univ. Freiburg, building 079; meshes/maps/geb079.bt, see meshes/ATTRIBUTION.md), on
# the straight line from (23.63, 0.18) to (19.83, 0.33), close to the corridor's north wall.
#
# The robots, bodies, gains and penalty settings are those of geb079-corridor.yaml; the formation
# is that scene's, turned by pi about the beam (the leader now leads west: heading -0.012 rad,
# facing the beam, driving backwards). Start and goal are task 79 of the 100 geb079 tasks of
# docs/robustness.md, drawn by `tandem sweep --free-space` (start, goal and the formation's
# straight path clear of the map).
#
# What it shows: penalties doing the work on a map nobody tuned them for. Without penalties the
# leader's platform drives into the north wall (y = 1.2 m) at x = 18.5 m (distance 0, about 1000
# of the 100 Hz samples below delta) with either method; with them it holds 0.146 m
# (leader-follower) / 0.132 m (centralized) off the wall. Measured numbers and commands:
# docs/scenes.md.
format: tandem-scene/1
name: geb079-wall-pass

robots:
  - name: leader
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      com_x_m: 0
      inertia_zz_kgm2: 20*0.5/12
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.2*0.08*0.08/2, yaw_inertia_kgm2: 0.2*0.08*0.08/4, viscous_friction_Nms: 0}
      geometry:                               # PAL PMB2 collision hull (0.50 m round, z[-0.0735, 0.2015] in the file), lifted onto the ground
        mesh: {file: ../meshes/pmb2/base_collision.stl}
        origin: {xyz_m: [0, 0, 0.0735]}
        proxy: sphere
    arm:
      base_offset_m: 0.3
      plane_height_m: 0.5
      links:                                  # capsules of radius 3 cm along each link (FCL capsule axis = z, turned onto x)
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 2.5*0.5*0.5/12, limits_rad: [-2*pi/5, 2*pi/5],
           geometry: {capsule: {radius_m: 0.03, length_m: 0.44}, origin: {xyz_m: [0.25, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 2*0.5*0.5/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.03, length_m: 0.44}, origin: {xyz_m: [0.25, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.3, mass_kg: 1, com_m: 0.15, inertia_zz_kgm2: 1*0.3*0.3/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.03, length_m: 0.24}, origin: {xyz_m: [0.15, 0, 0], rpy_rad: [0, pi/2, 0]}}}
    grasp: {x_m: 1.69/2, y_m: 0, phi_rad: 0}
    initial: {x_m: 21.336652, y_m: 0.563063, theta_rad: -0.011813571, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

  - name: follower
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      com_x_m: 0
      inertia_zz_kgm2: 20*0.5/12
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.2*0.08*0.08/2, yaw_inertia_kgm2: 0.2*0.08*0.08/4, viscous_friction_Nms: 0}
      geometry:
        mesh: {file: ../meshes/pmb2/base_collision.stl}
        origin: {xyz_m: [0, 0, 0.0735]}
        proxy: sphere
    arm:
      base_offset_m: 0.3
      plane_height_m: 0.5
      links:
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 2.5*0.5*0.5/12, limits_rad: [-2*pi/5, 2*pi/5],
           geometry: {capsule: {radius_m: 0.03, length_m: 0.44}, origin: {xyz_m: [0.25, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 2*0.5*0.5/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.03, length_m: 0.44}, origin: {xyz_m: [0.25, 0, 0], rpy_rad: [0, pi/2, 0]}}}
        - {length_m: 0.3, mass_kg: 1, com_m: 0.15, inertia_zz_kgm2: 1*0.3*0.3/12, limits_rad: [-pi/3, pi/3],
           geometry: {capsule: {radius_m: 0.03, length_m: 0.24}, origin: {xyz_m: [0.15, 0, 0], rpy_rad: [0, pi/2, 0]}}}
    grasp: {x_m: 1.69/2, y_m: 0, phi_rad: pi}
    initial: {x_m: 25.933531, y_m: 0.508755, theta_rad: -3.153406224, wheels_rad: [0, 0], joints_rad: [0, pi/4, -pi/4]}

object:
  name: beam
  mass_kg: 2
  inertia_zz_kgm2: 2*1.69*1.69/12
  plane_height_m: 0.5
  geometry:                                   # the Gazebo 2x4x48 (1.219 m, inches via <unit>) stretched to 1.69 m along x
    mesh: {file: ../meshes/objects/2x4x48.dae, scale: [1.69/1.2192, 1, 1]}

obstacles:
  - name: geb079
    octomap: {file: ../meshes/maps/geb079.bt, z_range_m: [0.0, 3.0]}   # the floor removed, walls kept up to the ceiling

collision:
  enabled: true
  delta_m: 0.04                               # the margin the penalties keep (they are soft: checked in clearance.json)
  epsilon_m: 0.2                              # the activation band and the weight of geb079-corridor.yaml, unchanged
  rho_c: 5
  penalty: cubic-c3
  fade_in_s: 2                                # the penalties enter over the first 2 s: a start within the band is not kicked (docs/design.md)

task:
  start: [23.6309, 0.1824, -0.011814]
  start_tolerance_m: 0.01
  goal: [19.8256, 0.3336, 0.019658]

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
