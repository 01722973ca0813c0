# Swing-leg experiment (thesis Sect. 3.2): reference and laws without Bullet;
# whole runs, golden log and bad input through the app.
quadsim_add_test(swing_tests
  reference_test.cc
  law_test.cc
)
target_link_libraries(swing_tests PRIVATE quadsim_swing)

if(QUADSIM_WITH_SIM)
  quadsim_add_test(swing_run_tests
    run_test.cc
    golden_test.cc
    bad_input_test.cc
  )
  target_link_libraries(swing_run_tests PRIVATE quadsim_app)
endif()
