include(GoogleTest)

# One test executable per library folder; sources mirror the tree.
add_executable(adam_core_tests
  src/robot_spec_test.cpp
  src/lexer_test.cpp
  src/parser_test.cpp
  src/expand_test.cpp
  src/writer_test.cpp
  src/limits_test.cpp
  src/data_files_test.cpp
)
target_link_libraries(adam_core_tests PRIVATE adam_core GTest::gtest_main Threads::Threads)
target_include_directories(adam_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(adam_core_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_core_tests DISCOVERY_TIMEOUT 60)

add_executable(adam_geometry_tests
  geometry/placement_test.cpp
  geometry/validation_test.cpp
  geometry/descriptors_test.cpp
  geometry/geometry_json_test.cpp
  geometry/script_geometry_test.cpp
)
target_link_libraries(adam_geometry_tests PRIVATE adam_geometry GTest::gtest_main Threads::Threads)
# The tests use the deterministic random robots of geometry/detail/random_robot.hpp.
target_include_directories(adam_geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/geometry)
target_compile_definitions(adam_geometry_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_geometry_tests DISCOVERY_TIMEOUT 60)

# Command-line tests run the built executable.
add_test(NAME cli_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:adam> ${PROJECT_SOURCE_DIR}/data)

# adam_sim: physics behaviour and determinism (a few simulated seconds per test).
add_executable(adam_sim_tests
  sim/simulation_test.cpp
  sim/evaluation_test.cpp
)
target_link_libraries(adam_sim_tests PRIVATE adam_sim adam_core PkgConfig::ODE GTest::gtest_main)
target_compile_definitions(adam_sim_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_sim_tests DISCOVERY_TIMEOUT 60)

# NLopt refinement (optim/refine).
add_executable(adam_refine_tests
  optim/refine_test.cpp
)
target_link_libraries(adam_refine_tests PRIVATE adam_optim adam_core GTest::gtest_main)
target_compile_definitions(adam_refine_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_refine_tests DISCOVERY_TIMEOUT 60)

# adam_optim: genetic operators, selection, the tree GA and the run driver (fake and short
# real evaluations; a few seconds in all).
add_executable(adam_optim_tests
  optim/rng_test.cpp
  optim/selection_test.cpp
  optim/genetic_operators_test.cpp
  optim/tree_ga_test.cpp
  optim/evolution_run_test.cpp
)
target_link_libraries(adam_optim_tests PRIVATE adam_optim adam_sim adam_core GTest::gtest_main)
gtest_discover_tests(adam_optim_tests DISCOVERY_TIMEOUT 60)


# ---- Browser tests (label `browser`; docs/viewer.md) -------------------------------------
# Headless Chromium (Debian's chromium, installed by scripts/setup_web.sh) driven by
# playwright-core from web/node_modules opens a replay page and an evolution report made by
# the built `adam`, and asserts on screenshots: not blank, the robot's share of the canvas,
# no console errors, the time slider changes the picture.
add_test(NAME browser_pages
  COMMAND ${ADAM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/browser_test.mjs $<TARGET_FILE:adam>
          ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/web ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(browser_pages PROPERTIES LABELS browser TIMEOUT 300)
# adam_viewer without a browser: page assembly, embedded data, the report's charts.
add_executable(adam_viewer_tests viewer/viewer_test.cpp)
target_link_libraries(adam_viewer_tests PRIVATE adam_viewer adam_core nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(adam_viewer_tests DISCOVERY_TIMEOUT 60)
