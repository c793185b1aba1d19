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

# Scaled skeletons (root scale 0.01 / 100 twins of the test rig).
add_executable(test_ragdoll_scale ${CMAKE_SOURCE_DIR}/tests/runtime/physics/test_ragdoll_scale.c)
target_link_libraries(test_ragdoll_scale PRIVATE pp_testsupport pp_runtime_physics)
add_test(NAME runtime/physics/test_ragdoll_scale COMMAND test_ragdoll_scale WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(runtime/physics/test_ragdoll_scale PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Real characters from ../shared/data (RobotExpressive, Quaternius, KayKit knight), baked by
# puppet-bake into test-tmp/ragdoll as ctest fixtures; without the data the bakes and the
# test skip (77). The test also drops the project's puppet (the character_puppet fixture
# of runtime/character.cmake) as the reference for the step cost.
if(TARGET puppet-bake)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp/ragdoll)
  add_executable(test_ragdoll_characters ${CMAKE_SOURCE_DIR}/tests/runtime/physics/test_ragdoll_characters.c)
  target_link_libraries(test_ragdoll_characters PRIVATE pp_testsupport pp_runtime_physics)
  target_compile_definitions(test_ragdoll_characters PRIVATE PP_RAGDOLL_PACK_DIR="${CMAKE_BINARY_DIR}/test-tmp/ragdoll"
                             PP_PUPPET_PACK="${CMAKE_BINARY_DIR}/test-tmp/character/puppet.pack")
  add_test(NAME runtime/physics/test_ragdoll_characters COMMAND test_ragdoll_characters WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(runtime/physics/test_ragdoll_characters PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                       FIXTURES_REQUIRED "ragdoll_characters;character_puppet")
  foreach(pair "robot|robot-expressive/RobotExpressive.glb" "quaternius|quaternius-character/Character.glb"
               "knight|kaykit-knight/Knight.glb")
    string(REPLACE "|" ";" pair "${pair}")
    list(GET pair 0 _name)
    list(GET pair 1 _data)
    add_test(NAME runtime/physics/bake_ragdoll_${_name}
      COMMAND sh -c "test -f \"$1\" || { echo \"no $1: skipped\"; exit 77; }; exec \"$2\" \"$3\" -o \"$4\" -j 2 -q" bake
              ${CMAKE_SOURCE_DIR}/../shared/data/${_data} $<TARGET_FILE:puppet-bake>
              ${CMAKE_SOURCE_DIR}/tests/bake/data/${_name}.bake.yaml ${CMAKE_BINARY_DIR}/test-tmp/ragdoll/${_name}.pack)
    set_tests_properties(runtime/physics/bake_ragdoll_${_name} PROPERTIES FIXTURES_SETUP ragdoll_characters
                         SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
