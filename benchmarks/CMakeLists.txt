# Google Benchmark programs (not tests). Run them with `adam bench` or directly.

# Simulation throughput (adam_sim) against raw ODE and MuJoCo. The measuring code is a small
# library so that `adam bench sim` runs the same code; MuJoCo is linked only here.
add_library(adam_sim_measure sim_measure.cpp accuracy.cpp)
target_include_directories(adam_sim_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_sim_measure PUBLIC adam_sim adam_core PRIVATE PkgConfig::ODE adam_mujoco)
target_include_directories(adam_sim_measure PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)  # detail::quick_step

add_executable(adam_sim_bench sim_bench.cpp)
target_link_libraries(adam_sim_bench PRIVATE adam_sim_measure adam_sim benchmark::benchmark)

# Fixed-work driver for callgrind instruction counts (docs/simulation.md, Throughput).
add_executable(adam_sim_profile sim_profile.cpp)
target_link_libraries(adam_sim_profile PRIVATE adam_sim_measure adam_sim)

# Placement + FCL validation (broadphase vs all-pairs) and CGAL descriptors.
add_executable(adam_geometry_bench geometry_bench.cpp)
target_link_libraries(adam_geometry_bench PRIVATE adam_geometry benchmark::benchmark)
target_include_directories(adam_geometry_bench PRIVATE ${PROJECT_SOURCE_DIR}/geometry)

# Evolution: evaluations/s at 1 and 2 workers, share of wall time outside simulation.
add_executable(adam_evolve_bench evolve_bench.cpp)
target_link_libraries(adam_evolve_bench PRIVATE adam_optim adam_sim)

# Refinement suite: tasks x methods x seeds (NLopt, the restricted GA, random search and
# pagmo2's CMA-ES as the peer). A library so that `adam bench suite` runs it. suite_stats.cpp:
# the comparisons' statistics (Mann-Whitney U, A12, Holm, bootstrap CI), matching scipy 1.10.
add_library(adam_suite suite.cpp suite_ga.cpp suite_stats.cpp)
target_include_directories(adam_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_suite PUBLIC adam_optim adam_sim adam_core PRIVATE adam_viewer Pagmo::pagmo Threads::Threads
                      nlohmann_json::nlohmann_json)

# The FCL gate against 20 s of simulation of the same 30-module robots (ratio in one run).
add_executable(adam_gate_bench gate_bench.cpp)
target_link_libraries(adam_gate_bench PRIVATE adam_sim adam_geometry)
target_include_directories(adam_gate_bench PRIVATE ${PROJECT_SOURCE_DIR}/geometry)

# The convergence study of the simulation defaults (docs/simulation.md, "Convergence study").
add_executable(adam_fidelity_study fidelity_study.cpp)
target_link_libraries(adam_fidelity_study PRIVATE adam_optim adam_sim adam_core)

# The benchmark's own correctness: the raw-ODE anchor repeats a run exactly (a test, not a
# benchmark; here because the measuring library is defined here).
if(ADAM_BUILD_TESTS)
  add_executable(adam_sim_measure_tests sim_measure_test.cpp)
  target_link_libraries(adam_sim_measure_tests PRIVATE adam_sim_measure adam_sim adam_core GTest::gtest_main)
  gtest_discover_tests(adam_sim_measure_tests DISCOVERY_TIMEOUT 60)
  # `adam bench accuracy` (accuracy.cpp): the study's rows on worm5, a short window.
  add_executable(adam_accuracy_tests accuracy_test.cpp)
  target_link_libraries(adam_accuracy_tests PRIVATE adam_sim_measure adam_sim adam_core GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  gtest_discover_tests(adam_accuracy_tests DISCOVERY_TIMEOUT 60)
  # The suite's statistics (suite_stats.cpp) against values computed with scipy 1.10.
  add_executable(adam_suite_stats_tests suite_stats_test.cpp)
  target_link_libraries(adam_suite_stats_tests PRIVATE adam_suite GTest::gtest_main)
  gtest_discover_tests(adam_suite_stats_tests DISCOVERY_TIMEOUT 60)
endif()
