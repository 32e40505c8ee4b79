# The one place that lists Adam's third-party dependencies (all Debian packages,
# installed by scripts/setup.sh). Later components link the imported targets below.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)                 # libeigen3-dev
find_package(fcl REQUIRED)                                  # libfcl-dev
find_package(CGAL REQUIRED)                                 # libcgal-dev
find_package(NLopt REQUIRED)                                # libnlopt-cxx-dev
find_package(MPI REQUIRED COMPONENTS CXX)                   # libopenmpi-dev
find_package(CLI11 REQUIRED)                                # libcli11-dev
find_package(nlohmann_json 3 REQUIRED)                      # nlohmann-json3-dev
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)         # libode-dev

if(ADAM_BUILD_PYTHON)
  # Debian's python3, whose packages (python3-numpy, python3-pytest) the setup installs, even
  # when another python3 comes first on PATH; -DPython3_EXECUTABLE=... chooses another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)  # python3-dev
  find_package(pybind11 CONFIG REQUIRED)                    # pybind11-dev (NumPy: python3-numpy, at run time)
endif()
if(ADAM_BUILD_TESTS)
  find_package(GTest REQUIRED)                              # libgtest-dev, libgmock-dev
endif()
if(ADAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                          # libbenchmark-dev
endif()

# --- MuJoCo: Adam's second engine (src/sim/mujoco_engine.cpp, `--engine mujoco`) ----------
# and the peer of the simulation benchmark. Found by path: Debian's mujocoConfig.cmake lists
# /usr/include/libqhull_r, which the package does not install, and CMake refuses such an
# imported target.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)      # libmujoco-dev (2.2.2)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(adam_mujoco INTERFACE IMPORTED)
target_include_directories(adam_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(adam_mujoco INTERFACE ${MUJOCO_LIBRARY})

# --- pagmo2, whose CMA-ES is the peer of the refinement suite -----------------------------
# (optim/suite, `adam bench suite`; the `adam` binary links it, and through it TBB and
# Boost.Serialization). Only adam_suite links it.
find_package(pagmo REQUIRED)                                # libpagmo-dev (2.18)
