quadsim_add_test(render_tests
  overlay_test.cc
  render_test.cc
  video_test.cc
)
target_link_libraries(render_tests PRIVATE quadsim_app)
target_compile_definitions(render_tests PRIVATE QUADSIM_EXE="$<TARGET_FILE:quadsim>")
add_dependencies(render_tests quadsim)
