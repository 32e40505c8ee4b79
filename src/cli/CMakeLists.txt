add_executable(adam
  main.cpp
  common.cpp
  cmd_check.cpp
  cmd_fmt.cpp
)
target_link_libraries(adam PRIVATE adam_core adam_geometry CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(adam PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(adam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
