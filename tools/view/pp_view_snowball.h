/* pp_view_snowball.h: the baked snowball LODs for puppet-view --scene (issue 14; paper 5).
 *
 * A pack's MESH section may carry the OpenSubdiv snowball (puppet-bake's `snowball:`
 * section): records named "snowball", lod_level 0 the finest, unskinned, a unit sphere.
 * pp_view_snowball_load decodes them (Draco); the renderer draws each ball of the world
 * as the LOD pp_view_snowball_lod picks for its projected radius, scaled to the ball and
 * rotated by its rolling rotation (pp_view_renderer_set_snowball).
 *
 * LOD choice (pure): every LOD is one Catmull-Clark level coarser than the one before,
 * which doubles its on-screen edge length; so LOD k is kept while the ball's projected
 * radius is at least PP_VIEW_SNOWBALL_LOD0_PX / 2^k pixels (LOD 0 from 64 px, LOD 1 from
 * 32 px, LOD 2 from 16 px, ...), the coarsest below that. Edges then stay about as long
 * on screen whatever the distance.
 *
 * Ownership: a caller-owned struct; load decodes into it and borrows the pack's bytes
 * (the pack must outlive it); pp_view_snowball_free releases the decoded meshes.
 */
#ifndef PP_VIEW_SNOWBALL_H
#define PP_VIEW_SNOWBALL_H

#include "pp_base.h"
#include "pp_mesh.h"
#include "pp_pack.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_VIEW_SNOWBALL_MAX_LODS 8u
#define PP_VIEW_SNOWBALL_LOD0_PX 64.0f

/* The LOD (0 = finest) for a ball of radius_px projected pixels; 0 when lod_count <= 1;
 * a non-finite or negative radius gets the coarsest. */
uint32_t pp_view_snowball_lod(float radius_px, uint32_t lod_count);

typedef struct pp_view_snowball {
    uint32_t lod_count;                     /* 0: the pack has no snowball LODs */
    pp_mesh lods[PP_VIEW_SNOWBALL_MAX_LODS];
    void *decoded_[PP_VIEW_SNOWBALL_MAX_LODS];
} pp_view_snowball;

/* Decodes the pack's "snowball" LODs 0, 1, ... (stops at the first level missing).
 * PP_OK with lod_count 0 when there are none; PP_ERR_UNSUPPORTED when built without Draco;
 * a decode failure returns its result with diag. */
pp_result pp_view_snowball_load(const pp_pack *pack, pp_view_snowball *out, pp_diag *diag);
void pp_view_snowball_free(pp_view_snowball *sb);

#ifdef __cplusplus
}
#endif
#endif
