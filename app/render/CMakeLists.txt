# Off-screen rendering (OSMesa), overlay text (FreeType), video export (ffmpeg), PNG frames, the run recorder.
# Links OSMesa only: libGL or GLU beside it sends the calls to GLVND and frames come back empty.
add_library(quadsim_render
  camera.cc
  font.cc
  ground.cc
  image.cc
  lighting.cc
  meshes.cc
  overlays.cc
  primitives.cc
  renderer.cc
  robot_parts.cc
  shadows.cc
  video_writer.cc
  recorder.cc
)
target_include_directories(quadsim_render PUBLIC ${QUADSIM_SOURCE_DIR})
target_link_libraries(quadsim_render
  PUBLIC quadsim_output quadsim_sim yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OSMESA PkgConfig::ASSIMP PNG::PNG Freetype::Freetype)
