/* pp_blendspace.h: blend spaces of dimension 1, 2 or 3 (immutable data) and the
 * barycentric weights of a point in them.
 *
 * A blend space places clips at points in parameter space p in [0,1]^dim and carries a
 * simplicial triangulation of those points (segments, triangles or tetrahedra) that the
 * bake computes once (CGAL Delaunay) and stores in the pack. Inside the triangulation a
 * point gets the barycentric weights of its simplex; outside, the weights of the
 * closest point on the triangulation's boundary (Godot/Unreal behaviour). Degenerate
 * simplices (zero length/area/volume) are skipped.
 *
 * A pp_blendspace is a view that borrows its arrays from the pack.
 *
 * Usage
 *   float w[PP_BLENDSPACE_MAX_POINTS];
 *   float p[2] = {0.2f, 0.73f};
 *   pp_blendspace_weights(bs, p, w, NULL);   // w[i] weights clip bs->clips[i]
 */
#ifndef PP_BLENDSPACE_H
#define PP_BLENDSPACE_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_BLENDSPACE_MAX_DIM 3
#define PP_BLENDSPACE_MAX_POINTS 64
/* Most simplices a blend space may have (validation reports PP_ERR_LIMIT beyond). */
#define PP_BLENDSPACE_MAX_SIMPLICES 512

typedef struct pp_blendspace {
    const char *name;
    uint32_t dim;                  /* 1..3 */
    uint32_t point_count;          /* 1..PP_BLENDSPACE_MAX_POINTS */
    const float *points;           /* [point_count * dim] */
    const uint32_t *clips;         /* [point_count] clip index in the owning pack */
    uint32_t simplex_count;
    const uint32_t *simplices;     /* [simplex_count * (dim + 1)] point indices */
} pp_blendspace;

/* Writes point_count weights summing to 1 (all non-negative). Non-finite p components
 * are treated as 0. Inside (all barycentric coordinates >= -1e-6) the most interior
 * containing simplex wins; outside, the boundary is the set of facets used by exactly
 * one non-degenerate simplex (relative volume > 1e-6) and the closest point on them is
 * weighted within its facet. With no usable simplex, the nearest point gets weight 1.
 * Cost: O(simplices) inside; O(F log F) outside, F = simplices * (dim + 1), no
 * allocation. Reentrant. out_projected_or_null receives the point actually used (p itself
 * inside, its closest boundary point outside). Returns PP_ERR_INVALID_ARGUMENT for a
 * malformed blend space (validated by loaders, so this is a programming error guard). */
pp_result pp_blendspace_weights(const pp_blendspace *bs, const float *p, float *out_weights,
                                float *out_projected_or_null);

/* Structural check: dim, counts, indices in range, finite points. */
pp_result pp_blendspace_validate(const pp_blendspace *bs, uint32_t clip_count, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
