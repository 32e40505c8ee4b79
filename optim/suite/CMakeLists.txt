# adam_suite: the refinement suite of `adam bench suite` (docs/suite.md): tasks x methods x
# seeds at equal evaluation budgets (the methods of adam_optim's continuous_algorithm.hpp:
# NLopt, the restricted GA, random search and pagmo2's CMA-ES, xNES, SADE, DE and PSO as the
# peers), resumable, on threads or the MPI farm, and its report. The files by concern:
# run_one.cpp (one cell), run_suite.cpp (running the cells and
# the fidelity checks), records.cpp (runs.csv, robots/, fidelity.csv, settings.json),
# suite_stats.cpp (Mann-Whitney U, A12, Holm, bootstrap CI, matching scipy 1.10),
# report_stats.cpp, report_tables.cpp and report_plots.cpp (the report), suite_farm.cpp (MPI).
add_library(adam_suite
  run_one.cpp
  run_suite.cpp
  records.cpp
  suite_stats.cpp
  report_stats.cpp
  report_tables.cpp
  report_plots.cpp
  suite_farm.cpp
)
target_include_directories(adam_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_suite PUBLIC adam_optim adam_mpi adam_sim adam_core
                                 PRIVATE adam_viewer Threads::Threads nlohmann_json::nlohmann_json)
