# The PyBullet Laikago (third-party, in ../shared) described for quadsim. Its
# joints are continuous, so the limits come from here (laikago_toes_limits.urdf).
urdf: ../../../shared/robots/laikago-pybullet/laikago_toes_zup.urdf
base_link: chassis
legs:
  FR: {joints: [FR_hip_motor_2_chassis_joint, FR_upper_leg_2_hip_motor_joint, FR_lower_leg_2_upper_leg_joint], foot: toeFR}
  FL: {joints: [FL_hip_motor_2_chassis_joint, FL_upper_leg_2_hip_motor_joint, FL_lower_leg_2_upper_leg_joint], foot: toeFL}
  RR: {joints: [RR_hip_motor_2_chassis_joint, RR_upper_leg_2_hip_motor_joint, RR_lower_leg_2_upper_leg_joint], foot: toeRR}
  RL: {joints: [RL_hip_motor_2_chassis_joint, RL_upper_leg_2_hip_motor_joint, RL_lower_leg_2_upper_leg_joint], foot: toeRL}
standing_pose_rad: [0.0, 0.07, -0.59]
torque_limit_Nm: [100.0, 100.0, 100.0]
velocity_limit_rps: [100.0, 100.0, 100.0]
position_limits_rad: [-0.873, 1.0472, -1.3, 3.4, -2.164, 0.0]
foot_radius_m: 0.03
leg_axis_tolerance: 1e-5   # PyBullet writes pi/2 as 1.57079: its leg axes are 6.3e-6 off +-x / +-y
contact:
  friction: 1.0
  stiffness_N_per_m: 30000.0
  damping_Ns_per_m: 1000.0
  spinning_friction: 0.0   # PyBullet's 0.1 kept the trot from turning (0.014 rad/s for 0.8 commanded; docs/design/locomotion.md)
nominal:
  body_height_m: 0.42       # base origin above the ground while walking (the MPC's height command)
  drop_height_m: 0.486      # base origin above the ground at the start of a run (0.48 put the toes 5.8 mm in)
  stand_kp_Nm_per_rad: [220.0, 220.0, 220.0]   # joint PD of the stand scenario
  stand_kd_Nms_per_rad: [1.0, 2.0, 2.0]
# The joint motors, for `actuators.model: motor`: the same Laikago as robots/laikago/laikago.yaml,
# whose section cites Unitree's figures (unitree_ros laikago_description const.xacro) and
# Cheetah-Software's Mini Cheetah friction.
motor:
  stall_torque_Nm: [18.954, 40.0, 40.0]
  no_load_speed_rps: [27.0, 12.794, 12.794]
  torque_limit_Nm: [18.954, 40.0, 40.0]
  coulomb_friction_Nm: [0.2, 0.2, 0.2]
  viscous_friction_Nms_per_rad: [0.01, 0.01, 0.01]
