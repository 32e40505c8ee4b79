cmake_minimum_required(VERSION 3.22)
project(adam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# Every third-party dependency is found in this one file.
include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict on "literal" + std::string (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()

add_subdirectory(src)        # adam_core (model, script)
add_subdirectory(geometry)   # adam_geometry (placement, FCL validation, CGAL descriptors)
add_subdirectory(src/sim)    # adam_sim (ODE simulation), depends on adam_geometry
add_subdirectory(src/viewer) # adam_viewer (replay and report pages with three.js), depends on adam_sim
add_subdirectory(optim)      # adam_optim (GA, NLopt refinement, evaluation farm)
add_subdirectory(src/cli)    # the adam executable

if(ADAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)       # fuzz targets: regression replay tests; libFuzzer binaries only with -DADAM_FUZZ=ON (clang)
if(ADAM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
