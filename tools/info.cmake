# tools/info.cmake: puppet-info, the pack generators (fixture pack, golden pack + fuzz
# seeds), their tool tests and the libFuzzer harness of the pack loader. Owner: pack (issue 2).

add_executable(puppet-info ${CMAKE_SOURCE_DIR}/tools/info/puppet_info.c)
target_link_libraries(puppet-info PRIVATE pp_runtime)
install(TARGETS puppet-info RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# pp-golden-pack OUT | --corpus DIR: tests/golden/pack_v1.pack and tests/fuzz/corpus/pack/.
add_executable(pp-golden-pack ${CMAKE_SOURCE_DIR}/tools/info/golden_pack.c)
target_link_libraries(pp-golden-pack PRIVATE pp_runtime)

# pp-fixture-pack OUT: a pack from the test fixtures (make demo, until the bake exists).
add_executable(pp-fixture-pack ${CMAKE_SOURCE_DIR}/tools/info/fixture_pack.c)
target_link_libraries(pp-fixture-pack PRIVATE pp_testsupport)

# Tool tests: tools/info/test_info.cmake runs the binaries and checks exit codes/messages.
foreach(case usage check-good check-corrupt summary json fixture-pack)
  add_test(NAME tools/puppet-info/${case}
    COMMAND ${CMAKE_COMMAND} -DCASE=${case} -DINFO=$<TARGET_FILE:puppet-info>
            -DGOLDEN_GEN=$<TARGET_FILE:pp-golden-pack> -DFIXTURE_GEN=$<TARGET_FILE:pp-fixture-pack>
            -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/test-tmp/info-${case}
            -P ${CMAKE_SOURCE_DIR}/tools/info/test_info.cmake)
  set_tests_properties(tools/puppet-info/${case} PROPERTIES TIMEOUT 300)
endforeach()

# The fuzz harness without libFuzzer: replays the seed corpus in every test build (plain
# and ASan+UBSan), where checksums are enforced.
add_executable(pack_fuzz_replay ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_pack.c ${CMAKE_SOURCE_DIR}/tests/fuzz/replay_main.c)
target_link_libraries(pack_fuzz_replay PRIVATE pp_runtime)
add_test(NAME fuzz/pack-corpus-replay COMMAND pack_fuzz_replay ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/pack)
set_tests_properties(fuzz/pack-corpus-replay PROPERTIES TIMEOUT 300)

# libFuzzer harness: clang only. The runtime sources are compiled into the harness with
# the fuzzer instrumentation and FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION (checksum
# mismatches ignored so mutations reach the field checks). Other areas may add harnesses
# with add_dependencies(pp_fuzz_targets <their target>); scripts/fuzz.sh runs bin/fuzz_*.
if(PP_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(WARNING "PP_FUZZ=ON needs clang (CC=clang); the fuzz harnesses are not built")
  else()
    set(PP_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_executable(fuzz_pack ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_pack.c ${PP_RUNTIME_SOURCES})
    target_include_directories(fuzz_pack PRIVATE ${CMAKE_SOURCE_DIR}/runtime)
    target_compile_definitions(fuzz_pack PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
    target_compile_options(fuzz_pack PRIVATE ${PP_FUZZ_FLAGS})
    target_link_options(fuzz_pack PRIVATE ${PP_FUZZ_FLAGS})
    target_link_libraries(fuzz_pack PRIVATE m PkgConfig::YAML)
    if(NOT TARGET pp_fuzz_targets)
      add_custom_target(pp_fuzz_targets)
    endif()
    add_dependencies(pp_fuzz_targets fuzz_pack)
  endif()
endif()
