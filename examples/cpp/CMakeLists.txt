# quadsim's C++ example, built against an installed quadsim like any outside
# project (README.md):
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/stand_pd
cmake_minimum_required(VERSION 3.25)
project(quadsim_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(quadsim 0.1 REQUIRED)

add_executable(stand_pd stand_pd.cc)
target_link_libraries(stand_pd PRIVATE quadsim::quadsim)
# The installed configs (quadsim_DATA_DIR, from quadsimConfig.cmake): the default config.
target_compile_definitions(stand_pd PRIVATE QUADSIM_STAND_CONFIG="${quadsim_DATA_DIR}/configs/stand.yaml")
