// tinygltf_impl.cc: the one translation unit that compiles tinygltf's implementation,
// with Draco (KHR_draco_mesh_compression) enabled. Debian's libtinygltf.so is built
// without Draco, so the project compiles its own. Other files include <tiny_gltf.h>
// without TINYGLTF_IMPLEMENTATION and link pp_tinygltf. Slow to compile: keep it alone.
#define TINYGLTF_IMPLEMENTATION
#ifndef TINYGLTF_ENABLE_DRACO
#define TINYGLTF_ENABLE_DRACO
#endif
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
