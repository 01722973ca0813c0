cmake_minimum_required(VERSION 3.25)
project(quadsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every library is position-independent: they are linked into the shared
# libquadsim and the Python module as well as into the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# AddressSanitizer + UndefinedBehaviorSanitizer over everything built here (scripts/test.sh
# runs the whole suite in such a tree, build-asan). -O1: ASan's recommended speed/cost trade.
option(QUADSIM_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
# libFuzzer instrumentation (clang only) and the harnesses' fuzzer executables (tests/fuzz).
option(QUADSIM_FUZZ "Instrument for libFuzzer and build the fuzzers (needs clang; implies QUADSIM_SANITIZE)" OFF)
if(QUADSIM_FUZZ)
  set(QUADSIM_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(QUADSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from Debian's packages (see scripts/setup.sh).
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# The controllers build and test without Bullet; OFF skips the simulator and the app.
option(QUADSIM_WITH_SIM "Build the Bullet simulator and the quadsim app" ON)
if(QUADSIM_WITH_SIM)
  # find_package(Bullet) gives single precision only; the float64 build is in pkg-config.
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
  pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
  # Off-screen rendering: OSMesa alone, never libGL or GLU beside it (see ../shared/REFERENCE.md).
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  find_package(PNG REQUIRED)
  # The video overlay's text: FreeType with a DejaVu font found at run time (app/render/font.h).
  find_package(Freetype REQUIRED)
endif()

# Where the tests find the project's data and the shared reference models.
set(QUADSIM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(QUADSIM_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared)

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(controllers)
if(QUADSIM_WITH_SIM)
  add_subdirectory(sim)
  add_subdirectory(app)
  include(cmake/install.cmake)
endif()

enable_testing()
add_subdirectory(tests)
