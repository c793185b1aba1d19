# runtime/physics.cmake: the ODE ragdoll (pp_runtime_physics) and its test.
# Debian's ODE is double precision (dDOUBLE comes from its pkg-config cflags).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

file(GLOB PP_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/physics/*.c)
add_library(pp_runtime_physics STATIC ${PP_PHYSICS_SOURCES})
target_include_directories(pp_runtime_physics PUBLIC ${CMAKE_SOURCE_DIR}/runtime/physics)
target_link_libraries(pp_runtime_physics PUBLIC pp_runtime PRIVATE PkgConfig::ODE)
set_target_properties(pp_runtime_physics PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(test_ragdoll ${CMAKE_SOURCE_DIR}/tests/runtime/physics/test_ragdoll.c)
target_link_libraries(test_ragdoll PRIVATE pp_testsupport pp_runtime_physics)
add_test(NAME runtime/physics/test_ragdoll COMMAND test_ragdoll WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(runtime/physics/test_ragdoll PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
