# tools/run.cmake: puppet-run (later) and the state machine content tests. Owner: sm (issue 5).
#
# content/state-machine-schema: content/puppet/puppet.sm.yaml validated against
# schemas/state-machine.schema.json by a real validator (ajv-cli, which reads YAML), and
# schema-level mistakes (written below into the build tree) rejected, so the schema can
# neither drift from the content nor accept everything. Skips (77) without node/ajv-cli.

find_program(PP_NODE_EXECUTABLE node)
if(NOT PP_NODE_EXECUTABLE)
  set(PP_NODE_EXECUTABLE node)
endif()
set(PP_AJV ${CMAKE_SOURCE_DIR}/tools/node/node_modules/ajv-cli/dist/index.js)
set(_sm_bad_dir ${CMAKE_BINARY_DIR}/test-tmp/sm-schema)

set(_sm_ok "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll}\n  walk: {logic: locomotion}\n")
set(_sm_bad_cases
  unknown_top_key     "version: 1\ndefualt: rag\nstates:\n  rag: {logic: ragdoll}\n"
  missing_default     "version: 1\nstates:\n  rag: {logic: ragdoll}\n"
  wrong_version       "version: 2\ndefault: rag\nstates:\n  rag: {logic: ragdoll}\n"
  unknown_logic       "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdol}\n"
  param_of_other_logic "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll, params: {anticipation: 0.1}}\n"
  clip_without_clip   "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll}\n  wave: {logic: clip}\n"
  quoted_number       "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll, params: {settle_time: \"0.5\"}}\n"
  negative_crossfade  "${_sm_ok}transitions:\n  - {from: walk, to: rag, when: held, crossfade: -1}\n"
  fractional_priority "${_sm_ok}transitions:\n  - {from: walk, to: rag, when: held, priority: 1.5}\n"
  to_any              "${_sm_ok}transitions:\n  - {from: walk, to: any, when: held}\n"
  missing_when        "${_sm_ok}transitions:\n  - {from: walk, to: rag}\n"
  numeric_when        "${_sm_ok}transitions:\n  - {from: walk, to: rag, when: 1}\n"
  unknown_transition_key "${_sm_ok}transitions:\n  - {from: walk, to: rag, when: held, crossfad: 0.1}\n"
  constant_named_like_var "version: 1\ndefault: rag\nconstants: {held: true}\nstates:\n  rag: {logic: ragdoll}\n"
  state_named_any     "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll}\n  any: {logic: ragdoll}\n"
  stride_match_below_one "version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll}\n  walk: {logic: locomotion, params: {stride_match: 0.5}}\n"
)
set(_sm_bad_files "")
list(LENGTH _sm_bad_cases _n)
math(EXPR _last "${_n} - 1")
foreach(i RANGE 0 ${_last} 2)
  math(EXPR j "${i} + 1")
  list(GET _sm_bad_cases ${i} _name)
  list(GET _sm_bad_cases ${j} _text)
  file(WRITE ${_sm_bad_dir}/${_name}.sm.yaml "${_text}")
  list(APPEND _sm_bad_files ${_sm_bad_dir}/${_name}.sm.yaml)
endforeach()
file(WRITE ${_sm_bad_dir}/minimal_ok.sm.yaml "${_sm_ok}")

set(_sm_schema_script [=[
node="$1"; ajv="$2"; schema="$3"; good="$4"; minimal="$5"; shift 5
if ! command -v "$node" >/dev/null 2>&1 || [ ! -f "$ajv" ]; then
  echo "SKIP: node or ajv-cli absent (bash scripts/node-deps.sh)"; exit 77
fi
"$node" "$ajv" validate --spec=draft2020 -s "$schema" -d "$good" -d "$minimal" || { echo "FAIL: must validate"; exit 1; }
args=""
for f in "$@"; do args="$args -d $f"; done
out=$("$node" "$ajv" validate --spec=draft2020 --errors=line -s "$schema" $args 2>&1)
status=0
for f in "$@"; do
  if printf '%s\n' "$out" | grep -qxF "$f invalid"; then echo "ok: rejected $(basename "$f")"
  else echo "FAIL: the schema accepts $f"; status=1; fi
done
[ $status -eq 0 ] || printf '%s\n' "$out"
exit $status
]=])
add_test(NAME content/state-machine-schema
  COMMAND sh -c "${_sm_schema_script}" sm-schema ${PP_NODE_EXECUTABLE} ${PP_AJV}
          ${CMAKE_SOURCE_DIR}/schemas/state-machine.schema.json
          ${CMAKE_SOURCE_DIR}/content/puppet/puppet.sm.yaml ${_sm_bad_dir}/minimal_ok.sm.yaml ${_sm_bad_files})
set_tests_properties(content/state-machine-schema PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# What puppet-bake refuses or warns about, the committed characters' feet, facing and design
# speeds, and puppet-run's n/a (tests/bake/checks_test.sh).
if(TARGET puppet-bake AND TARGET puppet-run)
  add_test(NAME bake/checks
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bake/checks_test.sh $<TARGET_FILE:puppet-bake> $<TARGET_FILE:puppet-run>
            ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bake-checks-test ${PP_SHARED_DIR})
  set_tests_properties(bake/checks PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
