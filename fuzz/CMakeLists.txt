# Fuzzing (docs/reliability.md). The fuzz targets are plain functions (fuzz_targets.cpp):
#  - every build with tests replays fuzz/regressions/<target>/ and data/*.adam through them
#    (CTest tests fuzz_regressions_<target>, label `fuzz`), so every input a fuzzer ever
#    found stays a test of the ordinary gcc build; fuzz/pending/<target>/ holds the inputs of
#    bugs not fixed yet, replayed by fuzz_pending_<target>, which passes while they still fail;
#  - with -DADAM_FUZZ=ON (clang only; scripts/ci_fuzz.sh configures build-fuzz/ with
#    -fsanitize=address,undefined,fuzzer-no-link) one libFuzzer binary per target is built.
option(ADAM_FUZZ "Build the libFuzzer binaries adam_fuzz_<target> (needs clang)" OFF)

set(ADAM_FUZZ_TARGETS parse roundtrip validate)

add_library(adam_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(adam_fuzz_targets PUBLIC adam_geometry adam_core)

if(ADAM_BUILD_TESTS)
  add_executable(adam_fuzz_replay replay.cpp)
  target_link_libraries(adam_fuzz_replay PRIVATE adam_fuzz_targets)
  foreach(target IN LISTS ADAM_FUZZ_TARGETS)
    set(seeds)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target})
      set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target})
    endif()
    add_test(NAME fuzz_regressions_${target}
             COMMAND adam_fuzz_replay ${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}
                     ${PROJECT_SOURCE_DIR}/data ${seeds})
    set_tests_properties(fuzz_regressions_${target} PROPERTIES LABELS fuzz TIMEOUT 300)
    # Inputs of bugs found and not fixed yet (fuzz/pending/README.md): they must still fail.
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/pending/${target})
      add_test(NAME fuzz_pending_${target}
               COMMAND adam_fuzz_replay ${target} --expect-failure ${CMAKE_CURRENT_SOURCE_DIR}/pending/${target})
      set_tests_properties(fuzz_pending_${target} PROPERTIES LABELS fuzz TIMEOUT 300)
    endif()
  endforeach()
endif()

if(ADAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ADAM_FUZZ needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  foreach(target IN LISTS ADAM_FUZZ_TARGETS)
    add_executable(adam_fuzz_${target} fuzz_entry.cpp)
    target_compile_definitions(adam_fuzz_${target} PRIVATE ADAM_FUZZ_TARGET=fuzz_${target})
    target_link_libraries(adam_fuzz_${target} PRIVATE adam_fuzz_targets)
    target_link_options(adam_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
