/* pp_draco_encode.h: compressing a pp_mesh with Google Draco (C shim over the C++ encoder).
 *
 * Attributes: positions (POSITION), normals (NORMAL, octahedral), UVs (TEX_COORD),
 * colours (COLOR, uint8 x4, exact), joint indices (GENERIC uint16 x4, exact) and skinning
 * weights (GENERIC float x4, quantised). The two generic attributes carry Draco attribute
 * metadata "name" = "JOINTS_0" / "WEIGHTS_0", which the decoder (runtime/draco/pp_draco.h)
 * uses to find them.
 *
 * Quantisation. Each float attribute is quantised to the bits in desc->quantization
 * (0 = default: positions 14, normals 10, UVs 12, weights 10). Positions and UVs are
 * snapped to a uniform grid over the attribute's bounding cube: with r the largest
 * extent of the bounding box, every decoded component is within r / (2^bits - 1) / 2 of
 * the source. Normals use Draco's octahedral grid (angular error about 3/2^bits rad).
 * Weights are quantised like UVs, then renormalised by the decoder to sum to 1.
 *
 * Connectivity. Edgebreaker by default (best ratio; vertex and triangle order change,
 * identical vertices are merged, triangles keep their winding); desc->sequential keeps
 * the input order instead (bigger). Degenerate triangles (a repeated index) are dropped
 * (blob.index_count says what remains); a mesh with no other triangle is refused.
 *
 * Ownership. The output bytes are allocated with desc->allocator (zero = libc) and owned
 * by the pp_draco_blob until pp_draco_blob_free. Nothing is kept between calls.
 *
 * Errors. The mesh is checked first (pp_mesh_validate: indices in range, finite values,
 * weights >= 0 with a positive sum); a bad mesh is PP_ERR_INVALID_ARGUMENT naming the mesh
 * and vertex. Every C++ exception is caught at this boundary (PP_ERR_INTERNAL or
 * PP_ERR_OUT_OF_MEMORY). On failure *out is zeroed.
 *
 * Threading. Reentrant; encode different meshes on different threads freely.
 *
 * Usage
 *   pp_draco_blob blob; pp_diag diag = {0};
 *   if (pp_draco_encode(&mesh, &(pp_draco_encode_desc){.quantization = {.position_bits = 16}},
 *                       &blob, &diag) != PP_OK) { fprintf(stderr, "%s\n", diag.message); ... }
 *   ... record.blob = blob.bytes; record.blob_size = blob.size; record.quantization = blob.quantization;
 *   pp_draco_blob_free(&blob);
 */
#ifndef PP_DRACO_ENCODE_H
#define PP_DRACO_ENCODE_H

#include "pp_base.h"
#include "pp_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PP_DRACO_DEFAULT_POSITION_BITS 14
#define PP_DRACO_DEFAULT_NORMAL_BITS 10
#define PP_DRACO_DEFAULT_UV_BITS 12
#define PP_DRACO_DEFAULT_WEIGHT_BITS 10

typedef struct pp_draco_encode_desc {
    pp_mesh_quantization quantization; /* per attribute, 1..30 bits; 0 = default (above) */
    int compression_level;   /* 1 (fastest) .. 10 (smallest); 0 = 7 (Draco's default) */
    int sequential;          /* nonzero: keep vertex/triangle order (sequential coder) */
    pp_allocator allocator;  /* for the output bytes; zero = libc */
} pp_draco_encode_desc;

typedef struct pp_draco_blob {
    uint8_t *bytes;          /* [size], owned */
    size_t size;
    uint32_t vertex_count;   /* vertices the blob decodes to (after merging duplicates) */
    uint32_t index_count;    /* indices the blob decodes to */
    uint32_t attributes;     /* PP_MESH_ATTR_* encoded */
    pp_mesh_quantization quantization; /* bits actually used, 0 for absent attributes */
    pp_vec3 bounds_min, bounds_max;    /* of the source positions */
    pp_allocator allocator_;
} pp_draco_blob;

/* joint_count: skeleton joints (joint indices must be below it); 0 skips that check. */
pp_result pp_draco_encode(const pp_mesh *mesh, uint32_t joint_count, const pp_draco_encode_desc *desc_or_null,
                          pp_draco_blob *out, pp_diag *diag);
void pp_draco_blob_free(pp_draco_blob *blob);

/* Convenience: a MESH section record describing blob (name, counts, attributes, bits,
 * bounds, blob pointer + size); the caller sets texture/material/rigid_joint/lod_level
 * afterwards if needed (they start at -1/-1/-1/0). name and blob must outlive the record. */
pp_mesh_record pp_draco_blob_record(const pp_draco_blob *blob, const char *name, uint32_t joint_count);

#ifdef __cplusplus
}
#endif
#endif
