/* pp_view_snowball.c: the baked snowball LODs for the viewer. See pp_view_snowball.h. */
#include "pp_view_snowball.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(PP_VIEW_HAVE_DRACO)
#include "pp_draco.h"
#endif

uint32_t pp_view_snowball_lod(float radius_px, uint32_t lod_count) {
    if (lod_count <= 1) return 0;
    if (!(radius_px >= 0.0f) || !isfinite(radius_px)) return radius_px > 0.0f ? 0 : lod_count - 1;
    float threshold = PP_VIEW_SNOWBALL_LOD0_PX;
    for (uint32_t k = 0; k + 1 < lod_count; ++k, threshold *= 0.5f)
        if (radius_px >= threshold) return k;
    return lod_count - 1;
}

void pp_view_snowball_free(pp_view_snowball *sb) {
    if (!sb) return;
#if defined(PP_VIEW_HAVE_DRACO)
    for (uint32_t k = 0; k < PP_VIEW_SNOWBALL_MAX_LODS; ++k) {
        pp_draco_mesh *dm = (pp_draco_mesh *)sb->decoded_[k];
        if (dm) pp_draco_mesh_free(dm);
        free(dm);
    }
#endif
    memset(sb, 0, sizeof *sb);
}

pp_result pp_view_snowball_load(const pp_pack *pack, pp_view_snowball *out, pp_diag *diag) {
    memset(out, 0, sizeof *out);
#if defined(PP_VIEW_HAVE_DRACO)
    uint64_t size = 0;
    const void *bytes = pack ? pp_pack_section(pack, PP_SECTION_MESH, &size) : NULL;
    if (!bytes) return PP_OK;
    pp_mesh_section sec;
    pp_result r = pp_mesh_section_parse(bytes, size, &sec, diag);
    if (r != PP_OK) return r;
    for (uint32_t k = 0; k < PP_VIEW_SNOWBALL_MAX_LODS; ++k) {
        const int32_t i = pp_mesh_section_find(&sec, "snowball", k);
        if (i < 0) break;
        pp_mesh_record rec;
        pp_mesh_section_record(&sec, (uint32_t)i, &rec);
        pp_draco_mesh *dm = (pp_draco_mesh *)calloc(1, sizeof *dm);
        if (!dm) {
            pp_view_snowball_free(out);
            return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "snowball: out of memory");
        }
        r = pp_draco_decode_record(&rec, NULL, dm, diag);
        if (r != PP_OK) {
            free(dm);
            pp_view_snowball_free(out);
            return r;
        }
        out->decoded_[k] = dm;
        out->lods[k] = dm->mesh;
        out->lod_count = k + 1;
    }
    return PP_OK;
#else
    (void)pack;
    return pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "snowball: built without Draco");
#endif
}
