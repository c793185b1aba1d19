/* pp_lookup_build.h: building the lookup tables of runtime/pp_lookup.h (offline, the
 * bake's side; the runtime only validates, queries and parses them).
 *
 * What is here: the probe grid's positions and range, the dense grid's coordinate map
 * (per-axis warp, 2D shear), resampling the exact IDW into the dense grid (exact and
 * binned), and encoding tables and borders into their pack sections (schemas/pack.md
 * LOOK, BORD). Resampling evaluates the runtime's own IDW and grid map through the
 * primitives pp_lookup.h shares with the builder, so that what the bake stores is what
 * the runtime would compute.
 *
 * Ownership: tables are the caller's views; functions write into caller arrays and never
 * allocate. Threading: no shared state; resample ranges can run on different threads.
 * Errors: PP_ERR_INVALID_ARGUMENT for bad arguments; encoders validate every table first
 * and write nothing on failure.
 *
 * Usage (what bake/pp_probe.c does)
 *   pp_lookup_grid_points(dim, density, probe_p);          // then measure u*_k per probe
 *   pp_lookup_compute_range(&t);
 *   t.grid_size[j] = pp_lookup_default_grid_size(dim);
 *   pp_lookup_build_grid_map(&t, PP_LOOKUP_DEFAULT_WARP_KNOTS, warp, shear);
 *   pp_lookup_resample_binned(&t, 0, cells, grid, scratch, scratch_size);
 *   pp_lookup_encode(&t, 1, NULL, 0, &size, &diag);         // then again into a buffer
 */
#ifndef PP_LOOKUP_BUILD_H
#define PP_LOOKUP_BUILD_H

#include "pp_lookup.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Probe positions on the grid: writes product(density) * dim values, axis 0 fastest,
 * coordinate i of an axis is i / (density - 1). Returns the probe count (0 if invalid). */
uint32_t pp_lookup_grid_points(uint32_t dim, const uint32_t *density, float *out_p);
/* Sets t->u_min/u_max from t->probe_u (the probe range per axis). */
void pp_lookup_compute_range(pp_lookup_table *t);
/* Default dense grid size per axis for a dimension (1D 1024, 2D 384, 3D 40). */
uint32_t pp_lookup_default_grid_size(uint32_t dim);
/* Builds a warp (see pp_lookup_table.warp) from the probes' distribution along each
 * axis: half the grid samples follow the probes' marginal distribution, half are
 * uniform, so no cell grows beyond twice its uniform size. t->probe_u and the range
 * must be set. Writes dim * knots floats. knots: 2..PP_LOOKUP_MAX_WARP_KNOTS. */
pp_result pp_lookup_build_warp(const pp_lookup_table *t, uint32_t knots, float *out_warp);
/* Builds the dense grid's coordinate map: the warp and, for 2D tables with a measured
 * axis, the shear (out_shear_or_null [2 * grid_size of the other axis]). t->grid_size,
 * probes and range must be set; sets t->warp_knots/warp and t->shear_axis/shear to the
 * given arrays. Call before pp_lookup_resample*. */
pp_result pp_lookup_build_grid_map(pp_lookup_table *t, uint32_t knots, float *out_warp,
                                   float *out_shear_or_null);
/* Resamples the exact IDW into grid samples [first, first + count) of t's grid
 * (t->grid_size set; t->grid_p ignored), writing count * dim floats to out. Independent
 * ranges can be filled by different threads; the result does not depend on the split. */
pp_result pp_lookup_resample(const pp_lookup_table *t, size_t first, size_t count, float *out);

/* Faster resampling for the bake: probes bucketed in a uniform bin grid (built in the
 * caller's scratch, size from pp_lookup_resample_scratch_size), and probes whose
 * relative IDW weight (d_min / d)^q is below PP_LOOKUP_RESAMPLE_CUTOFF skipped: the
 * result differs from the exact IDW by less than probe_count * cutoff (~1e-4 for
 * 33 x 33 probes), far below the dense grid's own interpolation error. Deterministic
 * and independent of how the samples are split between calls. */
#define PP_LOOKUP_RESAMPLE_CUTOFF 1e-7
size_t pp_lookup_resample_scratch_size(const pp_lookup_table *t);
pp_result pp_lookup_resample_binned(const pp_lookup_table *t, size_t first, size_t count, float *out,
                                    void *scratch, size_t scratch_size);

/* 16-bit dense grids (PP_LOOKUP_GRID_U16): the default 2D grid size (the puppet's grid
 * error at 224: 0.0037, at 384: 0.0020, both far below 0.01) and the quantisation step. */
#define PP_LOOKUP_U16_GRID_SIZE_2D 224u
/* Above this grid-vs-exact error the bake takes the finer f32 default size instead (the
 * fixture's sharper map: 0.014 at 224). Below 0.01 with room for the 16-bit steps. */
#define PP_LOOKUP_U16_MAX_GRID_ERROR 0.008f
/* The 16-bit sample of p (clamped to [0,1], rounded to the nearest step). */
uint16_t pp_lookup_grid_quant(float p);
/* Rounds the measured axes of a grid of t (grid [cells * dim], t->grid_size set) to their
 * 16-bit steps in place: the float grid then holds exactly what the pack will store. */
void pp_lookup_grid_quantize(const pp_lookup_table *t, float *grid);

/* ---- pack sections ------------------------------------------------------------------ */


/* Encodes tables into a PP_SECTION_LOOKUP payload. out_or_null == NULL: only
 * *out_size is computed. Otherwise capacity must be >= that size. Validates every table
 * first (nothing written on failure). Output is deterministic (same views, same bytes). */
pp_result pp_lookup_encode(const pp_lookup_table *tables, uint32_t count, void *out_or_null,
                           size_t capacity, size_t *out_size, pp_diag *diag);
/* Same for borders into a PP_SECTION_BORDER payload. */
pp_result pp_lookup_border_encode(const pp_lookup_border *borders, uint32_t count,
                                  void *out_or_null, size_t capacity, size_t *out_size,
                                  pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif /* PP_LOOKUP_BUILD_H */
