# SPDX-License-Identifier: Apache-2.0
find_package(benchmark REQUIRED)
add_executable(ntoa-bench ntoa_bench.cpp)
target_link_libraries(ntoa-bench PRIVATE ntoa::firmware ntoa::sim ntoa_test_support benchmark::benchmark ntoa_warnings)
set_target_properties(ntoa-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
if(NTOA_BUILD_TESTS)
  # Runs every benchmark briefly: proves the binary works; timing is never asserted in a test.
  add_test(NAME bench.Smoke COMMAND ntoa-bench --benchmark_min_time=0.001)
endif()
