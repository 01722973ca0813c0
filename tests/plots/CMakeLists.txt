# The run plots (scripts/plot_locomotion.py, plot_swing_leg.py) are fit for a paper:
# SVG beside every PNG, units on every axis, legends off the data, events marked.
# Runs short trot, push and swing_leg runs; needs Debian's /usr/bin/python3 with matplotlib.
add_test(NAME plots_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.py $<TARGET_FILE:quadsim>
                                 ${QUADSIM_SOURCE_DIR})
set_tests_properties(plots_test PROPERTIES LABELS plots TIMEOUT 120)

# The measured figures of docs/*.md (the guide among them) are what docs/figures/figures.json holds, dated,
# and a rerun of the cheap deterministic ones repeats them (scripts/regenerate_figures.py writes both).
foreach(mode_name IN ITEMS "blocks;figures_docs_blocks_match_figures_json"
                           "rerun;figures_a1_and_tracking_rerun_match_the_docs"
                           "push;figures_push_limit_holds_at_every_phase")
  list(GET mode_name 0 mode)
  list(GET mode_name 1 name)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py ${mode}
                                $<TARGET_FILE:quadsim> ${QUADSIM_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS figures TIMEOUT 300)
endforeach()

# The picture of app/'s rooms (scripts/plot_rooms.py, docs/design/architecture.md): no circle of rooms on
# this tree, and a circle drawn as one when a copy of app/ gets an upward include.
add_test(NAME plot_rooms_draws_the_rooms_and_their_circles COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rooms.py
                                                              ${QUADSIM_SOURCE_DIR})
set_tests_properties(plot_rooms_draws_the_rooms_and_their_circles PROPERTIES LABELS plots TIMEOUT 120)
