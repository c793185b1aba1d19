# tests/web/web.cmake: the WebAssembly runtime's tests in the native build (issue 13).
# The module itself is built apart with emscripten (`make web` -> build-web/); these tests
# skip (77) when it is absent.
#
# puppet-run-nophysics: puppet-run over the same character sources without the ODE ragdoll
# (no PP_HAVE_PHYSICS), i.e. the configuration of the web build, so that the WASM replay
# can be compared frame by frame on every trace, ragdoll states included.
set(PP_WEB_BUILD_DIR "${CMAKE_SOURCE_DIR}/build-web" CACHE PATH "emscripten build of runtime/web (make web)")
if(TARGET puppet-run)
  add_library(pp_character_nophysics STATIC ${PP_CHARACTER_SOURCES})
  target_include_directories(pp_character_nophysics PUBLIC ${CMAKE_SOURCE_DIR}/runtime/character)
  target_link_libraries(pp_character_nophysics PUBLIC pp_runtime m)
  add_executable(puppet-run-nophysics ${CMAKE_SOURCE_DIR}/tools/run/puppet_run.c)
  target_link_libraries(puppet-run-nophysics PRIVATE pp_character_nophysics)
  # the page's API compiled natively too: the native warnings (-Werror in CI) see it, and
  # its header compiles as C++
  add_library(pp_web_native STATIC ${CMAKE_SOURCE_DIR}/runtime/web/pp_web.c)
  target_include_directories(pp_web_native PUBLIC ${CMAKE_SOURCE_DIR}/runtime/web)
  target_link_libraries(pp_web_native PUBLIC pp_character_nophysics)
  if(TARGET pp_runtime_draco)
    target_link_libraries(pp_web_native PUBLIC pp_runtime_draco)
    target_compile_definitions(pp_web_native PRIVATE PP_WEB_HAVE_DRACO=1)
  endif()
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/pp_web_header_check.cc
       CONTENT "#include \"pp_web.h\"\nint pp_web_header_check_cc() { return 0; }\n")
  add_library(pp_web_header_check OBJECT ${CMAKE_BINARY_DIR}/pp_web_header_check.cc)
  target_include_directories(pp_web_header_check PRIVATE ${CMAKE_SOURCE_DIR}/runtime/web)

  add_test(NAME web/replay
    COMMAND ${PP_NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/web/replay_test.mjs
            --module ${PP_WEB_BUILD_DIR}/site/pp_web.js --run $<TARGET_FILE:puppet-run>
            --run-nophysics $<TARGET_FILE:puppet-run-nophysics>
            --pack ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack
            --sm ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml --traces ${CMAKE_SOURCE_DIR}/content/puppet/traces
            --tmp ${CMAKE_BINARY_DIR}/test-tmp/web)
  # the page's API: bad packs and machines give codes and readable messages; the readers
  add_test(NAME web/api
    COMMAND ${PP_NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/web/api_test.mjs
            --module ${PP_WEB_BUILD_DIR}/site/pp_web.js --pack ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack
            --sm ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml
            --trace ${CMAKE_SOURCE_DIR}/content/puppet/traces/speed_sweep.trace)
  set_tests_properties(web/replay web/api PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # the AR page in Debian's chromium (playwright-core + iwer from tools/node), served by
  # puppet-view --phone --site over HTTPS: WebXR immersive-ar with a hit test and the replay
  # of a scenario trace against puppet-run-nophysics, the magic window through emulated
  # device orientation, bad packs on screen. A browser and a software GPU take both cores:
  # RUN_SERIAL, label "browser" (ctest -LE browser leaves it out). Skips (77) without
  # chromium, the node packages or the web build.
  # puppet-view is defined after this file: its path (the test skips when it is absent)
  add_test(NAME web/browser
    COMMAND ${PP_NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/web/browser_test.mjs
            --view ${CMAKE_BINARY_DIR}/bin/puppet-view --pack ${PP_WEB_BUILD_DIR}/site/puppet.pack
            --sm ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml --site ${PP_WEB_BUILD_DIR}/site
            --run $<TARGET_FILE:puppet-run-nophysics> --trace ${CMAKE_SOURCE_DIR}/content/puppet/traces/jump_valid.trace
            --work ${CMAKE_BINARY_DIR}/test-tmp/web-browser)
  set_tests_properties(web/browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE LABELS "browser;serial")
  # the pack's textures on the page (the Knight from ../shared/data, baked here): drawn, and
  # a bad texture record warned about and drawn in the flat colour
  if(TARGET puppet-bake)
    add_test(NAME web/textures
      COMMAND ${PP_NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/web/textures_test.mjs
              --bake $<TARGET_FILE:puppet-bake> --manifest ${CMAKE_SOURCE_DIR}/tests/bake/data/knight.bake.yaml
              --sm ${CMAKE_SOURCE_DIR}/content/puppet/traces/locomotion_only.sm.yaml --site ${PP_WEB_BUILD_DIR}/site
              --work ${CMAKE_BINARY_DIR}/test-tmp/web-textures)
    set_tests_properties(web/textures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE LABELS "browser;serial")
  endif()
  if(TEST runtime/character/bake_puppet)
    set_tests_properties(web/replay web/api PROPERTIES FIXTURES_REQUIRED character_puppet)
  endif()
endif()
