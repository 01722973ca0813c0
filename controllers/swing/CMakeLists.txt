# Swing-leg control: circular foot reference, the thesis's two swing laws, an
# RK4 plant of a LegModel (Eigen and quadsim_legs only, never Bullet).
add_library(quadsim_swing
  circle_reference.cc
  swing_controller.cc
  analytic_leg_plant.cc
)
target_link_libraries(quadsim_swing PUBLIC quadsim_legs Eigen3::Eigen)
