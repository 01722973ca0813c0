# Convex MPC stance controller: Eigen and Ipopt only (no Bullet).
add_library(quadsim_mpc
  srb_model.cc
  reference_trajectory.cc
  sparse_ldl.cc
  ipopt_qp.cc
  ipopt_options_memo.cc
  convex_mpc.cc
  async_mpc.cc
  cpu_affinity.cc
  mpc_benchmark.cc
)
target_link_libraries(quadsim_mpc
  PUBLIC quadsim_controllers Eigen3::Eigen Threads::Threads
  PRIVATE PkgConfig::IPOPT ${CMAKE_DL_LIBS})

