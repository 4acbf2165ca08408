# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (clang, the `fuzz` preset): every place outside data enters the firmware or the
# simulator. Each CTest entry runs one target for a bounded number of executions from its seed corpus
# (tests/fuzz/run_fuzz.sh); docs/reliability.md has the command for long runs.
set(NTOA_FUZZ_RUNS 200000 CACHE STRING "executions per fuzz target in the test suite")

# tests/support's header-only fakes (fake_clock.hpp); the fuzz preset does not build the rest of tests/support.
set(_support ${PROJECT_SOURCE_DIR}/tests/support)
add_executable(ntoa-fuzz-seeds make_seeds.cpp)
target_link_libraries(ntoa-fuzz-seeds PRIVATE ntoa_scenario ntoa_warnings)
target_include_directories(ntoa-fuzz-seeds PRIVATE ${_support})

foreach(target frames app_receive step scenario)
  add_executable(ntoa-fuzz-${target} fuzz_${target}.cpp)
  target_link_libraries(ntoa-fuzz-${target} PRIVATE ntoa_scenario ntoa_warnings)
  target_include_directories(ntoa-fuzz-${target} PRIVATE ${_support})
  target_link_options(ntoa-fuzz-${target} PRIVATE -fsanitize=fuzzer)
endforeach()

set(_scenarios ${PROJECT_SOURCE_DIR}/tests/host_sim/scenarios)
# The receive path runs a whole control loop per input: fewer executions in the same time. The step runs six
# controllers (three scalars, two modes, the obstacle moved before each) and an SVD per input: half the
# executions (it was the suite's longest test, 305 s for 200,000).
set(_runs_frames ${NTOA_FUZZ_RUNS})
math(EXPR _runs_step "${NTOA_FUZZ_RUNS} / 2")
set(_runs_scenario ${NTOA_FUZZ_RUNS})
math(EXPR _runs_app_receive "${NTOA_FUZZ_RUNS} / 10")
foreach(target frames app_receive step scenario)
  string(REPLACE "app_receive" "app" _seed_dir ${target})
  add_test(NAME fuzz.${target}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:ntoa-fuzz-${target}> ${_runs_${target}}
                   ${CMAKE_CURRENT_BINARY_DIR}/runs/${target} $<TARGET_FILE:ntoa-fuzz-seeds> ${_seed_dir} ${_scenarios})
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT 1200)
endforeach()
