# Leg models: the thesis leg and the chain leg (any URDF's three-joint leg) behind one interface (Eigen only).
add_library(quadsim_legs
  leg_model.cc
  rigid_chain.cc
  thesis_leg.cc
  chain_leg.cc
)
target_link_libraries(quadsim_legs PUBLIC quadsim_controllers Eigen3::Eigen)
