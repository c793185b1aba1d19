# bake/lookup.cmake: the CGAL shim (Delaunay, hulls, alpha shapes, areas) and the probe
# measurement of blend spaces for the lookup table, with their tests.
# runtime/pp_lookup.c (IDW, dense grid, border, parsing the sections) is part of pp_runtime;
# bake/pp_lookup_build.c (grid map, resampling, encoding) is pp_lookup_build, defined by the
# root CMakeLists.txt next to the runtime's tests, which build tables with it.

# CGAL behind a C shim: one slow C++ TU, kept alone.
if(EXISTS ${CMAKE_SOURCE_DIR}/bake/pp_cgal.cc)
  add_library(pp_cgal STATIC ${CMAKE_SOURCE_DIR}/bake/pp_cgal.cc)
  target_include_directories(pp_cgal PUBLIC ${CMAKE_SOURCE_DIR}/bake)
  target_link_libraries(pp_cgal PUBLIC pp_runtime PRIVATE CGAL::CGAL)
  set_target_properties(pp_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# Probe measurement: plain C11 over the runtime's own blending jobs, pthreads.
if(TARGET pp_cgal AND EXISTS ${CMAKE_SOURCE_DIR}/bake/pp_probe.c)
  add_library(pp_probe STATIC ${CMAKE_SOURCE_DIR}/bake/pp_probe.c)
  target_include_directories(pp_probe PUBLIC ${CMAKE_SOURCE_DIR}/bake)
  target_link_libraries(pp_probe PUBLIC pp_cgal pp_lookup_build pp_runtime Threads::Threads)
  set_target_properties(pp_probe PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

foreach(_pp_t cgal probe)
  if(TARGET pp_${_pp_t} AND EXISTS ${CMAKE_SOURCE_DIR}/tests/bake/test_${_pp_t}.c)
    add_executable(test_${_pp_t} ${CMAKE_SOURCE_DIR}/tests/bake/test_${_pp_t}.c)
    target_link_libraries(test_${_pp_t} PRIVATE pp_${_pp_t} pp_testsupport)
    add_test(NAME bake/test_${_pp_t} COMMAND test_${_pp_t} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(bake/test_${_pp_t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endforeach()
