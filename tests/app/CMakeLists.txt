quadsim_add_test(app_tests
  bad_input_test.cc
  cli_parity_test.cc
  config_input_test.cc
  divergence_test.cc
  log_histogram_test.cc
  reliability_test.cc
  run_test.cc
  slurm_cluster_test.cc
  sweep_expr_test.cc
  sweep_test.cc
)
target_link_libraries(app_tests PRIVATE quadsim_app)
target_compile_definitions(app_tests PRIVATE QUADSIM_EXE="$<TARGET_FILE:quadsim>")
add_dependencies(app_tests quadsim)
