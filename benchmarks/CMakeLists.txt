# Google Benchmark programs and study drivers (not tests, not part of `adam`), built with
# ADAM_BUILD_BENCHMARKS. They use the product's libraries; `adam bench` runs the same
# measuring code (adam_sim_measure, adam_suite) from the command line.

# Simulation throughput (adam_sim) against raw ODE and MuJoCo (src/sim/measure).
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

# The FCL gate against 20 s of simulation of the same 30-module robots (ratio in one run).
add_executable(adam_gate_bench gate_bench.cpp)
target_link_libraries(adam_gate_bench PRIVATE adam_sim adam_geometry)
target_include_directories(adam_gate_bench PRIVATE ${PROJECT_SOURCE_DIR}/geometry)

# The convergence study of the simulation defaults (docs/simulation.md, "Convergence study").
add_executable(adam_fidelity_study fidelity_study.cpp)
target_link_libraries(adam_fidelity_study PRIVATE adam_optim adam_sim adam_core)
