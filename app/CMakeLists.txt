# The application, in rooms (app/README.md): configs, runs, logs, benchmarks and the quadsim executable.
add_subdirectory(render)
# Checked, link-refusing, atomic output files and the out-directory lock (used by render and app).
add_library(quadsim_output outputs/output_file.cc)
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

# Every scenario kind is one file, scenarios/scenario_<kind>.cc (app/scenarios/scenario.h lists them).
file(GLOB scenario_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/scenario_*.cc)
add_library(quadsim_app
  # app/README.md: the rooms, bottom up.
  outputs/csv_log.cc outputs/log_histogram.cc
  config/config_io.cc config/run_config.cc config/locomotion_gaits.cc config/faults.cc config/data_dir.cc
  config/swing_leg_config.cc
  report/report.cc report/report_data.cc
  plant/quadruped_plant.cc plant/sensors.cc plant/state_estimator.cc plant/estimation_stats.cc
  run/run.cc run/run_common.cc
  scenarios/scenario.cc ${scenario_sources} scenarios/robot_scenario.cc scenarios/locomotion_evaluator.cc
  scenarios/segment_stats.cc scenarios/locomotion_log.cc scenarios/swing_leg_setup.cc scenarios/summary_schema.cc
  simulation/simulation.cc simulation/render_figures.cc
  sweep/sweep.cc sweep/sweep_expr.cc sweep/sweep_run.cc sweep/sweep_workers.cc sweep/sweep_slurm.cc sweep/sweep_aggregate.cc sweep/sweep_report.cc
  bench/bench.cc bench/bench_render.cc bench/bench_soak.cc bench/bench_sweep.cc
  ${report_assets_cc}
  ${revision_cc}
)
add_dependencies(quadsim_app quadsim_revision)
target_include_directories(quadsim_app PUBLIC ${QUADSIM_SOURCE_DIR})
# No source path is compiled in: data (robots, configs, plot scripts) is found at run time (app/config/data_dir.h).
target_link_libraries(quadsim_app PUBLIC quadsim_render quadsim_sim quadsim_controllers quadsim_swing quadsim_locomotion yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# The generated reference (app/cli/schema_doc.h): `quadsim schema`, docs/reference/*.md.
add_library(quadsim_schema_doc STATIC cli/schema_doc.cc cli/schema_cli.cc)
target_link_libraries(quadsim_schema_doc PUBLIC quadsim_app PRIVATE CLI11::CLI11)

# The command line as a function (app/cli/cli.h): the executable's main() and the Python module's `-m quadsim`.
add_library(quadsim_cli STATIC cli/cli.cc)
target_link_libraries(quadsim_cli PUBLIC quadsim_app quadsim_schema_doc PRIVATE CLI11::CLI11)
target_compile_definitions(quadsim_cli PRIVATE QUADSIM_VERSION="${PROJECT_VERSION}")

add_executable(quadsim main.cc)
target_link_libraries(quadsim PRIVATE quadsim_cli)
# The executable's allocator is gperftools' tcmalloc: Ipopt makes about 6,000
# allocations a solve, and tcmalloc's per-thread caches cut the MPC's CPU by
# about 13 % (docs/results/performance.md). Only the executable's: the library
# and the Python module leave malloc to their host, and the sanitizers bring
# their own. Linked whole: nothing names it, it replaces malloc and new.
option(QUADSIM_TCMALLOC "Link the quadsim executable with tcmalloc_minimal (Debian: libtcmalloc-minimal4)" ON)
if(QUADSIM_TCMALLOC AND NOT QUADSIM_SANITIZE)
  find_library(QUADSIM_TCMALLOC_LIBRARY NAMES tcmalloc_minimal libtcmalloc_minimal.so.4)
  if(NOT QUADSIM_TCMALLOC_LIBRARY)
    message(FATAL_ERROR "QUADSIM_TCMALLOC: libtcmalloc_minimal not found; install Debian's libtcmalloc-minimal4 "
                        "(scripts/setup.sh does) or configure with -DQUADSIM_TCMALLOC=OFF")
  endif()
  target_link_libraries(quadsim PRIVATE "-Wl,--push-state,--no-as-needed" ${QUADSIM_TCMALLOC_LIBRARY} "-Wl,--pop-state")
endif()
set_target_properties(quadsim PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# libquadsim.so, the installed library (quadsim::quadsim): the whole app inside,
# its interface the public headers (include/quadsim) and Eigen only. The target
# is quadsim_shared because `quadsim` is the executable.
# Its only source of its own is generated: CMake wants one, and the code is the app's archive.
set(libquadsim_cc ${CMAKE_CURRENT_BINARY_DIR}/libquadsim.cc)
file(CONFIGURE OUTPUT ${libquadsim_cc} CONTENT "// libquadsim.so: quadsim_app's archive, whole (app/CMakeLists.txt).\n")
add_library(quadsim_shared SHARED ${libquadsim_cc})
add_library(quadsim::quadsim ALIAS quadsim_shared)
# Whole: nothing in the library itself references the app's objects.
target_link_libraries(quadsim_shared PRIVATE $<LINK_LIBRARY:WHOLE_ARCHIVE,quadsim_app>)
target_link_libraries(quadsim_shared PUBLIC Eigen3::Eigen)
target_include_directories(quadsim_shared PUBLIC
  $<BUILD_INTERFACE:${QUADSIM_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# 0.x: a minor version may change the ABI, so the SONAME carries it (libquadsim.so.0.1).
set_target_properties(quadsim_shared PROPERTIES
  OUTPUT_NAME quadsim EXPORT_NAME quadsim
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# The Python module (app/python/), built into build/python/. Not in a sanitized
# tree: an ASan-instrumented module cannot be loaded into Debian's python3.
if(NOT QUADSIM_SANITIZE)
  add_subdirectory(python)
endif()
