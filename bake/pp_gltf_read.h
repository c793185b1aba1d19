/* pp_gltf_read.h: glTF 2.0 (.gltf/.glb) read into plain C data, through tinygltf (C shim).
 *
 * What it gives: the node tree (TRS, matrices decomposed to TRS too, parents and
 * children, checked acyclic), skins (joints + inverse bind matrices), animations
 * (channels and samplers with LINEAR / STEP / CUBICSPLINE keys, values checked finite),
 * mesh primitives (positions, normals, UVs, JOINTS_0 of any component type widened to
 * uint16, WEIGHTS_0 float or normalized ubyte/ushort widened to float; indices widened to
 * uint32; KHR_draco_mesh_compression is decoded by tinygltf) and images decoded through
 * OpenImageIO (pp_image_read_memory) and resized to a power of two <= 1024.
 *
 * Ownership: pp_gltf_load allocates one pp_gltf; everything it points to belongs to it
 * and dies with pp_gltf_free. Nothing here keeps global state; loads may run on several
 * threads at once.
 *
 * Errors: every exception is caught at the shim boundary. A file that cannot be parsed
 * or whose accessors point outside their buffers fails with a pp_result and a diag naming
 * the path and the problem (tinygltf's own error text included). Things that can be
 * ignored (an undecodable image, an unknown extension) become warnings in out->warnings.
 *
 * Limits (checked on the JSON before tinygltf or Draco reads a byte; the diag names the
 *   limit and the value): a file or a buffer at most 2 GiB; a glb's buffer 0 no longer
 *   than its BIN chunk; every buffer view inside its buffer's declared byteLength, every
 *   accessor (and sparse part) inside its view; componentType one of 5120..5126; accessor
 *   count at most 2^26 and count x components at most 2^25; a Draco mesh at most 2^21
 *   points and 2^21 faces (decoded sizes are checked before tinygltf allocates them).
 *
 * Usage
 *   pp_gltf *g; pp_diag d = {0};
 *   if (pp_gltf_load("Knight.glb", NULL, &g, &d) != PP_OK) { puts(d.message); return; }
 *   for (uint32_t i = 0; i < g->animation_count; ++i) puts(g->animations[i].name);
 *   pp_gltf_free(g);
 */
#ifndef PP_GLTF_READ_H
#define PP_GLTF_READ_H

#include "pp_base.h"
#include "pp_image.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pp_gltf_path {
    PP_GLTF_TRANSLATION = 0,
    PP_GLTF_ROTATION = 1,
    PP_GLTF_SCALE = 2,
    PP_GLTF_WEIGHTS = 3      /* morph weights: read, not used by the importer */
} pp_gltf_path;

typedef enum pp_gltf_interp {
    PP_GLTF_LINEAR = 0,
    PP_GLTF_STEP = 1,
    PP_GLTF_CUBICSPLINE = 2
} pp_gltf_interp;

typedef struct pp_gltf_node {
    const char *name;            /* never NULL ("" when unnamed) */
    int32_t parent;              /* -1 for scene roots */
    uint32_t child_count;
    const int32_t *children;
    float translation[3];
    float rotation[4];           /* x, y, z, w (unit) */
    float scale[3];
    float matrix[16];            /* local matrix, column-major (= T*R*S when TRS given) */
    int has_matrix;              /* node gave a matrix (TRS above is its decomposition) */
    int32_t mesh;                /* -1 none */
    int32_t skin;                /* -1 none */
} pp_gltf_node;

typedef struct pp_gltf_skin {
    const char *name;
    uint32_t joint_count;
    const int32_t *joints;       /* node indices */
    const float *inverse_bind;   /* [joint_count * 16] column-major, or NULL (identity) */
    int32_t skeleton;            /* node or -1 */
} pp_gltf_skin;

typedef struct pp_gltf_sampler {
    pp_gltf_interp interpolation;
    uint32_t key_count;
    uint32_t components;         /* 3 (T, S), 4 (R), n (weights) */
    const float *times;          /* [key_count], non-decreasing, finite */
    const float *values;         /* LINEAR/STEP: [key_count * components];
                                  * CUBICSPLINE: [key_count * 3 * components] (in, value, out) */
} pp_gltf_sampler;

typedef struct pp_gltf_channel {
    int32_t node;                /* target node, -1 when the channel has none (ignored) */
    pp_gltf_path path;
    uint32_t sampler;            /* index into the animation's samplers */
} pp_gltf_channel;

typedef struct pp_gltf_animation {
    const char *name;            /* "" when unnamed */
    uint32_t channel_count;
    const pp_gltf_channel *channels;
    uint32_t sampler_count;
    const pp_gltf_sampler *samplers;
    float start, end;            /* min first key, max last key over its samplers */
    const char *error;           /* NULL, or why this animation cannot be used (NaN keys,
                                  * bad accessor, ...): naming the animation and channel.
                                  * The rest of the file stays usable. */
} pp_gltf_animation;

typedef struct pp_gltf_primitive {
    uint32_t vertex_count;
    uint32_t index_count;        /* triangles only (other modes are skipped with a warning) */
    const float *positions;      /* [vertex_count * 3] */
    const float *normals;        /* [vertex_count * 3] or NULL */
    const float *uvs;            /* [vertex_count * 2] or NULL */
    const uint8_t *colors;       /* [vertex_count * 4] RGBA8 from COLOR_0 (linear, as stored), or NULL */
    const uint16_t *joints;      /* [vertex_count * 4] or NULL */
    const float *weights;        /* [vertex_count * 4] or NULL (not renormalised here) */
    const uint32_t *indices;     /* [index_count] (generated 0..n-1 when the primitive has none) */
    int32_t image;               /* base colour image index, -1 none */
} pp_gltf_primitive;

typedef struct pp_gltf_mesh {
    const char *name;
    uint32_t primitive_count;
    const pp_gltf_primitive *primitives;
} pp_gltf_mesh;

typedef struct pp_gltf_load_desc {
    int skip_meshes;             /* nonzero: no meshes, no images (clip libraries) */
    int skip_images;             /* nonzero: meshes but no images */
    uint32_t max_texture_size;   /* 0 = 1024; textures resized to a power of two <= this */
} pp_gltf_load_desc;

typedef struct pp_gltf {
    uint32_t node_count;
    const pp_gltf_node *nodes;
    uint32_t skin_count;
    const pp_gltf_skin *skins;
    uint32_t animation_count;
    const pp_gltf_animation *animations;
    uint32_t mesh_count;
    const pp_gltf_mesh *meshes;
    uint32_t image_count;
    const pp_image *images;      /* width == 0 when the image could not be decoded (warned) */
    uint32_t warning_count;
    const char *const *warnings; /* tinygltf warnings and our own, one line each */
    void *impl_;
} pp_gltf;

/* desc may be NULL (defaults). On failure *out is NULL and nothing leaks. */
pp_result pp_gltf_load(const char *path, const pp_gltf_load_desc *desc, pp_gltf **out,
                       pp_diag *diag);
void pp_gltf_free(pp_gltf *gltf);

/* Index of the animation called name, or -1. */
int32_t pp_gltf_find_animation(const pp_gltf *gltf, const char *name);

/* Evaluates a sampler at time t (clamped to its key range) into out[components]:
 * LINEAR (rotations: slerp, shortest path), STEP, CUBICSPLINE (Hermite with the stored
 * tangents scaled by the key interval). Rotations are returned normalised when
 * is_rotation is nonzero. */
void pp_gltf_sampler_eval(const pp_gltf_sampler *sampler, float t, int is_rotation, float *out);

#ifdef __cplusplus
}
#endif
#endif
