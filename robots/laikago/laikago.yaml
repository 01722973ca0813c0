# The project's Laikago: robot description beside laikago.urdf.
# Leg order is FR, FL, RR, RL; joints per leg are abduction, hip pitch, knee.
urdf: laikago.urdf
base_link: chassis
legs:
  FR: {joints: [FR_abduction, FR_hip, FR_knee], foot: FR_toe}
  FL: {joints: [FL_abduction, FL_hip, FL_knee], foot: FL_toe}
  RR: {joints: [RR_abduction, RR_hip, RR_knee], foot: RR_toe}
  RL: {joints: [RL_abduction, RL_hip, RL_knee], foot: RL_toe}
# Standing pose, URDF joint angles per leg (abduction, hip, knee), rad.
standing_pose_rad: [0.0, 0.07, -0.59]
# Joint limits applied by the simulator.
torque_limit_Nm: [100.0, 100.0, 100.0]
velocity_limit_rps: [100.0, 100.0, 100.0]
position_limits_rad: []   # [] takes the URDF's limits; else lower, upper for abduction, hip, knee
foot_radius_m: 0.03
contact:
  friction: 1.0
  stiffness_N_per_m: 30000.0
  damping_Ns_per_m: 1000.0
  spinning_friction: 0.0     # Bullet's torsional friction (N m per N); PyBullet's 0.1, even 0.005, kept a trotting Laikago from turning (docs/design/locomotion.md)
# Operating figures the robot model hands to the scenarios.
nominal:
  body_height_m: 0.42       # base origin above the ground while walking (the MPC's height command)
  drop_height_m: 0.486      # base origin above the ground at the start of a run: the toes 0.2 mm above it at the standing pose (0.48 put them 5.8 mm in)
  stand_kp_Nm_per_rad: [220.0, 220.0, 220.0]   # joint PD of the stand scenario, thesis Table 3.1
  stand_kd_Nms_per_rad: [1.0, 2.0, 2.0]
# The joint motors, for `actuators.model: motor` (sim/actuator.h; the ideal
# actuator keeps the limits above). Unitree's published Laikago joint figures
# (unitree_ros robots/laikago_description/xacro/const.xacro): abduction 18.954 N m
# and 27 rad/s, hip and knee 40 N m and 12.794 rad/s. A data sheet's two figures,
# read conservatively as the ends of the DC-motor line: stall torque = peak
# torque, no-load speed = top speed, the peak as the current limit. Unitree
# publishes no gearbox friction: the Coulomb 0.2 N m and viscous 0.01 N m s/rad
# are Cheetah-Software's Mini Cheetah figures (robot/include/MiniCheetah.h:
# _jointDryFriction, _jointDamping).
motor:
  stall_torque_Nm: [18.954, 40.0, 40.0]
  no_load_speed_rps: [27.0, 12.794, 12.794]
  torque_limit_Nm: [18.954, 40.0, 40.0]
  coulomb_friction_Nm: [0.2, 0.2, 0.2]
  viscous_friction_Nms_per_rad: [0.01, 0.01, 0.01]
