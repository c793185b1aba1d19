cmake_minimum_required(VERSION 3.20)
project(puppetphone VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Options
option(PP_WERROR   "Treat warnings as errors (CI)" OFF)
option(PP_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(PP_FUZZ     "Build libFuzzer harnesses (clang only)" OFF)
option(PP_RUNTIME_ONLY "Build only the runtime library and its tests (no C++ deps)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2 -g -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -g -DNDEBUG")
# The sanitizer build is Debug: asserts on, -O1 so that tests stay fast.
set(CMAKE_C_FLAGS_DEBUG "-O1 -g")
set(CMAKE_CXX_FLAGS_DEBUG "-O1 -g")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(PP_C_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wvla -Wformat=2 -Wundef -Wcast-align -Wpointer-arith)
set(PP_CXX_WARNINGS -Wall -Wextra -Wshadow)
if(PP_WERROR)
  list(APPEND PP_C_WARNINGS -Werror)
  list(APPEND PP_CXX_WARNINGS -Werror)
endif()
add_compile_options("$<$<COMPILE_LANGUAGE:C>:${PP_C_WARNINGS}>")
add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:${PP_CXX_WARNINGS}>")
# The fuzz build (clang, PP_FUZZ=ON): every TU carries the fuzzer's coverage and
# ASan+UBSan, so that the harnesses see into the libraries they link (tests/fuzz/fuzz.cmake).
if(PP_FUZZ AND CMAKE_C_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where ../shared lives (tests that use third-party data skip when absent); a worktree
# elsewhere passes -DPP_SHARED_DIR=/path/to/shared.
if(NOT PP_SHARED_DIR)
  get_filename_component(PP_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
endif()
set(PP_SOURCE_DIR ${CMAKE_SOURCE_DIR})

enable_testing()
find_package(PkgConfig REQUIRED)

# ---------------------------------------------------------------------------
# Runtime: pure C11, libc + libm (+ libyaml for text content). Every runtime/*.c and
# runtime/world/*.c (the scene and the world, issue 14) is part of the library; each
# module is one header + one .c.
file(GLOB PP_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/*.c ${CMAKE_SOURCE_DIR}/runtime/world/*.c)
file(GLOB PP_RUNTIME_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/*.h ${CMAKE_SOURCE_DIR}/runtime/world/*.h)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
add_library(pp_runtime STATIC ${PP_RUNTIME_SOURCES})
# The pose jobs take square roots of values that are never negative (squared lengths):
# without errno the compiler emits the bare instruction (no check and libm call per root).
set_source_files_properties(${CMAKE_SOURCE_DIR}/runtime/pp_pose.c PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_include_directories(pp_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/runtime>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/runtime/world>
  $<INSTALL_INTERFACE:include/puppetphone>)
target_link_libraries(pp_runtime PUBLIC m PRIVATE PkgConfig::YAML)
set_target_properties(pp_runtime PROPERTIES OUTPUT_NAME puppetphone POSITION_INDEPENDENT_CODE ON)
add_library(puppetphone::runtime ALIAS pp_runtime)

include(GNUInstallDirs)
install(TARGETS pp_runtime EXPORT puppetphoneTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PP_RUNTIME_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetphone)
install(EXPORT puppetphoneTargets NAMESPACE puppetphone:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetphone)
configure_file(${CMAKE_SOURCE_DIR}/cmake/puppetphone.pc.in ${CMAKE_BINARY_DIR}/puppetphone.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/puppetphone.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Building lookup tables (bake/pp_lookup_build.c): offline code the runtime never calls, pure
# C on the runtime; the bake links it, and so do the runtime tests that build their tables.
add_library(pp_lookup_build STATIC ${CMAKE_SOURCE_DIR}/bake/pp_lookup_build.c)
target_include_directories(pp_lookup_build PUBLIC ${CMAKE_SOURCE_DIR}/bake)
target_link_libraries(pp_lookup_build PUBLIC pp_runtime)
set_target_properties(pp_lookup_build PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---------------------------------------------------------------------------
# Test support + runtime unit tests: every tests/runtime/test_*.c is one ctest.
add_library(pp_testsupport STATIC ${CMAKE_SOURCE_DIR}/tests/support/pp_test.c
  ${CMAKE_SOURCE_DIR}/tests/support/fixtures.c)
target_include_directories(pp_testsupport PUBLIC ${CMAKE_SOURCE_DIR}/tests/support)
target_link_libraries(pp_testsupport PUBLIC pp_runtime pp_lookup_build)
target_compile_definitions(pp_testsupport PUBLIC
  PP_SHARED_DIR="${PP_SHARED_DIR}" PP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PP_BINARY_DIR="${CMAKE_BINARY_DIR}")

file(GLOB PP_RUNTIME_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/runtime/test_*.c
     ${CMAKE_SOURCE_DIR}/tests/runtime/world/test_*.c)
foreach(src ${PP_RUNTIME_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pp_testsupport)
  add_test(NAME runtime/${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(runtime/${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# Public headers must compile as C and as C++.
file(WRITE ${CMAKE_BINARY_DIR}/pp_headers_check.c.in "")
set(_hdr_includes "")
foreach(h ${PP_RUNTIME_HEADERS})
  get_filename_component(hn ${h} NAME)
  string(APPEND _hdr_includes "#include \"${hn}\"\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/pp_headers_check.c CONTENT "${_hdr_includes}int pp_headers_check_c(void);\nint pp_headers_check_c(void) { return 0; }\n")
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/pp_headers_check.cc CONTENT "${_hdr_includes}int pp_headers_check_cc() { return 0; }\n")
add_library(pp_headers_check OBJECT ${CMAKE_BINARY_DIR}/pp_headers_check.c ${CMAKE_BINARY_DIR}/pp_headers_check.cc)
target_include_directories(pp_headers_check PRIVATE ${CMAKE_SOURCE_DIR}/runtime ${CMAKE_SOURCE_DIR}/runtime/world)

# ---------------------------------------------------------------------------
# The rest of the tree: each area owns a CMake fragment (targets + their tests).
# Fragments are included when present so that the tree configures at every step.
set(PP_FRAGMENTS
  tools/info.cmake          # puppet-info, pack tests needing tools, fuzz harness
  tools/bench.cmake         # puppet-bench
  bake/deps.cmake           # C++ libraries behind C shims (tinygltf, CGAL, Draco, OSD, OIIO)
  bake/import.cmake         # glTF / BVH import
  bake/mesh.cmake           # Draco meshes, OpenSubdiv snowballs
  bake/lookup.cmake         # CGAL shim, probe measurement
  bake/bake.cmake           # puppet-bake
  tools/gen.cmake           # puppet-gen (default content)
  runtime/physics.cmake     # ODE ragdoll (pp_runtime_physics)
  runtime/character.cmake   # the character: stick + state machine + lookup + blend + jump + ragdoll
  runtime/world.cmake       # scene schema test, scene fuzz harness (the world's sources are in pp_runtime)
  tools/run.cmake           # puppet-run
  runtime/snowman.cmake     # the snowman's speed sweeps at three sizes (pp_snowman)
  tests/web/web.cmake       # the WebAssembly runtime against the native one (make web)
  tools/view.cmake          # puppet-view
  tests/fuzz/fuzz.cmake     # harnesses of every input format + their corpus replays
)
foreach(frag ${PP_FRAGMENTS})
  if(EXISTS ${CMAKE_SOURCE_DIR}/${frag})
    if(PP_RUNTIME_ONLY AND NOT frag MATCHES "^(tools/(info|bench)|runtime/world|tests/fuzz)")
      continue()
    endif()
    include(${CMAKE_SOURCE_DIR}/${frag})
  endif()
endforeach()

# Every tool's --help: a usage synopsis that lists every option, exit codes and an
# example; one wording for usage errors (tests/tools/cli_help_test.sh).
set(_pp_cli_tools "")
foreach(t puppet-bake puppet-info puppet-bench puppet-gen puppet-sheet puppet-run puppet-view)
  if(TARGET ${t})
    list(APPEND _pp_cli_tools $<TARGET_FILE:${t}>)
  endif()
endforeach()
if(_pp_cli_tools)
  add_test(NAME tools/cli_help COMMAND bash ${CMAKE_SOURCE_DIR}/tests/tools/cli_help_test.sh ${_pp_cli_tools})
  set_tests_properties(tools/cli_help PROPERTIES TIMEOUT 300)
endif()
