/* pp_gltf_write.h: writing glTF 2.0 binary files (.glb) from plain C arrays, through
 * tinygltf (C shim; the C++ side catches every exception at the boundary).
 *
 * The caller describes a scene as flat arrays (nodes with parents, meshes, skins,
 * animations); nothing is copied beyond the call. The writer builds one binary buffer
 * with 4-byte aligned views in a fixed order (meshes, skins, animations), so the same
 * document always yields the same bytes: no timestamps, JSON numbers formatted by
 * nlohmann (shortest round-trip), object order fixed by tinygltf.
 *
 * Writes are atomic: bytes go to "<path>.tmp" and are renamed over path only when
 * complete; a failed write leaves no output file.
 *
 * Also here, for the generator's own tests: reading back the extras of a named
 * animation (pp_gltfw_read_animation_extras), so tests check the file, not memory.
 *
 * Usage
 *   pp_gltfw_doc doc = {.generator = "puppet-gen 0.1.0", .nodes = nodes, .node_count = n, ...};
 *   if (pp_gltf_write_glb("puppet.glb", &doc, &diag) != PP_OK) fprintf(stderr, "%s\n", diag.message);
 */
#ifndef PP_GLTF_WRITE_H
#define PP_GLTF_WRITE_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_gltfw_node {
    const char *name;
    int32_t parent;            /* node index < this index, or -1 for a scene root */
    float translation[3];
    float rotation[4];         /* x, y, z, w */
    float scale[3];
    int32_t mesh;              /* -1 none */
    int32_t skin;              /* -1 none */
} pp_gltfw_node;

typedef struct pp_gltfw_mesh {
    const char *name;
    uint32_t vertex_count;
    const float *positions;    /* [vertex_count*3], required */
    const float *normals;      /* [vertex_count*3] or NULL */
    const float *uvs;          /* [vertex_count*2] or NULL */
    const uint8_t *colors;     /* [vertex_count*4] RGBA8 (written normalized) or NULL */
    const uint16_t *joints;    /* [vertex_count*4] or NULL */
    const float *weights;      /* [vertex_count*4] or NULL */
    uint32_t index_count;
    const uint32_t *indices;   /* [index_count] triangles */
    const char *material_name;
    float base_color[4];       /* multiplied with vertex colours */
    float metallic, roughness;
} pp_gltfw_mesh;

typedef struct pp_gltfw_skin {
    const char *name;
    uint32_t joint_count;
    const uint32_t *joint_nodes;   /* [joint_count] node indices */
    const float *inverse_bind;     /* [joint_count*16] column-major */
    int32_t skeleton_node;         /* -1 none */
} pp_gltfw_skin;

typedef enum pp_gltfw_path { PP_GLTFW_TRANSLATION = 0, PP_GLTFW_ROTATION = 1, PP_GLTFW_SCALE = 2 } pp_gltfw_path;

typedef struct pp_gltfw_channel {
    uint32_t node;
    pp_gltfw_path path;
    uint32_t key_count;
    const float *times;        /* [key_count]; channels sharing one pointer share one accessor */
    const float *values;       /* [key_count * 3 or 4] */
} pp_gltfw_channel;

typedef struct pp_gltfw_animation {
    const char *name;
    uint32_t channel_count;
    const pp_gltfw_channel *channels;
    const char *extras_json;   /* a JSON object or NULL */
} pp_gltfw_animation;

typedef struct pp_gltfw_doc {
    const char *generator;
    const char *asset_extras_json;   /* JSON object or NULL */
    uint32_t node_count;
    const pp_gltfw_node *nodes;
    uint32_t mesh_count;
    const pp_gltfw_mesh *meshes;
    uint32_t skin_count;
    const pp_gltfw_skin *skins;
    uint32_t animation_count;
    const pp_gltfw_animation *animations;
} pp_gltfw_doc;

/* Encodes doc as glb bytes (malloc'd, free with free()). */
pp_result pp_gltf_encode_glb(const pp_gltfw_doc *doc, uint8_t **out_bytes, size_t *out_size,
                             pp_diag *diag);
/* Encodes and writes atomically. */
pp_result pp_gltf_write_glb(const char *path, const pp_gltfw_doc *doc, pp_diag *diag);

/* Reads path (.glb/.gltf) and writes the extras of the animation called name as compact
 * JSON into out ("{}" when it has none). PP_ERR_NOT_FOUND when there is no such animation,
 * PP_ERR_LIMIT when out is too small, PP_ERR_PARSE when the file is not glTF. */
pp_result pp_gltfw_read_animation_extras(const char *path, const char *name, char *out,
                                        size_t out_size, pp_diag *diag);

/* Reads COLOR_0 of mesh mesh_index's first primitive as RGBA8 (float, ubyte or ushort,
 * VEC3 or VEC4 widened; malloc'd, free with free()). PP_ERR_NOT_FOUND when absent. For
 * tools whose loader does not carry vertex colours. */
pp_result pp_gltfw_read_colors(const char *path, uint32_t mesh_index, uint8_t **out_rgba, uint32_t *out_count,
                               pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
