# The installed quadsim (docs/design/architecture.md, "Installed layout"): the CLI,
# libquadsim.so with its public headers and CMake package, and the data a run
# needs in share/quadsim, found at run time (app/config/data_dir.h). Nothing installed
# names the source tree.
include(CMakePackageConfigHelpers)

set(QUADSIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/quadsim)
set(QUADSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/quadsim)
# What runs read: robots, configs (gaits, sweeps), and the plot scripts with the module they import.
set(QUADSIM_DATA_SUBDIRS robots configs)
set(QUADSIM_PLOT_SCRIPTS plot_locomotion.py plot_swing_leg.py plot_sweep.py figure_tools.py)

# The build tree has the same layout, build/share/quadsim, linked to the source
# (the build may point at the source; an install may not), so the build's
# quadsim, its tests and the Python module find their data the same way.
set(build_data_dir ${CMAKE_BINARY_DIR}/${QUADSIM_INSTALL_DATADIR})
file(MAKE_DIRECTORY ${build_data_dir})
foreach(dir ${QUADSIM_DATA_SUBDIRS} scripts)
  file(CREATE_LINK ${QUADSIM_SOURCE_DIR}/${dir} ${build_data_dir}/${dir} SYMBOLIC)
endforeach()
# The benches' PyBullet reference model: source builds only (app/config/data_dir.h, pybullet_reference).
file(CREATE_LINK ${QUADSIM_SOURCE_DIR}/tests/data ${build_data_dir}/reference SYMBOLIC)

install(TARGETS quadsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS quadsim_shared EXPORT quadsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${QUADSIM_SOURCE_DIR}/include/quadsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
foreach(dir ${QUADSIM_DATA_SUBDIRS})
  install(DIRECTORY ${QUADSIM_SOURCE_DIR}/${dir} DESTINATION ${QUADSIM_INSTALL_DATADIR})
endforeach()
list(TRANSFORM QUADSIM_PLOT_SCRIPTS PREPEND ${QUADSIM_SOURCE_DIR}/scripts/ OUTPUT_VARIABLE plot_scripts)
install(PROGRAMS ${plot_scripts} DESTINATION ${QUADSIM_INSTALL_DATADIR}/scripts)

install(EXPORT quadsimTargets NAMESPACE quadsim:: DESTINATION ${QUADSIM_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/quadsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/quadsimConfig.cmake
  INSTALL_DESTINATION ${QUADSIM_INSTALL_CMAKEDIR}
  PATH_VARS QUADSIM_INSTALL_DATADIR)
# 0.x: a minor version may break the API, as the SONAME says.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/quadsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/quadsimConfigVersion.cmake
  DESTINATION ${QUADSIM_INSTALL_CMAKEDIR})
