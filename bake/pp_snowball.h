/* pp_snowball.h: snowball meshes for the paper's snowman demo (section 5): a quad cage
 * (a cube unless one is given) refined with OpenSubdiv's Catmull-Clark scheme at several
 * uniform levels, one LOD per level, every refined vertex projected onto a sphere,
 * triangulated into a pp_mesh with normals and UVs, and Draco-compressed.
 *
 * Geometry. Vertex positions are p / |p| * radius, normals p / |p| (outward); triangles
 * keep the cage's winding (counter-clockwise seen from outside). Each quad is split along
 * its shorter diagonal. UVs are face-varying: each cage face gets its own square cell of
 * an atlas (ceil(sqrt(F)) cells per row; the cube gives 3 x 2), refined bilinearly, so
 * vertices are split along cage edges (the surface itself is closed: welding vertices
 * by position gives a closed 2-manifold; welded_vertex_count counts those, and for the
 * cube at level L it is 6 * 4^L + 2).
 *
 * LODs. lods[0] is the finest. LOD k is refinement level
 * coarsest_level + lod_count - 1 - k.
 *
 * Ownership. pp_snowball_create allocates one pp_snowball (and one block per LOD) with
 * desc->allocator (zero = libc); pp_snowball_destroy frees all of it, including the
 * Draco blobs. Meshes and blobs are valid until then.
 *
 * Errors. A bad desc or cage (open surface, non-quad face, index out of range, a vertex
 * at the centre, NaN) is PP_ERR_INVALID_ARGUMENT naming the problem; exceptions from
 * OpenSubdiv or Draco are caught at this boundary (PP_ERR_INTERNAL / OUT_OF_MEMORY).
 * On failure *out is NULL.
 *
 * Usage
 *   pp_snowball *ball; pp_diag diag = {0};
 *   if (pp_snowball_create(&(pp_snowball_desc){.lod_count = 3}, &ball, &diag) != PP_OK) ...
 *   pp_mesh_record recs[PP_SNOWBALL_MAX_LODS];
 *   uint32_t n = pp_snowball_records(ball, "snowball", recs, PP_SNOWBALL_MAX_LODS);
 *   ... pp_mesh_section_write(recs, n, ...) ...
 *   pp_snowball_destroy(ball);
 */
#ifndef PP_SNOWBALL_H
#define PP_SNOWBALL_H

#include "pp_base.h"
#include "pp_mesh.h"
#include "pp_draco_encode.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_SNOWBALL_MAX_LODS 8
#define PP_SNOWBALL_MAX_LEVEL 8

typedef struct pp_snowball_desc {
    float radius;               /* sphere radius; 0 = 1 */
    uint32_t lod_count;         /* 0 = 4; 1..PP_SNOWBALL_MAX_LODS */
    uint32_t coarsest_level;    /* refinement level of the last LOD; 0 = 1 (the cage itself
                                 * is not offered); finest level <= PP_SNOWBALL_MAX_LEVEL */
    /* Optional cage: NULL = a cube. Quads counter-clockwise seen from outside, closed,
     * no vertex at the origin. */
    const float *cage_positions;      /* [cage_vertex_count * 3] */
    uint32_t cage_vertex_count;
    const uint32_t *cage_quads;       /* [cage_quad_count * 4] */
    uint32_t cage_quad_count;
    int skip_draco;             /* nonzero: no Draco blobs (meshes only) */
    pp_draco_encode_desc draco; /* quantisation etc.; zero = defaults */
    pp_allocator allocator;     /* zero = libc */
} pp_snowball_desc;

typedef struct pp_snowball_lod {
    pp_mesh mesh;                  /* name "snowball"; positions, normals, uvs, indices */
    uint32_t level;                /* Catmull-Clark refinement level */
    uint32_t welded_vertex_count;  /* distinct surface points (before UV seams split them) */
    pp_draco_blob draco;           /* empty when skip_draco */
    void *block_;
} pp_snowball_lod;

typedef struct pp_snowball {
    uint32_t lod_count;
    float radius;
    pp_snowball_lod lods[PP_SNOWBALL_MAX_LODS];
    pp_allocator allocator_;
} pp_snowball;

pp_result pp_snowball_create(const pp_snowball_desc *desc_or_null, pp_snowball **out, pp_diag *diag);
void pp_snowball_destroy(pp_snowball *snowball);
/* One MESH record per LOD (name, lod_level k, the Draco blob); returns the number written
 * (min(lod_count, capacity)), 0 when the blobs were skipped. */
uint32_t pp_snowball_records(const pp_snowball *snowball, const char *name, pp_mesh_record *out,
                             uint32_t capacity);

#ifdef __cplusplus
}
#endif
#endif
