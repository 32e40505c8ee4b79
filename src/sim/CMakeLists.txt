# adam_sim: ODE simulation of placed robots. Depends on adam_geometry.
add_library(adam_sim
  simulation.cpp
  fidelity.cpp
  ode_runtime.cpp
  evaluation.cpp
  trajectory.cpp
)
target_include_directories(adam_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_sim
  PUBLIC adam_geometry
  PRIVATE PkgConfig::ODE nlohmann_json::nlohmann_json Threads::Threads)
