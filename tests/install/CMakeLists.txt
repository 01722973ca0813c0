# The installed quadsim (issue 23, item 4): the public headers stand alone,
# and an install is found and used like any library.

# Each public header compiles alone with only include/ and Eigen: one TU per
# header, built with everything else (a header that needs more fails the build).
file(GLOB public_headers CONFIGURE_DEPENDS ${QUADSIM_SOURCE_DIR}/include/quadsim/*.h)
set(header_tus)
foreach(header ${public_headers})
  get_filename_component(stem ${header} NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/public_header_${stem}.cc)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"quadsim/${stem}.h\"\n")
  list(APPEND header_tus ${tu})
endforeach()
add_library(public_headers_alone OBJECT ${header_tus})
target_include_directories(public_headers_alone PRIVATE ${QUADSIM_SOURCE_DIR}/include)
target_link_libraries(public_headers_alone PRIVATE Eigen3::Eigen)

# /usr/include has yaml-cpp's and nlohmann's headers too, so compiling alone
# cannot prove their absence: every #include must be the standard library's,
# Eigen's or quadsim's own.
add_test(NAME public_headers_include_only_std_eigen_and_quadsim
  COMMAND ${CMAKE_COMMAND} -DHEADERS=${QUADSIM_SOURCE_DIR}/include/quadsim -P ${CMAKE_CURRENT_SOURCE_DIR}/check_public_headers.cmake)
set_tests_properties(public_headers_include_only_std_eigen_and_quadsim PROPERTIES LABELS install)

# Install into a temporary prefix, build examples/cpp against it out of tree,
# run it and the installed CLI, and find no source path in the install.
set(example_flags "")
if(QUADSIM_SANITIZE)
  # An instrumented libquadsim needs the sanitizers' runtime in the program that loads it.
  set(example_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install_then_build_example_out_of_tree
  COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${QUADSIM_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${example_flags}")
set_tests_properties(install_then_build_example_out_of_tree PROPERTIES LABELS install TIMEOUT 300)

# app/config/data_dir.h: the override, its error, the build tree's layout, and a quadsim copied away.
quadsim_add_test(data_dir_tests data_dir_test.cc)
target_link_libraries(data_dir_tests PRIVATE quadsim_app)
target_compile_definitions(data_dir_tests PRIVATE QUADSIM_EXE="$<TARGET_FILE:quadsim>")
add_dependencies(data_dir_tests quadsim)
