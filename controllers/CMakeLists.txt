# Controllers and models: Eigen (and Ipopt for the MPC) only, never Bullet.
add_library(quadsim_controllers
  stand_controller.cc
)
target_include_directories(quadsim_controllers PUBLIC ${QUADSIM_SOURCE_DIR})
target_link_libraries(quadsim_controllers PUBLIC quadsim_core Eigen3::Eigen)

foreach(part leg mpc swing locomotion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
