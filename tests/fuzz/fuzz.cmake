# tests/fuzz/fuzz.cmake: the harnesses of every input format besides the pack (that one is
# in tools/info.cmake): expression, trace, state machine (bound to the character fixture),
# bake manifest, BVH, glTF/GLB import (tinygltf + Draco), the phone bridge's messages. Owner: hardening (issue 17).
#
# Every build replays each harness over its seed corpus tests/fuzz/corpus/<name>/ (the
# project's own files plus the regression inputs of the findings) without libFuzzer, so
# the plain and the ASan+UBSan suites run them too: fuzz/<name>-corpus-replay.
# With PP_FUZZ=ON (clang) each harness is also a libFuzzer binary bin/fuzz_<name>, built
# by the pp_fuzz_targets target; scripts/fuzz.sh runs them. The fuzz build instruments
# every TU (CMakeLists.txt adds -fsanitize=fuzzer-no-link with ASan+UBSan) but builds
# only what the harnesses link: no CGAL, no OpenSubdiv.

set(_pp_fuzz_harnesses expr trace)
set(_pp_fuzz_libs_expr pp_runtime)
set(_pp_fuzz_libs_trace pp_character)
if(TARGET pp_character)
  list(APPEND _pp_fuzz_harnesses sm)
  set(_pp_fuzz_libs_sm pp_character pp_testsupport)
  set(_pp_fuzz_extra_sm ${CMAKE_SOURCE_DIR}/tests/runtime/character/character_fixture.c)
  set(_pp_fuzz_incs_sm ${CMAKE_SOURCE_DIR}/tests/runtime/character)
else()
  list(REMOVE_ITEM _pp_fuzz_harnesses trace)
endif()
if(TARGET pp_manifest)
  list(APPEND _pp_fuzz_harnesses manifest)
  set(_pp_fuzz_libs_manifest pp_manifest)
endif()
if(TARGET pp_import)
  list(APPEND _pp_fuzz_harnesses bvh gltf)
  set(_pp_fuzz_libs_bvh pp_import)
  set(_pp_fuzz_libs_gltf pp_import)
endif()

# the phone bridge's messages (tools/phone: pure C, compiled into the harness)
list(APPEND _pp_fuzz_harnesses phone)
set(_pp_fuzz_libs_phone pp_runtime)
set(_pp_fuzz_extra_phone ${CMAKE_SOURCE_DIR}/tools/phone/pp_phone_proto.c)
set(_pp_fuzz_incs_phone ${CMAKE_SOURCE_DIR}/tools/phone)

if(PP_FUZZ AND CMAKE_C_COMPILER_ID MATCHES "Clang" AND NOT TARGET pp_fuzz_targets)
  add_custom_target(pp_fuzz_targets)
endif()
foreach(h ${_pp_fuzz_harnesses})
  set(_src ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_${h}.c)
  add_executable(${h}_fuzz_replay ${_src} ${_pp_fuzz_extra_${h}} ${CMAKE_SOURCE_DIR}/tests/fuzz/replay_main.c)
  target_link_libraries(${h}_fuzz_replay PRIVATE ${_pp_fuzz_libs_${h}})
  target_include_directories(${h}_fuzz_replay PRIVATE ${_pp_fuzz_incs_${h}})
  add_test(NAME fuzz/${h}-corpus-replay COMMAND ${h}_fuzz_replay ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${h})
  set_tests_properties(fuzz/${h}-corpus-replay PROPERTIES TIMEOUT 300)
  if(PP_FUZZ AND CMAKE_C_COMPILER_ID MATCHES "Clang")
    add_executable(fuzz_${h} ${_src} ${_pp_fuzz_extra_${h}})
    target_link_libraries(fuzz_${h} PRIVATE ${_pp_fuzz_libs_${h}})
    target_include_directories(fuzz_${h} PRIVATE ${_pp_fuzz_incs_${h}})
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer,address,undefined)
    add_dependencies(pp_fuzz_targets fuzz_${h})
  endif()
endforeach()
