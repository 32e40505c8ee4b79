add_executable(adam
  main.cpp
)
target_link_libraries(adam PRIVATE adam_core adam_geometry CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(adam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
