# bake/mesh.cmake: Draco-compressed meshes (bake encoder + optional runtime decoder)
# and OpenSubdiv snowballs, with their tests (ctest names bake/test_draco,
# bake/test_snowball). Needs bake/deps.cmake (PkgConfig::DRACO, pp_osd).
option(PP_WITH_DRACO "Build the runtime Draco decoder library pp_runtime_draco" ON)

# Bake side: pp_mesh -> Draco bytes (C shim, bake/pp_draco_encode.h).
add_library(pp_draco_encode STATIC ${CMAKE_SOURCE_DIR}/bake/pp_draco_encode.cc)
target_include_directories(pp_draco_encode PUBLIC ${CMAKE_SOURCE_DIR}/bake)
target_link_libraries(pp_draco_encode PUBLIC pp_runtime PRIVATE PkgConfig::DRACO)
set_target_properties(pp_draco_encode PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Snowballs: OpenSubdiv Catmull-Clark LODs of a quad cage on the unit sphere (bake/pp_snowball.h).
add_library(pp_snowball STATIC ${CMAKE_SOURCE_DIR}/bake/pp_snowball.cc)
target_include_directories(pp_snowball PUBLIC ${CMAKE_SOURCE_DIR}/bake)
target_link_libraries(pp_snowball PUBLIC pp_runtime pp_draco_encode PRIVATE pp_osd)
set_target_properties(pp_snowball PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(PP_WITH_DRACO)
  # Runtime side: Draco bytes -> pp_mesh (runtime/draco/pp_draco.h). Optional, so that a
  # runtime without C++ still loads packs (pp_mesh.h lists the meshes).
  add_library(pp_runtime_draco STATIC ${CMAKE_SOURCE_DIR}/runtime/draco/pp_draco.cc)
  target_include_directories(pp_runtime_draco PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/runtime/draco>)
  target_link_libraries(pp_runtime_draco PUBLIC pp_runtime PRIVATE PkgConfig::DRACO)
  set_target_properties(pp_runtime_draco PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(puppetphone::runtime_draco ALIAS pp_runtime_draco)

  # Its public header must compile as C and as C++ too.
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/pp_draco_header_check.c
       CONTENT "#include \"pp_draco.h\"\nint pp_draco_header_check_c(void);\nint pp_draco_header_check_c(void) { return 0; }\n")
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/pp_draco_header_check.cc
       CONTENT "#include \"pp_draco.h\"\nint pp_draco_header_check_cc() { return 0; }\n")
  add_library(pp_draco_header_check OBJECT ${CMAKE_BINARY_DIR}/pp_draco_header_check.c
              ${CMAKE_BINARY_DIR}/pp_draco_header_check.cc)
  target_include_directories(pp_draco_header_check PRIVATE ${CMAKE_SOURCE_DIR}/runtime
                             ${CMAKE_SOURCE_DIR}/runtime/draco)

  foreach(name test_draco test_snowball)
    if(NOT EXISTS ${CMAKE_SOURCE_DIR}/tests/bake/${name}.c)
      continue()
    endif()
    add_executable(${name} ${CMAKE_SOURCE_DIR}/tests/bake/${name}.c)
    target_link_libraries(${name} PRIVATE pp_testsupport pp_draco_encode pp_runtime_draco)
    add_test(NAME bake/${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(bake/${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
  if(TARGET test_snowball)
    target_link_libraries(test_snowball PRIVATE pp_snowball)
  endif()
  # The real-character case uses the importer when its library is part of the build.
  if(TARGET test_draco AND TARGET pp_import)
    target_link_libraries(test_draco PRIVATE pp_import)
    target_compile_definitions(test_draco PRIVATE PP_HAVE_IMPORT=1)
  endif()
endif()
