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
