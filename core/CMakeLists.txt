# Shared vocabulary of the simulator and the controllers: states, commands,
# legs, the URDF as plain data, input errors. Eigen only; neither sim/ nor
# controllers/ is a dependency.
add_library(quadsim_core
  robot_description.cc
  urdf_chain.cc
  schema.cc
)
# include/: the public API's headers (quadsim/*.h), which core's InputError is part of.
target_include_directories(quadsim_core PUBLIC ${QUADSIM_SOURCE_DIR} ${QUADSIM_SOURCE_DIR}/include)
target_link_libraries(quadsim_core PUBLIC Eigen3::Eigen)
