# core/: the URDF as plain data and the pure functions over it. The hand-built
# cases need Eigen only; the cases on the project's URDF files need the loader.
quadsim_add_test(core_tests urdf_chain_test.cc)
target_link_libraries(core_tests PRIVATE quadsim_core)
if(QUADSIM_WITH_SIM)
  target_sources(core_tests PRIVATE urdf_chain_files_test.cc)
  target_link_libraries(core_tests PRIVATE quadsim_sim quadsim_legs)
endif()
