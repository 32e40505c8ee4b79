add_executable(adam
  main.cpp
  common.cpp
  cmd_check.cpp
  cmd_fmt.cpp
  cmd_simulate.cpp
  sim_options.cpp
  cmd_fidelity.cpp
  cmd_bench.cpp
  cmd_optimize.cpp
  cmd_suite.cpp
  cmd_evolve.cpp
  cmd_view.cpp
  cmd_render.cpp
  cmd_export.cpp
  mpi_cli.cpp
  cmd_bench_mpi.cpp
)
target_link_libraries(adam PRIVATE adam_core adam_geometry adam_sim adam_optim adam_mpi adam_viewer CLI11::CLI11 nlohmann_json::nlohmann_json)
# `adam bench sim` runs benchmarks/sim_measure (which links MuJoCo) when benchmarks are built.
target_link_libraries(adam PRIVATE $<TARGET_NAME_IF_EXISTS:adam_sim_measure>)
target_compile_definitions(adam PRIVATE ADAM_HAVE_SIM_MEASURE=$<BOOL:$<TARGET_EXISTS:adam_sim_measure>>)
target_include_directories(adam PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(adam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `adam bench suite` runs benchmarks/suite (which links pagmo2) when benchmarks are built.
target_link_libraries(adam PRIVATE $<TARGET_NAME_IF_EXISTS:adam_suite>)
target_compile_definitions(adam PRIVATE ADAM_HAVE_SUITE=$<BOOL:$<TARGET_EXISTS:adam_suite>>)
