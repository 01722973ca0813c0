# The run report in a real browser: headless Chromium (Debian's chromium) loads
# report.html from file:// and reads back the page's self-check (app/report/replay.js).
# Labelled "report" (ctest -L report); never skipped: no chromium is a failure.
# report_input_test.cc: `quadsim report` on a run's files edited into bad input (no browser).
add_executable(report_tests report_browser_test.cc report_input_test.cc)
target_link_libraries(report_tests PRIVATE Catch2::Catch2WithMain quadsim_app nlohmann_json::nlohmann_json)
target_compile_definitions(report_tests PRIVATE
  QUADSIM_SOURCE_DIR="${QUADSIM_SOURCE_DIR}"
  QUADSIM_SHARED_DIR="${QUADSIM_SHARED_DIR}"
  QUADSIM_BINARY_DIR="${CMAKE_BINARY_DIR}"
  QUADSIM_EXE="$<TARGET_FILE:quadsim>")
target_include_directories(report_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${QUADSIM_SOURCE_DIR}/tests ${QUADSIM_SOURCE_DIR}/tests/app)
add_dependencies(report_tests quadsim)
catch_discover_tests(report_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS report)
