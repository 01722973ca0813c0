quadsim_add_test(app_tests
  bad_input_test.cc
  cli_parity_test.cc
  cli_words_test.cc
  config_input_test.cc
  csv_log_test.cc
  divergence_test.cc
  loop_test.cc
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
# The malloc the executable's figures are measured with (app/CMakeLists.txt links tcmalloc into it).
if(QUADSIM_TCMALLOC AND NOT QUADSIM_SANITIZE)
  target_compile_definitions(app_tests PRIVATE QUADSIM_EXE_TCMALLOC=1)
else()
  target_compile_definitions(app_tests PRIVATE QUADSIM_EXE_TCMALLOC=0)
endif()

# Per-segment figures of a locomotion run (app/scenarios/segment_stats.h): its own binary, Bullet runs included.
quadsim_add_test(segment_tests segment_stats_test.cc)
target_link_libraries(segment_tests PRIVATE quadsim_app)
target_compile_definitions(segment_tests PRIVATE QUADSIM_EXE="$<TARGET_FILE:quadsim>")
add_dependencies(segment_tests quadsim)

# The single-leg figure's axes (app/scenarios/render_tools.h with_xz_axes_cm).
quadsim_add_test(figure_axes_tests figure_axes_test.cc)
target_link_libraries(figure_axes_tests PRIVATE quadsim_app)

# quadsim::Simulation through its public headers only (include/quadsim/).
quadsim_add_test(simulation_tests simulation_test.cc)
target_link_libraries(simulation_tests PRIVATE quadsim_app)

# The sensors, the kalman estimator and the plant's sensing side (app/plant/sensors.h, app/plant/state_estimator.h), closed-loop runs included.
quadsim_add_test(sensing_tests sensing_test.cc)
target_link_libraries(sensing_tests PRIVATE quadsim_app)
target_include_directories(sensing_tests PRIVATE ${QUADSIM_SOURCE_DIR}/tests/locomotion ${QUADSIM_SOURCE_DIR}/tests/golden)

# The actuators and the joint faults (issue 26): the motor model, the command delay, the faults in the plant and in whole runs.
quadsim_add_test(actuator_tests actuator_test.cc actuation_run_test.cc)
target_link_libraries(actuator_tests PRIVATE quadsim_app)

# The generated reference (issue 24.2): docs/reference/*.md against `quadsim schema`, and every key's meaning.
quadsim_add_test(reference_tests reference_test.cc)
target_link_libraries(reference_tests PRIVATE quadsim_schema_doc yaml-cpp)
target_compile_definitions(reference_tests PRIVATE QUADSIM_EXE="$<TARGET_FILE:quadsim>")
add_dependencies(reference_tests quadsim)

# What is on disk before summary.json (fsync interposed, so a binary of its own).
quadsim_add_test(durability_tests durability_test.cc)
target_link_libraries(durability_tests PRIVATE quadsim_app ${CMAKE_DL_LIBS})
