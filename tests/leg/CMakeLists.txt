quadsim_add_test(leg_tests
  kinematics_test.cc
  dynamics_test.cc
  thesis_errata_test.cc
  urdf_test.cc
  shared_terms_test.cc
)
target_link_libraries(leg_tests PRIVATE quadsim_legs quadsim_swing)
