# tools/gen.cmake: puppet-gen (the default content generator), puppet-sheet (contact
# sheets of the clips) and their tests. Needs bake/deps.cmake (pp_tinygltf, pp_image).

# The generator as a library (C) + its one C++ shim over tinygltf's writer.
add_library(pp_gltf_write STATIC ${CMAKE_SOURCE_DIR}/tools/gen/pp_gltf_write.cc)
target_include_directories(pp_gltf_write PUBLIC ${CMAKE_SOURCE_DIR}/tools/gen)
target_link_libraries(pp_gltf_write PUBLIC pp_runtime PRIVATE pp_tinygltf)

add_library(pp_gen STATIC
  ${CMAKE_SOURCE_DIR}/tools/gen/pp_gen.c
  ${CMAKE_SOURCE_DIR}/tools/gen/pp_gen_shape.c
  ${CMAKE_SOURCE_DIR}/tools/gen/pp_gen_body.c
  ${CMAKE_SOURCE_DIR}/tools/gen/pp_gen_motion.c
  ${CMAKE_SOURCE_DIR}/tools/gen/pp_gen_snowman.c
  ${CMAKE_SOURCE_DIR}/tools/gen/pp_gen_quadruped.c)
target_include_directories(pp_gen PUBLIC ${CMAKE_SOURCE_DIR}/tools/gen)
target_link_libraries(pp_gen PUBLIC pp_runtime pp_gltf_write m)

add_executable(puppet-gen ${CMAKE_SOURCE_DIR}/tools/gen/puppet_gen.c)
target_link_libraries(puppet-gen PRIVATE pp_gen)

# Contact sheets (reads the glb through the importer, draws with the runtime's jobs).
if(TARGET pp_import AND TARGET pp_image)
  add_executable(puppet-sheet ${CMAKE_SOURCE_DIR}/tools/gen/puppet_sheet.c)
  target_link_libraries(puppet-sheet PRIVATE pp_import pp_image pp_gltf_write pp_runtime m)
endif()

# ---- tests ---------------------------------------------------------------------------
set(PP_GEN_CONTENT
  ${CMAKE_SOURCE_DIR}/content/puppet/puppet.glb
  ${CMAKE_SOURCE_DIR}/content/snowman/snowball_cage.glb
  ${CMAKE_SOURCE_DIR}/content/snowman/snowman_rig.glb
  ${CMAKE_SOURCE_DIR}/content/quadruped/quadruped.glb
  ${CMAKE_SOURCE_DIR}/content/puppet_negz/puppet_negz.glb)

if(TARGET pp_import)
  add_executable(test_gen ${CMAKE_SOURCE_DIR}/tests/tools/test_gen.c)
  target_link_libraries(test_gen PRIVATE pp_gen pp_import pp_testsupport)
  add_test(NAME tools/test_gen COMMAND test_gen WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools/test_gen PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The quadruped and the puppet facing -Z (issue 11).
  add_executable(test_gen_characters ${CMAKE_SOURCE_DIR}/tests/tools/test_gen_characters.c)
  target_link_libraries(test_gen_characters PRIVATE pp_gen pp_import pp_testsupport)
  add_test(NAME tools/test_gen_characters COMMAND test_gen_characters WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools/test_gen_characters PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# An independent check in Python (stdlib, no project code) of the committed characters
# against their design.json: stance speeds within 1%, contacts and duty factors, paws on
# the ground, hocks above 8 cm, the quadruped's gaits; and that it fails on a wrong facing.
add_test(NAME tools/gen_design_check
  COMMAND sh -c "command -v python3 >/dev/null 2>&1 || { echo 'SKIP: python3 not found'; exit 77; }; set -e; \
c=\"$0\"; d=\"$1/gen_design_check\"; rm -rf \"$d\"; mkdir -p \"$d\"; \
python3 \"$c/tests/tools/check_gen_glb.py\" \"$c/content/quadruped/quadruped.glb\" \"$c/content/quadruped/design.json\" --hock-min 0.08 --gait; \
python3 \"$c/tests/tools/check_gen_glb.py\" \"$c/content/puppet_negz/puppet_negz.glb\" \"$c/content/puppet_negz/design.json\"; \
python3 \"$c/tests/tools/check_gen_glb.py\" \"$c/content/puppet/puppet.glb\" \"$c/content/puppet_negz/design.json\" >\"$d/wrong_facing.log\" && exit 1; \
grep -q 'stance speed' \"$d/wrong_facing.log\"; \
sed 's/\"design_speed\": 1.2,/\"design_speed\": 1.22,/' \"$c/content/quadruped/design.json\" >\"$d/fast.json\"; \
python3 \"$c/tests/tools/check_gen_glb.py\" \"$c/content/quadruped/quadruped.glb\" \"$d/fast.json\" >\"$d/fast.log\" && exit 1; \
grep -q 'trot hind_paw_l: stance speed' \"$d/fast.log\"; echo 'wrong designs refused'"
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(tools/gen_design_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Khronos glTF Validator on every committed file (skips when node or the package is absent).
add_test(NAME tools/gltf_validator
  COMMAND sh -c "command -v node >/dev/null 2>&1 || { echo 'SKIP: node not found'; exit 77; }; exec node \"$0\" \"$@\""
          ${CMAKE_SOURCE_DIR}/tests/tools/validate_gltf.mjs ${PP_GEN_CONTENT})
set_tests_properties(tools/gltf_validator PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The command line: regenerating gives the committed bytes; bad input fails without output.
add_test(NAME tools/puppet_gen_cli
  COMMAND sh -c "set -e; d=\"$1/gen_cli\"; rm -rf \"$d\"; mkdir -p \"$d/puppet\" \"$d/snowman\"; \
\"$0\" -q --all \"$d\"; cmp \"$d/puppet/puppet.glb\" \"$2/puppet/puppet.glb\"; \
cmp \"$d/snowman/snowball_cage.glb\" \"$2/snowman/snowball_cage.glb\"; \
cmp \"$d/snowman/snowman_rig.glb\" \"$2/snowman/snowman_rig.glb\"; \
for f in quadruped/quadruped.glb quadruped/design.json puppet_negz/puppet_negz.glb puppet_negz/design.json; do cmp \"$d/$f\" \"$2/$f\"; done; \
\"$0\" -q --puppet-facing -z -o \"$d/negz.glb\" --design \"$d/negz.json\"; cmp \"$d/negz.glb\" \"$2/puppet_negz/puppet_negz.glb\"; \
cmp \"$d/negz.json\" \"$2/puppet_negz/design.json\"; \
\"$0\" -q --quadruped -o \"$d/q.glb\"; cmp \"$d/q.glb\" \"$2/quadruped/quadruped.glb\"; \
if \"$0\" --puppet-facing +y -o \"$d/bad.glb\" 2>/dev/null; then exit 1; fi; \
if \"$0\" --quadruped --puppet-facing -z -o \"$d/bad.glb\" 2>/dev/null; then exit 1; fi; \
if \"$0\" --quadruped -o \"$d/q2.glb\" --design \"$d/missing/dir/d.json\" 2>/dev/null; then exit 1; fi; test ! -e \"$d/q2.glb\"; \
\"$0\" --version >/dev/null; \"$0\" --help >/dev/null; \
if \"$0\" --snowman-rig --head -1 -o \"$d/bad.glb\" 2>/dev/null; then exit 1; fi; test ! -e \"$d/bad.glb\"; \
if \"$0\" -o \"$d/missing/dir/p.glb\" 2>/dev/null; then exit 1; fi; test ! -e \"$d/missing\"; \
if \"$0\" --frobnicate 2>/dev/null; then exit 1; fi"
          $<TARGET_FILE:puppet-gen> ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/content)
set_tests_properties(tools/puppet_gen_cli PROPERTIES TIMEOUT 300)

if(TARGET puppet-sheet)
  add_test(NAME tools/puppet_sheet
    COMMAND sh -c "set -e; d=\"$1/sheets_test\"; rm -rf \"$d\"; \"$0\" \"$2\" -o \"$d\" --frames 4 --height 128 >/dev/null; \
for c in idle walk run idle_crouched walk_crouched get_up mid_jump; do test -s \"$d/$c.png\"; done; \
\"$0\" \"$2\" -o \"$d/front\" --front --clip walk --frames 2 --height 96 >/dev/null; test -s \"$d/front/walk.png\"; \
\"$0\" \"$3\" -o \"$d/snowman\" --frames 2 --height 96 >/dev/null; \
for c in idle walk run idle_crouched walk_crouched get_up mid_jump; do test -s \"$d/snowman/$c.png\"; done; \
if \"$0\" \"$2\" -o \"$d\" --clip nope 2>/dev/null; then exit 1; fi"
            $<TARGET_FILE:puppet-sheet> ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/content/puppet/puppet.glb
            ${CMAKE_SOURCE_DIR}/content/snowman/snowman_rig.glb)
  set_tests_properties(tools/puppet_sheet PROPERTIES TIMEOUT 300)
endif()

# The new characters bake with today's puppet-bake (import, clips, contacts, meshes). The
# -Z puppet's manifest carries character.forward, which the loader learns in issue 11:
# until then a copy without that line is baked.
if(TARGET puppet-bake)
  add_test(NAME tools/gen_characters_bake
    COMMAND sh -c "set -e; d=\"$1/gen_characters_bake\"; rm -rf \"$d\"; mkdir -p \"$d\"; \
\"$0\" \"$2/quadruped/quadruped.bake.yaml\" -o \"$d/quadruped.pack\" -q -j 2; test -s \"$d/quadruped.pack\"; \
sed -e '/^  forward:/d' -e \"s|source: puppet_negz.glb|source: $2/puppet_negz/puppet_negz.glb|\" \"$2/puppet_negz/puppet_negz.bake.yaml\" >\"$d/negz.bake.yaml\"; \
\"$0\" \"$d/negz.bake.yaml\" -o \"$d/puppet_negz.pack\" -q -j 2; test -s \"$d/puppet_negz.pack\""
            $<TARGET_FILE:puppet-bake> ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/content)
  set_tests_properties(tools/gen_characters_bake PROPERTIES TIMEOUT 300)
endif()
