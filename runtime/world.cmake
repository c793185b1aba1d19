# runtime/world.cmake: the scene and world content tests (issue 14). The world's C sources
# are part of pp_runtime (runtime/world/*.c, see CMakeLists.txt) and its unit tests are
# tests/runtime/world/test_*.c.
#
# content/scene-schema: content/scenes/*.scene.yaml validated against
# schemas/scene.schema.json by ajv-cli (which reads YAML), and schema-level mistakes
# (written below into the build tree) rejected, so the schema can neither drift from the
# content nor accept everything. Skips (77) without node/ajv-cli.

find_program(PP_NODE_EXECUTABLE node)
if(NOT PP_NODE_EXECUTABLE)
  set(PP_NODE_EXECUTABLE node)
endif()
set(PP_AJV ${CMAKE_SOURCE_DIR}/tools/node/node_modules/ajv-cli/dist/index.js)
set(_scene_bad_dir ${CMAKE_BINARY_DIR}/test-tmp/scene-schema)
set(_scene_ok "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2}\n")
set(_scene_bad_cases
  unknown_top_key      "version: 1\nobjetcs: {}\n"
  missing_version      "boxes: {}\n"
  wrong_version        "version: 2\n"
  box_without_max      "version: 1\nboxes:\n  t: {min: [0, 0, 0]}\n"
  box_two_numbers      "version: 1\nboxes:\n  t: {min: [0, 0], max: [1, 1, 1]}\n"
  unknown_kind         "version: 1\nobjects:\n  b: {kind: snowbal, position: [0, 0.2, 0], radius: 0.2}\n"
  snowball_with_size   "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2, size: [1, 1, 1]}\n"
  snowball_no_radius   "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0]}\n"
  prop_without_shape   "version: 1\nobjects:\n  p: {kind: prop, position: [0, 0.2, 0], radius: 0.2}\n"
  box_prop_radius      "version: 1\nobjects:\n  p: {kind: prop, shape: box, size: [1, 1, 1], radius: 0.2, position: [0, 1, 0]}\n"
  quoted_number        "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: \"0.2\"}\n"
  negative_radius      "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: -0.2}\n"
  prop_with_growth     "version: 1\nobjects:\n  p: {kind: prop, shape: sphere, radius: 0.1, position: [0, 1, 0], growth: 0.1}\n"
  growth_out_of_range  "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2, growth: 2}\n"
  yaw_out_of_range     "version: 1\nobjects:\n  p: {kind: prop, shape: sphere, radius: 0.1, position: [0, 1, 0], yaw: 720}\n"
  character_no_pack    "version: 1\ncharacters:\n  c: {state_machine: a.sm.yaml, position: [0, 0]}\n"
  character_3d_position "version: 1\ncharacters:\n  c: {pack: a.pack, state_machine: a.sm.yaml, position: [0, 0, 0]}\n"
  snowman_no_sm        "version: 1\nsnowman: {pack: s.pack}\n"
  snowman_one_object   "version: 1\nsnowman: {pack: s.pack, state_machine: a.sm.yaml, objects: 1}\n"
  bad_name             "version: 1\nboxes:\n  2nd: {min: [0, 0, 0], max: [1, 1, 1]}\n"
)
set(_scene_bad_files "")
list(LENGTH _scene_bad_cases _n)
math(EXPR _last "${_n} - 1")
foreach(i RANGE 0 ${_last} 2)
  math(EXPR j "${i} + 1")
  list(GET _scene_bad_cases ${i} _name)
  list(GET _scene_bad_cases ${j} _text)
  file(WRITE ${_scene_bad_dir}/${_name}.scene.yaml "${_text}")
  list(APPEND _scene_bad_files ${_scene_bad_dir}/${_name}.scene.yaml)
endforeach()
file(WRITE ${_scene_bad_dir}/minimal_ok.scene.yaml "${_scene_ok}")
file(GLOB _scene_content CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/content/scenes/*.scene.yaml)

set(_scene_schema_script [=[
node="$1"; ajv="$2"; schema="$3"; bad_dir="$4"; shift 4
if ! command -v "$node" >/dev/null 2>&1 || [ ! -f "$ajv" ]; then
  echo "SKIP: node or ajv-cli absent (bash scripts/node-deps.sh)"; exit 77
fi
good=""; for f in "$@"; do good="$good -d $f"; done
"$node" "$ajv" validate --spec=draft2020 -s "$schema" $good || { echo "FAIL: must validate"; exit 1; }
args=""; n=0
for f in "$bad_dir"/*.scene.yaml; do
  case "$f" in */minimal_ok.scene.yaml) continue;; esac
  args="$args -d $f"; n=$((n + 1))
done
[ "$n" -gt 0 ] || { echo "FAIL: no bad cases"; exit 1; }
out=$("$node" "$ajv" validate --spec=draft2020 --errors=line -s "$schema" $args 2>&1)
status=0
for f in "$bad_dir"/*.scene.yaml; do
  case "$f" in */minimal_ok.scene.yaml) continue;; esac
  if printf '%s\n' "$out" | grep -qxF "$f invalid"; then echo "ok: rejected $(basename "$f")"
  else echo "FAIL: the schema accepts $f"; status=1; fi
done
[ $status -eq 0 ] || printf '%s\n' "$out"
exit $status
]=])
add_test(NAME content/scene-schema
  COMMAND sh -c "${_scene_schema_script}" scene-schema ${PP_NODE_EXECUTABLE} ${PP_AJV}
          ${CMAKE_SOURCE_DIR}/schemas/scene.schema.json ${_scene_bad_dir}
          ${_scene_bad_dir}/minimal_ok.scene.yaml ${_scene_content})
set_tests_properties(content/scene-schema PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The scene loader's fuzz harness (tests/fuzz/fuzz_scene.c): replayed over its seed
# corpus in every test build; a libFuzzer target with PP_FUZZ=ON and clang (run by
# scripts/fuzz.sh with the others).
add_executable(scene_fuzz_replay ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_scene.c ${CMAKE_SOURCE_DIR}/tests/fuzz/replay_main.c)
target_link_libraries(scene_fuzz_replay PRIVATE pp_runtime)
add_test(NAME fuzz/scene-corpus-replay COMMAND scene_fuzz_replay ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/scene)
set_tests_properties(fuzz/scene-corpus-replay PROPERTIES TIMEOUT 300)
if(PP_FUZZ AND CMAKE_C_COMPILER_ID MATCHES "Clang")
  set(_scene_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_executable(fuzz_scene ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_scene.c ${PP_RUNTIME_SOURCES})
  target_include_directories(fuzz_scene PRIVATE ${CMAKE_SOURCE_DIR}/runtime ${CMAKE_SOURCE_DIR}/runtime/world)
  target_compile_options(fuzz_scene PRIVATE ${_scene_fuzz_flags})
  target_link_options(fuzz_scene PRIVATE ${_scene_fuzz_flags})
  target_link_libraries(fuzz_scene PRIVATE m PkgConfig::YAML)
  if(NOT TARGET pp_fuzz_targets)
    add_custom_target(pp_fuzz_targets)
  endif()
  add_dependencies(pp_fuzz_targets fuzz_scene)
endif()

# puppet-run --scene on the baked puppet (tests/runtime/world/puppet_run_scene_test.sh).
if(TARGET puppet-run AND TARGET puppet-bake AND TARGET test_puppet)
  add_test(NAME runtime/world/puppet_run_scene
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/world/puppet_run_scene_test.sh $<TARGET_FILE:puppet-run>
            ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/test-tmp/world/puppet_run_scene)
  set_tests_properties(runtime/world/puppet_run_scene PROPERTIES FIXTURES_REQUIRED character_puppet
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The world's scenario traces on the baked puppet: pick up from behind, roll a ball from
# 0.2 to 0.5 m, stack three balls into a snowman (tests/runtime/world/world_scenarios_test.sh).
if(TARGET puppet-run AND TARGET puppet-bake AND TARGET test_puppet)
  add_test(NAME runtime/world/scenarios
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/runtime/world/world_scenarios_test.sh $<TARGET_FILE:puppet-run>
            ${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/test-tmp/world/scenarios)
  set_tests_properties(runtime/world/scenarios PROPERTIES FIXTURES_REQUIRED character_puppet
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
