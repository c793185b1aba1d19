/* pp_ik.h: analytic two-bone IK (hip-knee-ankle, shoulder-elbow-wrist) on a local pose.
 *
 * Model
 *   A chain of three joints a -> b -> c where b's parent is a and c's parent is b. Given
 *   the chain's model-space (or world-space) positions and rotations, pp_ik_two_bone
 *   rotates a and b in the plane of the chain so that c reaches the target (law of
 *   cosines, then a swing of the whole chain onto the target), and keeps c's model-space
 *   rotation when keep_end_rotation is set (a foot stays flat, a hand keeps its grip).
 *   The target is clamped to `max_extension` of the chain's length so the knee never
 *   snaps straight; a target closer than 1% of the shorter bone is pushed out. The bend
 *   plane is the chain's own (a, b, c); a straight chain bends towards `pole` (a model
 *   direction; e.g. the character's forward for knees).
 *   Rotations compose as plain quaternions: exact for rigs with uniform scale (the
 *   common case, scaled roots included); with non-uniform scale along the chain the end
 *   lands within the anisotropy times the bone length.
 *
 * The job writes the three local rotations only; translations and scales are untouched.
 * It never allocates and validates its input: PP_ERR_INVALID_ARGUMENT for non-finite
 * numbers or a zero-length bone. reach_error (optional) is how far the target lies beyond
 * the clamped reach (0 when it is in reach).
 *
 * Usage (foot locking, see pp_character.c)
 *   pp_ik_two_bone_job ik = {a_pos, b_pos, c_pos, a_rot, b_rot, c_rot, parent_of_a_rot,
 *                            target, pole, 0.995f, true,
 *                            &local[a].rotation, &local[b].rotation, &local[c].rotation};
 *   pp_ik_two_bone(&ik, &reach_error);
 *   then rerun local-to-model for the chain's subtree.
 */
#ifndef PP_IK_H
#define PP_IK_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_ik_two_bone_job {
    pp_vec3 a, b, c;                 /* joint positions (model or world space) */
    pp_quat a_rot, b_rot, c_rot;     /* their rotations in the same space */
    pp_quat parent_rot;              /* rotation of a's parent in that space */
    pp_vec3 target;                  /* where c should go */
    pp_vec3 pole;                    /* bend direction for a straight chain */
    float max_extension;             /* fraction of |ab| + |bc| the chain may reach, (0, 1]; 0 = 0.999 */
    bool keep_end_rotation;          /* c keeps c_rot in that space */
    pp_quat *a_local, *b_local, *c_local;   /* in: current local rotations; out: solved */
} pp_ik_two_bone_job;

pp_result pp_ik_two_bone(const pp_ik_two_bone_job *job, float *reach_error_or_null);

#ifdef __cplusplus
}
#endif
#endif /* PP_IK_H */
