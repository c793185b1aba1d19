/* pp_bvh.h: BVH (Biovision hierarchy) motion files, parsed by the project's own reader.
 *
 * Grammar: HIERARCHY, one or more ROOT blocks of JOINT / End Site blocks with OFFSET and
 * CHANNELS (any order of the six X/Y/Z position/rotation channels), then MOTION,
 * "Frames: N", "Frame Time: T" and N rows of exactly the declared channel count.
 * Everything is bounded and checked: a bad token, a missing brace, a short row or a
 * non-finite number fails with PP_ERR_PARSE (or PP_ERR_LIMIT / PP_ERR_TRUNCATED) and a
 * diag positioned at file:line:col. End Sites are not joints (they carry no channels);
 * their offsets are kept on the parent (end_offset) for size estimates.
 *
 * Transforms: a joint's local transform at a frame has translation = OFFSET, with the
 * position channels (when present) replacing the corresponding components, and rotation =
 * the product of the rotation channels in file order (degrees), i.e. for
 * "Zrotation Yrotation Xrotation" R = Rz * Ry * Rx. Units are the file's: see
 * pp_bvh_guess_unit_scale.
 *
 * Ownership: pp_bvh_load/parse allocate one pp_bvh that owns everything it points to;
 * free with pp_bvh_free. Reentrant, no global state.
 *
 * Usage
 *   pp_bvh *b; pp_diag d = {0};
 *   if (pp_bvh_load("131_01.bvh", &b, &d) != PP_OK) { puts(d.message); return; }
 *   pp_transform t; pp_bvh_local(b, 10, 0, &t);   // root at frame 10
 *   pp_bvh_free(b);
 */
#ifndef PP_BVH_H
#define PP_BVH_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_BVH_MAX_NAME 64
#define PP_BVH_MAX_FRAMES 1000000u
#define PP_BVH_MAX_VALUES (64u * 1024u * 1024u) /* frames * channels */

typedef enum pp_bvh_channel {
    PP_BVH_XPOSITION = 0, PP_BVH_YPOSITION, PP_BVH_ZPOSITION,
    PP_BVH_XROTATION, PP_BVH_YROTATION, PP_BVH_ZROTATION
} pp_bvh_channel;

typedef struct pp_bvh_joint {
    char name[PP_BVH_MAX_NAME];
    int32_t parent;              /* -1 for a ROOT; parents come before children */
    pp_vec3 offset;
    pp_vec3 end_offset;          /* offset of its End Site, or 0 */
    int has_end_site;
    uint32_t channel_count;      /* 0..6 */
    uint8_t channels[6];         /* pp_bvh_channel, file order */
    uint32_t first_channel;      /* column of its first channel in a motion row */
} pp_bvh_joint;

typedef struct pp_bvh {
    uint32_t joint_count;
    pp_bvh_joint *joints;
    uint32_t channel_count;      /* per frame */
    uint32_t frame_count;        /* >= 1 */
    float frame_time;            /* seconds, > 0 */
    float *motion;               /* [frame_count * channel_count] */
} pp_bvh;

pp_result pp_bvh_load(const char *path, pp_bvh **out, pp_diag *diag);
/* Parses text (not NUL-terminated necessarily); name is used in messages. */
pp_result pp_bvh_parse(const char *text, size_t size, const char *name, pp_bvh **out, pp_diag *diag);
void pp_bvh_free(pp_bvh *bvh);

/* Local transform of joint at frame (both in range; scale 1), in file units. */
void pp_bvh_local(const pp_bvh *bvh, uint32_t frame, uint32_t joint, pp_transform *out);

/* Index of the joint called name, or -1. */
int32_t pp_bvh_find_joint(const pp_bvh *bvh, const char *name);

/* Rest-pose height (max - min Y over joints and end sites, offsets only), file units. */
float pp_bvh_rest_height(const pp_bvh *bvh);

/* Metres per file unit, guessed from the rest height of a human-sized figure: the
 * candidate among metres (1), CMU mocap units (0.056444: cgspeed's conversion, 1 unit =
 * 1/0.45 inch), inches (0.0254), centimetres (0.01) and millimetres (0.001) that makes
 * the figure closest to 1.7 m. *out_unit_name_or_null gets "m", "CMU units", ... */
float pp_bvh_guess_unit_scale(const pp_bvh *bvh, const char **out_unit_name_or_null);

#ifdef __cplusplus
}
#endif
#endif
