/* pp_clip_compress.h: the bake's encoder of compact clips (pack format 2, section CLPQ;
 * the layout and the runtime's decoder: runtime/pp_clip_compact.h).
 *
 * Error. Measured as ACL measures it, in model space: at every frame, every joint's origin
 * and three virtual points at virtual_distance along its axes, decoded (with the runtime's
 * own decoder) against the clip's float frames, so that a small rotation error at the hip
 * counts by the length of the leg below it. The encoder keeps the largest error within
 * tolerance:
 *   1. stride: the largest s (8 down to 1, (frame_count - 1) % s == 0) whose keys alone,
 *      lerped / nlerped between, stay within half the tolerance;
 *   2. per track: constant when its keys lie within a budget of the first (a rotation's
 *      angle times the joint's reach: the farthest descendant plus virtual_distance), else
 *      the fewest bits (1..16) a component whose quantisation stays within the budget
 *      (rotations with w rebuilt from x, y, z when every key has w >= 0.05 after the sign
 *      that makes w positive);
 *   3. the whole clip decoded and measured; over tolerance: the budget halves and 2. runs
 *      again (at most 12 times), then the stride steps down. Nothing within tolerance:
 *      PP_ERR_LIMIT (the caller keeps the float frames).
 *
 * Threading: reentrant. Allocates with the desc's allocator, frees before returning except
 * *out_blob (free with pp_clip_compress_free).
 */
#ifndef PP_CLIP_COMPRESS_H
#define PP_CLIP_COMPRESS_H

#include "pp_base.h"
#include "pp_clip.h"
#include "pp_skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_CLIP_COMPRESS_DEFAULT_TOLERANCE 0.0005f   /* m */
#define PP_CLIP_COMPRESS_DEFAULT_VIRTUAL 0.1f        /* m */

typedef struct pp_clip_compress_desc {
    const pp_skeleton *skeleton;
    float tolerance;            /* m; 0 = PP_CLIP_COMPRESS_DEFAULT_TOLERANCE */
    float virtual_distance;     /* m; 0 = PP_CLIP_COMPRESS_DEFAULT_VIRTUAL */
    pp_allocator allocator;
} pp_clip_compress_desc;

typedef struct pp_clip_compress_stats {
    size_t bytes;               /* the blob */
    size_t float_bytes;         /* the same frames as floats in CLIP (frame_count * joints * 40) */
    float max_error;            /* m, model space, measured */
    uint32_t stride, keys;
    uint32_t constant_tracks, animated_tracks;
    float mean_bits;            /* per stored component of the animated tracks */
} pp_clip_compress_stats;

pp_result pp_clip_compress(const pp_clip_compress_desc *desc, const pp_clip *clip, uint8_t **out_blob,
                           size_t *out_size, pp_clip_compress_stats *out_stats_or_null, pp_diag *diag);
void pp_clip_compress_free(const pp_clip_compress_desc *desc, uint8_t *blob);

/* Largest model-space distance between the joints and virtual points of frames_a and
 * frames_b (frame_count frames each), m. -1 when local-to-model fails. */
double pp_clip_compress_error(const pp_skeleton *skeleton, const pp_transform *frames_a, const pp_transform *frames_b,
                              uint32_t frame_count, float virtual_distance, pp_allocator allocator);

#ifdef __cplusplus
}
#endif
#endif
