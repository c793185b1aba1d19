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
 * Rotations are accumulated with a sign fix against the first contributing layer and
 * normalised (normalised-lerp generalised to N); translations and scales are weighted
 * averages. Zero total weight writes the rest pose. */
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
 * so advancing phase by dt * speed_factor / D keeps every clip's feet in step. */
typedef struct pp_sync_clip { const pp_clip *clip; float weight; } pp_sync_clip;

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
} pp_sync_blend_job;

bool pp_sync_blend_validate(const pp_sync_blend_job *job);
pp_result pp_sync_blend_run(const pp_sync_blend_job *job);

/* Blended root velocity of synchronised layers at phase: the weighted average of each
 * clip's root-motion velocity (m/s, clip frame) and yaw rate (rad/s), each clip's
 * velocity measured over its own cycle and the result expressed per second of the
 * blended cycle. Clips without root motion contribute zero. */
typedef struct pp_root_velocity { pp_vec3 linear; float yaw_rate; } pp_root_velocity;
pp_root_velocity pp_sync_root_velocity(const pp_sync_clip *layers, uint32_t count, float phase);

/* ---- Local to model ----------------------------------------------------------------
 * model[i] = model[parent[i]] * local[i] (roots: local[i]). Relies on parent order. */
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
