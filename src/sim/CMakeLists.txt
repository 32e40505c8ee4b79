# adam_sim: simulation of placed robots in ODE (and MuJoCo, the second engine). Depends on adam_geometry.
add_library(adam_sim
  simulation.cpp
  episode.cpp
  option_table.cpp
  sim_model.cpp
  controller.cpp
  terrain.cpp
  mjcf.cpp
  urdf.cpp
  mujoco_engine.cpp
  ode_engine.cpp
  rollout.cpp
  fidelity.cpp
  ode_runtime.cpp
  evaluation.cpp
  trajectory.cpp
  support_points.cpp
)
target_include_directories(adam_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_sim
  PUBLIC adam_geometry nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::ODE adam_mujoco Threads::Threads)
add_subdirectory(measure)  # adam_sim_measure: `adam bench sim` and `adam bench accuracy`
