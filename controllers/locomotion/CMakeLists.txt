# Locomotion: gait scheduling, swing trajectories and footholds, and the
# controller that joins the MPC (stance) and the proposed swing law (no Bullet).
add_library(quadsim_locomotion
  gait.cc
  contact_phase.cc
  swing_trajectory.cc
  locomotion_controller.cc
)
target_link_libraries(quadsim_locomotion PUBLIC quadsim_mpc quadsim_swing quadsim_legs quadsim_controllers Eigen3::Eigen)
