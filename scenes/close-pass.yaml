# close-pass: the two robots pass close to each other. They hold the beam side by side from the
# south (grasps 0.5 m either side of its centre, arms pointing north) and turn it by 90 degrees
# in place, counter-clockwise. The leader (west end) must swing south into the place where the
# follower stands, so its arm sweeps over the follower's platform while the follower backs out.
#
# Robots, gains and dynamics of paper-case1.yaml (Pajak 2018, Sec. 7.2, case 1); bodies of
# paper-meshes.yaml, except that the platforms are the PMB2 hull stretched to 0.454 m tall
# (scale 1.65 in z: a base with a torso cover), so that an arm at 0.5 m cannot pass over the
# other base (link capsules reach down to 0.47 m).
#
# What it shows: without penalties the leader's second link passes 0.016 m above the follower's
# platform (891 of the 100 Hz samples below delta); with them the follower backs further out and
# the gap stays at least 0.116 m. Measured numbers, commands and sensitivity: docs/scenes.md.
#
# Platform starts: the grippers at (-+0.5, 0) minus the arm at joints (0, -pi/4, pi/4) with heading
# pi/2: 1.4536 m south and 0.3536 m west of each gripper.
format: tandem-scene/1
name: close-pass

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
        mesh: {file: ../meshes/pmb2/base_collision.stl, scale: [1, 1, 1.65]}   # 0.50 m round, 0.454 m tall
        origin: {xyz_m: [0, 0, 0.0735*1.65]}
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
    grasp: {x_m: 0, y_m: -0.5, phi_rad: -pi/2}
    initial: {x_m: -0.8536, y_m: -1.4536, theta_rad: pi/2, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

  - name: follower
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20
      com_x_m: 0
      inertia_zz_kgm2: 20*0.5/12
      wheel: {mass_kg: 0.2, spin_inertia_kgm2: 0.2*0.08*0.08/2, yaw_inertia_kgm2: 0.2*0.08*0.08/4, viscous_friction_Nms: 0}
      geometry:
        mesh: {file: ../meshes/pmb2/base_collision.stl, scale: [1, 1, 1.65]}   # 0.50 m round, 0.454 m tall
        origin: {xyz_m: [0, 0, 0.0735*1.65]}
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
    grasp: {x_m: 0, y_m: 0.5, phi_rad: -pi/2}
    initial: {x_m: 0.1464, y_m: -1.4536, theta_rad: pi/2, wheels_rad: [0, 0], joints_rad: [0, -pi/4, pi/4]}

object:
  name: beam
  mass_kg: 2
  inertia_zz_kgm2: 2*1.69*1.69/12
  plane_height_m: 0.5
  geometry:                                   # the Gazebo 2x4x48 (1.219 m, inches via <unit>) stretched to 1.69 m along x
    mesh: {file: ../meshes/objects/2x4x48.dae, scale: [1.69/1.2192, 1, 1]}

collision:
  enabled: true
  delta_m: 0.04                               # the margin the penalties keep (they are soft: checked in clearance.json)
  epsilon_m: 0.08                             # narrow band: the 14 settings tried with rho_c 2-20, epsilon 0.05-0.12 converge (docs/scenes.md);
  rho_c: 5                                    # wider bands or stronger penalties jerk the follower's platform (wheel torque peaks 20-5000 N m)
  penalty: cubic-c3

task:
  start: [0, 0, 0]
  start_tolerance_m: 0.01
  goal: [0, 0, pi/2]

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
  integrator: {rel_tol: 1e-6, abs_tol: 1e-8}
  project_follower_start: true
  stop: {e_p: 0.01, e_v: 0.01, time_limit_s: 120, wall_time_limit_s: 60}
