# adam_sim_measure: the measurements behind `adam bench sim` (Adam's steps/s against raw ODE
# and MuJoCo on the same compiled model) and `adam bench accuracy` (error against cost of the
# engine configurations). In the sim layer because it measures the engines and needs nothing
# above them; the Google Benchmark programs of benchmarks/ (sim_bench, sim_profile) use it too.
add_library(adam_sim_measure sim_measure.cpp sim_bench_report.cpp accuracy.cpp)
target_include_directories(adam_sim_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)  # detail::quick_step
target_link_libraries(adam_sim_measure PUBLIC adam_sim adam_core PRIVATE PkgConfig::ODE adam_mujoco nlohmann_json::nlohmann_json)
