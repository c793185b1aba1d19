/* pp_analysis.h: clip analysis for the bake: per-foot contact intervals (any number of feet
 * up to PP_MAX_FEET: bipeds, quadrupeds), the sync marker (the first foot's plant), the clip's
 * measured ground speed, and the choice of the feet themselves (pp_analysis_detect_feet).
 *
 * Time grid. The clip is analysed as the runtime samples it on a fixed grid of
 * PP_ANALYSIS_RATE samples a second, never on its stored frames, so that the same motion
 * stored at 24, 48 or 96 Hz (faithful clips keep the source's rate) gets the same contacts,
 * sync marker and speed (within float rounding); the speed itself is measured on the clip
 * as stored.
 *
 * Contacts. Each foot's trajectory is computed through the runtime's local-to-model job
 * and the clip's root motion (so travelling clips are analysed in world space and in-place
 * clips in the root's frame; either way a planted foot is low and moves at constant
 * velocity). A frame is in contact when the foot is LOW and SLOW relative to the clip's
 * own range:
 *     height <= h_min + contact_height * (h_max - h_min)
 *     |horizontal velocity - stance velocity| <= contact_speed * (s_max - s_min)
 * where the stance velocity is the foot's median horizontal velocity over its lowest
 * samples, the bottom fifth of that height band (0 for root motion, -speed for in-place
 * clips). Gaps and runs shorter than min_contact
 * (fraction of the cycle) are closed / dropped. A foot that hardly moves (height range
 * < 1 cm and speed < 0.1 m/s) is planted for the whole clip. Looping clips wrap: an
 * interval crossing the seam has start > end (pp_clip.h).
 *
 * Sync. sync_phase = start of the first foot's longest contact (the plant), so blends of
 * cycles of different lengths stay in step (pp_pose.h). No contact of the first foot: 0.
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
 *   pp_analysis_desc d = {.skeleton = sk, .foot_count = 2, .feet = {lf, rf}};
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

#define PP_ANALYSIS_MAX_CONTACTS 32
#define PP_ANALYSIS_DEFAULT_CONTACT_HEIGHT 0.25f
#define PP_ANALYSIS_DEFAULT_CONTACT_SPEED 0.35f
#define PP_ANALYSIS_DEFAULT_MIN_CONTACT 0.05f
/* The time grid the analysis samples a clip on, whatever rate it is stored at (Hz; samples
 * per cycle at least / at most): contacts, sync marker and speed depend on the motion,
 * not on the storage rate. */
/* 30 Hz: the rate every clip was stored and analysed at before faithful clips, which the
 * contact thresholds were tuned on (the committed puppet, stored at 30 Hz, bakes as before);
 * a finer grid labels the touch-down samples between two stored frames as contact (120 Hz:
 * the puppet's walk plants 0.02 of a cycle early and its lookup skates 1.85 cm/s, not 1.44). */
#define PP_ANALYSIS_RATE 30.0
#define PP_ANALYSIS_MIN_SAMPLES 16u
#define PP_ANALYSIS_MAX_SAMPLES 20000u

typedef struct pp_analysis_desc {
    const pp_skeleton *skeleton;
    uint32_t foot_count;             /* <= PP_MAX_FEET */
    int32_t feet[PP_MAX_FEET];       /* joint indices; -1 = absent (no contacts for it) */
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
    pp_contact contacts[PP_ANALYSIS_MAX_CONTACTS]; /* grouped by foot, in desc.feet order */
    uint32_t contact_count;
    float sync_phase;                /* [0,1) */
    float speed;                     /* measured ground speed, m/s */
    float root_speed;                /* from root motion (0 when in place) */
    float foot_speed;                /* stance-foot estimate (0 without feet) */
    uint32_t method;                 /* pp_measure_method of `speed` */
    pp_foot_stats feet[PP_MAX_FEET]; /* in desc.feet order */
    /* direction of travel in the clip's model frame (unit, horizontal; 0 when the clip
     * does not travel): root motion's displacement; a clip that travels in its frames
     * (root motion not extracted) by the body's centroid; else opposite to the mean
     * velocity of the planted feet (in-place clips: the ground moves backwards under them) */
    pp_vec3 travel_dir;
    float travel_speed;              /* m/s, the length of that mean velocity */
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

/* Feet from the clips (any number of legs). A leg is a chain that ends in a leaf joint;
 * the clips (all frames, through the runtime's local-to-model, in the model frame) give
 * each joint its lowest height, and the ground is the lowest height of any joint. The
 * leaves whose lowest point comes within `ground_band` of the ground are leg ends (a
 * head, hand or tail tip that never gets there is no leg); legs that share their chain
 * below a branch are one leg (toe and heel ends of one foot). On each leg the contact
 * joint is the highest joint of its lower end that still comes within `foot_band` of the
 * leg end's own lowest height: the ankle of a human foot (the toe joint only a few cm
 * lower), the paw of a quadruped (the hock above it far from the ground). Named hints
 * (hint_or_null, from pp_analysis_guess_feet: a "foot_l") only order the feet found: a
 * hint never makes a hock a foot. Bands: ground_band = 0.04 of the character's
 * height; foot_band = 0.12 of the leg's length (leaf up to the first branch above a
 * quarter of the height, at least a quarter of the height), or up to 0.3 of it for a joint
 * at least half as far from the leaf horizontally as it rises (a flat foot's ankle, not a
 * hock over a paw); all at least 1 cm. A leaf is "on the
 * ground" within ground_band of the ground (the 25th percentile of each frame's lowest
 * joint) in at least 15% of the frames; the climb never reaches a root joint nor a joint
 * above another leg's leaf (one that is low at other times). deform_or_null
 * [joint_count]: 1 for joints that move mesh vertices; the others (a rig's IK targets and
 * control bones) are never feet.
 * Writes up to PP_MAX_FEET joints: the hints' order first, then front (+Z) to back and
 * left (+X, the character's left under the glTF convention) to right in the rest pose,
 * and per foot the lowest height reached. */
/* The lowest height of every joint over every frame of the clips (the rest pose when no
 * clip has frames), in the model frame plus root motion's height: out_low [joint_count],
 * the lowest of all in *out_ground. scratch: [joint_count] matrices. */
pp_result pp_analysis_joint_lows(const pp_skeleton *skeleton, const pp_clip *clips, uint32_t clip_count,
                                 pp_mat4 *scratch, float *out_low, float *out_ground, pp_diag *diag);

typedef struct pp_feet_report {
    uint32_t count;
    int32_t joints[PP_MAX_FEET];
    float lowest[PP_MAX_FEET];       /* m above the ground, over the clips */
    uint32_t legs_found;             /* leg ends found (more than PP_MAX_FEET: the rest dropped) */
    float ground;                    /* the lowest height of any joint (model frame) */
    float height;                    /* the character's height in the rest pose */
} pp_feet_report;
pp_result pp_analysis_detect_feet(const pp_skeleton *skeleton, const pp_clip *clips, uint32_t clip_count,
                                  const uint8_t *deform_or_null, const int32_t *hint_or_null, uint32_t hint_count,
                                  pp_feet_report *out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
