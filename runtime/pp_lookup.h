/* pp_lookup.h: the paper's lookup table (section 3.3): from user input u to blend
 * parameters p by inverse distance weighting over measured probes, plus the border of
 * feasible input and the speed-up for input outside it.
 *
 * Model
 *   One table per blend space of dimension N (1..3). The bake places probe points p*_k on
 *   a grid over [0,1]^N (density[j] points per axis, axis 0 varying fastest), blends the
 *   clips at each p*_k with the runtime's own blending and measures u*_k (bake/pp_probe.h).
 *   At run time u -> p(u) by IDW (paper eq. 1-2):
 *     p(u) = sum_k w_k p*_k / sum_k w_k,  w_k = 1 / d(u, u*_k)^q,  and p*_k exactly when
 *     d(u, u*_k) == 0 (the exact-hit rule; the first such probe wins).
 *   d is the euclidean distance in *normalised* u-space: every axis j is mapped by
 *   (u_j - u_min[j]) / (u_max[j] - u_min[j]) (its probe range; a zero range counts as 1)
 *   so that m/s and metres weigh alike. Weights are computed stably: distances are
 *   divided by the nearest one first, w_k = (d_min / d_k)^q <= 1, so q = 7 neither
 *   overflows nor underflows for tiny or huge distances.
 *   For O(1) per-frame queries the table may carry a dense grid of p resampled from the
 *   exact IDW over the normalised box [0,1]^N (grid_size[j] samples per axis, axis 0
 *   fastest); queries interpolate it (linear, bilinear, trilinear) after clamping the
 *   normalised u into [0,1]. With q = 7 the IDW is close to piecewise constant with
 *   sharp steps between neighbouring probes, so the grid must resolve the probe spacing
 *   everywhere: a per-axis warp crowds samples where probes are dense, and in 2D a shear
 *   maps each row of the measured axis onto its feasible extent (crouched rows are
 *   slower than standing ones). The bake's pp_lookup_build_grid_map (bake/pp_lookup_build.h)
 *   builds both; with the defaults (33 x 33 probes, 224 x 224 grid of 16-bit samples, the
 *   measured axis only: 98 KB) grid vs exact stays below 0.01 in p (the puppet: 0.0037).
 *
 * Nodal functions (pp_lookup_table.nodal)
 *   With a constant nodal value p*_k (eq. 1-2 as printed) and q = 7 the IDW is close to
 *   piecewise constant: as u sweeps, p climbs in steps of one probe spacing (1/32 with
 *   33 probes per axis) and every step is a small jump of the blend weights, which moves
 *   planted feet. PP_LOOKUP_NODAL_LINEAR is Shepard's method with linear nodal functions
 *   (Franke & Nielson 1980): each probe contributes its first-order Taylor expansion
 *   p*_k + G_k (un - un*_k), where G_k = (d un / d p)^-1 at the probe is estimated from
 *   its neighbours on the probe grid (central differences, one-sided at the edges) and
 *   the correction is clamped to two probe spacings per axis. The interpolant keeps the
 *   exact-hit rule and reproduces locally linear maps, so p follows u smoothly without
 *   the steps; where the local map is singular (|det| tiny) the probe falls back to its
 *   constant value. Same weights, same cost per grid sample (the gradient is a few
 *   neighbour reads); the dense grid resolves it like the constant form.
 *
 * Axes
 *   PP_LOOKUP_AXIS_SPEED      measured ground speed (m/s) of the blend.
 *   PP_LOOKUP_AXIS_TURN_RATE  measured yaw rate (rad/s); reserved, measured like speed.
 *   PP_LOOKUP_AXIS_LINEAR     u given directly: p = (u - a) / (b - a) clamped to [0,1]
 *                             (paper 3.3, e.g. phone height -> crouch). Its probes carry
 *                             u*_k = a + p*_k (b - a); queries return the exact linear
 *                             map for such axes (the IDW equals it at every probe).
 *
 * Border
 *   The set of feasible u (the image of the blend space) is bounded by a border: 1D an
 *   interval, 2D a simple polygon (CCW; convex hull or concave), 3D a closed triangle
 *   mesh (outward-facing, CCW seen from outside). pp_lookup_border_project maps an input
 *   u outside it to the nearest border point u' (nearest in the same normalised u-space)
 *   and returns the speed factor u_vel / u'_vel (>= 1) along the speed axis: the play
 *   rate that makes the blend at u' deliver the requested speed. Inside: u' = u, factor 1.
 *
 * Ownership
 *   pp_lookup_table and pp_lookup_border are views (like pp_clip): they borrow their
 *   arrays, from a loaded pack's section bytes (pp_lookup_parse_*, zero-copy, the bytes
 *   must outlive the views) or from the bake's own arrays. They are immutable: share
 *   them between threads and characters.
 *
 * Errors and cost
 *   Queries validate cheap things (finite input) and return PP_ERR_INVALID_ARGUMENT
 *   without writing outputs otherwise; they never allocate. Parsing treats bytes as
 *   untrusted: every count, offset and index range-checked, NaN/Inf rejected,
 *   PP_ERR_TRUNCATED / PP_ERR_CORRUPT / PP_ERR_VERSION with a message naming the field.
 *   Byte layout: schemas/pack.md (LOOK, BORD).
 *
 * Usage (load once, then per frame)
 *   pp_lookup_table tables[PP_LOOKUP_MAX_TABLES]; uint32_t n_tables;
 *   uint64_t size; const void *look = pp_pack_section(pack, PP_SECTION_LOOKUP, &size);
 *   if (!look || pp_lookup_parse(look, (size_t)size, tables, PP_LOOKUP_MAX_TABLES, &n_tables, &diag)) ...
 *   const pp_lookup_table *table = pp_lookup_find(tables, n_tables, bs_index);   // same for BORD
 *
 *   float u[2] = {stick_speed, phone_height}, p[2];
 *   pp_border_projection proj;
 *   pp_lookup_border_project(border, u, &proj);       // u' and the speed factor
 *   pp_lookup_query(table, proj.u, p);                 // dense grid, O(1)
 *   pp_blendspace_weights(bs, p, weights, NULL);
 *   phase = pp_sync_advance(layers, n, phase, dt, proj.speed_factor);
 */
#ifndef PP_LOOKUP_H
#define PP_LOOKUP_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_LOOKUP_MAX_DIM 3
#define PP_LOOKUP_DEFAULT_POWER 7.0f
#define PP_LOOKUP_DEFAULT_DENSITY 33u
#define PP_LOOKUP_MAX_DENSITY 1024u        /* per axis */
#define PP_LOOKUP_MAX_PROBES (1u << 20)
#define PP_LOOKUP_MAX_GRID_CELLS (1u << 22)
#define PP_LOOKUP_MAX_TABLES 64u           /* per section */
#define PP_LOOKUP_MAX_WARP_KNOTS 4096u
#define PP_LOOKUP_DEFAULT_WARP_KNOTS 65u
#define PP_LOOKUP_MAX_BORDER_VERTICES (1u << 20)
/* Cap of the speed factor. When the projected speed is ~0 (below 1e-4 m/s: a standing
 * blend, which no play rate makes travel) the factor is 1. */
#define PP_LOOKUP_MAX_SPEED_FACTOR 16.0f

typedef enum pp_lookup_axis_kind {
    PP_LOOKUP_AXIS_SPEED = 0,
    PP_LOOKUP_AXIS_LINEAR = 1,
    PP_LOOKUP_AXIS_TURN_RATE = 2,
    PP_LOOKUP_AXIS_KIND_COUNT_
} pp_lookup_axis_kind;

/* What a probe contributes to the weighted sum (see Nodal functions at the top). */
typedef enum pp_lookup_nodal {
    PP_LOOKUP_NODAL_CONSTANT = 0,   /* p*_k: the paper's eq. 1-2 as printed */
    PP_LOOKUP_NODAL_LINEAR = 1,     /* p*_k + G_k (u - u*_k), G_k from the probe grid */
    PP_LOOKUP_NODAL_COUNT_
} pp_lookup_nodal;

/* Storage of the dense grid (pp_lookup_table.grid_encoding). */
typedef enum pp_lookup_grid_encoding {
    PP_LOOKUP_GRID_F32 = 0,         /* every axis, 32-bit floats (LOOK v1..v3) */
    PP_LOOKUP_GRID_U16 = 1,         /* measured axes only, 16-bit steps of 1/65535 (LOOK v4) */
    PP_LOOKUP_GRID_ENCODING_COUNT_
} pp_lookup_grid_encoding;

/* p of a 16-bit grid sample (the one formula the bake quantises to and the runtime reads). */
static inline float pp_lookup_grid_dequant(uint16_t q) { return (float)q * (1.0f / 65535.0f); }

typedef struct pp_lookup_axis {
    uint32_t kind;   /* pp_lookup_axis_kind */
    float a, b;      /* LINEAR: input range (a != b); measured axes: unused (0) */
} pp_lookup_axis;

typedef struct pp_lookup_table {
    uint32_t blendspace;                    /* index of the blend space in the pack */
    uint32_t dim;                           /* 1..3 */
    pp_lookup_axis axes[PP_LOOKUP_MAX_DIM];
    float power;                            /* q > 0 (paper: 7) */
    uint32_t nodal;                         /* pp_lookup_nodal: what each probe contributes */
    uint32_t sync;                          /* pp_sync_mode the probes were measured with */
    uint32_t density[PP_LOOKUP_MAX_DIM];    /* probes per axis (>= 2; unused axes 1) */
    uint32_t probe_count;                   /* product of density[0..dim) */
    const float *probe_p;                   /* [probe_count * dim] p*_k, grid order */
    const float *probe_u;                   /* [probe_count * dim] u*_k, raw units */
    float u_min[PP_LOOKUP_MAX_DIM];         /* normalisation: probe range per axis */
    float u_max[PP_LOOKUP_MAX_DIM];
    uint32_t grid_size[PP_LOOKUP_MAX_DIM];  /* dense grid samples per axis; all 0 = none */
    const float *grid_p;                    /* [cells * dim] or NULL */
    /* How the dense grid is stored (pp_lookup_grid_encoding). PP_LOOKUP_GRID_U16 (LOOK v4):
     * only the measured (non-linear) axes, whose p the queries read from the grid (linear
     * axes take their exact map), each quantised to q / 65535 (pp_lookup_grid_dequant):
     * grid_q [cells * measured axes], grid_p NULL in a parsed table. A table the bake
     * builds keeps grid_p (values already on the quantisation steps) and the encoder
     * writes grid_q from it. */
    uint32_t grid_encoding;
    const uint16_t *grid_q;
    /* Optional per-axis warp of the dense grid, so that its samples crowd where the
     * probes do (slow blends are dense in u): for axis j, warp[j * warp_knots + i] is
     * the grid coordinate (0..1) of normalised u = i / (warp_knots - 1), strictly
     * increasing from 0 to 1, linear in between. warp_knots 0 = uniform grid. */
    uint32_t warp_knots;
    const float *warp;                      /* [dim * warp_knots] or NULL */
    /* Optional shear of a 2D dense grid (NULL = none): the grid coordinate along
     * shear_axis s is taken relative to the feasible extent at the other axis o,
     * s' = (un_s - lo) / (hi - lo), with lo/hi = shear[2i], shear[2i+1] at grid line i
     * of o (linear in between). Crouched rows are much slower than standing ones; the
     * shear gives every row the full grid resolution. The warp of axis s applies to s'. */
    int32_t shear_axis;
    const float *shear;                     /* [2 * grid_size[other axis]] or NULL */
} pp_lookup_table;

typedef enum pp_border_kind {
    PP_BORDER_CONVEX_HULL = 0,
    PP_BORDER_ALPHA_SHAPE = 1,              /* concave: CGAL alpha shape of the u*_k */
    PP_BORDER_PROBE_BOUNDARY = 2,           /* concave: image of the probe grid's boundary */
    PP_BORDER_KIND_COUNT_
} pp_border_kind;

typedef struct pp_lookup_border {
    uint32_t blendspace;                    /* index of the blend space in the pack */
    uint32_t dim;                           /* 1..3 */
    uint32_t kind;                          /* pp_border_kind (informational) */
    int32_t speed_axis;                     /* axis the speed factor is taken on, -1 none */
    float u_min[PP_LOOKUP_MAX_DIM];         /* normalisation (same as the table's) */
    float u_max[PP_LOOKUP_MAX_DIM];
    uint32_t vertex_count;                  /* 1D: 2 (lo, hi); 2D: polygon size >= 3; 3D: >= 4 */
    const float *vertices;                  /* [vertex_count * dim] raw u units */
    uint32_t triangle_count;                /* 3D only */
    const uint32_t *triangles;              /* [triangle_count * 3] 3D only, else NULL */
} pp_lookup_border;

typedef struct pp_border_projection {
    float u[PP_LOOKUP_MAX_DIM];             /* u' (== u when inside) */
    float speed_factor;                     /* u_vel / u'_vel >= 1; 1 inside */
    float distance;                         /* normalised distance u -> u' (0 inside) */
    bool inside;
} pp_border_projection;

/* ---- checking tables ------------------------------------------------------------ */

/* Structural check of a view: dims, counts, finite values, ranges, grid sizes, p in
 * [0,1]. PP_OK or PP_ERR_CORRUPT with a message naming the field. */
pp_result pp_lookup_validate(const pp_lookup_table *t, pp_diag *diag);
pp_result pp_lookup_border_validate(const pp_lookup_border *b, pp_diag *diag);

/* Number of grid samples (product of grid_size[0..dim)); 0 when no grid. */
size_t pp_lookup_grid_cell_count(const pp_lookup_table *t);
/* Does the table carry a dense grid (sizes set and an array in either encoding)? */
bool pp_lookup_has_grid(const pp_lookup_table *t);
/* Axes the grid stores: all dim for PP_LOOKUP_GRID_F32, the non-linear ones for U16. */
uint32_t pp_lookup_grid_stored_axes(const pp_lookup_table *t);

/* Building tables (probe grids, the dense grid's warp and shear, resampling) and encoding
 * the sections is the bake's: bake/pp_lookup_build.h. */

/* ---- per-frame queries (never allocate) ---------------------------------------- */

/* Normalised u-space coordinates of u (not clamped). */
void pp_lookup_normalize(const pp_lookup_table *t, const float *u, float *out_un);
/* Exact IDW over all probes (O(probe_count)). */
pp_result pp_lookup_idw(const pp_lookup_table *t, const float *u, float *out_p);
/* Dense grid interpolation (O(1)); PP_ERR_UNSUPPORTED when the table has no grid. */
pp_result pp_lookup_grid(const pp_lookup_table *t, const float *u, float *out_p);
/* Grid when present, else exact IDW. */
pp_result pp_lookup_query(const pp_lookup_table *t, const float *u, float *out_p);
/* p of a linear axis: (u - a) / (b - a) clamped to [0,1]; and back (p -> u). */
float pp_lookup_axis_linear_p(const pp_lookup_axis *axis, float u);
float pp_lookup_axis_linear_u(const pp_lookup_axis *axis, float p);

/* Generic stable IDW (the core of pp_lookup_idw): points [count * dim] in the space the
 * distance is measured in, values [count * value_dim], power q. Exact hit returns the
 * first hit's values. Writes value_dim floats. */
pp_result pp_lookup_idw_points(uint32_t dim, uint32_t count, const float *points,
                               uint32_t value_dim, const float *values, float q,
                               const float *query, float *out_values);

/* Is u inside (or on) the border? */
bool pp_lookup_border_contains(const pp_lookup_border *b, const float *u);
/* Projects u onto the border when outside (see the header comment). */
pp_result pp_lookup_border_project(const pp_lookup_border *b, const float *u,
                                   pp_border_projection *out);

/* ---- pack sections (schemas/pack.md (LOOK, BORD)) ------------------------------------ */

/* Section versions the runtime reads (LOOK 1..3, BORD 1) and their fixed word counts. */
#define PP_LOOKUP_SECTION_VERSION 4u        /* v4 the grid encoding word, v3 sync, v2 nodal */
#define PP_BORDER_SECTION_VERSION 1u
#define PP_LOOKUP_TABLE_HEADER_WORDS 31u    /* v3: 30 (no encoding word), v2: 29, v1: 28 */
#define PP_LOOKUP_BORDER_HEADER_WORDS 13u
#define PP_LOOKUP_SECTION_HEADER_WORDS 4u

/* Zero-copy parse: fills up to capacity views pointing into bytes (4-byte aligned;
 * pack sections are 64-byte aligned). PP_ERR_LIMIT when more tables than capacity. */
pp_result pp_lookup_parse(const void *bytes, size_t size, pp_lookup_table *out_tables,
                          uint32_t capacity, uint32_t *out_count, pp_diag *diag);
pp_result pp_lookup_border_parse(const void *bytes, size_t size, pp_lookup_border *out_borders,
                                 uint32_t capacity, uint32_t *out_count, pp_diag *diag);

/* ---- evaluation primitives shared with the table builder ---------------------------
 * The bake resamples the dense grid from the very IDW and grid map the queries use, so
 * the builder (bake/pp_lookup_build.c) calls these instead of keeping its own copies.
 * Inputs are trusted (a table the builder made): no validation. */

/* 1 / (u_max - u_min) of an axis (1 for a zero range): normalised u = (u - u_min) * scale. */
double pp_lookup_axis_scale(const pp_lookup_table *t, uint32_t axis);
/* Grid coordinate (0..1) of normalised u along an axis through the table's warp (u itself
 * without a warp). */
double pp_lookup_warp_coord(const pp_lookup_table *t, uint32_t axis, double un);
/* Does the table carry a usable shear (2D, shear axis 0 or 1, array present)? */
bool pp_lookup_has_shear(const pp_lookup_table *t);
/* Normalised u of the shear axis relative to its feasible extent at continuous grid
 * position pos_other (0..G-1) of the other axis, clamped to [0,1]. */
double pp_lookup_shear_coord(const pp_lookup_table *t, double pos_other, double un);
/* Exact IDW at a normalised point (double); true on an exact hit. Writes dim floats. */
bool pp_lookup_idw_normalized(const pp_lookup_table *t, const double *un, float *out_p);
/* Probe k's nodal value at normalised un (pk_un: the probe's normalised u); dim doubles. */
void pp_lookup_nodal_value(const pp_lookup_table *t, uint32_t k, const double *pk_un, const double *un,
                           double *out);
/* Relative IDW weight (d2min / d2)^(q/2) of r = d2min / d2; q7: q == 7 (done without pow). */
double pp_lookup_relative_weight(double r, double half_q, bool q7);

/* First table / border of blend space index bs, or NULL. */
const pp_lookup_table *pp_lookup_find(const pp_lookup_table *tables, uint32_t count, uint32_t bs);
const pp_lookup_border *pp_lookup_border_find(const pp_lookup_border *borders, uint32_t count,
                                              uint32_t bs);

#ifdef __cplusplus
}
#endif
#endif /* PP_LOOKUP_H */
