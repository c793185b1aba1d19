# tools/view.cmake: puppet-view, the runtime viewer (desktop GLFW + headless EGL), and its
# tests. Owner: view (issue 6).
#
#   pp_view_logic  input -> phone pose -> trace, HUD text (no GL; tested windowless)
#   pp_view_core   scene (pack, meshes, animation / character) + GL renderer + EGL context
#   puppet-view    the command (bin/puppet-view)
#   pp_phone_*     the phone bridge (--phone), tools/phone/phone.cmake
pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
pkg_check_modules(GLFW IMPORTED_TARGET glfw3)
include(${CMAKE_SOURCE_DIR}/tools/phone/phone.cmake)   # the phone bridge (issue 12)

add_library(pp_view_logic STATIC ${CMAKE_SOURCE_DIR}/tools/view/pp_view_logic.c)
target_include_directories(pp_view_logic PUBLIC ${CMAKE_SOURCE_DIR}/tools/view)
target_link_libraries(pp_view_logic PUBLIC pp_runtime)

add_executable(test_view_logic ${CMAKE_SOURCE_DIR}/tests/tools/view/test_view_logic.c)
target_link_libraries(test_view_logic PRIVATE pp_view_logic pp_testsupport)
target_compile_definitions(test_view_logic PRIVATE PP_VIEW_TMP="${CMAKE_BINARY_DIR}/test-tmp/view")
if(TARGET pp_character)
  target_link_libraries(test_view_logic PRIVATE pp_character)
  target_compile_definitions(test_view_logic PRIVATE PP_VIEW_HAVE_CHARACTER=1)
endif()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp/view)
add_test(NAME tools/view/logic COMMAND test_view_logic WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(tools/view/logic PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The scene's world for puppet-view --scene: focus, the phone's grab, the draw list (no GL).
add_library(pp_view_world STATIC ${CMAKE_SOURCE_DIR}/tools/view/pp_view_world.c)
target_include_directories(pp_view_world PUBLIC ${CMAKE_SOURCE_DIR}/tools/view)
target_link_libraries(pp_view_world PUBLIC pp_runtime)
if(TARGET pp_character)   # the scene's snowman comes alive (runtime/character/pp_snowmen.h)
  target_link_libraries(pp_view_world PUBLIC pp_character)
  target_compile_definitions(pp_view_world PUBLIC PP_VIEW_HAVE_SNOWMEN=1)
endif()
add_executable(test_view_world ${CMAKE_SOURCE_DIR}/tests/tools/view/test_view_world.c)
target_link_libraries(test_view_world PRIVATE pp_view_world pp_testsupport)
add_test(NAME tools/view/world COMMAND test_view_world WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(tools/view/world PROPERTIES TIMEOUT 300)
if(TARGET pp_character)   # the scene's snowman in the viewer's world (needs the snowman pack)
  add_executable(test_view_snowman ${CMAKE_SOURCE_DIR}/tests/tools/view/test_view_snowman.c)
  target_link_libraries(test_view_snowman PRIVATE pp_view_world pp_testsupport)
  add_test(NAME tools/view/snowman
    COMMAND test_view_snowman ${CMAKE_BINARY_DIR}/test-tmp/world/snowman.pack
            ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml)
  set_tests_properties(tools/view/snowman PROPERTIES FIXTURES_REQUIRED snowman_pack SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

if(NOT EPOXY_FOUND)
  message(STATUS "puppet-view: libepoxy not found; the viewer is not built")
  return()
endif()

# The shaders: tools/view/shaders/*.glsl (shared with the web page, runtime/web) as C
# strings with "#version 330 core" first, regenerated when a shader changes.
file(GLOB _view_shaders CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/view/shaders/*.glsl)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/generated/view/pp_view_shaders.h
  COMMAND ${CMAKE_COMMAND} -DMODE=c -DSHADER_DIR=${CMAKE_SOURCE_DIR}/tools/view/shaders
          -DOUT=${CMAKE_BINARY_DIR}/generated/view/pp_view_shaders.h -P ${CMAKE_SOURCE_DIR}/tools/view/shaders/embed.cmake
  DEPENDS ${_view_shaders} ${CMAKE_SOURCE_DIR}/tools/view/shaders/embed.cmake VERBATIM)
add_library(pp_view_core STATIC
  ${CMAKE_SOURCE_DIR}/tools/view/pp_view_scene.c
  ${CMAKE_SOURCE_DIR}/tools/view/pp_view_render.c
  ${CMAKE_SOURCE_DIR}/tools/view/pp_view_snowball.c
  ${CMAKE_BINARY_DIR}/generated/view/pp_view_shaders.h)
target_include_directories(pp_view_core PUBLIC ${CMAKE_SOURCE_DIR}/tools/view)
target_include_directories(pp_view_core PRIVATE ${CMAKE_BINARY_DIR}/generated/view)
target_link_libraries(pp_view_core PUBLIC pp_runtime PkgConfig::EPOXY)
if(TARGET pp_runtime_draco)
  target_link_libraries(pp_view_core PUBLIC pp_runtime_draco)
  target_compile_definitions(pp_view_core PRIVATE PP_VIEW_HAVE_DRACO=1)
endif()
if(TARGET pp_character)
  target_link_libraries(pp_view_core PUBLIC pp_character)
  target_compile_definitions(pp_view_core PUBLIC PP_VIEW_HAVE_CHARACTER=1)
endif()

add_executable(puppet-view ${CMAKE_SOURCE_DIR}/tools/view/puppet_view.c)
target_link_libraries(puppet-view PRIVATE pp_view_core pp_view_logic pp_view_world pp_image)
if(GLFW_FOUND)
  target_link_libraries(puppet-view PRIVATE PkgConfig::GLFW)
  target_compile_definitions(puppet-view PRIVATE PP_VIEW_HAVE_GLFW=1)
endif()
install(TARGETS puppet-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET pp_phone_server)
  target_link_libraries(puppet-view PRIVATE pp_phone_server)
  target_compile_definitions(puppet-view PRIVATE PP_VIEW_HAVE_PHONE=1
    PP_PHONE_WEB_DIR="${CMAKE_SOURCE_DIR}/web/phone" PP_PHONE_SITE_DIR="${CMAKE_SOURCE_DIR}/build-web/site")
endif()

# A pack from the test fixtures for the render tests (no bake needed).
set(_view_tmp ${CMAKE_BINARY_DIR}/test-tmp/view)
# GL tests run on software Mesa (llvmpipe) whatever the machine has.
set(_view_env "LIBGL_ALWAYS_SOFTWARE=1")
add_test(NAME tools/view/fixture-pack COMMAND pp-fixture-pack ${_view_tmp}/fixture.pack)
set_tests_properties(tools/view/fixture-pack PROPERTIES FIXTURES_SETUP view_pack TIMEOUT 300)

add_executable(test_view_render ${CMAKE_SOURCE_DIR}/tests/tools/view/test_view_render.c)
target_link_libraries(test_view_render PRIVATE pp_view_core pp_view_logic pp_testsupport)
target_compile_definitions(test_view_render PRIVATE PP_VIEW_PACK="${_view_tmp}/fixture.pack"
  PP_VIEW_TMP="${_view_tmp}")
add_test(NAME tools/view/render COMMAND test_view_render WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(tools/view/render PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  FIXTURES_REQUIRED view_pack ENVIRONMENT "${_view_env}")

# The command line: usage errors, a bad pack, headless PNG frames, determinism of the files.
add_test(NAME tools/view/cli
  COMMAND sh ${CMAKE_SOURCE_DIR}/tests/tools/view/cli_test.sh $<TARGET_FILE:puppet-view>
          ${_view_tmp}/fixture.pack ${_view_tmp}/cli)
set_tests_properties(tools/view/cli PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  FIXTURES_REQUIRED view_pack ENVIRONMENT "${_view_env}")

# The baked puppet (Draco meshes, lookup tables) driven by a runtime character, plus the
# state machine hot reload. Needs puppet-bake (0.4 s for the puppet) and pp_character.
if(TARGET puppet-bake AND TARGET pp_character)
  add_test(NAME tools/view/bake-puppet
    COMMAND puppet-bake ${CMAKE_SOURCE_DIR}/content/puppet/puppet.bake.yaml -o ${_view_tmp}/puppet.pack)
  set_tests_properties(tools/view/bake-puppet PROPERTIES FIXTURES_SETUP view_puppet TIMEOUT 300)
  add_test(NAME tools/view/render-character COMMAND test_view_render ${_view_tmp}/puppet.pack
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools/view/render-character PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    FIXTURES_REQUIRED view_puppet ENVIRONMENT "${_view_env}")
  # The snowballs as the baked OpenSubdiv LODs (issue 14): LOD choice, decode, shaded frame.
  add_executable(test_view_snowball ${CMAKE_SOURCE_DIR}/tests/tools/view/test_view_snowball.c)
  target_link_libraries(test_view_snowball PRIVATE pp_view_core pp_testsupport)
  add_test(NAME tools/view/snowball COMMAND test_view_snowball ${_view_tmp}/puppet.pack
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools/view/snowball PROPERTIES TIMEOUT 300
    FIXTURES_REQUIRED view_puppet ENVIRONMENT "${_view_env}")
  # The command on the full state machine (lift, drop, ragdoll, get up), headless.
  add_test(NAME tools/view/cli-character
    COMMAND puppet-view ${_view_tmp}/puppet.pack --sm ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml
            --trace ${CMAKE_SOURCE_DIR}/content/puppet/traces/drop_get_up.trace --size 96x64 --fps 15
            --strip ${_view_tmp}/cli-character-strip.png --quiet)
  set_tests_properties(tools/view/cli-character PROPERTIES TIMEOUT 300
    FIXTURES_REQUIRED view_puppet ENVIRONMENT "${_view_env}")
  # The desktop window (GLFW) under Xvfb: 30 fixed frames of a trace, exit 0 (skips without xvfb-run).
  add_test(NAME tools/view/window
    COMMAND sh ${CMAKE_SOURCE_DIR}/tests/tools/view/window_test.sh $<TARGET_FILE:puppet-view> ${_view_tmp}/puppet.pack
            ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml ${CMAKE_SOURCE_DIR}/content/puppet/traces/demo.trace)
  set_tests_properties(tools/view/window PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    FIXTURES_REQUIRED view_puppet ENVIRONMENT "${_view_env}")
  # The HUD's stick speed at --fps 1 equals the one at 30 fps (runtime sub-steps of <= 1/60 s).
  add_test(NAME tools/view/low-fps
    COMMAND sh ${CMAKE_SOURCE_DIR}/tests/tools/view/low_fps_test.sh $<TARGET_FILE:puppet-view> ${_view_tmp}/puppet.pack
            ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml ${CMAKE_SOURCE_DIR}/content/puppet/traces/demo.trace)
  set_tests_properties(tools/view/low-fps PROPERTIES TIMEOUT 300
    FIXTURES_REQUIRED view_puppet ENVIRONMENT "${_view_env}")
  # p, u and the foot skate only in states that use the blend space (tests/tools/view/hud_states_test.sh)
  add_test(NAME tools/view/hud-states
    COMMAND sh ${CMAKE_SOURCE_DIR}/tests/tools/view/hud_states_test.sh $<TARGET_FILE:puppet-view> ${_view_tmp}/puppet.pack
            ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml ${CMAKE_SOURCE_DIR}/content/puppet/traces/demo.trace
    WORKING_DIRECTORY ${_view_tmp})
  set_tests_properties(tools/view/hud-states PROPERTIES TIMEOUT 300
    FIXTURES_REQUIRED view_puppet ENVIRONMENT "${_view_env}")
  # The Knight from ../shared with one weapon set (meshes.exclude in the manifest): its
  # texture drawn, framed whole at 2.3 m (skipped when ../shared/data is absent).
  set(_knight_glb ${PP_SHARED_DIR}/data/kaykit-knight/Knight.glb)
  add_test(NAME tools/view/bake-knight
    COMMAND sh -c "rm -f \"$3\"; test -f \"$1\" || { echo 'Knight absent (../shared/data): skipped'; exit 77; }; \"$0\" \"$2\" -o \"$3\""
            $<TARGET_FILE:puppet-bake> ${_knight_glb} ${CMAKE_SOURCE_DIR}/tests/bake/data/knight-armed.bake.yaml
            ${_view_tmp}/knight.pack)
  set_tests_properties(tools/view/bake-knight PROPERTIES SKIP_RETURN_CODE 77 FIXTURES_SETUP view_knight TIMEOUT 300)
  add_test(NAME tools/view/render-knight COMMAND test_view_render --real ${_view_tmp}/knight.pack walk
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools/view/render-knight PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    FIXTURES_REQUIRED view_knight ENVIRONMENT "${_view_env}")
  # A mesh name that matches nothing: exit 1, the name's line:col, a suggestion, no pack.
  file(WRITE ${_view_tmp}/knight-typo.bake.yaml
    "character: {source: '${_knight_glb}'}\nclips: {idle: Idle}\nmeshes:\n  include: [Cube.125, Cube.1Z4]\n")
  add_test(NAME tools/view/bake-knight-bad-mesh
    COMMAND sh -c "rm -f \"$3\"; test -f \"$1\" || exit 77; \"$0\" \"$2\" -o \"$3\" 2>&1; test $? -eq 1 && test ! -e \"$3\" && echo bake-exit-ok"
            $<TARGET_FILE:puppet-bake> ${_knight_glb} ${_view_tmp}/knight-typo.bake.yaml ${_view_tmp}/knight-typo.pack)
  set_tests_properties(tools/view/bake-knight-bad-mesh PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    PASS_REGULAR_EXPRESSION "knight-typo.bake.yaml:4:23: error: meshes.include: mesh 'Cube.1Z4' not found.*did you mean 'Cube.124'.*bake-exit-ok")
  # A state machine with a typo: exit 1 with file:line:col naming the key.
  file(WRITE ${_view_tmp}/typo.sm.yaml "version: 1\ndefualt: locomotion\nstates:\n  locomotion: {logic: locomotion}\n")
  add_test(NAME tools/view/cli-bad-sm
    COMMAND sh -c "\"$1\" \"$2\" --sm \"$3\" --frames \"$4\" 2>&1; test $? -eq 1 && test ! -e \"$4\" && echo view-exit-ok"
            sh $<TARGET_FILE:puppet-view> ${_view_tmp}/puppet.pack ${_view_tmp}/typo.sm.yaml ${_view_tmp}/bad-sm-frames)
  set_tests_properties(tools/view/cli-bad-sm PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED view_puppet
    PASS_REGULAR_EXPRESSION "typo.sm.yaml:2:[0-9]+: error: .*defualt.*view-exit-ok")
endif()

# The phone bridge end to end (issue 12): the real server headless on loopback, a real
# WebSocket client (node ws), the replay through puppet-run. Skips without node/ws.
if(TARGET pp_phone_server AND TARGET puppet-bake AND TARGET pp_character AND TARGET puppet-run)
  add_test(NAME tools/phone/cli
    COMMAND sh ${CMAKE_SOURCE_DIR}/tests/tools/phone/phone_cli_test.sh $<TARGET_FILE:puppet-view>
            ${_view_tmp}/puppet.pack ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml ${CMAKE_BINARY_DIR}/test-tmp/phone/cli)
  set_tests_properties(tools/phone/cli PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED view_puppet)
  find_program(PP_NODE node)
  if(PP_NODE)
    add_test(NAME tools/phone/ws
      COMMAND ${PP_NODE} ${CMAKE_SOURCE_DIR}/tests/tools/phone/phone_ws_test.mjs $<TARGET_FILE:puppet-view>
              ${_view_tmp}/puppet.pack ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml $<TARGET_FILE:puppet-run>
              ${CMAKE_BINARY_DIR}/test-tmp/phone/ws)
    set_tests_properties(tools/phone/ws PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED view_puppet)
    # The page in Debian's chromium (playwright-core), 6DoF through iwer's emulated WebXR
    # device and 3DoF through emulated device orientation. Skips without chromium.
    add_test(NAME tools/phone/browser
      COMMAND ${PP_NODE} ${CMAKE_SOURCE_DIR}/tests/tools/phone/phone_browser_test.mjs $<TARGET_FILE:puppet-view>
              ${_view_tmp}/puppet.pack ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml $<TARGET_FILE:puppet-run>
              ${CMAKE_BINARY_DIR}/test-tmp/phone/browser)
    set_tests_properties(tools/phone/browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED view_puppet
      RUN_SERIAL TRUE)
  endif()
endif()
