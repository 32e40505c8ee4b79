# adam_optim: the tree GA, refinement and its continuous algorithms (algorithms/: NLopt,
# random search, pagmo2's peers, the restricted GA; pagmo2 is linked here for
# algorithms/pagmo_algorithms.cpp) and the evaluation farm. Depends on adam_sim.
add_library(adam_optim
  genes.cpp
  refine.cpp
  algorithms/continuous_algorithm.cpp
  algorithms/nlopt_algorithm.cpp
  algorithms/random_algorithm.cpp
  algorithms/pagmo_algorithms.cpp
  algorithms/restricted_ga.cpp
  fitness.cpp
  selection.cpp
  genetic_operators.cpp
  population.cpp
  tree_ga.cpp
  breeder.cpp
  archive.cpp
  search_algorithm.cpp
  random_search.cpp
  map_elites.cpp
  age_fitness.cpp
  memetic.cpp
  evolution_run.cpp
  evolve_settings.cpp
  protocol.cpp
)
target_include_directories(adam_optim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_optim PUBLIC adam_sim adam_geometry PRIVATE NLopt::nlopt Pagmo::pagmo nlohmann_json::nlohmann_json)
add_subdirectory(mpi)    # adam_mpi: evaluation over MPI (issue 8)
add_subdirectory(suite)  # adam_suite: the refinement suite of `adam bench suite`
