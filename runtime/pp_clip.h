/* pp_clip.h: animation clips (immutable data) and sampling them.
 *
 * Layout. A clip is uniformly resampled: frame_count poses of joint_count local
 * transforms, frame i at time i * duration / (frame_count - 1), both ends included.
 * A looping clip's last frame equals its first, so sampling wraps with no seam.
 * Clips are in place: when the source travels, the root joint's horizontal
 * displacement and yaw are moved out of the pose into root_motion (cumulative from
 * frame 0, in the clip's start frame), so one cycle can be replayed anywhere.
 *
 * Phase. A clip's normalized time ("ratio") runs 0..1 over its duration. sync_phase is
 * the ratio at which the left foot plants (the sync marker); blends of cycles share one
 * phase measured from that marker (see pp_pose.h), which keeps walk+run in step.
 *
 * A pp_clip is a view like pp_skeleton: it borrows its arrays from the pack.
 *
 * Usage
 *   pp_transform local[64];
 *   pp_sample_job job = {clip, 0.25f, local, skeleton->joint_count};
 *   if (pp_sample_run(&job) != PP_OK) ...    // invalid inputs: nothing written
 */
#ifndef PP_CLIP_H
#define PP_CLIP_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    PP_CLIP_LOOP = 1u << 0,        /* cyclic: wraps; last frame == first frame */
    PP_CLIP_ROOT_MOTION = 1u << 1  /* root_motion holds a travelling root */
};

/* Root displacement relative to frame 0, in the clip's start frame: position (x, y, z)
 * and heading yaw about +Y in radians. */
typedef struct pp_root_sample { pp_vec3 position; float yaw; } pp_root_sample;

/* A foot contact interval, in the clip's own normalized time. start > end means the
 * interval wraps past the loop seam. */
typedef struct pp_contact { uint32_t joint; float start; float end; } pp_contact;

/* The most feet (contact joints) a character has: bipeds 2, quadrupeds 4. The bake, the
 * probes and the character all use this one limit. */
#define PP_MAX_FEET 4u

typedef struct pp_clip {
    const char *name;
    float duration;                   /* seconds; > 0 unless frame_count == 1 */
    uint32_t frame_count;             /* >= 1 */
    uint32_t joint_count;
    uint32_t flags;                   /* PP_CLIP_* */
    uint32_t root_joint;              /* joint whose motion root_motion describes */
    float sync_phase;                 /* ratio of the left-foot plant, [0,1) */
    float speed;                      /* measured ground speed m/s (0 = unknown / standing) */
    const pp_transform *frames;       /* [frame_count * joint_count], frame-major */
    const pp_root_sample *root_motion;/* [frame_count] or NULL */
    uint32_t contact_count;
    const pp_contact *contacts;       /* [contact_count] or NULL */
} pp_clip;

/* Sampling job: writes the clip's local pose at ratio into output: the two bracketing
 * frames lerped (translation, scale) and nlerped with the shortest-path sign fix
 * (rotation; output rotations are unit length).
 * ratio: looping clips wrap it into [0,1); others clamp it. Non-finite ratio fails
 * validation. output_count must be >= clip->joint_count. Never allocates. */
typedef struct pp_sample_job {
    const pp_clip *clip;
    float ratio;
    pp_transform *output;
    uint32_t output_count;
} pp_sample_job;

bool pp_sample_validate(const pp_sample_job *job);
pp_result pp_sample_run(const pp_sample_job *job);

/* Root displacement at ratio (wrapping cycles accumulate for looping clips when
 * ratio > 1 or < 0: cycle k adds k times the full-cycle displacement D when the cycle
 * does not turn; a turning cycle (full-cycle yaw Y != 0) composes, each cycle starting
 * in the heading the previous one ended in: P(k + r) = sum_{j<k} R(jY) D + R(kY) p(r),
 * yaw = kY + yaw(r), computed in closed form). Non-looping clips clamp ratio to [0,1].
 * Zero when the clip has no root motion or ratio is not finite. */
pp_root_sample pp_clip_root_at(const pp_clip *clip, float ratio);

/* Checks sizes, finite values and unit rotations. PP_OK or PP_ERR_CORRUPT naming the clip. */
pp_result pp_clip_validate(const pp_clip *clip, uint32_t joint_count, pp_diag *diag);

/* Is ratio r inside contact c? Intervals are half-open [start, end) (end == 1 includes
 * 1); start > end wraps past the seam; r outside [0,1] is wrapped first; NaN -> false. */
bool pp_contact_active(const pp_contact *c, float r);

#ifdef __cplusplus
}
#endif
#endif
