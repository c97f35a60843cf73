# Pajak 2018, "Real-Time Trajectory Generation Methods for Cooperating Mobile Manipulators
# Subject to State and Control Constraints", Sec. 7.1 (system) and Sec. 7.2 (case 1: no control
# constraints, leader-follower approach).
#
# Every value the paper states is copied as printed; every value it omits is marked
# "# our choice: ..." with the reason. Format: docs/scene-format.md.
# For the centralized run of Sec. 7.2 set generator.method: centralized (same gains).
format: tandem-scene/1
name: paper-case1

robots:
  # Both robots are identical (Sec. 7.1). Robot 0 is the leader.
  - name: leader
    platform:
      wheel_radius_m: 0.08                    # r
      half_axle_m: 0.2                        # a
      mass_kg: 20                             # m_p; our choice: read as the body without the two driving wheels (the paper says "total mass of the platform", i.e. possibly 20 including 2 x 0.2)
      com_x_m: 0                              # our choice: centre of mass on the wheel axle midpoint P
      inertia_zz_kgm2: 20*0.5/12             # our choice: uniform 0.5 m x 0.5 m slab, m (a^2 + b^2) / 12 = 20 (0.25 + 0.25) / 12 = 0.8333
      wheel:
        mass_kg: 0.2                          # m_w
        spin_inertia_kgm2: 0.2*0.08*0.08/2    # our choice: uniform disc, m r^2 / 2 = 0.00064
        yaw_inertia_kgm2: 0.2*0.08*0.08/4     # our choice: thin disc about a diameter, m r^2 / 4 = 0.00032
        viscous_friction_Nms: 0               # our choice: no friction (the paper models none)
      geometry:                               # our choice: a 0.5 x 0.5 x 0.3 m box standing on the ground
        box: {size_m: [0.5, 0.5, 0.3]}
        origin: {xyz_m: [0, 0, 0.15]}
    arm:
      base_offset_m: 0.3                      # l_0
      plane_height_m: 0.5                     # our choice: arm plane 0.5 m above the ground (geometry only)
      links:
        # Masses m_1..m_3 and lengths l_1..l_3 from Sec. 7.1; limits q_max = -q_min = [2pi/5, pi/3, pi/3].
        # our choice: links are uniform rods (com at l/2, inertia m l^2 / 12), without joint friction,
        # with a box of l x 0.06 x 0.06 m along the link.
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 2.5*0.5*0.5/12, limits_rad: [-2*pi/5, 2*pi/5],
           viscous_friction_Nms: 0, geometry: {box: {size_m: [0.5, 0.06, 0.06]}, origin: {xyz_m: [0.25, 0, 0]}}}
        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 2*0.5*0.5/12, limits_rad: [-pi/3, pi/3],
           viscous_friction_Nms: 0, geometry: {box: {size_m: [0.5, 0.06, 0.06]}, origin: {xyz_m: [0.25, 0, 0]}}}
        - {length_m: 0.3, mass_kg: 1, com_m: 0.15, inertia_zz_kgm2: 1*0.3*0.3/12, limits_rad: [-pi/3, pi/3],
           viscous_friction_Nms: 0, geometry: {box: {size_m: [0.3, 0.06, 0.06]}, origin: {xyz_m: [0.15, 0, 0]}}}
    grasp: {x_m: 1.69/2, y_m: 0, phi_rad: 0}  # x_O,1 = 1.69/2, y_O,1 = 0, phi_O,1 = 0
    initial:                                  # q_1(0) = [0, -1, 0, 0, 0, 0, pi/4, pi/4]
      x_m: 0
      y_m: -1
      theta_rad: 0
      wheels_rad: [0, 0]
      joints_rad: [0, pi/4, pi/4]

  - name: follower
    platform:
      wheel_radius_m: 0.08
      half_axle_m: 0.2
      mass_kg: 20                             # our choice: as for the leader (body without wheels)
      com_x_m: 0                              # our choice: as for the leader
      inertia_zz_kgm2: 20*0.5/12             # our choice: as for the leader
      wheel:
        mass_kg: 0.2
        spin_inertia_kgm2: 0.2*0.08*0.08/2    # our choice: as for the leader
        yaw_inertia_kgm2: 0.2*0.08*0.08/4     # our choice: as for the leader
        viscous_friction_Nms: 0               # our choice: as for the leader
      geometry:                               # our choice: as for the leader
        box: {size_m: [0.5, 0.5, 0.3]}
        origin: {xyz_m: [0, 0, 0.15]}
    arm:
      base_offset_m: 0.3
      plane_height_m: 0.5                     # our choice: as for the leader
      links:                                  # our choice (inertia, com, friction, geometry): as for the leader
        - {length_m: 0.5, mass_kg: 2.5, com_m: 0.25, inertia_zz_kgm2: 2.5*0.5*0.5/12, limits_rad: [-2*pi/5, 2*pi/5],
           viscous_friction_Nms: 0, geometry: {box: {size_m: [0.5, 0.06, 0.06]}, origin: {xyz_m: [0.25, 0, 0]}}}
        - {length_m: 0.5, mass_kg: 2, com_m: 0.25, inertia_zz_kgm2: 2*0.5*0.5/12, limits_rad: [-pi/3, pi/3],
           viscous_friction_Nms: 0, geometry: {box: {size_m: [0.5, 0.06, 0.06]}, origin: {xyz_m: [0.25, 0, 0]}}}
        - {length_m: 0.3, mass_kg: 1, com_m: 0.15, inertia_zz_kgm2: 1*0.3*0.3/12, limits_rad: [-pi/3, pi/3],
           viscous_friction_Nms: 0, geometry: {box: {size_m: [0.3, 0.06, 0.06]}, origin: {xyz_m: [0.15, 0, 0]}}}
    grasp: {x_m: 1.69/2, y_m: 0, phi_rad: pi} # x_O,2 = 1.69/2, y_O,2 = 0, phi_O,2 = pi
    initial:                                  # q_2(0) = [0, 2, 0, 0, 0, 0, -pi/4, -pi/4]
      x_m: 0
      y_m: 2
      theta_rad: 0
      wheels_rad: [0, 0]
      joints_rad: [0, -pi/4, -pi/4]

object:                                       # the uniform 2 kg beam, 1.69 m long
  name: beam
  mass_kg: 2
  inertia_zz_kgm2: 2*1.69*1.69/12             # our choice: uniform thin rod about its centre O, m L^2 / 12 = 0.47602
  plane_height_m: 0.5                         # our choice: held in the arm plane, 0.5 m above the ground (geometry only)
  geometry:                                   # our choice: a 1.69 x 0.08 x 0.08 m box centred on O, along O's x axis
    box: {size_m: [1.69, 0.08, 0.08]}

# The paper's example has no obstacles.
collision:
  enabled: false                              # our choice: off for the reproduction (the paper's example reports no collision terms); the values below apply when it is switched on
  delta_m: 0.05                               # our choice: safety margin delta, 5 cm
  epsilon_m: 0.10                             # our choice: activation threshold epsilon, 10 cm
  rho_c: 100                                  # our choice: penalty strength rho_c
  penalty: quadratic                          # the paper's rho_c (psi - epsilon)^2

task:
  start: [1.15, 0.5, pi/2]                    # p_0, checked against the start configuration
  start_tolerance_m: 0.01                     # our choice: the paper rounds p_0 (the printed q(0) give it to a few mm)
  goal: [4.0, 2.0, -pi/2]                     # p_f

generator:
  method: leader-follower                     # Sec. 4 (set "centralized" for Sec. 5)
  gains:                                      # Sec. 7.2: Lambda_L^I = I, Lambda_V^I = 2.1 Lambda_L^I, Lambda_L^II = I
    mode: constant
    lambda_L: 1.0
    lambda_V_ratio: 2.1
    lambda_II: 1.0
    reading: literal
    follower_lambda_L: 1.0                    # Lambda_L,2^I = I (the paper gives the same gains for i = 1, 2)
  sigma: 0.01                                 # our choice: I~ = 1 / (sigma + w); small against w at the start
  rho_m: 0.01                                 # our choice: joint-limit penalty rho_m / psi, weak away from the limits
  manipulability: full                        # eq. (22) with the full Jacobian, as printed
  free_joints: [1, 2]                         # our choice: F = (q2, q3), the split that converges (docs/design.md, "The Jacobian split")
  project_follower_start: true                # our choice: the printed q(0) leave a 2.9 mm closed-chain residual
  stop:
    e_p: 0.01                                 # Sec. 7.1, eq. (78)
    e_v: 0.01                                 # Sec. 7.1, eq. (78)
    time_limit_s: 120                         # our choice: ten times the reported T = 11.31 s
    wall_time_limit_s: 60                     # our choice
  integrator:                                 # our choice: Dormand-Prince tolerances and safeguards
    rel_tol: 1e-8
    abs_tol: 1e-10
    max_step_s: 0.2                           # the same accuracy as 0.05 with 29% fewer right-hand sides (docs/PERFORMANCE.md)
    singular_condition: 1e12

output:
  rate_hz: 100                                # our choice: resampling rate of the written trajectory
