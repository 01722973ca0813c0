# Gait, swing trajectory and contact state machine: no Bullet.
quadsim_add_test(locomotion_unit_tests
  gait_test.cc
  swing_trajectory_test.cc
  contact_phase_test.cc
)
target_link_libraries(locomotion_unit_tests PRIVATE quadsim_locomotion)

# Closed-loop runs through the app and the Bullet simulator.
if(QUADSIM_WITH_SIM)
  quadsim_add_test(locomotion_tests
    closed_loop_test.cc
    golden_trot_test.cc
    mpc_bench_problems_test.cc
    robots_test.cc
    terrain_walk_test.cc
  )
  target_link_libraries(locomotion_tests PRIVATE quadsim_app)
  target_include_directories(locomotion_tests PRIVATE ${QUADSIM_SOURCE_DIR}/tests/golden)
endif()
