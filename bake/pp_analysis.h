/* pp_analysis.h: clip analysis for the bake: per-foot contact intervals, the sync marker
 * (left-foot plant) and the clip's measured ground speed.
 *
 * Contacts. Each foot's trajectory is computed through the runtime's local-to-model job
 * and the clip's root motion (so travelling clips are analysed in world space and in-place
 * clips in the root's frame; either way a planted foot is low and moves at constant
 * velocity). A frame is in contact when the foot is LOW and SLOW relative to the clip's
 * own range:
 *     height <= h_min + contact_height * (h_max - h_min)
 *     |horizontal velocity - stance velocity| <= contact_speed * (s_max - s_min)
 * where the stance velocity is the foot's median horizontal velocity over its low frames
 * (0 for root motion, -speed for in-place clips). Gaps and runs shorter than min_contact
 * (fraction of the cycle) are closed / dropped. A foot that hardly moves (height range
 * < 1 cm and speed < 0.1 m/s) is planted for the whole clip. Looping clips wrap: an
 * interval crossing the seam has start > end (pp_clip.h).
 *
 * Sync. sync_phase = start of the left foot's longest contact (the plant), so blends of
 * cycles of different lengths stay in step (pp_pose.h). No left contact: 0.
 *
 * Speed. After contacts are known, the clip is measured on its own with the same code that
 * measures blended probes (pp_probe_measure_clip): root motion where it travels, else the
 * stance foot. The result is what the probe table sees at the clip's own point.
 *
 * Ownership. pp_clip_analysis holds its contacts inline; pp_analysis_apply makes the clip
 * point into it, so the analysis must outlive every use of the clip's contacts (or the
 * caller copies them, as the pack writer does).
 *
 * Threading. Reentrant; allocates scratch with the desc's allocator and frees it.
 *
 * Usage
 *   pp_analysis_desc d = {.skeleton = sk, .left_foot = lf, .right_foot = rf};
 *   pp_clip_analysis a;
 *   if (pp_analysis_run(&d, &clip, &a, &diag) == PP_OK) pp_analysis_apply(&a, &clip);
 */
#ifndef PP_ANALYSIS_H
#define PP_ANALYSIS_H

#include "pp_base.h"
#include "pp_skeleton.h"
#include "pp_clip.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_ANALYSIS_MAX_CONTACTS 16
#define PP_ANALYSIS_DEFAULT_CONTACT_HEIGHT 0.25f
#define PP_ANALYSIS_DEFAULT_CONTACT_SPEED 0.35f
#define PP_ANALYSIS_DEFAULT_MIN_CONTACT 0.05f

typedef struct pp_analysis_desc {
    const pp_skeleton *skeleton;
    int32_t left_foot, right_foot;   /* joint indices; -1 = absent (no contacts for it) */
    float contact_height;            /* fraction of the foot's height range; 0 = 0.25 */
    float contact_speed;             /* fraction of the foot's speed range; 0 = 0.35 */
    float min_contact;               /* fraction of the cycle; 0 = 0.05 */
    pp_allocator allocator;          /* scratch; zero = libc */
} pp_analysis_desc;

typedef struct pp_foot_stats {
    float height_min, height_max;    /* m, world/root frame */
    float speed_min, speed_max;      /* m/s horizontal */
    float contact_ratio;             /* share of the cycle in contact */
    int planted;                     /* 1: hardly moves, planted all clip */
} pp_foot_stats;

typedef struct pp_clip_analysis {
    pp_contact contacts[PP_ANALYSIS_MAX_CONTACTS]; /* left-foot intervals first */
    uint32_t contact_count;
    float sync_phase;                /* [0,1) */
    float speed;                     /* measured ground speed, m/s */
    float root_speed;                /* from root motion (0 when in place) */
    float foot_speed;                /* stance-foot estimate (0 without feet) */
    uint32_t method;                 /* pp_measure_method of `speed` */
    pp_foot_stats feet[2];           /* [0] left, [1] right */
} pp_clip_analysis;

/* Analyses clip (frames, root motion) against desc->skeleton. PP_ERR_INVALID_ARGUMENT for
 * bad inputs (joint count mismatch, foot index out of range). Writes *out on success. */
pp_result pp_analysis_run(const pp_analysis_desc *desc, const pp_clip *clip, pp_clip_analysis *out,
                          pp_diag *diag);

/* Points clip->contacts at a->contacts and sets contact_count, sync_phase and speed. */
void pp_analysis_apply(const pp_clip_analysis *a, pp_clip *clip);

/* Root motion against the stance foot over the same frames: over the frames in the middle
 * half of a's contact intervals, the mean horizontal root speed (from root_motion) and the
 * mean horizontal speed, relative to the root, of the planted ground point (of the contact
 * feet and their child joints (toes), the point that moves least in the world): the speed
 * at which the ground must move under a planted foot. A foot that really stays planted
 * gives equal values, so this cross-checks root-motion extraction against the foot-based
 * measure. Clips without root motion give out_root 0. */
pp_result pp_analysis_contact_speeds(const pp_analysis_desc *desc, const pp_clip *clip,
                                     const pp_clip_analysis *a, float *out_root, float *out_foot,
                                     uint32_t *out_frames, pp_diag *diag);

/* Foot joints by name when the importer did not find them ("foot_l", "LeftFoot",
 * "l_foot", "ankle" variants); -1 when absent. */
void pp_analysis_guess_feet(const pp_skeleton *skeleton, int32_t *out_left, int32_t *out_right);

#ifdef __cplusplus
}
#endif
#endif
