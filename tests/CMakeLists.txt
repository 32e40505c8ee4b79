include(GoogleTest)

# One test executable per library folder; sources mirror the tree.
add_executable(adam_core_tests
  core/robot_spec_test.cpp
  core/lexer_test.cpp
  core/parser_test.cpp
  core/expand_test.cpp
  core/writer_test.cpp
  core/controller_script_test.cpp
  core/limits_test.cpp
  core/data_files_test.cpp
  core/parallel_test.cpp
)
target_link_libraries(adam_core_tests PRIVATE adam_core GTest::gtest_main Threads::Threads)
# tests/shared: the robots the test programs share (test_robots.hpp).
target_include_directories(adam_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/core ${CMAKE_CURRENT_SOURCE_DIR}/core
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/shared)
target_compile_definitions(adam_core_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_core_tests DISCOVERY_TIMEOUT 60)

add_executable(adam_geometry_tests
  geometry/placement_test.cpp
  geometry/validation_test.cpp
  geometry/descriptors_test.cpp
  geometry/geometry_json_test.cpp
  geometry/script_geometry_test.cpp
  geometry/morphology_test.cpp
)
target_link_libraries(adam_geometry_tests PRIVATE adam_geometry GTest::gtest_main Threads::Threads)
# The tests use the deterministic random robots of geometry/detail/random_robot.hpp.
target_include_directories(adam_geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/geometry ${CMAKE_CURRENT_SOURCE_DIR}/shared)
target_compile_definitions(adam_geometry_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_geometry_tests DISCOVERY_TIMEOUT 60)

# Command-line tests run the built executable.
add_test(NAME cli_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:adam> ${PROJECT_SOURCE_DIR}/data)
# cli_NAME runs tests/cli/cli_NAME_test.sh on the built adam and the data folder:
# - convention: docs/cli.md's convention: messages, --json on errors, stdin, refusals of view/render.
# - long_commands: SIGINT/SIGTERM exit 130 and say how to continue, default run folders,
#   --resume of finished runs, rounded summaries, simulate --record refusals, aliases (~10 s).
# - export: both formats, -o, refusals, script errors; check_urdf (liburdfdom-tools) on the
#   URDFs when it is installed.
# - search: adam evolve's search algorithms: --algorithm, --evals never exceeded, the archive's files.
# - errors: what the command line does when something is wrong: non-UTF-8 file names, --json
#   errors, output paths checked before the work, one message for an invalid robot (~20 s).
# - protocol: a robot file carries its protocol: fidelity and simulate score by it, evolve says
#   when its champion failed the check; keys name their units (~15 s).
foreach(name convention long_commands export search errors protocol)
  add_test(NAME cli_${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_${name}_test.sh $<TARGET_FILE:adam>
                                    ${PROJECT_SOURCE_DIR}/data)
endforeach()
# adam bench suite's held-out scores and statistics, recomputed by scipy from runs.csv
# (optim/suite/suite_recompute.py; Debian's python3 with python3-scipy, installed by setup.sh).
find_program(ADAM_SCIPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli_suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_suite_test.sh $<TARGET_FILE:adam>
                                ${PROJECT_SOURCE_DIR}/data ${ADAM_SCIPY_PYTHON} ${PROJECT_SOURCE_DIR}/optim/suite/suite_recompute.py)
# papers/quality-diversity/figures.py: the study's SVG figures from the pilot's runs, well-formed,
# one series per method (standard library only; no build of adam needed, ~2 s).
add_test(NAME papers_qd_figures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/papers/qd_figures_test.sh ${ADAM_SCIPY_PYTHON}
                                        ${PROJECT_SOURCE_DIR}/papers/quality-diversity)
# The README's "Using it" block and docs/cli.md's examples, run from a folder outside the
# clone with tiny budgets (~20 s).
add_test(NAME cli_docs_examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_docs_examples_test.sh $<TARGET_FILE:adam>
                                        ${PROJECT_SOURCE_DIR})
# Every subcommand's --help: the shared options spelled and defaulted alike.
add_test(NAME cli_options COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_options_test.sh $<TARGET_FILE:adam>)

# adam_sim: physics behaviour and determinism (a few simulated seconds per test).
add_executable(adam_sim_tests
  sim/simulation_test.cpp
  sim/evaluation_test.cpp
  sim/fidelity_test.cpp
  sim/export_test.cpp
  sim/engine_test.cpp
  sim/controller_test.cpp
  sim/task_test.cpp
  sim/terrain_test.cpp
  sim/support_points_test.cpp
  sim/rollout_test.cpp
  sim/option_table_test.cpp
  sim/episode_test.cpp
)
target_link_libraries(adam_sim_tests PRIVATE adam_sim adam_core PkgConfig::ODE GTest::gtest_main)
target_compile_definitions(adam_sim_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                                  ADAM_PAPERS_DIR="${PROJECT_SOURCE_DIR}/papers")
# export_test uses the deterministic random robots of geometry/detail/random_robot.hpp.
target_include_directories(adam_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/geometry ${CMAKE_CURRENT_SOURCE_DIR}/shared)
gtest_discover_tests(adam_sim_tests DISCOVERY_TIMEOUT 60)

# Refinement (optim/refine) and its continuous algorithms (optim/algorithms).
add_executable(adam_refine_tests
  optim/refine_test.cpp
  optim/continuous_algorithm_test.cpp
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
  optim/genes_test.cpp
  optim/tree_ga_test.cpp
  optim/evolution_run_test.cpp
  optim/run_folder_test.cpp
  optim/memetic_test.cpp
  optim/search_algorithm_test.cpp
)
target_link_libraries(adam_optim_tests PRIVATE adam_optim adam_sim adam_core GTest::gtest_main)
target_compile_definitions(adam_optim_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_include_directories(adam_optim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/optim)
gtest_discover_tests(adam_optim_tests DISCOVERY_TIMEOUT 60)

# adam_sim_measure (src/sim/measure): the raw-ODE anchor of `adam bench sim` repeats a run
# exactly; `adam bench accuracy`'s rows on worm5, a short window.
add_executable(adam_sim_measure_tests sim/sim_measure_test.cpp)
target_link_libraries(adam_sim_measure_tests PRIVATE adam_sim_measure adam_sim adam_core GTest::gtest_main)
gtest_discover_tests(adam_sim_measure_tests DISCOVERY_TIMEOUT 60)
add_executable(adam_accuracy_tests sim/accuracy_test.cpp)
target_link_libraries(adam_accuracy_tests PRIVATE adam_sim_measure adam_sim adam_core GTest::gtest_main
                      nlohmann_json::nlohmann_json)
gtest_discover_tests(adam_accuracy_tests DISCOVERY_TIMEOUT 60)

# adam_suite (optim/suite): the suite's statistics against values computed with scipy 1.10.
add_executable(adam_suite_stats_tests suite/suite_stats_test.cpp)
target_link_libraries(adam_suite_stats_tests PRIVATE adam_suite GTest::gtest_main)
gtest_discover_tests(adam_suite_stats_tests DISCOVERY_TIMEOUT 60)

# ---- Hardening (issue 9; docs/reliability.md): soak, crash safety, fault injection -------
# adam_soak builds, validates and briefly simulates random robots; `soak` (a million robots,
# label soak) stays out of the default run, soak_smoke keeps the program working in it.
add_executable(adam_soak soak/adam_soak.cpp)
target_link_libraries(adam_soak PRIVATE adam_optim adam_sim adam_geometry adam_core Threads::Threads)
add_test(NAME soak COMMAND adam_soak --robots 1000000)
set_tests_properties(soak PROPERTIES LABELS soak TIMEOUT 7200)
add_test(NAME soak_smoke COMMAND adam_soak --robots 5000 --recheck-every 500)
set_tests_properties(soak_smoke PROPERTIES TIMEOUT 300)
# Fault injection: NaN in running simulations (ODE calls interposed by the test), an
# evaluation farm that dies mid-run (tests/crash/fault_injection_test.cpp).
add_executable(adam_crash_tests crash/fault_injection_test.cpp)
target_link_libraries(adam_crash_tests PRIVATE adam_optim adam_sim adam_core PkgConfig::ODE GTest::gtest_main
                                               ${CMAKE_DL_LIBS})
target_compile_definitions(adam_crash_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_include_directories(adam_crash_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(adam_crash_tests DISCOVERY_TIMEOUT 60)
# Crash safety: SIGKILL `adam evolve` at random moments and resume. 12 kills in the default
# run; crash_kill_resume (label crash) does 200.
add_test(NAME crash_kill_resume_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crash/kill_resume_test.sh $<TARGET_FILE:adam>
                 ${CMAKE_CURRENT_BINARY_DIR}/crash_kill_resume_quick 12 1)
set_tests_properties(crash_kill_resume_quick PROPERTIES TIMEOUT 600)
add_test(NAME crash_kill_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crash/kill_resume_test.sh $<TARGET_FILE:adam>
                 ${CMAKE_CURRENT_BINARY_DIR}/crash_kill_resume 200 2)
set_tests_properties(crash_kill_resume PROPERTIES LABELS crash TIMEOUT 3600)
add_test(NAME crash_script_vanishes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crash/script_vanishes_test.sh $<TARGET_FILE:adam> ${PROJECT_SOURCE_DIR}/data
                 ${CMAKE_CURRENT_BINARY_DIR}/crash_script_vanishes)
set_tests_properties(crash_script_vanishes PROPERTIES TIMEOUT 600)
# ---- end of the hardening block ------------------------------------------------------------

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

# ---- Evaluation over MPI (issue 8; docs/mpi.md), label `mpi`, in the default run ----------
# The wire format without MPI; then `mpirun -np 3 --oversubscribe` on localhost: equality
# with the local farm, a worker rank killed or hung mid-run, Ctrl-C and resume, root.
add_executable(adam_mpi_tests mpi/wire_format_test.cpp)
target_link_libraries(adam_mpi_tests PRIVATE adam_mpi adam_optim adam_sim adam_core GTest::gtest_main)
target_compile_definitions(adam_mpi_tests PRIVATE ADAM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(adam_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mpi)
foreach(case equals_local search_equals_local worker_killed worker_killed_recovery worker_hung worker_hung_recovery interrupt_resume suite optimize
        bench_mpi stop_cancels root_message)
  add_test(NAME mpi_${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh ${case} $<TARGET_FILE:adam> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_${case})
  set_tests_properties(mpi_${case} PROPERTIES LABELS mpi TIMEOUT 180 SKIP_RETURN_CODE 77)
endforeach()

# The Python module (src/python, docs/python.md): pytest on Debian's python3 (python3-pytest,
# python3-numpy, python3-scipy; installed by setup.sh), label `python`: every result against
# the command line's, the examples of examples/ (~1 min).
if(ADAM_BUILD_PYTHON)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ADAM_BIN=$<TARGET_FILE:adam>;ADAM_DATA=${PROJECT_SOURCE_DIR}/data;ADAM_SOURCE=${PROJECT_SOURCE_DIR}")
endif()
