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
target_link_libraries(adam PRIVATE adam_core adam_geometry adam_sim adam_optim adam_mpi adam_viewer adam_suite
                                   adam_sim_measure adam_reports CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(adam PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(adam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
