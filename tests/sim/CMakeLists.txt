quadsim_add_test(sim_tests
  urdf_test.cc
  urdf_hostile_test.cc
  standing_test.cc
  leg_crosscheck_test.cc
  a1_leg_crosscheck_test.cc
  terrain_test.cc
  restore_test.cc
  state_read_test.cc
)
target_link_libraries(sim_tests PRIVATE quadsim_app quadsim_legs)
