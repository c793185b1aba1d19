/* pp_skeleton.h: the joint hierarchy (immutable data).
 *
 * A pp_skeleton is a *view*: plain pointers to arrays owned by someone else, usually a
 * loaded pp_pack (zero-copy into its bytes) or a bake-time builder. It must not outlive
 * that owner. Joints are ordered parents-before-children: parents[i] < i, or -1 for a
 * root. Loaders validate that; code that consumes a skeleton may rely on it.
 *
 * Usage
 *   const pp_skeleton *sk = pp_pack_skeleton(pack);
 *   int32_t hips = pp_skeleton_find_joint(sk, "pelvis");
 */
#ifndef PP_SKELETON_H
#define PP_SKELETON_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_MAX_JOINTS 1024

typedef struct pp_skeleton {
    uint32_t joint_count;
    const int16_t *parents;           /* [joint_count]; -1 for roots; parents[i] < i */
    const pp_transform *rest;         /* [joint_count] local rest (bind-time) pose */
    const pp_mat4 *inverse_bind;      /* [joint_count] or NULL (identity) */
    const char *const *joint_names;   /* [joint_count] NUL-terminated, unique */
} pp_skeleton;

/* Index of the joint called name, or -1. Linear scan: for load time, not per frame. */
int32_t pp_skeleton_find_joint(const pp_skeleton *skeleton, const char *name);

/* Checks parent order, finite rest pose, unit rotations (within 1e-3), unique names.
 * Returns PP_OK or PP_ERR_CORRUPT with a message naming the joint. */
pp_result pp_skeleton_validate(const pp_skeleton *skeleton, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
