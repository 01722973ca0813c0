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

# The dense LDL^T kernel (sparse_ldl.h) and H x (ipopt_qp.h dense_times) must
# give the same bits in their baseline and AVX2 builds: no fused multiply-adds,
# even where a target has them.
set_source_files_properties(sparse_ldl.cc ipopt_qp.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
