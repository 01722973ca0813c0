include(Catch)

# Each area keeps its own test list; a test target links Catch2's main.
function(quadsim_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain)
  target_compile_definitions(${name} PRIVATE
    QUADSIM_SOURCE_DIR="${QUADSIM_SOURCE_DIR}"
    QUADSIM_SHARED_DIR="${QUADSIM_SHARED_DIR}"
    QUADSIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

# Areas with Bullet-free tests always; each guards its own closed-loop tests
# with QUADSIM_WITH_SIM. sim, app and render need Bullet throughout.
set(parts core leg mpc swing locomotion)
if(QUADSIM_WITH_SIM)
  list(APPEND parts sim app render report fuzz plots install)
  # The Python module is not built in a sanitized tree (app/CMakeLists.txt).
  if(NOT QUADSIM_SANITIZE)
    list(APPEND parts python)
  endif()
endif()
foreach(part ${parts})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
