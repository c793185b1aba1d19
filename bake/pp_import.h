/* pp_import.h: importing characters and clips for the bake (glTF 2.0 through tinygltf,
 * BVH through the project's own parser).
 *
 * The result is a pp_imported: a skeleton and clips in exactly the runtime's layout
 * (pp_skeleton / pp_clip views, uniformly resampled at the requested rate), plus the
 * skinned meshes and textures, all owned by the pp_imported and freed by
 * pp_import_destroy. Clips from other files (KayKit's Med_*.glb clip libraries, BVH
 * mocap) are mapped onto the character's skeleton by joint name (with an optional
 * name map); joints the source lacks keep the rest pose.
 *
 * Real assets are messy: what can be repaired is repaired (weights renormalised, node
 * transforms above skinned meshes baked in, unit scale applied) and reported as a
 * warning naming the asset path; only what cannot be used is refused with an error.
 *
 * Usage
 *   pp_imported *imp; pp_diag diag = {0};
 *   if (pp_import_character("Knight.glb", &(pp_import_desc){.frame_rate = 30}, &imp, &diag)) ...
 *   pp_import_clip(imp, &(pp_import_clip_desc){.source_path = "Knight.glb",
 *                  .animation = "Walking_A", .name = "walk"}, &diag);
 *   ... imp->skeleton, imp->clips[i] ...
 *   pp_import_destroy(imp);
 */
#ifndef PP_IMPORT_H
#define PP_IMPORT_H

#include "pp_base.h"
#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_mesh.h"
#include "pp_image.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_IMPORT_MAX_WARNINGS 64

typedef struct pp_import_desc {
    float frame_rate;            /* resampling rate, Hz; 0 = 30 */
    float unit_scale;            /* multiply source lengths; 0 = auto (1 for glTF metres) */
    const char *root_joint;      /* NULL = auto ("root"/"hips"/"pelvis"/first root) */
    int skip_meshes;             /* nonzero: skeleton + clips only */
} pp_import_desc;

typedef struct pp_import_clip_desc {
    const char *source_path;     /* .gltf/.glb/.bvh; NULL = the character file */
    const char *animation;       /* animation name in the source (BVH: ignored) */
    const char *name;            /* clip name in the pack; NULL = animation */
    int loop;                    /* -1 auto-detect, 0 no, 1 yes */
    int extract_root_motion;     /* nonzero: move root horizontal travel + yaw into root_motion */
    float unit_scale;            /* 0 = auto (BVH: centimetres -> metres when it looks like cm) */
    const char *const *joint_map;/* NULL or {source_name, target_name, ..., NULL} pairs */
} pp_import_clip_desc;

typedef struct pp_imported {
    pp_skeleton skeleton;
    pp_clip *clips;              /* [clip_count] */
    uint32_t clip_count;
    pp_mesh *meshes;             /* [mesh_count] skinned to skeleton */
    uint32_t mesh_count;
    pp_image *textures;          /* [texture_count] */
    uint32_t texture_count;
    int32_t root_joint;
    int32_t left_foot, right_foot; /* auto-detected from names, -1 when not found */
    int32_t left_hand, right_hand;
    uint32_t warning_count;
    char warnings[PP_IMPORT_MAX_WARNINGS][256];  /* "path: skin weights renormalised on 312 vertices" */
    void *impl_;                 /* owned storage */
} pp_imported;

pp_result pp_import_character(const char *path, const pp_import_desc *desc, pp_imported **out,
                              pp_diag *diag);
/* Adds one clip (resampled to the character's frame rate) to imp->clips. */
pp_result pp_import_clip(pp_imported *imp, const pp_import_clip_desc *desc, pp_diag *diag);
/* Names of the animations a source file holds (for error messages such as
 * "clip 'wlak' not found; animations are Idle, Walking_A, ..."). Writes a comma list. */
pp_result pp_import_list_animations(const char *path, char *out, size_t out_size, pp_diag *diag);
void pp_import_destroy(pp_imported *imp);

#ifdef __cplusplus
}
#endif
#endif
