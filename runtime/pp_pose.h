/* pp_pose.h: pose jobs: N-way blending, synchronised blends of cycles, local-to-model
 * and skinning matrices.
 *
 * Every job is a plain struct of borrowed inputs and outputs with a validate + run pair
 * (ozz-animation style). run validates first and returns PP_ERR_INVALID_ARGUMENT without
 * touching outputs when the inputs are bad. No job allocates; scratch memory, when
 * needed, belongs to the caller and its size comes from a query.
 *
 * Threading: jobs touch only what they are given; run any number on different threads.
 *
 * Usage: one character update with a synchronised blend of three cycles
 *   pp_sync_clip layers[3] = {{walk, w0}, {run, w1}, {idle, w2}};
 *   phase = pp_sync_advance(layers, 3, phase, dt, speed_factor);
 *   pp_sync_blend_job blend = {skeleton, layers, 3, phase, local, skeleton->joint_count};
 *   pp_sync_blend_run(&blend);
 *   pp_local_to_model_job l2m = {skeleton, local, model, skeleton->joint_count};
 *   pp_local_to_model_run(&l2m);
 */
#ifndef PP_POSE_H
#define PP_POSE_H

#include "pp_base.h"
#include "pp_math.h"
#include "pp_skeleton.h"
#include "pp_clip.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- N-way weighted blend of poses ------------------------------------------------
 * Weights need not be normalised; negative or non-finite weights fail validation.
 * Rotations are accumulated with a sign fix against the running sum (which starts as the
 * first contributing layer, so q and -q blend to q) and normalised: normalised-lerp
 * generalised to N. Translations and scales are weighted averages. Zero total weight
 * writes the rest pose (also used for a joint whose rotations cancel exactly). output may
 * alias one of the layer poses. */
typedef struct pp_blend_layer { const pp_transform *pose; float weight; } pp_blend_layer;

typedef struct pp_blend_job {
    const pp_blend_layer *layers;
    uint32_t layer_count;
    const pp_transform *rest;      /* [joint_count] fallback for zero total weight */
    uint32_t joint_count;
    pp_transform *output;          /* [joint_count] */
} pp_blend_job;

bool pp_blend_validate(const pp_blend_job *job);
pp_result pp_blend_run(const pp_blend_job *job);

/* ---- Phase-synchronised blends of cycles -----------------------------------------
 * All layers share one normalized phase measured from their sync markers: layer i plays
 * at ratio frac(phase + clip_i->sync_phase). The blended cycle lasts
 *   D = sum(w_i * duration_i) / sum(w_i)
 * so advancing phase by dt * speed_factor / D keeps every clip's feet in step.
 * pp_sync_blend_run gives the same pose as sampling each layer with pp_sample_run at
 * pp_sync_clip_ratio and blending with pp_blend_run, in one pass without scratch poses:
 * each layer's rotation is its normalised nlerp between frames (the length comes from the
 * sign-fix dot product, for unit keys), so every layer weighs exactly its weight at any
 * phase, on frames and between them. Agreement: float rounding, below 1e-5 m in model
 * space at every joint of every committed and shared character at random phases
 * (tests/bake/test_pose_characters.c, puppet-bench's self-check); ~2x faster than the
 * reference for 3-4 layers (tools/bench). Layers with weight 0 are skipped (their data is
 * not read). At most PP_SYNC_MAX_LAYERS layers. */
typedef struct pp_sync_clip { const pp_clip *clip; float weight; } pp_sync_clip;

/* Most layers a synchronised blend takes (validation fails beyond). */
#define PP_SYNC_MAX_LAYERS 16

/* The ratio at which clip plays for shared phase: frac(phase + clip->sync_phase). */
float pp_sync_clip_ratio(const pp_clip *clip, float phase);

/* How layers are put in step (a lookup table records the mode its probes were measured
 * with, so runtime and bake agree):
 *   PP_SYNC_PHASE     one marker: layer i plays at frac(phase + sync_phase_i) (above).
 *   PP_SYNC_CONTACTS  registration by contact events (Kovar & Gleicher's registration
 *       curves with the events as keys, UE's sync markers): every foot's touchdown and
 *       lift-off (the ends of its longest contact) are markers. The blend places each
 *       marker at the weight-averaged phase of the layers' markers, and each layer's
 *       ratio is piecewise linear in the shared phase between markers, so all layers
 *       plant and lift each foot at the same instant even when their duty factors differ
 *       (a walk's stance is 40% of its cycle, a run's 17%). Layers agree on markers only
 *       when they have them in the same cyclic order: otherwise only the touchdowns are
 *       used; failing that the longest run of touchdowns that every layer has in the same
 *       order (a quadruped's lateral walk LH LF RH RF against its trot LH+RF, RH+LF: feet
 *       that land together are markers at one phase); failing that only the sync marker
 *       (= PP_SYNC_PHASE). A layer without
 *       markers (an idle, both feet planted throughout) plays at frac(phase + sync_phase).
 *       A foot of the blend is in contact when the layers that have it in the air weigh
 *       less than PP_SYNC_LIFT_SHARE of the layers that label it (contact share above
 *       pp_sync_contact_threshold = 0.75; PP_SYNC_PHASE keeps the majority, 0.5). A layer
 *       in its swing lifts the blended foot by about its weight times its own lift, and
 *       from a quarter of the weight on that leaves the band the bake itself calls
 *       "low" (contact_height, 0.25 of a foot's height range by default). A majority
 *       vote held the swinging foot of a 70% idle + 30% walk blend, or of a 55% walk +
 *       45% run blend whose lift-offs cannot be registered, "in contact" while it was
 *       2-3 cm in the air. */
#define PP_SYNC_LIFT_SHARE 0.25f
typedef enum pp_sync_mode { PP_SYNC_PHASE = 0, PP_SYNC_CONTACTS = 1, PP_SYNC_MODE_COUNT_ } pp_sync_mode;

/* Each layer's clip ratio at shared phase and d ratio / d phase (slope; 1 in PP_SYNC_PHASE).
 * out_slope_or_null may be NULL. Layers with weight <= 0 get frac(phase + sync_phase), 1. */
void pp_sync_ratios(const pp_sync_clip *layers, uint32_t count, float phase, pp_sync_mode mode,
                    float *out_ratio, float *out_slope_or_null);

/* A clip's markers for PP_SYNC_CONTACTS (what pp_sync_ratios derives from its contacts
 * on every call): keys joint * 2 + (1 for lift-off), phases relative to sync_phase in
 * non-decreasing order (feet that touch down together share a phase), the first at 0.
 * count 0: no usable markers (no contacts, feet planted throughout). Data: compute once
 * per clip. */
#define PP_SYNC_MAX_MARKERS (2u * PP_MAX_FEET)
typedef struct pp_sync_markers {
    uint32_t count;
    uint32_t key[PP_SYNC_MAX_MARKERS];
    float at[PP_SYNC_MAX_MARKERS];
} pp_sync_markers;
void pp_sync_markers_of(const pp_clip *clip, pp_sync_markers *out);
/* pp_sync_ratios with the layers' markers given (markers[i] = pp_sync_markers_of(layer i)). */
void pp_sync_ratios_markers(const pp_sync_clip *layers, const pp_sync_markers *markers, uint32_t count,
                            float phase, pp_sync_mode mode, float *out_ratio, float *out_slope_or_null);

/* Weighted share, in [0,1], of the layers whose clip has joint in contact at phase
 * (layers without a contact label for the joint do not vote); -1 when no layer votes.
 * The foot is in contact when the share exceeds pp_sync_contact_threshold(mode). */
float pp_sync_contact_threshold(pp_sync_mode mode);
float pp_sync_contact_share(const pp_sync_clip *layers, uint32_t count, float phase, pp_sync_mode mode,
                            uint32_t joint);
/* The same from the layers' ratios (pp_sync_ratios at that phase, in either mode), so that
 * a caller that asks several questions about one phase registers the layers once. */
float pp_sync_contact_share_ratios(const pp_sync_clip *layers, uint32_t count, const float *ratios,
                                   uint32_t joint);

/* Blended cycle duration (seconds); 0 when the total weight is 0. */
float pp_sync_duration(const pp_sync_clip *layers, uint32_t count);
/* Returns the new phase in [0,1). speed_factor scales play rate (paper 3.3 speed-up). */
float pp_sync_advance(const pp_sync_clip *layers, uint32_t count, float phase, float dt,
                      float speed_factor);

/* Fused sample + blend of synchronised layers (the hot path; no per-clip scratch pose). */
typedef struct pp_sync_blend_job {
    const pp_skeleton *skeleton;
    const pp_sync_clip *layers;
    uint32_t layer_count;
    float phase;                   /* shared phase in [0,1) (wrapped if outside) */
    pp_transform *output;          /* [output_count >= joint_count] */
    uint32_t output_count;
    pp_sync_mode mode;             /* zero: PP_SYNC_PHASE */
    const float *ratios;           /* optional [layer_count]: pp_sync_ratios(layers, phase, mode)
                                      computed by the caller (NULL: the job computes them) */
} pp_sync_blend_job;

bool pp_sync_blend_validate(const pp_sync_blend_job *job);
pp_result pp_sync_blend_run(const pp_sync_blend_job *job);
/* The same for a subset of joints only (e.g. one leg's chain): writes output[joints[i]]
 * for each i, bitwise what pp_sync_blend_run writes there; other entries are untouched.
 * PP_ERR_INVALID_ARGUMENT for a joint index out of range. */
pp_result pp_sync_blend_joints_run(const pp_sync_blend_job *job, const uint16_t *joints, uint32_t joint_count);

/* Blended root velocity of synchronised layers at phase: the weighted average of each
 * clip's root-motion velocity and yaw rate, each clip's displacement taken per unit of its
 * own ratio (so per cycle) and the result expressed per second of the blended cycle D:
 *   v = sum_i w_i * dP_i/dratio / (D * sum_i w_i)   (m/s at speed_factor 1; scale by it)
 * linear is in the root's current heading frame (rotated by -yaw at that ratio), ready to
 * integrate as world += R(world_yaw) * linear * dt; yaw_rate in rad/s. Clips without root
 * motion contribute zero (but still weigh in the average). All zero when the total weight
 * is 0 or phase is not finite. */
typedef struct pp_root_velocity { pp_vec3 linear; float yaw_rate; } pp_root_velocity;
pp_root_velocity pp_sync_root_velocity(const pp_sync_clip *layers, uint32_t count, float phase);
/* The same with the layers registered by mode (each clip's displacement per unit of its
 * ratio times its slope d ratio / d phase). */
pp_root_velocity pp_sync_root_velocity_mode(const pp_sync_clip *layers, uint32_t count, float phase,
                                            pp_sync_mode mode);

/* ---- Local to model ----------------------------------------------------------------
 * model[i] = model[parent[i]] * local[i] (roots: root_or_null * local[i], or local[i]).
 * Relies on parent order (validated by loaders; a joint whose parent index is not < i is
 * treated as a root rather than read out of bounds). Matrices are affine: the bottom row
 * of every output is 0 0 0 1 (for a root_or_null with another bottom row, the product
 * keeps it). input and output must not overlap. */
typedef struct pp_local_to_model_job {
    const pp_skeleton *skeleton;
    const pp_transform *input;     /* [joint_count] local pose */
    pp_mat4 *output;               /* [output_count >= joint_count] model-space matrices */
    uint32_t output_count;
    const pp_mat4 *root_or_null;   /* optional world transform applied to roots */
} pp_local_to_model_job;

bool pp_local_to_model_validate(const pp_local_to_model_job *job);
pp_result pp_local_to_model_run(const pp_local_to_model_job *job);

/* ---- Skinning matrices ------------------------------------------------------------
 * out[i] = model[i] * inverse_bind[i] (identity when the skeleton has none). */
typedef struct pp_skinning_job {
    const pp_skeleton *skeleton;
    const pp_mat4 *model;          /* [joint_count] */
    pp_mat4 *output;               /* [output_count >= joint_count] */
    uint32_t output_count;
} pp_skinning_job;

bool pp_skinning_validate(const pp_skinning_job *job);
pp_result pp_skinning_run(const pp_skinning_job *job);

#ifdef __cplusplus
}
#endif
#endif
