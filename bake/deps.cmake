# bake/deps.cmake: the C++ libraries the bake and tools use, each behind a C shim.
# Debian 12 traps: OpenSubdiv's and OpenImageIO's CMake packages are broken, so
# OpenSubdiv is found by library + headers and OpenImageIO through pkg-config;
# Debian's tinygltf has no Draco, so pp_tinygltf compiles the implementation itself.
pkg_check_modules(DRACO REQUIRED IMPORTED_TARGET draco)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(CGAL CONFIG REQUIRED)
find_library(PP_OSD_CPU_LIB osdCPU REQUIRED)
find_path(PP_OSD_INCLUDE opensubdiv/far/topologyRefiner.h REQUIRED)
find_package(Threads REQUIRED)

# tinygltf + Draco + stb (one slow TU).
add_library(pp_tinygltf STATIC ${CMAKE_SOURCE_DIR}/bake/tinygltf_impl.cc)
target_include_directories(pp_tinygltf SYSTEM PUBLIC /usr/include/stb)
target_compile_definitions(pp_tinygltf PUBLIC TINYGLTF_ENABLE_DRACO)
target_link_libraries(pp_tinygltf PUBLIC PkgConfig::DRACO)
set_target_properties(pp_tinygltf PROPERTIES POSITION_INDEPENDENT_CODE ON)

# OpenSubdiv as an imported target.
add_library(pp_osd INTERFACE)
target_include_directories(pp_osd SYSTEM INTERFACE ${PP_OSD_INCLUDE})
target_link_libraries(pp_osd INTERFACE ${PP_OSD_CPU_LIB})

# Images through OpenImageIO (read, resize, write PNG), C API in bake/pp_image.h.
add_library(pp_image STATIC ${CMAKE_SOURCE_DIR}/bake/pp_image.cc)
target_include_directories(pp_image PUBLIC ${CMAKE_SOURCE_DIR}/bake)
target_link_libraries(pp_image PUBLIC pp_runtime PRIVATE PkgConfig::OIIO)
