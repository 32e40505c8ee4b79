# adam_reports: what a command reports of a robot, as one JSON object (`adam check --json`,
# `adam simulate --json`, `adam fidelity --json`), built once for both interfaces above it:
# the command line (src/cli) and the Python module (src/python) print or return the same object.
add_library(adam_reports reports.cpp evolve_summary.cpp)
target_include_directories(adam_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adam_reports PUBLIC adam_optim adam_sim adam_geometry adam_core nlohmann_json::nlohmann_json)
