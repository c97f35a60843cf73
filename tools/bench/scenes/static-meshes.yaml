# static-meshes: a benchmark scene for issue 12 (a scene with static meshed obstacles and penalties
# on), not a bundled scene: scenes/paper-meshes.yaml with its column replaced by three static
# meshes, the 2x4 beam stood upright as a post where the column was, the Husky chassis parked
# behind the leader's start and the PMB2 hull as a stool beside the follower's goal (meshes and
# their licences: meshes/ATTRIBUTION.md). Robots, task, gains and penalties are paper-meshes'.
# Plan it as it is (`collision.static_distance: exact`) and with `static_distance: field` added
# to `collision`; figures and commands: docs/PERFORMANCE.md, "Static distance field".
format: tandem-scene/1
name: static-meshes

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
        mesh: {file: ../../../meshes/pmb2/base_collision.stl}
        origin: {xyz_m: [0, 0, 0.0735]}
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
    initial: {x_m: 0, y_m: -1, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, pi/4, pi/4]}

  - name: follower
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      com_x_m: 0
      inertia_zz_kgm2: 20*0.5/12
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.2*0.08*0.08/2, yaw_inertia_kgm2: 0.2*0.08*0.08/4, viscous_friction_Nms: 0}
      geometry:
        mesh: {file: ../../../meshes/pmb2/base_collision.stl}
        origin: {xyz_m: [0, 0, 0.0735]}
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
    initial: {x_m: 0, y_m: 2, theta_rad: 0, wheels_rad: [0, 0], joints_rad: [0, -pi/4, -pi/4]}

object:
  name: beam
  mass_kg: 2
  inertia_zz_kgm2: 2*1.69*1.69/12
  plane_height_m: 0.5
  geometry:                                   # the Gazebo 2x4x48 (1.219 m, inches via <unit>) stretched to 1.69 m along x
    mesh: {file: ../../../meshes/objects/2x4x48.dae, scale: [1.69/1.2192, 1, 1]}

obstacles:
  - name: column                              # the 2x4 beam mesh stood upright as a post, where paper-meshes has its column
    mesh: {file: ../../../meshes/objects/2x4x48.dae}
    origin: {xyz_m: [3.96, 3.46, 0.61], rpy_rad: [0, pi/2, 0]}
  - name: cart                                # the Husky chassis mesh parked beside the route
    mesh: {file: ../../../meshes/husky/base_link.stl}
    origin: {xyz_m: [-0.2, -1.95, 0.0]}
  - name: stool                               # the PMB2 hull as a low stool
    mesh: {file: ../../../meshes/pmb2/base_collision.stl}
    origin: {xyz_m: [5.55, 0.45, 0.0735]}

collision:
  enabled: true
  delta_m: 0.04                               # the margin the penalties keep (they are soft: checked in clearance.json)
  epsilon_m: 0.5                              # wide activation band, weak C2 penalty: rho_c 60 (quadratic) or 40 (cubic) at epsilon 0.3 diverge (docs/design.md)
  rho_c: 20
  penalty: cubic-c3

task:
  start: [1.15, 0.5, pi/2]
  start_tolerance_m: 0.01
  goal: [4.0, 2.0, -pi/2]

generator:
  method: leader-follower
  gains: {mode: constant, lambda_L: 1.0, lambda_V_ratio: 2.1, lambda_II: 1.0, reading: literal, follower_lambda_L: 1.0}
  sigma: 0.01
  rho_m: 0.01
  manipulability: full
  free_joints: [1, 2]
  # Error control looser than the default (1e-8 / 1e-10): the capsule-mesh and link-cylinder
  # distances come from GJK, accurate to ~5e-5 m, and the default tolerances chase that noise
  # (45 700 right-hand sides, 8.6 s). Here: 5 500, 1.3 s; clearance 0.066649 m against
  # 0.066663 m, T 13.5614 s against 13.5617 s (docs/scenes.md).
  # Steps up to 0.2 s, as paper-case1 and paper-case2 (the default 0.05 s caps the steps where
  # the tolerance would allow longer ones): 2911 -> 2191 right-hand sides here, 4213 -> 3595 in
  # tools/bench/scenes/static-meshes.yaml, the same clearance verdict (docs/PERFORMANCE.md, "The
  # bundled meshed scenes, third round").
  integrator: {rel_tol: 1e-6, abs_tol: 1e-8, max_step_s: 0.2}
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
