# The Python module `quadsim` (pybind11 from Debian): the package's Python files
# and the compiled _quadsim beside them in build/python/quadsim/, so that
# PYTHONPATH=build/python python3 -c "import quadsim" works after a build.
# Debian's interpreter: the python3 first on PATH may be one without numpy or pybind11.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the quadsim module is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)

set(QUADSIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the quadsim Python package is built")
pybind11_add_module(quadsim_python MODULE quadsim_module.cc)
set_target_properties(quadsim_python PROPERTIES OUTPUT_NAME _quadsim LIBRARY_OUTPUT_DIRECTORY ${QUADSIM_PYTHON_DIR}/quadsim)
# The internal static libraries for now; the shared libquadsim once it exists.
target_link_libraries(quadsim_python PRIVATE quadsim_cli)

# The package's pure-Python files, copied on every build that changes them.
foreach(file __init__.py __main__.py)
  add_custom_command(OUTPUT ${QUADSIM_PYTHON_DIR}/quadsim/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/quadsim/${file} ${QUADSIM_PYTHON_DIR}/quadsim/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quadsim/${file})
  list(APPEND package_files ${QUADSIM_PYTHON_DIR}/quadsim/${file})
endforeach()
add_custom_target(quadsim_python_package ALL DEPENDS ${package_files})
add_dependencies(quadsim_python quadsim_python_package)

# Installed as Debian lays out Python packages: P/lib/python3/dist-packages/quadsim
# (the module finds P/share/quadsim from there, app/config/data_dir.h).
set(QUADSIM_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/quadsim)
install(TARGETS quadsim_python LIBRARY DESTINATION ${QUADSIM_PYTHON_INSTALL_DIR})
install(FILES quadsim/__init__.py quadsim/__main__.py DESTINATION ${QUADSIM_PYTHON_INSTALL_DIR})
