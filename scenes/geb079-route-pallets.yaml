# geb079-route-pallets: the beam of geb079-corridor.yaml carried 10 m east along the corridor of the
# real OctoMap geb079.bt (Univ. Freiburg, building 079; meshes/maps/geb079.bt, see
# meshes/ATTRIBUTION.md) past two obstacles placed on alternate sides (task.route.mode: auto).
#
# Robots, bodies, gains and penalties are those of geb079-corridor.yaml: the paper's robots with
# PAL PMB2 hulls carrying the 1.69 m 2x4 beam, leader east facing the beam (heading pi), follower
# west; both arms at (0, -+pi/4, +-pi/4), so each platform is 2.2986 m along the train from the
# beam's centre and 0.3536 m south of it. Its route footprint is 5.4 m from disc to disc.
#
# Obstacles: a stack of goods (1.0 x 0.95 x 1.2 m box) against the north wall at x = 18.5 m, and a
# low pallet (1.0 x 0.9 x 0.15 m) against the south wall at x = 24.1 m. The straight line at
# y = 0.72 m runs into the stack; the route (docs/scenes.md) backs off, passes south of the stack
# and climbs north before the leader's platform reaches the pallet, over which the beam and the
# arms pass (2.5D footprint: the pallet only blocks the platforms).
format: tandem-scene/1
name: geb079-route-pallets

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
    initial: {x_m: 17.2986, y_m: 0.3664, theta_rad: pi, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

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
    initial: {x_m: 12.7014, y_m: 0.3664, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, pi/4, -pi/4]}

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
  - {name: stack, box: {size_m: [1.0, 0.95, 1.2]}, origin: {xyz_m: [18.5, 0.725, 0.6]}}
  - {name: pallet, box: {size_m: [1.0, 0.9, 0.15]}, origin: {xyz_m: [24.1, -0.8, 0.075]}}

collision:
  enabled: true
  delta_m: 0.04                               # the margin the penalties keep (they are soft: checked in clearance.json)
  epsilon_m: 0.2                              # narrow band: the side walls and a low box near the end wall stay outside it;
                                              # epsilon 0.25 diverges and 0.5 ends in contact (0.3 converges; docs/scenes.md)
  rho_c: 5                                    # 3 and 8 converge too (clearance 0.123 / 0.148 m)
  penalty: cubic-c3

task:
  start: [15.0, 0.72, pi]
  start_tolerance_m: 0.01
  goal: [25.0, 0.72, pi]
  route:
    mode: auto

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  # The steering term on the second try of each route (retry): docs/design.md "Steering the
  # pushed platform"; the plan converges on route variant 1 with it.
  steering: {heading: 1, retry: true}
  project_follower_start: true
  # Four attempts and the exact clearance of the converged plan's 7055 samples: about 4.5 s of CPU
  # (docs/scenes.md; before the report culled its queries, 43 s, and 60 s of wall time on a loaded
  # machine stopped the report half way).
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
