/* pp_probe.h: measuring blends for the lookup table (paper 3.3), bake side.
 *
 * Measurement. A blend (synchronised layers, as the runtime plays them) is run over one
 * full synchronised cycle with `samples` (>= 60) evenly spaced phases through the
 * RUNTIME's own jobs (pp_sync_blend_run, pp_local_to_model_run, pp_sync_root_velocity),
 * so what is measured is what will play. Ground speed:
 *   - root motion, where a layer's clip travels (PP_CLIP_ROOT_MOTION): the horizontal
 *     length of the blended root velocity, averaged over the cycle;
 *   - else the stance foot: the speed at which the ground must move under the planted
 *     foot so it stays put, i.e. the foot's horizontal speed in model space (clips are
 *     in place, so that is relative to the travelling root; the root joint, often the
 *     bobbing hips, is not used as the reference). The
 *     stance foot at a sample is the foot in contact (contact labels of the layers,
 *     carried by phase, pp_sync_contact_share > 0.5) or, without labels, the lowest foot;
 *     of several feet in contact (double support, a quadruped's three), the lowest.
 *     A sample's speed is the central difference of its neighbours, taken only where
 *     the same foot stands at both (at a touchdown or a lift-off the difference would
 *     straddle the swing; the runtime's delivered speed likewise needs the foot in
 *     contact in both frames). The result is the median of those speeds over the
 *     contact samples (robust to the heel strike and toe-off ends of a real stance);
 *   - neither (no feet, no root motion, or a standing blend): 0.
 * Turn rate is the blended root yaw rate.
 *
 * Probe grid. pp_probe_bake measures every probe p*_k of a grid over [0,1]^N for one
 * blend space, builds the pp_lookup_table (probes, normalisation range, warped and
 * sheared dense grid resampled from the IDW by pp_lookup_resample_binned, within ~1e-6
 * of the exact IDW) and the border (convex hull by default; concave
 * options), and fills statistics for the bake report. Work is split over `threads`
 * pthreads; every probe and grid sample is written to its own slot, so the result is
 * byte-identical for any thread count.
 *
 * Ownership: the result owns its arrays (one allocation set, freed by
 * pp_probe_result_free); the views in it point there. The desc's skeleton and clips are
 * only borrowed during the call.
 *
 * Usage
 *   pp_probe_desc d = {.skeleton = sk, .clips = clips, .clip_count = n, .blendspace = bs,
 *                      .axes = {{PP_LOOKUP_AXIS_SPEED}, {PP_LOOKUP_AXIS_LINEAR, 0.2f, 1.4f}},
 *                      .foot_count = 2, .feet = {lf, rf}, .threads = 2};
 *   pp_probe_result r;
 *   if (pp_probe_bake(&d, &r, &diag) == PP_OK) { ... r.table, r.border ...; pp_probe_result_free(&r); }
 */
#ifndef PP_PROBE_H
#define PP_PROBE_H

#include "pp_base.h"

#include <signal.h>
#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_pose.h"
#include "pp_blendspace.h"
#include "pp_lookup_build.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_PROBE_MIN_SAMPLES 60u
#define PP_PROBE_DEFAULT_SAMPLES 64u
#define PP_PROBE_MAX_THREADS 64u

typedef enum pp_measure_method {
    PP_MEASURE_NONE = 0,          /* nothing travels: speed 0 */
    PP_MEASURE_ROOT_MOTION = 1,
    PP_MEASURE_STANCE_FOOT = 2
} pp_measure_method;

typedef struct pp_measure_desc {
    const pp_skeleton *skeleton;
    const pp_sync_clip *layers;   /* weights need not be normalised */
    uint32_t layer_count;
    uint32_t samples;             /* per cycle; 0 = PP_PROBE_DEFAULT_SAMPLES; < 60 fails */
    uint32_t foot_count;          /* <= PP_MAX_FEET; 0 = no foot measurement */
    int32_t feet[PP_MAX_FEET];    /* joint indices, -1 = unknown */
    pp_allocator allocator;       /* scratch (zero = libc) */
    pp_sync_mode sync;            /* how the layers are put in step (zero: PP_SYNC_PHASE) */
} pp_measure_desc;

typedef struct pp_measurement {
    float ground_speed;           /* m/s, the value of a SPEED axis */
    float turn_rate;              /* rad/s, the value of a TURN_RATE axis */
    float root_speed;             /* m/s from root motion (0 when no layer travels) */
    float foot_speed;             /* m/s stance-foot estimate (0 when no feet) */
    /* the ground velocity's components in the character's frame (m/s, signed; what
     * stick_forward / stick_lateral axes measure): along +Z (the facing) and along -X
     * (its right); root motion's mean or the stance foot's medians, like ground_speed */
    float ground_forward, ground_lateral;
    float root_forward, root_lateral, foot_forward, foot_lateral;
    float cycle_duration;         /* s, pp_sync_duration of the layers */
    uint32_t method;              /* pp_measure_method used for ground_speed */
    uint32_t contact_samples;     /* samples that had a stance foot */
} pp_measurement;

/* Measures one blend. PP_ERR_INVALID_ARGUMENT for bad inputs (message says which). */
pp_result pp_probe_measure(const pp_measure_desc *desc, pp_measurement *out, pp_diag *diag);
/* Convenience: the speed of one clip on its own. */
pp_result pp_probe_measure_clip(const pp_skeleton *skeleton, const pp_clip *clip,
                                const int32_t *feet, uint32_t foot_count, pp_measurement *out,
                                pp_diag *diag);

typedef struct pp_probe_desc {
    const pp_skeleton *skeleton;
    const pp_clip *clips;          /* the pack's clip array; blendspace->clips index it */
    uint32_t clip_count;
    const pp_blendspace *blendspace;
    uint32_t blendspace_index;     /* stored in table/border .blendspace */
    pp_lookup_axis axes[PP_LOOKUP_MAX_DIM];   /* one per blend-space axis */
    /* pp_input of each axis: a SPEED axis measures stick_forward / stick_lateral as the
     * signed velocity component, anything else (0 = none) as the ground speed */
    uint8_t inputs[PP_LOOKUP_MAX_DIM];
    uint32_t density[PP_LOOKUP_MAX_DIM];      /* probes per axis; 0 = 33 */
    float power;                   /* IDW q; 0 = 7 */
    uint32_t nodal;                /* pp_lookup_nodal (0 = constant, the paper's form) */
    uint32_t sync;                 /* pp_sync_mode the probes are measured with (0 = phase) */
    uint32_t samples;              /* per cycle; 0 = 64 */
    uint32_t threads;              /* 0 = 1 */
    uint32_t foot_count;           /* <= PP_MAX_FEET */
    int32_t feet[PP_MAX_FEET];     /* -1 = unknown */
    uint32_t grid_size[PP_LOOKUP_MAX_DIM];    /* dense grid; 0 = pp_lookup_default_grid_size
                                                 (2D 16-bit grids: PP_LOOKUP_U16_GRID_SIZE_2D) */
    uint32_t grid_encoding;        /* pp_lookup_grid_encoding (0 = f32); U16: the grid's measured
                                      axes rounded to 16-bit steps before the statistics, so
                                      grid_max_error is the error of what the pack stores */
    int no_grid;                   /* nonzero: no dense grid (exact IDW only) */
    uint32_t border_kind;          /* pp_border_kind; 2D only for the concave kinds */
    float alpha;                   /* PP_BORDER_ALPHA_SHAPE: squared radius in normalised
                                      u-space; 0 = optimal */
    int32_t speed_axis;            /* axis of the speed factor; -1 = first SPEED axis */
    pp_allocator allocator;        /* result storage and measurement scratch (zero = libc);
                                      called from the worker threads */
    /* Optional progress callback, called with a lock held from worker threads. */
    void (*progress)(void *user, uint32_t done, uint32_t total);
    void *progress_user;
    /* Optional stop flag (a signal handler sets it): read before every probe; once nonzero
     * the measurement stops within one probe and fails with PP_ERR_IO "interrupted". */
    const volatile sig_atomic_t *cancel_or_null;
} pp_probe_desc;

typedef struct pp_probe_stats {
    uint32_t probe_count;
    uint32_t method_counts[3];     /* probes measured by pp_measure_method */
    float u_min[PP_LOOKUP_MAX_DIM], u_max[PP_LOOKUP_MAX_DIM];
    /* p_vel monotonicity: fraction of adjacent probe pairs along the speed axis whose
     * measured speed does not decrease as p grows (1 = fully monotone). */
    float speed_monotone_ratio;
    /* dense grid vs exact IDW on a fine sample of points inside the border (4096 Halton
     * points of p-space mapped to u through the probe cells; 2048 in 3D): the max over
     * samples of the largest component error |p_grid - p_idw|, and its mean. */
    float grid_max_error, grid_mean_error;
    uint32_t grid_error_samples;
    /* 2D: areas in normalised u-space (pp_cgal_hull_excess_2d) */
    double hull_area, region_area, hull_excess_area, hull_excess_ratio;
    uint32_t border_vertex_count, border_triangle_count;
    uint32_t probes_outside_border;   /* should be 0 for the convex hull */
    double measure_seconds, grid_seconds, border_seconds, check_seconds;
} pp_probe_stats;

typedef struct pp_probe_result {
    pp_lookup_table table;         /* views into owned arrays */
    pp_lookup_border border;
    pp_measurement *measurements;  /* [probe_count], owned */
    pp_probe_stats stats;
    pp_allocator allocator_;
    void *storage_[6];
} pp_probe_result;

/* Probe count of a desc (product of densities), 0 when invalid. */
uint32_t pp_probe_count(const pp_probe_desc *desc);
/* Measures the grid only: out_p, out_u [probe_count * dim], out_measurements_or_null
 * [probe_count]. Parallel over desc->threads, deterministic. */
/* The u* of one probe at p (p-space, blend-space dim values): the weights at p, the clips
 * blended over one synchronised cycle with the runtime's jobs, each axis's value (SPEED:
 * ground speed, TURN_RATE: turn rate, LINEAR: the axis's u of p). The grid measures every
 * probe through this very function, so puppet-info --check re-measures what was baked.
 * Only desc's skeleton, clips, blendspace, axes, samples, feet and allocator matter. */
pp_result pp_probe_measure_point(const pp_probe_desc *desc, const float *p, float *out_u,
                                 pp_measurement *out_m_or_null, pp_diag *diag);
pp_result pp_probe_measure_grid(const pp_probe_desc *desc, float *out_p, float *out_u,
                                pp_measurement *out_measurements_or_null, pp_diag *diag);
/* The whole table: measure, range, dense grid, border, statistics. On failure *out is
 * zeroed and nothing is left allocated. */
pp_result pp_probe_bake(const pp_probe_desc *desc, pp_probe_result *out, pp_diag *diag);
void pp_probe_result_free(pp_probe_result *result);

#ifdef __cplusplus
}
#endif
#endif /* PP_PROBE_H */
