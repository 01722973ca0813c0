# core/: the URDF as plain data and the pure functions over it. The hand-built
# cases need Eigen only; the cases on the project's URDF files need the loader.
quadsim_add_test(core_tests urdf_chain_test.cc)
target_link_libraries(core_tests PRIVATE quadsim_core)
if(QUADSIM_WITH_SIM)
  target_sources(core_tests PRIVATE urdf_chain_files_test.cc)
  target_link_libraries(core_tests PRIVATE quadsim_sim quadsim_legs)
endif()

# The layers of the source tree (scripts/include_graph.py): no include from a lower layer
# to a higher one (core < sim, controllers < app's rooms (app/README.md) < app/python;
# sim and controllers apart, app/report and app/plant apart), and no module cycle but
# the renderer's, whose parts draw through one another inside app/render.
add_test(NAME "include graph: no upward include and no new module cycle"
  COMMAND /usr/bin/python3 ${QUADSIM_SOURCE_DIR}/scripts/include_graph.py ${QUADSIM_SOURCE_DIR}
          --allow app/render/renderer)
