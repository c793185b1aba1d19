/* pp_draco.h: decoding Draco-compressed meshes into a pp_mesh (optional runtime module).
 *
 * Built as the library pp_runtime_draco when the CMake option PP_WITH_DRACO is ON (the
 * default); a runtime without it still lists meshes (pp_mesh.h reads MESH records) but
 * cannot decode them. One C++ file behind this C API; every exception is caught inside.
 *
 * What comes out. A pp_draco_mesh holds a pp_mesh whose arrays (positions, normals, uvs,
 * joints, weights, colors, indices) all live in ONE block allocated with desc->allocator
 * (zero = libc) and stored in the pp_draco_mesh; pp_draco_mesh_free releases it. The
 * caller owns the pp_draco_mesh; the mesh's pointers are valid until that free. The
 * input bytes are not referenced after the call returns.
 * Attributes absent from the stream are NULL. Joint indices and weights are found by
 * the encoder's attribute metadata ("JOINTS_0"/"WEIGHTS_0", see bake/pp_draco_encode.h),
 * else as the 4-component integer / float GENERIC attributes. Weights are clamped at 0
 * and renormalised so that each vertex's four weights sum to 1 (the float sum
 * w0 + w1 + w2 + w3, evaluated in that order, is 1 up to one rounding).
 * Normals are renormalised to unit length.
 *
 * Untrusted bytes. Any bytes may be passed: a truncated or corrupt stream returns
 * PP_ERR_CORRUPT (or PP_ERR_TRUNCATED / PP_ERR_UNSUPPORTED: a point cloud, an unknown
 * version) with Draco's reason, never a crash and never a half-filled mesh (*out is
 * zeroed on failure). Decoded values are checked too: NaN/Inf, indices, joints below
 * desc->joint_count, counts equal to what the MESH record promised.
 *
 * Threading. Reentrant; no global state.
 *
 * Usage
 *   pp_mesh_record rec;  pp_mesh_section_record(&sec, i, &rec);
 *   pp_draco_mesh dm;    pp_diag diag = {0};
 *   if (pp_draco_decode_record(&rec, NULL, &dm, &diag) != PP_OK) { puts(diag.message); ... }
 *   upload(dm.mesh.positions, dm.mesh.vertex_count, ...);
 *   pp_draco_mesh_free(&dm);
 */
#ifndef PP_DRACO_H
#define PP_DRACO_H

#include "pp_base.h"
#include "pp_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_draco_decode_desc {
    pp_allocator allocator;         /* zero = libc */
    uint32_t joint_count;           /* nonzero: every joint index must be below it */
    uint32_t expect_vertex_count;   /* nonzero: the stream must decode to this many vertices */
    uint32_t expect_index_count;    /* nonzero: ... and this many indices */
} pp_draco_decode_desc;

typedef struct pp_draco_mesh {
    pp_mesh mesh;                   /* arrays point into block_ */
    uint32_t attributes;            /* PP_MESH_ATTR_* present */
    void *block_;
    pp_allocator allocator_;
} pp_draco_mesh;

pp_result pp_draco_decode(const void *bytes, size_t size, const pp_draco_decode_desc *desc_or_null,
                          pp_draco_mesh *out, pp_diag *diag);
/* Decodes rec->blob and checks it against the record (vertex/index/joint counts and the
 * attributes it lists); copies name, texture and rigid_joint into out->mesh (the name
 * points into the record's bytes, so the section must outlive the mesh). Only the
 * allocator of desc_or_null is used. */
pp_result pp_draco_decode_record(const pp_mesh_record *rec, const pp_draco_decode_desc *desc_or_null,
                                 pp_draco_mesh *out, pp_diag *diag);
void pp_draco_mesh_free(pp_draco_mesh *mesh);

#ifdef __cplusplus
}
#endif
#endif
