# The application: configs, runs, logs, benchmarks and the quadsim executable.
add_subdirectory(render)
# Checked, link-refusing, atomic output files and the out-directory lock (used by render and app).
add_library(quadsim_output output_file.cc)
target_include_directories(quadsim_output PUBLIC ${QUADSIM_SOURCE_DIR})
target_link_libraries(quadsim_output PUBLIC quadsim_core)

set(revision_cc ${CMAKE_CURRENT_BINARY_DIR}/revision.cc)
add_custom_target(quadsim_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${QUADSIM_SOURCE_DIR} -DOUT=${revision_cc} -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${revision_cc}
  COMMENT "Recording the git revision")

# The report page's own JS and CSS (app/report/), embedded into the binary.
set(report_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc)
add_custom_command(OUTPUT ${report_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${report_assets_cc} -DJS=${CMAKE_CURRENT_SOURCE_DIR}/report/replay.js
          -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/report/report.css -DSWEEP_JS=${CMAKE_CURRENT_SOURCE_DIR}/report/sweep.js
          -DERRORS_JS=${CMAKE_CURRENT_SOURCE_DIR}/report/errors.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed.cmake
  DEPENDS report/replay.js report/report.css report/sweep.js report/errors.js report/embed.cmake
  COMMENT "Embedding the report pages' replay.js, sweep.js, errors.js and report.css")

# Every scenario kind is one file, scenario_<kind>.cc (app/scenario.h lists them).
file(GLOB scenario_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario_*.cc)
add_library(quadsim_app
  config_io.cc
  run_config.cc
  run_common.cc
  segment_stats.cc
  log_histogram.cc
  quadruped_plant.cc
  robot_scenario.cc
  simulation.cc
  ${scenario_sources}
  csv_log.cc
  run.cc
  bench.cc
  bench_render.cc
  bench_soak.cc
  bench_sweep.cc
  render_figures.cc
  sweep_expr.cc
  sweep.cc
  summary_schema.cc
  sweep_run.cc
  sweep_slurm.cc
  sweep_aggregate.cc
  sweep_report.cc
  report.cc
  report_data.cc
  ${report_assets_cc}
  ${revision_cc}
)
add_dependencies(quadsim_app quadsim_revision)
target_include_directories(quadsim_app PUBLIC ${QUADSIM_SOURCE_DIR})
target_compile_definitions(quadsim_app PRIVATE QUADSIM_SOURCE_DIR="${QUADSIM_SOURCE_DIR}")
target_link_libraries(quadsim_app PUBLIC quadsim_render quadsim_sim quadsim_controllers quadsim_swing quadsim_locomotion yaml-cpp nlohmann_json::nlohmann_json)

# The command line as a function (app/cli.h): the executable's main() and the Python module's `-m quadsim`.
add_library(quadsim_cli STATIC cli.cc)
target_link_libraries(quadsim_cli PUBLIC quadsim_app PRIVATE CLI11::CLI11)
target_compile_definitions(quadsim_cli PRIVATE QUADSIM_VERSION="${PROJECT_VERSION}")

add_executable(quadsim main.cc)
target_link_libraries(quadsim PRIVATE quadsim_cli)

# The Python module (app/python/), built into build/python/.
add_subdirectory(python)
