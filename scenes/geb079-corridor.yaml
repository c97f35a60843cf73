# geb079-corridor: the beam carried to the east end of a real building corridor, the OctoMap
# geb079.bt (Univ. Freiburg, building 079; meshes/maps/geb079.bt, see meshes/ATTRIBUTION.md).
#
# The robots, gains and dynamics are those of paper-case1.yaml (Pajak 2018, Sec. 7.2, case 1), the
# bodies those of paper-meshes.yaml. The train runs along the corridor (+x): follower, beam,
# leader; the leader faces the beam (heading pi) and drives backwards towards the corridor's end
# wall (x = 27.84 m).
#
# What it shows: the direct route is blocked. Without penalties the leader's platform comes within
# delta of the end wall (leader-follower) or drives into it (centralized); with them it stops short
# of the wall and its arm stretches to carry the beam to the goal, with either method. The beam's
# own path is the task's straight line either way. Measured numbers and commands: docs/scenes.md
# (also why the goal is 25.35 m: 0.1 m further east, the centralized plan ends in contact).
#
# Map handling: z_range_m drops the mapped floor (voxel centres below z = 0 in the map frame;
# the floor's voxels end at z = 0, where the robots stand). The platforms use the bounding
# sphere of the round PMB2 hull as their map proxy (`proxy: sphere`): a box proxy faces the flat
# end wall face to face, its nearest point jumps between the corners as the heading wavers, and
# the penalty fails (measured without the two proxy lines: the leader touches the wall at 6.27 s).
# Platform starts: the beam's end (23.5 -+ 0.845, 0.65) minus the arm at joints (0, -+pi/4, +-pi/4),
# which reaches 0.3 + 0.5 + 0.5 cos(pi/4) + 0.3 = 1.4536 m along the heading and 0.3536 m aside.
format: tandem-scene/1
name: geb079-corridor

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
    initial: {x_m: 25.7986, y_m: 0.2964, theta_rad: pi, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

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
    initial: {x_m: 21.2014, y_m: 0.2964, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, pi/4, -pi/4]}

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
  epsilon_m: 0.2                              # narrow band: the side walls and a low box near the end wall stay outside it;
                                              # epsilon 0.25 diverges and 0.5 ends in contact (0.3 converges; docs/scenes.md)
  rho_c: 5                                    # 3 and 8 converge too (clearance 0.123 / 0.148 m)
  penalty: cubic-c3
  fade_in_s: 2                                # the penalties enter over the first 2 s: a start within the band is not kicked (docs/design.md)

task:
  start: [23.5, 0.65, pi]
  start_tolerance_m: 0.01
  goal: [25.35, 0.65, pi]

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
