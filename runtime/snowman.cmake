# runtime/snowman.cmake: the snowman (issue 14, paper 4): its speeds from its proportions.
# The fit's unit test is tests/runtime/world/test_snowman.c (built with the world's tests).
# runtime/world/snowman_sweep: snowmen of three sizes on the reference pack scaled
# (pp_character_desc.scale) against packs baked at each size, with both baselines
# (tests/runtime/world/snowman_sweep_test.sh; the figures are in its header).
if(TARGET puppet-gen AND TARGET puppet-bake AND TARGET puppet-run)
  add_test(NAME runtime/world/snowman_sweep
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/world/snowman_sweep_test.sh $<TARGET_FILE:puppet-gen>
            $<TARGET_FILE:puppet-bake> $<TARGET_FILE:puppet-run> ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/test-tmp/world/snowman_sweep)
  set_tests_properties(runtime/world/snowman_sweep PROPERTIES TIMEOUT 600)
endif()

# The snowman pack (a ctest fixture) and snowmen made from stacks of balls coming alive on
# it at their own scale (tests/runtime/world/snowman_living_test.c).
if(TARGET puppet-bake AND TARGET pp_character)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp/world)   # the pack's directory in a fresh build tree
  add_test(NAME runtime/world/bake_snowman
    COMMAND puppet-bake ${CMAKE_SOURCE_DIR}/content/snowman/snowman.bake.yaml
            -o ${CMAKE_BINARY_DIR}/test-tmp/world/snowman.pack -j 2 -q)
  set_tests_properties(runtime/world/bake_snowman PROPERTIES FIXTURES_SETUP snowman_pack TIMEOUT 300)
  add_executable(snowman_living_test ${CMAKE_SOURCE_DIR}/tests/runtime/world/snowman_living_test.c)
  target_link_libraries(snowman_living_test PRIVATE pp_character pp_testsupport)
  add_test(NAME runtime/world/snowman_living
    COMMAND snowman_living_test ${CMAKE_BINARY_DIR}/test-tmp/world/snowman.pack
            ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml)
  set_tests_properties(runtime/world/snowman_living PROPERTIES FIXTURES_REQUIRED snowman_pack
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The puppet's scenarios (walk, crouch, jump, ragdoll, get up) on snowmen of three sizes
# (tests/runtime/world/snowman_scenarios_test.sh).
if(TARGET puppet-bake AND TARGET puppet-run)
  add_test(NAME runtime/world/snowman_scenarios
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/world/snowman_scenarios_test.sh $<TARGET_FILE:puppet-run>
            ${CMAKE_BINARY_DIR}/test-tmp/world/snowman.pack ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/test-tmp/world/snowman_scenarios)
  set_tests_properties(runtime/world/snowman_scenarios PROPERTIES FIXTURES_REQUIRED snowman_pack
                       SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The snowman comes alive: a stack of three balls becomes a living snowman the phone drives
# (tests/runtime/world/snowman_alive_test.sh; runtime/character/pp_snowmen.h).
if(TARGET puppet-bake AND TARGET puppet-run AND TARGET test_puppet)
  add_test(NAME runtime/world/snowman_alive
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/world/snowman_alive_test.sh $<TARGET_FILE:puppet-run>
            ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack ${CMAKE_BINARY_DIR}/test-tmp/world/snowman.pack
            ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/world/snowman_alive)
  set_tests_properties(runtime/world/snowman_alive PROPERTIES FIXTURES_REQUIRED "snowman_pack;character_puppet"
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
