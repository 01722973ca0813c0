quadsim_add_test(mpc_tests
  test_srb_model.cc
  test_convex_mpc.cc
  test_fallback.cc
  test_async_mpc.cc
  test_benchmark.cc
  test_sparse_ldl.cc
  mpc_test_problems.cc
)
target_link_libraries(mpc_tests PRIVATE quadsim_mpc)
