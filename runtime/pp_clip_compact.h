/* pp_clip_compact.h: compact clips (pack format 2, section CLPQ; issue 15), decoded at load.
 *
 * A compact clip stores, per joint, its rotation, translation and scale tracks either once
 * (constant over the clip) or quantised per track (min + extent, 1..16 bits a component;
 * rotations as 4 components, or 3 with w >= 0 rebuilt), at every stride-th frame (keyframe
 * reduction by a uniform stride; the frames between are the lerp / nlerp of the keys, as
 * pp_sample_run would blend them). The bake (bake/pp_clip_compress.c) chooses constants,
 * bits and stride so that the model-space error on every joint and on virtual points at a
 * distance from it stays within the manifest's clip_compact_tolerance.
 *
 * The runtime decodes a compact clip once, when the pack loads, into the uniform float
 * frames every job reads (pp_clip.h): sampling, the fused blend and its cost per update
 * are the same as for a format-1 pack; the decoded frames cost frame_count * joint_count *
 * 40 bytes per clip (held by the pack, freed with it).
 *
 * Blob layout (little-endian; schemas/pack.md "CLPQ"):
 *   0  u32 stride s (>= 1; (frame_count - 1) % s == 0)   4  u32 key_count ((frame_count-1)/s + 1)
 *   8  u32 joint_count                                     12 u32 reserved (0)
 *   16 u8 kind[3 * joint_count]: track 3j + c, c = 0 rotation, 1 translation, 2 scale;
 *      bits 0..4 = bits per component (0 = constant), bit 5 = rotation with w rebuilt
 *      (3 components), bits 6..7 zero
 *   P = align4(16 + 3 * joint_count): f32 values per track, in track order: constant: the
 *      value (4 / 3 / 3 floats); quantised: m mins then m extents (m = components stored)
 *   B = P + 4 * floats: the keys' bits, key by key, track by track, component by component,
 *      each value `bits` wide, least significant bit first; the blob ends with the last byte
 *      holding a bit.
 *
 * Untrusted bytes: every count, kind, float and the exact size are checked; a value decodes
 * to min + extent * q / (2^bits - 1) with min and extent finite, extent >= 0, rotation
 * components within [-1.01, 1.01], translations within +-1e6, scales finite and within
 * +-1e6; rotations are normalised (a zero-length one is corrupt). Errors: PP_ERR_CORRUPT
 * with a message naming the joint and the track.
 */
#ifndef PP_CLIP_COMPACT_H
#define PP_CLIP_COMPACT_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_CLIP_COMPACT_HEAD 16u
#define PP_CLIP_COMPACT_MAX_BITS 16u
#define PP_CLIP_COMPACT_W_REBUILT 0x20u

/* Decodes a blob of size bytes into out_frames[frame_count * joint_count] (frame-major).
 * joint_names_or_null names joints in messages. Never allocates. */
pp_result pp_clip_compact_decode(const uint8_t *blob, size_t size, uint32_t frame_count, uint32_t joint_count,
                                 const char *const *joint_names_or_null, pp_transform *out_frames, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
