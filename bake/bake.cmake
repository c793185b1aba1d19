# bake/bake.cmake: the bake manifest, clip analysis, report, plot and the puppet-bake
# command, with their tests. Plain C11; the C++ libraries are reached through the shims
# of the other bake fragments (pp_import, pp_probe/pp_cgal, pp_image, mesh encoders).

# The manifest loader depends on nothing but the runtime and libyaml.
add_library(pp_manifest STATIC ${CMAKE_SOURCE_DIR}/bake/pp_manifest.c)
target_include_directories(pp_manifest PUBLIC ${CMAKE_SOURCE_DIR}/bake)
target_link_libraries(pp_manifest PUBLIC pp_runtime PRIVATE PkgConfig::YAML)

add_executable(test_manifest ${CMAKE_SOURCE_DIR}/tests/bake/test_manifest.c)
target_link_libraries(test_manifest PRIVATE pp_manifest pp_testsupport)
add_test(NAME bake/test_manifest COMMAND test_manifest WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(bake/test_manifest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Every content manifest validated against its JSON Schema by a real validator (ajv-cli).
add_test(NAME bake/schema_content
  COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bake/schema_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(bake/schema_content PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The bake proper needs the other bake fragments' libraries.
if(TARGET pp_import AND TARGET pp_probe AND TARGET pp_cgal AND TARGET pp_image)
  add_library(pp_bake STATIC
    ${CMAKE_SOURCE_DIR}/bake/pp_analysis.c
    ${CMAKE_SOURCE_DIR}/bake/pp_clip_compress.c
    ${CMAKE_SOURCE_DIR}/bake/pp_check.c
    ${CMAKE_SOURCE_DIR}/bake/pp_rig.c
    ${CMAKE_SOURCE_DIR}/bake/pp_report.c
    ${CMAKE_SOURCE_DIR}/bake/pp_plot.c
    ${CMAKE_SOURCE_DIR}/bake/pp_bake.c
    ${CMAKE_SOURCE_DIR}/bake/pp_inspect.c)
  target_include_directories(pp_bake PUBLIC ${CMAKE_SOURCE_DIR}/bake)
  target_link_libraries(pp_bake PUBLIC pp_manifest pp_import pp_probe pp_cgal pp_image pp_runtime
    Threads::Threads)
  if(TARGET pp_draco_encode AND TARGET pp_snowball)
    target_link_libraries(pp_bake PUBLIC pp_draco_encode pp_snowball)
    target_compile_definitions(pp_bake PRIVATE PP_BAKE_HAVE_MESH=1)
  endif()

  # puppet-info --check re-measures probes through pp_bake_check_hook (pp_bake.h).
  if(TARGET puppet-info)
    target_link_libraries(puppet-info PRIVATE pp_bake)
    target_compile_definitions(puppet-info PRIVATE PP_HAVE_BAKE_CHECK=1)
  endif()

  add_executable(puppet-bake ${CMAKE_SOURCE_DIR}/bake/puppet_bake.c)
  target_link_libraries(puppet-bake PRIVATE pp_bake)
  install(TARGETS puppet-bake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  add_executable(test_bake ${CMAKE_SOURCE_DIR}/tests/bake/test_bake.c)
  target_link_libraries(test_bake PRIVATE pp_bake pp_testsupport PkgConfig::YAML)
  add_test(NAME bake/test_bake COMMAND test_bake WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(bake/test_bake PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

  # the fused blend against the reference on every committed and shared character (issue 15)
  add_executable(test_pose_characters ${CMAKE_SOURCE_DIR}/tests/bake/test_pose_characters.c)
  target_link_libraries(test_pose_characters PRIVATE pp_bake pp_testsupport)
  add_test(NAME bake/test_pose_characters COMMAND test_pose_characters WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(bake/test_pose_characters PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  add_executable(test_clip_source ${CMAKE_SOURCE_DIR}/tests/bake/test_clip_source.c)
  target_link_libraries(test_clip_source PRIVATE pp_bake pp_testsupport)
  add_test(NAME bake/test_clip_source COMMAND test_clip_source WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(bake/test_clip_source PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # measured speeds, contacts and probes the same whatever rate the clips are stored at (issue 15)
  add_executable(test_analysis_rate ${CMAKE_SOURCE_DIR}/tests/bake/test_analysis_rate.c)
  target_link_libraries(test_analysis_rate PRIVATE pp_bake pp_testsupport)
  add_test(NAME bake/test_analysis_rate COMMAND test_analysis_rate WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(bake/test_analysis_rate PROPERTIES TIMEOUT 300)
  # compact clips: error bound, sizes, against the source (issue 15)
  add_executable(test_clip_compress ${CMAKE_SOURCE_DIR}/tests/bake/test_clip_compress.c)
  target_link_libraries(test_clip_compress PRIVATE pp_bake pp_testsupport)
  add_test(NAME bake/test_clip_compress COMMAND test_clip_compress WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(bake/test_clip_compress PROPERTIES TIMEOUT 300)

  add_test(NAME bake/bake_cli
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bake/bake_cli_test.sh $<TARGET_FILE:puppet-bake>
            ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bake-cli-test ${PP_SHARED_DIR})
  set_tests_properties(bake/bake_cli PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# puppet-info --check re-measures the probes of a baked pack (tests/tools/info_check_test.py).
if(TARGET puppet-bake AND TARGET puppet-info)
  find_program(PP_PYTHON3 python3)
  if(PP_PYTHON3)
    add_test(NAME tools/puppet-info/check_remeasure
      COMMAND ${PP_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/tools/info_check_test.py
              $<TARGET_FILE:puppet-bake> $<TARGET_FILE:puppet-info> ${CMAKE_SOURCE_DIR}
              ${CMAKE_BINARY_DIR}/info-check-test)
    set_tests_properties(tools/puppet-info/check_remeasure PROPERTIES TIMEOUT 300)
  endif()
endif()
