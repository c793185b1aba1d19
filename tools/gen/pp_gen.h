/* pp_gen.h: the generated default content (the puppet, the snowman parts) as plain
 * in-memory data, and writing it as glTF 2.0 binary.
 *
 * A pp_gen_character owns everything it points to: the joint hierarchy (rest pose with
 * identity rotations, so a joint's bind transform is a pure translation), one skinned
 * mesh, and clips keyed at PP_GEN_FPS on every frame. It is built by one of the builders
 * (pp_gen_puppet_create in pp_gen_motion.h, pp_gen_quadruped_create in
 * pp_gen_quadruped.h, the snowman parts in pp_gen_snowman.h) and
 * freed by pp_gen_destroy. Create it on the heap only: `skeleton` points into the
 * character itself.
 *
 * Determinism: builders use no randomness, no clocks and no global state; the glb
 * written by pp_gen_write_glb is a pure function of the character.
 *
 * Usage
 *   pp_gen_character *puppet; pp_diag diag = {0};
 *   if (pp_gen_puppet_create(&puppet, &diag) == PP_OK &&
 *       pp_gen_write_glb(puppet, "content/puppet/puppet.glb", &diag) == PP_OK) ...
 *   pp_clip walk; pp_gen_clip_view(puppet, pp_gen_find_clip(puppet, "walk"), &walk);
 *   pp_gen_destroy(puppet);
 */
#ifndef PP_GEN_H
#define PP_GEN_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_GEN_VERSION_STRING "0.1.0"
#define PP_GEN_FPS 30
#define PP_GEN_MAX_JOINTS 32
#define PP_GEN_MAX_CLIPS 8
#define PP_GEN_MAX_CONTACTS 4
#define PP_GEN_NAME_MAX 32

typedef struct pp_gen_clip {
    char name[PP_GEN_NAME_MAX];
    uint32_t key_count;            /* keys at i / PP_GEN_FPS s; loops: last key == first */
    int loop;
    int locomotion;                /* nonzero: design_speed and contacts are meaningful */
    float design_speed;            /* m/s the stance foot slides backward (0 standing) */
    uint32_t contact_count;
    pp_contact contacts[PP_GEN_MAX_CONTACTS]; /* joint index, normalized start/end */
    pp_transform *frames;          /* [key_count * joint_count] local transforms, owned */
} pp_gen_clip;

typedef struct pp_gen_character {
    char name[PP_GEN_NAME_MAX];
    uint32_t joint_count;          /* 0 for an unrigged part (the snowball cage) */
    char joint_names[PP_GEN_MAX_JOINTS][PP_GEN_NAME_MAX];
    const char *joint_name_ptrs[PP_GEN_MAX_JOINTS];
    int16_t parents[PP_GEN_MAX_JOINTS];
    pp_transform rest[PP_GEN_MAX_JOINTS];
    pp_mat4 inverse_bind[PP_GEN_MAX_JOINTS];
    pp_skeleton skeleton;          /* view of the arrays above */
    pp_mesh mesh;                  /* owned arrays; vertex_count 0 = no mesh */
    float base_color[4];
    float roughness;
    uint32_t clip_count;
    pp_gen_clip clips[PP_GEN_MAX_CLIPS];
    char extras_json[512];         /* asset.extras (JSON object) or "" */
    char forward[4];               /* the direction its clips walk: "+z" (default) or "-z" */
} pp_gen_character;

/* An empty character named name (heap, zeroed; skeleton view wired). */
pp_result pp_gen_create_empty(const char *name, pp_gen_character **out, pp_diag *diag);
void pp_gen_destroy(pp_gen_character *c);

/* Appends a joint at translation offset from its parent (rest rotation identity);
 * returns its index or -1 when full. Computes the inverse bind matrix. */
int32_t pp_gen_add_joint(pp_gen_character *c, const char *name, int32_t parent, pp_vec3 offset);
int32_t pp_gen_find_joint(const pp_gen_character *c, const char *name);
/* Bind-pose model-space position of joint j. */
pp_vec3 pp_gen_joint_bind_position(const pp_gen_character *c, int32_t j);

/* Appends a clip with key_count keys (frames allocated, set to the rest pose). */
pp_gen_clip *pp_gen_add_clip(pp_gen_character *c, const char *name, uint32_t key_count, int loop,
                             pp_diag *diag);
int32_t pp_gen_find_clip(const pp_gen_character *c, const char *name);
/* A runtime view of clip i (borrows the character's arrays): frame_count = key_count,
 * duration = (key_count - 1) / PP_GEN_FPS, contacts and speed filled in. */
void pp_gen_clip_view(const pp_gen_character *c, int32_t i, pp_clip *out);

/* Allocates the mesh arrays (positions, normals, uvs, colors, joints, weights, indices;
 * joints/weights only when the character has joints). */
pp_result pp_gen_mesh_alloc(pp_gen_character *c, uint32_t vertex_count, uint32_t index_count,
                            pp_diag *diag);

/* Skins the mesh with model-space joint matrices model[joint_count] and returns the
 * lowest vertex height (y). */
float pp_gen_mesh_min_y(const pp_gen_character *c, const pp_mat4 *model);

/* Checks what the content promises: weights sum to 1 and <= 4 influences, normals unit,
 * loops end where they start, every frame finite with unit rotations. */
pp_result pp_gen_validate(const pp_gen_character *c, pp_diag *diag);

/* Turns the whole character 180 degrees about +Y the way an exporter facing -Z writes
 * it: the root joint(s) carry the turn in their rest rotation (and in every key), the
 * mesh's vertices and normals are stored turned, the inverse binds are recomputed;
 * every other joint keeps its local rest and keys. Its clips then walk toward -Z and
 * c->forward becomes "-z". The asset extras are dropped (such files do not declare
 * their facing). */
void pp_gen_face_negative_z(pp_gen_character *c);

/* The design figures the clips were animated with, as JSON (malloc'd, NUL-terminated;
 * free with free()): the facing, and for each clip its loop flag, cycle frames, and for
 * locomotion clips the design speed (m/s the planted feet slide backward, along
 * -forward), the duty factor (mean share of the cycle a foot is planted) and each
 * contact (joint, normalized start and end, its duty). Deterministic. */
pp_result pp_gen_design_json(const pp_gen_character *c, char **out_text, pp_diag *diag);
pp_result pp_gen_write_design_json(const pp_gen_character *c, const char *path, pp_diag *diag);

/* glTF 2.0 binary (see pp_gltf_write.h). Clips become animations with LINEAR keys,
 * one channel per animated property (constant rest-valued channels are left out);
 * locomotion clips carry extras.design_speed and extras.contacts. */
pp_result pp_gen_encode_glb(const pp_gen_character *c, uint8_t **out_bytes, size_t *out_size,
                            pp_diag *diag);
pp_result pp_gen_write_glb(const pp_gen_character *c, const char *path, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
