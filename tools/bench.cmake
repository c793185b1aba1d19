# tools/bench.cmake: puppet-bench, the runtime animation-core benchmark. Owner: core (issue 2).
# Pure C on the runtime library; the ctest runs it in --smoke mode (never asserts time).

add_executable(puppet-bench ${CMAKE_SOURCE_DIR}/tools/bench/puppet_bench.c
  ${CMAKE_SOURCE_DIR}/tests/support/fixtures.c)
target_include_directories(puppet-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_link_libraries(puppet-bench PRIVATE pp_runtime)
add_test(NAME tools/puppet_bench_smoke COMMAND puppet-bench --smoke)
set_tests_properties(tools/puppet_bench_smoke PROPERTIES TIMEOUT 300)
