# runtime/character.cmake: the runtime character (stick + state machine + lookup + blend +
# jump + ragdoll), puppet-run and their tests. Owner: character (issue 5).
#
# pp_character: pure C11 like pp_runtime (runtime/character/*.c), linked with the ODE
# ragdoll library pp_runtime_physics when that target exists.

file(GLOB PP_CHARACTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/character/*.c)
add_library(pp_character STATIC ${PP_CHARACTER_SOURCES})
target_include_directories(pp_character PUBLIC ${CMAKE_SOURCE_DIR}/runtime/character)
target_link_libraries(pp_character PUBLIC pp_runtime m)
if(TARGET pp_runtime_physics)
  target_link_libraries(pp_character PUBLIC pp_runtime_physics)
  target_compile_definitions(pp_character PUBLIC PP_HAVE_PHYSICS=1)
endif()
set_target_properties(pp_character PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Public headers compile as C and as C++.
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/pp_character_headers_check.cc
     CONTENT "#include \"pp_character.h\"\n#include \"pp_trace.h\"\n#include \"pp_logic.h\"\n#include \"logic_pick_up.h\"\n#include \"logic_carry.h\"\n#include \"logic_locomotion.h\"\n#include \"logic_clip.h\"\n#include \"logic_jump.h\"\n#include \"logic_ragdoll.h\"\n#include \"logic_get_up.h\"\n#include \"logic_roll.h\"\nint pp_character_headers_check_cc() { return 0; }\n")
add_library(pp_character_headers_check OBJECT ${CMAKE_BINARY_DIR}/pp_character_headers_check.cc)
target_include_directories(pp_character_headers_check PRIVATE ${CMAKE_SOURCE_DIR}/runtime ${CMAKE_SOURCE_DIR}/runtime/world
                           ${CMAKE_SOURCE_DIR}/runtime/character)

# puppet-run: replays a phone trace through a character, writes frames + metrics.
add_executable(puppet-run ${CMAKE_SOURCE_DIR}/tools/run/puppet_run.c)
target_link_libraries(puppet-run PRIVATE pp_character)

# Tests: tests/runtime/character/test_*.c, one ctest each. Those that build a pack with a
# probed lookup table need pp_probe (CGAL); they are left out when it is not configured.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp/character)
file(GLOB PP_CHARACTER_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/runtime/character/test_*.c)
foreach(src ${PP_CHARACTER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  set(_needs_probe OFF)
  if(name MATCHES "locomotion|determinism|puppet|motion")
    set(_needs_probe ON)
  endif()
  if(_needs_probe AND NOT TARGET pp_probe)
    continue()
  endif()
  add_executable(${name} ${src} ${CMAKE_SOURCE_DIR}/tests/runtime/character/character_fixture.c)
  target_link_libraries(${name} PRIVATE pp_character pp_testsupport)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/runtime/character)
  if(_needs_probe)
    target_link_libraries(${name} PRIVATE pp_probe)
    target_compile_definitions(${name} PRIVATE PP_HAVE_PROBE=1)
  endif()
  target_compile_definitions(${name} PRIVATE PP_PUPPET_RUN="$<TARGET_FILE:puppet-run>")
  add_test(NAME runtime/character/${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(runtime/character/${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# The default puppet baked by puppet-bake from content/puppet/puppet.bake.yaml (a ctest
# fixture), for test_puppet: the real character's speed sweep, beyond-the-border run and
# metrics. test_puppet skips (77) when the pack could not be made.
if(TARGET puppet-bake AND TARGET test_puppet)
  add_test(NAME runtime/character/bake_puppet
    COMMAND puppet-bake ${CMAKE_SOURCE_DIR}/content/puppet/puppet.bake.yaml
            -o ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack -j 2 -q)
  set_tests_properties(runtime/character/bake_puppet PROPERTIES FIXTURES_SETUP character_puppet TIMEOUT 300)
  set_tests_properties(runtime/character/test_puppet PROPERTIES FIXTURES_REQUIRED character_puppet)
  # the world's logics through the whole character on the baked puppet (issue 14)
  set_tests_properties(runtime/character/test_character_world PROPERTIES FIXTURES_REQUIRED character_puppet)
endif()

# The paper's machine (content/puppet/puppet.sm.yaml) on the baked puppet: every scenario
# trace gives its expected state sequence (tests/runtime/character/scenarios_test.sh).
if(TARGET puppet-bake AND TARGET test_puppet)
  add_test(NAME runtime/character/scenarios
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/character/scenarios_test.sh $<TARGET_FILE:puppet-run>
            ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/test-tmp/character/scenarios)
  set_tests_properties(runtime/character/scenarios PROPERTIES FIXTURES_REQUIRED character_puppet
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
  # puppet-run --check: every warning and binding error of a machine against the pack
  add_test(NAME runtime/character/check
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/character/check_test.sh $<TARGET_FILE:puppet-run>
            ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/test-tmp/character/check)
  set_tests_properties(runtime/character/check PROPERTIES FIXTURES_REQUIRED character_puppet
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# A real character (RobotExpressive from ../shared/data; skips without it): bake, speed
# sweep scaled to its speeds, lookup against both baselines
# (tests/runtime/character/real_sweep_test.sh).
if(TARGET puppet-bake AND TARGET puppet-run)
  add_test(NAME runtime/character/real_sweep
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/character/real_sweep_test.sh $<TARGET_FILE:puppet-bake>
            $<TARGET_FILE:puppet-run> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/character/real_sweep)
  set_tests_properties(runtime/character/real_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# Declared axis inputs on the KayKit Knight's speed x direction space (../shared/data;
# skips without it): forwards, backwards and sideways sweeps against its speed-only space
# (tests/runtime/character/directional_test.sh).
if(TARGET puppet-bake AND TARGET puppet-run)
  add_test(NAME runtime/character/directional
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/character/directional_test.sh $<TARGET_FILE:puppet-bake>
            $<TARGET_FILE:puppet-run> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/character/directional)
  set_tests_properties(runtime/character/directional PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
