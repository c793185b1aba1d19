/* pp_cgal.h: the computational geometry the bake needs, through CGAL (C shim; one .cc
 * that catches every exception at the boundary and reports PP_ERR_INTERNAL).
 *
 *  - Delaunay triangulation of blend-space clip points, N = 1, 2, 3, as point index
 *    tuples in the layout of pp_blendspace.simplices (N + 1 indices per simplex;
 *    2D triangles CCW, 3D tetrahedra positively oriented; 1D segments sorted).
 *  - Convex hull of 2D points (CCW polygon, vertex indices) and of 3D points (triangle
 *    mesh, outward facing, indices into the input points).
 *  - 2D alpha shape (concave border) and the image of a probe grid's boundary.
 *  - Areas: polygon area, and how much area the convex hull adds beyond the probes'
 *    region (the union of the images of the probe grid cells).
 *
 * Inputs are float arrays, dim floats per point. Non-finite coordinates, duplicate
 * points (Delaunay) or degenerate sets (all collinear/coplanar) fail with
 * PP_ERR_INVALID_ARGUMENT and a message naming the point(s).
 *
 * Ownership: output arrays are allocated with the given allocator (NULL = libc) and
 * belong to the caller (pp_free with the same allocator). Nothing is written to the
 * out pointers on failure. Reentrant; no global state; deterministic for a given input.
 *
 * Usage
 *   uint32_t *tri, n;
 *   if (pp_cgal_delaunay(2, points, 5, NULL, &tri, &n, &diag) == PP_OK) { ...; pp_free(NULL, tri); }
 */
#ifndef PP_CGAL_H
#define PP_CGAL_H

#include "pp_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Delaunay simplices of count points in dim (1..3) dimensions. */
pp_result pp_cgal_delaunay(uint32_t dim, const float *points, uint32_t count,
                           const pp_allocator *alloc_or_null, uint32_t **out_simplices,
                           uint32_t *out_simplex_count, pp_diag *diag);

/* Convex hull of 2D points (xy pairs): CCW vertex indices, no collinear vertices. */
pp_result pp_cgal_convex_hull_2d(const float *xy, uint32_t count, const pp_allocator *alloc_or_null,
                                 uint32_t **out_indices, uint32_t *out_index_count, pp_diag *diag);

/* Convex hull of 3D points: triangles (3 indices into the input each), outward facing. */
pp_result pp_cgal_convex_hull_3d(const float *xyz, uint32_t count, const pp_allocator *alloc_or_null,
                                 uint32_t **out_triangles, uint32_t *out_triangle_count,
                                 pp_diag *diag);

/* 2D alpha shape (REGULARIZED) of the points: the outer boundary of its largest
 * component as a CCW vertex index polygon. alpha is CGAL's squared radius; alpha <= 0
 * picks the optimal alpha (smallest one giving a single solid component). */
pp_result pp_cgal_alpha_shape_2d(const float *xy, uint32_t count, float alpha,
                                 const pp_allocator *alloc_or_null, uint32_t **out_indices,
                                 uint32_t *out_index_count, pp_diag *diag);

/* Boundary of a 2D probe grid (nx x ny, axis 0 fastest) as probe indices, CCW in p-space
 * order (bottom row, right column, top row reversed, left column reversed), no repeats.
 * The image of this loop through u*_k is the PP_BORDER_PROBE_BOUNDARY polygon (made CCW
 * in u-space by the caller, see pp_cgal_polygon_area). Writes 2(nx + ny) - 4 indices. */
pp_result pp_cgal_grid_boundary_2d(uint32_t nx, uint32_t ny, const pp_allocator *alloc_or_null,
                                   uint32_t **out_indices, uint32_t *out_index_count,
                                   pp_diag *diag);

/* Signed area of a polygon (CCW > 0): xy points, indices_or_null selects and orders
 * them (NULL = points in order). */
double pp_cgal_polygon_area(const float *xy, const uint32_t *indices_or_null, uint32_t count);

/* Area statistics of a 2D probe table in the space of xy (the caller passes normalised
 * u-space coordinates of the probes for unit-free figures). The probes' region is the
 * union of the images of the (nx-1)(ny-1) grid cells (each split in two triangles),
 * measured on a raster of `resolution` samples along the larger side (0 = 1024), so
 * its relative error is about 1/resolution. */
typedef struct pp_cgal_area_stats {
    double hull_area;        /* exact convex hull area */
    double region_area;      /* union of cell images (raster estimate) */
    double excess_area;      /* max(0, hull - region) */
    double excess_ratio;     /* excess / hull (0..1) */
} pp_cgal_area_stats;
pp_result pp_cgal_hull_excess_2d(const float *xy, uint32_t nx, uint32_t ny, uint32_t resolution,
                                 pp_cgal_area_stats *out, pp_diag *diag);

#ifdef __cplusplus
}
#endif
#endif /* PP_CGAL_H */
