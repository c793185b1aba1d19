# bake/import.cmake: glTF / BVH import for the bake (library pp_import + its tests).
# pp_gltf_read.cc is the tinygltf C shim; pp_bvh.c and pp_import.c are plain C11.
add_library(pp_import STATIC
  ${CMAKE_SOURCE_DIR}/bake/pp_gltf_read.cc
  ${CMAKE_SOURCE_DIR}/bake/pp_bvh.c
  ${CMAKE_SOURCE_DIR}/bake/pp_import.c
  ${CMAKE_SOURCE_DIR}/bake/pp_source_fit.cc)
target_include_directories(pp_import PUBLIC ${CMAKE_SOURCE_DIR}/bake)
target_link_libraries(pp_import PUBLIC pp_runtime pp_image PRIVATE pp_tinygltf)
set_target_properties(pp_import PROPERTIES POSITION_INDEPENDENT_CODE ON)

foreach(name test_import test_bvh)
  if(EXISTS ${CMAKE_SOURCE_DIR}/tests/bake/${name}.c)
    add_executable(${name} ${CMAKE_SOURCE_DIR}/tests/bake/${name}.c)
    target_link_libraries(${name} PRIVATE pp_import pp_testsupport)
    add_test(NAME bake/${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(bake/${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endforeach()

# puppet-bench PACK --source FILE.glb: the clips' model-space error against their source.
if(TARGET puppet-bench)
  target_link_libraries(puppet-bench PRIVATE pp_import)
  target_compile_definitions(puppet-bench PRIVATE PP_BENCH_SOURCE_FIT=1)
endif()
