/* pp_source_fit.h: how faithfully a baked clip reproduces its glTF source.
 *
 * An evaluation of the source independent of the bake's import (pp_import /
 * pp_gltf_read): tinygltf reads the file, this module reads the accessors itself and
 * evaluates every channel with its own interpolation (LINEAR: lerp / slerp, STEP,
 * CUBICSPLINE: Hermite with the stored tangents, rotations normalised), composes the node
 * hierarchy into world space, and compares every joint's model-space position against
 * what the runtime samples from the clip (pp_sample_run + pp_local_to_model, the root
 * motion added back), at every source key and at 1/4, 1/2, 3/4 between keys. Two places
 * are reported apart: the seam of a looping clip (its last frame interval, where the bake
 * makes the last frame the first) and the frame interval before a STEP key that jumps.
 *
 * The pack's model space may differ from the source's world by a similarity (the bake's
 * unit scale, a turn to walk +z, grounding): it is fitted on the rest pose (uniform scale,
 * yaw about +Y, translation) and its residual is reported separately (rest_error).
 * Joints are matched to nodes by name; joints without a node of their name are skipped
 * (counted in unmatched).
 *
 * Usage
 *   pp_source *s = NULL;
 *   if (pp_source_open("Knight.glb", &s, &diag) == PP_OK) {
 *       pp_source_fit fit;
 *       if (pp_source_fit_clip(s, skeleton, clip, NULL, &fit, &diag) == PP_OK)
 *           printf("%s: %.3f mm\n", fit.animation, fit.max_error * 1e3);
 *       pp_source_close(s);
 *   } */
#ifndef PP_SOURCE_FIT_H
#define PP_SOURCE_FIT_H

#include "pp_base.h"
#include "pp_clip.h"
#include "pp_skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_source pp_source;

typedef struct pp_source_fit {
    char animation[128];      /* the source animation compared against */
    double max_error;         /* m: max over joints and times of |source - runtime| in model space */
    double rest_error;        /* m: residual of the rest-pose similarity fit */
    double seam_error;        /* m: looping clips, the last frame interval (the bake closes the loop:
                               * last frame := first), measured apart from max_error */
    uint32_t ramp_times;      /* times not compared: inside the frame interval before a STEP jump
                               * (uniform frames ramp over it) */
    uint32_t worst_joint;     /* where max_error is */
    float worst_time;         /* seconds from the animation's first key */
    uint32_t times;           /* times compared (keys and between keys) */
    uint32_t keys;            /* distinct source key times */
    uint32_t unmatched;       /* skeleton joints without a source node of their name */
} pp_source_fit;

/* Loads a .gltf/.glb (meshes not needed). PP_ERR_IO / PP_ERR_CORRUPT with the reason. */
pp_result pp_source_open(const char *path, pp_source **out, pp_diag *diag);
void pp_source_close(pp_source *s);

/* Compares clip (animating skeleton sk) against animation `animation` of the source, or,
 * when NULL, against the animation that fits best among those whose duration equals the
 * clip's (within 1% or one key). The clip must be the whole animation (not a trimmed
 * part). PP_ERR_NOT_FOUND when no animation matches. */
pp_result pp_source_fit_clip(const pp_source *s, const pp_skeleton *sk, const pp_clip *clip,
                             const char *animation_or_null, pp_source_fit *out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
