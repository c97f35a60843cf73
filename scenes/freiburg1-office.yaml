# freiburg1-office: the beam carried 1.2 m across a real office, the OctoMap freiburg1_360.bt
# (TUM RGB-D freiburg1_360, 2 cm voxels; meshes/maps/freiburg1_360.bt, see meshes/ATTRIBUTION.md),
# on the straight line from (-3.39, 1.13) to (-3.36, -0.10) while the beam turns by 0.42 rad.
#
# The robots, bodies, gains and penalty settings are those of geb079-corridor.yaml, untouched:
# the scene tests whether the corridor's settings carry over to another map. The map's floor is
# cut off at z = 0.12 m (the scan's floor voxels reach z = 0.1 m, so a band from 0 would make the
# floor an obstacle under the wheels). Start and goal are task 8 of the freiburg1_360 tasks of
# docs/robustness.md, drawn by `tandem sweep --free-space`; the formation is geb079-corridor's,
# turned to the start heading.
#
# What it shows: without penalties the leader's platform (leader-follower) drives into a mapped
# obstacle at (-2.26, -1.68), 0.22 m above the floor, at t = 2.71 s (distance 0, 919 samples
# below delta); with them it keeps 0.138 m. The centralized method's posture passes it 0.158 m
# clear without penalties and 0.156 m with them. Measured numbers and commands: docs/scenes.md.
format: tandem-scene/1
name: freiburg1-office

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
    initial: {x_m: -3.192360, y_m: -1.191186, theta_rad: 1.810292587, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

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
    initial: {x_m: -4.282877, y_m: 3.274799, theta_rad: -1.331300067, wheels_rad: [0, 0], joints_rad: [0, pi/4, -pi/4]}

object:
  name: beam
  mass_kg: 2
  inertia_zz_kgm2: 2*1.69*1.69/12
  plane_height_m: 0.5
  geometry:                                   # the Gazebo 2x4x48 (1.219 m, inches via <unit>) stretched to 1.69 m along x
    mesh: {file: ../meshes/objects/2x4x48.dae, scale: [1.69/1.2192, 1, 1]}

obstacles:
  - name: freiburg1_360
    octomap: {file: ../meshes/maps/freiburg1_360.bt, z_range_m: [0.12, 3.0]}   # the scan's floor voxels (up to z = 0.1 m) removed

collision:
  enabled: true
  delta_m: 0.04                               # the margin the penalties keep (they are soft: checked in clearance.json)
  epsilon_m: 0.2                              # the activation band and the weight of geb079-corridor.yaml, unchanged
  rho_c: 5
  penalty: cubic-c3
  fade_in_s: 2                                # the penalties enter over the first 2 s: a start within the band is not kicked (docs/design.md)

task:
  start: [-3.3941, 1.1256, 1.810293]
  start_tolerance_m: 0.01
  goal: [-3.3568, -0.0963, 1.387207]

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
