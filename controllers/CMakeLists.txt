# Controllers and models: Eigen (and Ipopt for the MPC) only, never Bullet.
# A controller with no library of its own is a <name>_controller.{h,cc} pair here.
file(GLOB controller_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_controller.cc)
add_library(quadsim_controllers ${controller_sources})
target_include_directories(quadsim_controllers PUBLIC ${QUADSIM_SOURCE_DIR})
target_link_libraries(quadsim_controllers PUBLIC quadsim_core Eigen3::Eigen)

foreach(part leg mpc swing locomotion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
