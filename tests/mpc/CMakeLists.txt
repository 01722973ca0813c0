quadsim_add_test(mpc_tests
  srb_model_test.cc
  convex_mpc_test.cc
  fallback_test.cc
  async_mpc_test.cc
  benchmark_test.cc
  sparse_ldl_test.cc
  solver_reuse_test.cc
  option_memory_test.cc
  warm_start_test.cc
  mpc_test_problems.cc
)
target_link_libraries(mpc_tests PRIVATE quadsim_mpc PkgConfig::IPOPT)
