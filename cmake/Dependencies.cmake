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

if(ADAM_BUILD_TESTS)
  find_package(GTest REQUIRED)                              # libgtest-dev, libgmock-dev
endif()
if(ADAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                          # libbenchmark-dev
endif()
