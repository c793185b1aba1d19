# runtime/web/CMakeLists.txt: the runtime in WebAssembly (issue 13), a project of its own
# configured with Debian's emscripten (`make web`, which runs:
#   emcmake cmake -S runtime/web -B build-web -G Ninja -DPP_YAML_SOURCE_DIR=... -DPP_DRACO_SOURCE_DIR=...
#   [-DPP_WEB_PACK=...]).
#
# What goes in: runtime/*.c, runtime/world/*.c and runtime/character/*.c (packs, pose jobs, lookup, state
# machine, character, jump, traces) and the page's API runtime/web/pp_web.c. Left out:
#   - the ODE ragdoll (runtime/physics): the character is built without PP_HAVE_PHYSICS and
#     its ragdoll state uses the documented fallback (pp_character.h);
# libyaml (the state machine's parser) and Draco's decoder (the pack's meshes) are compiled
# here from Debian's source packages (scripts/web-deps.sh fetches them with apt-get
# source): emscripten ships neither. Draco goes through the runtime's own shim
# (runtime/draco/pp_draco.cc), so that the page's meshes get the native build's checks;
# the npm draco3d decoder would have meant a second decoder with its own checks in JS.
# Only the decoder's 50 files are built (no encoder, no I/O, no transcoder).
#
# Output: build-web/site/ (pp_web.js + pp_web.wasm, the page index.html + ar.js +
# mesh_worker.js, the viewer's shaders as pp_shaders.js (tools/view/shaders, "#version 300
# es"), the default state machine, the pack when PP_WEB_PACK names one): everything a
# static server needs.
cmake_minimum_required(VERSION 3.20)
project(puppetphone_web C CXX)

if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "runtime/web is the emscripten build: configure it with emcmake (make web)")
endif()

option(PP_WERROR "Treat warnings as errors (CI)" OFF)
set(PP_YAML_SOURCE_DIR "" CACHE PATH "libyaml source tree (scripts/web-deps.sh)")
set(PP_DRACO_SOURCE_DIR "" CACHE PATH "Draco source tree (scripts/web-deps.sh)")
set(PP_WEB_PACK "" CACHE FILEPATH "baked pack copied into site/ as puppet.pack (optional)")
if(NOT EXISTS "${PP_YAML_SOURCE_DIR}/src/api.c")
  message(FATAL_ERROR "PP_YAML_SOURCE_DIR='${PP_YAML_SOURCE_DIR}' holds no libyaml source: run scripts/web-deps.sh")
endif()

if(NOT EXISTS "${PP_DRACO_SOURCE_DIR}/src/draco/compression/decode.cc")
  message(FATAL_ERROR "PP_DRACO_SOURCE_DIR='${PP_DRACO_SOURCE_DIR}' holds no Draco source: run scripts/web-deps.sh")
endif()

get_filename_component(PP_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3 with WebAssembly SIMD (the counterpart of the SSE2 that every x86-64 native build
# has): measured 1.4-1.5x native per character update against 2.0-2.2x at -O2 without it
# (make bench-web), the same frames (web/replay). SIMD needs Chrome 91, Firefox 89,
# Safari 16.4 or later; PP_WEB_OPT=-O2 builds a module for older browsers.
set(PP_WEB_OPT "-O3 -msimd128" CACHE STRING "emcc optimisation flags (compile and link)")
set(CMAKE_C_FLAGS_RELEASE "${PP_WEB_OPT} -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "${PP_WEB_OPT} -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Draco and libyaml at the module's flags too: the browser compiles a module's functions
# lazily, on their first call, and -Os (less inlined) meant 516 functions compiled between
# the pack's load and the character's against 244 at -O3 (-O3 -flto: 215), measured with
# tests/web/first_frame.mjs --trace-file: the page decodes the meshes in a worker instead
# (site/mesh_worker.js), where the decoder's compile costs the main thread nothing.
# PP_WEB_DEPS_OPT adds flags for those two (after the module's: "-Os" to compare).
set(PP_WEB_DEPS_OPT "" CACHE STRING "extra emcc flags of Draco's decoder and libyaml (load-time code)")
separate_arguments(_deps_opt UNIX_COMMAND "${PP_WEB_DEPS_OPT}")
# libyaml 0.2.5 from Debian's source package (third-party: its own warnings are not ours).
file(GLOB PP_YAML_SOURCES ${PP_YAML_SOURCE_DIR}/src/*.c)
add_library(pp_yaml STATIC ${PP_YAML_SOURCES})
target_include_directories(pp_yaml PUBLIC ${PP_YAML_SOURCE_DIR}/include)
target_compile_definitions(pp_yaml PUBLIC YAML_DECLARE_STATIC
  PRIVATE YAML_VERSION_MAJOR=0 YAML_VERSION_MINOR=2 YAML_VERSION_PATCH=5 YAML_VERSION_STRING="0.2.5")
target_compile_options(pp_yaml PRIVATE -w ${_deps_opt})

# Draco 1.5.5's decoder (third-party, its warnings are not ours): the mesh, point-cloud and
# attribute decoders, entropy and bit coders, core, metadata; features as Debian's build
# has them, less the transcoder (glTF/scene I/O, not needed to decode a mesh).
set(_dsrc ${PP_DRACO_SOURCE_DIR}/src/draco)
file(GLOB_RECURSE PP_DRACO_SOURCES ${_dsrc}/attributes/*.cc ${_dsrc}/compression/*.cc ${_dsrc}/core/*.cc
     ${_dsrc}/mesh/*.cc ${_dsrc}/metadata/*.cc ${_dsrc}/point_cloud/*.cc)
list(FILTER PP_DRACO_SOURCES EXCLUDE REGEX "(_test|test_utils|_enc[a-z_]*|encod[a-z_]*|/expert[a-z_]*)\\.cc$")
list(FILTER PP_DRACO_SOURCES EXCLUDE REGEX
     "/(mesh_are_equivalent|mesh_splitter|mesh_stripifier|mesh_utils|mesh_cleanup|mesh_connected_components|mesh_features|property_table|structural_metadata|cycle_timer)\\.cc$")
file(WRITE ${CMAKE_BINARY_DIR}/draco-features/draco/draco_features.h.in
"#ifndef DRACO_FEATURES_H_\n#define DRACO_FEATURES_H_\n#define DRACO_POINT_CLOUD_COMPRESSION_SUPPORTED\n\
#define DRACO_MESH_COMPRESSION_SUPPORTED\n#define DRACO_NORMAL_ENCODING_SUPPORTED\n\
#define DRACO_STANDARD_EDGEBREAKER_SUPPORTED\n#define DRACO_PREDICTIVE_EDGEBREAKER_SUPPORTED\n\
#define DRACO_BACKWARDS_COMPATIBILITY_SUPPORTED\n#endif\n")
configure_file(${CMAKE_BINARY_DIR}/draco-features/draco/draco_features.h.in
               ${CMAKE_BINARY_DIR}/draco-features/draco/draco_features.h COPYONLY)
add_library(pp_draco_lib STATIC ${PP_DRACO_SOURCES})
target_include_directories(pp_draco_lib PUBLIC ${PP_DRACO_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/draco-features)
target_compile_options(pp_draco_lib PRIVATE -w ${_deps_opt})
# the runtime's shim. emscripten builds without exception catching (smaller, faster): Draco
# reports errors through its Status, not exceptions; what is left is std::bad_alloc, which
# here aborts the module (the page then shows "the WebAssembly module aborted") instead of
# becoming PP_ERR_OUT_OF_MEMORY as natively.
add_library(pp_web_draco STATIC ${PP_SOURCE_DIR}/runtime/draco/pp_draco.cc)
target_include_directories(pp_web_draco PRIVATE ${PP_SOURCE_DIR}/runtime ${PP_SOURCE_DIR}/runtime/draco)
target_link_libraries(pp_web_draco PUBLIC pp_draco_lib)

set(PP_C_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wvla -Wformat=2 -Wundef -Wcast-align -Wpointer-arith)
if(PP_WERROR)
  list(APPEND PP_C_WARNINGS -Werror)
endif()

file(GLOB PP_RUNTIME_SOURCES CONFIGURE_DEPENDS ${PP_SOURCE_DIR}/runtime/*.c)
file(GLOB PP_CHARACTER_SOURCES CONFIGURE_DEPENDS ${PP_SOURCE_DIR}/runtime/character/*.c)
file(GLOB PP_WORLD_SOURCES CONFIGURE_DEPENDS ${PP_SOURCE_DIR}/runtime/world/*.c)
add_executable(pp_web ${PP_RUNTIME_SOURCES} ${PP_CHARACTER_SOURCES} ${PP_WORLD_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/pp_web.c)
target_include_directories(pp_web PRIVATE ${PP_SOURCE_DIR}/runtime ${PP_SOURCE_DIR}/runtime/character
                           ${PP_SOURCE_DIR}/runtime/world ${PP_SOURCE_DIR}/runtime/draco ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pp_web.c PROPERTIES COMPILE_DEFINITIONS PP_WEB_HAVE_DRACO=1)
target_compile_options(pp_web PRIVATE $<$<COMPILE_LANGUAGE:C>:${PP_C_WARNINGS}>)
target_link_libraries(pp_web PRIVATE pp_yaml pp_web_draco)
# clang's -Wcast-align (gcc's is silent on x86, where the native build runs) flags the
# character's carving of its one allocation into aligned buffers (pp_character_create);
# the offsets are aligned by construction. runtime/character belongs to another module:
# the warning is off for those sources only, until they cast through void *.
set_source_files_properties(${PP_CHARACTER_SOURCES} PROPERTIES COMPILE_OPTIONS -Wno-cast-align)

set(PP_WEB_EXPORTS _malloc _free _pp_web_create _pp_web_destroy _pp_web_error _pp_web_warning _pp_web_version
    _pp_web_load_pack _pp_web_load_sm _pp_web_create_character _pp_web_step _pp_web_load_trace
    _pp_web_trace_start _pp_web_trace_end _pp_web_step_trace _pp_web_joint_count _pp_web_joint_name
    _pp_web_joint_parent _pp_web_joint_positions _pp_web_world_matrices _pp_web_skinning_matrices _pp_web_time
    _pp_web_state_name _pp_web_state_logic _pp_web_state_changed _pp_web_held _pp_web_p_dim _pp_web_p _pp_web_requested_speed
    _pp_web_delivered_speed _pp_web_speed_factor _pp_web_root _pp_web_shadow_count _pp_web_shadows _pp_web_stick
    _pp_web_pointing _pp_web_size_scale _pp_web_set_size_scale _pp_web_load_meshes _pp_web_mesh_count _pp_web_mesh_vertex_count
    _pp_web_mesh_index_count _pp_web_mesh_positions _pp_web_mesh_normals _pp_web_mesh_uvs _pp_web_mesh_joints
    _pp_web_mesh_weights _pp_web_mesh_colors _pp_web_mesh_indices _pp_web_mesh_rigid_joint _pp_web_mesh_texture
    _pp_web_texture_count _pp_web_texture_png _pp_web_texture_png_size _pp_web_texture_width _pp_web_texture_height
    _pp_web_metrics_enable _pp_web_metrics)
string(REPLACE ";" "," _exports "${PP_WEB_EXPORTS}")
set(_site ${CMAKE_BINARY_DIR}/site)
set_target_properties(pp_web PROPERTIES SUFFIX ".js" RUNTIME_OUTPUT_DIRECTORY ${_site})
# One factory, createPpWeb(options) -> Promise<Module>, usable from a page's <script> and
# from node (require). Node 20's fetch cannot read file:// URLs: node callers pass the
# module's bytes as options.wasmBinary (tests/web/pp_web_node.mjs).
separate_arguments(_web_opt UNIX_COMMAND "${PP_WEB_OPT}")
target_link_options(pp_web PRIVATE ${_web_opt} -sMODULARIZE=1 -sEXPORT_NAME=createPpWeb -sENVIRONMENT=web,worker,node
  -sALLOW_MEMORY_GROWTH=1 -sFILESYSTEM=0 -sEXPORTED_FUNCTIONS=${_exports}
  "-sEXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8")

# The site's other files, copied when they change.
set(_site_files "")
foreach(pair "${PP_SOURCE_DIR}/content/puppet/puppet.sm.yaml|puppet.sm.yaml"
             "${CMAKE_CURRENT_SOURCE_DIR}/site/index.html|index.html"
             "${CMAKE_CURRENT_SOURCE_DIR}/site/ar.js|ar.js"
             "${CMAKE_CURRENT_SOURCE_DIR}/site/mesh_worker.js|mesh_worker.js"
             "${PP_SOURCE_DIR}/content/puppet/traces/demo.trace|demo.trace")
  string(REPLACE "|" ";" pair "${pair}")
  list(GET pair 0 _from)
  list(GET pair 1 _to)
  add_custom_command(OUTPUT ${_site}/${_to} COMMAND ${CMAKE_COMMAND} -E copy ${_from} ${_site}/${_to}
                     DEPENDS ${_from} VERBATIM)
  list(APPEND _site_files ${_site}/${_to})
endforeach()
if(PP_WEB_PACK)
  add_custom_command(OUTPUT ${_site}/puppet.pack COMMAND ${CMAKE_COMMAND} -E copy ${PP_WEB_PACK} ${_site}/puppet.pack
                     DEPENDS ${PP_WEB_PACK} VERBATIM)
  list(APPEND _site_files ${_site}/puppet.pack)
endif()
# The viewer's shaders (tools/view/shaders/*.glsl, the one source of both renderers)
file(GLOB _shaders CONFIGURE_DEPENDS ${PP_SOURCE_DIR}/tools/view/shaders/*.glsl)
add_custom_command(OUTPUT ${_site}/pp_shaders.js
  COMMAND ${CMAKE_COMMAND} -DMODE=js -DSHADER_DIR=${PP_SOURCE_DIR}/tools/view/shaders -DOUT=${_site}/pp_shaders.js
          -P ${PP_SOURCE_DIR}/tools/view/shaders/embed.cmake
  DEPENDS ${_shaders} ${PP_SOURCE_DIR}/tools/view/shaders/embed.cmake VERBATIM)
list(APPEND _site_files ${_site}/pp_shaders.js)
add_custom_target(pp_web_site ALL DEPENDS ${_site_files})
