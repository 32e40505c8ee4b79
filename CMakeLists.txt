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
option(ADAM_BUILD_PYTHON "Build the Python module adam (build/python, docs/python.md)" ON)
if(ADAM_BUILD_PYTHON)
  # The libraries are linked into the Python extension, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Every third-party dependency is found in this one file.
include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict on "literal" + std::string (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()

# The layers, bottom up (docs/architecture.md): one library a folder, each using only those
# above it in this list.
add_subdirectory(src/core)   # 0 adam_core: the robot model and the Adam script
add_subdirectory(geometry)   # 1 adam_geometry: placement, FCL validation, CGAL descriptors
add_subdirectory(src/sim)    # 2 adam_sim: the compiled model, both engines, trials, fidelity (+ measure/)
add_subdirectory(src/viewer) # 2 adam_viewer: replay and report pages (three.js), on adam_sim's data
add_subdirectory(optim)      # 3 adam_optim: searches, refinement, the run loop (+ mpi/: 3, suite/: 4)
add_subdirectory(src/reports) # 4 adam_reports: check, simulate and fidelity reports as JSON, for both interfaces
add_subdirectory(src/cli)    # 5 the adam executable: the command line
if(ADAM_BUILD_PYTHON)
  add_subdirectory(src/python) # 5 the Python module adam, beside the command line
endif()

if(ADAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)       # fuzz targets: regression replay tests; libFuzzer binaries only with -DADAM_FUZZ=ON (clang)
if(ADAM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
