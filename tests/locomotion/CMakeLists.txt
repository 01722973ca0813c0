quadsim_add_test(locomotion_unit_tests
  gait_test.cc
  swing_trajectory_test.cc
)
target_link_libraries(locomotion_unit_tests PRIVATE quadsim_locomotion)

quadsim_add_test(locomotion_tests
  closed_loop_test.cc
  golden_trot_test.cc
)
target_link_libraries(locomotion_tests PRIVATE quadsim_app)
target_include_directories(locomotion_tests PRIVATE ${QUADSIM_SOURCE_DIR}/tests/golden)
