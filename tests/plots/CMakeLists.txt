# The run plots (scripts/plot_locomotion.py, plot_swing_leg.py) are fit for a paper:
# SVG beside every PNG, units on every axis, legends off the data, events marked.
# Runs short trot, push and swing_leg runs; needs Debian's /usr/bin/python3 with matplotlib.
add_test(NAME plots_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.py $<TARGET_FILE:quadsim>
                                 ${QUADSIM_SOURCE_DIR})
set_tests_properties(plots_test PROPERTIES LABELS plots TIMEOUT 120)
