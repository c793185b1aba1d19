/* pp_mesh.h: skinned triangle meshes as the runtime sees them (decoded data).
 *
 * A pp_mesh is plain arrays; who owns them is said where a mesh is produced (the
 * importer, the Draco decoder, a fixture). Attributes are per vertex; joints index
 * the skeleton; weights of a vertex sum to 1. Packs store meshes Draco-compressed in
 * PP_SECTION_MESH sections; decoding lives in an optional module (pp_draco.h).
 */
#ifndef PP_MESH_H
#define PP_MESH_H

#include "pp_base.h"
#include "pp_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_mesh {
    const char *name;
    uint32_t vertex_count;
    uint32_t index_count;          /* multiple of 3 */
    float *positions;              /* [vertex_count * 3] bind-pose, model space */
    float *normals;                /* [vertex_count * 3] or NULL */
    float *uvs;                    /* [vertex_count * 2] or NULL */
    uint16_t *joints;              /* [vertex_count * 4] or NULL (rigid / unskinned) */
    float *weights;                /* [vertex_count * 4] or NULL */
    uint8_t *colors;               /* [vertex_count * 4] RGBA or NULL */
    uint32_t *indices;             /* [index_count] */
    int32_t texture;               /* index of the texture in the owner, -1 none */
    int32_t rigid_joint;           /* unskinned mesh parented to this joint, -1 none */
} pp_mesh;


/* ------------------------------------------------------------------------------------
 * The pack's MESH section (byte layout: schemas/pack.md (MESH)).
 *
 * A MESH section holds mesh records: name, counts, the joint count the joint indices
 * refer to, the attributes present, the quantisation the bake used, bounds, texture /
 * material / rigid-joint indices, LOD level, and the offset + size of a Draco blob inside
 * the same section. This module reads and writes the records only; it never decodes
 * Draco (that is pp_draco.h, optional at build time), so any runtime can list meshes.
 *
 * Untrusted bytes: pp_mesh_section_parse checks the header, every record field, every
 * name (inside the section, NUL-terminated, no embedded NUL, unique per LOD), every blob
 * range (inside the section, after the records, not overlapping another blob), bounds
 * finite with min <= max, before it returns PP_OK. Later accessors cannot fail.
 * The parsed section is a zero-copy view: the bytes must outlive it and stay unchanged.
 * All reads are bytewise little-endian, so the section needs no alignment.
 *
 * Usage (runtime)
 *   uint64_t size; const void *bytes = pp_pack_section(pack, PP_SECTION_MESH, &size);
 *   pp_mesh_section sec;
 *   if (bytes && pp_mesh_section_parse(bytes, size, &sec, &diag) == PP_OK) {
 *       pp_mesh_record rec;
 *       pp_mesh_section_record(&sec, (uint32_t)pp_mesh_section_find(&sec, "knight", 0), &rec);
 *       ... pp_draco_decode(rec.blob, rec.blob_size, ...) ...
 *   }
 * Usage (bake): fill pp_mesh_record[] (name, counts, blob, blob_size, ...), then
 *   pp_mesh_section_measure(recs, n, &size, &diag); buf = malloc(size);
 *   pp_mesh_section_write(recs, n, buf, size, &written, &diag);
 * ------------------------------------------------------------------------------------ */

#define PP_MESH_SECTION_VERSION 1u
#define PP_MESH_SECTION_HEADER_SIZE 16u
#define PP_MESH_RECORD_SIZE 96u
#define PP_MESH_MAX_RECORDS 4096u
#define PP_MESH_MAX_NAME 255u        /* bytes, without the NUL */
#define PP_MESH_MAX_LOD 15u
#define PP_MESH_MAX_JOINTS 65536u    /* joint indices are uint16 */
#define PP_MESH_MAX_QUANT_BITS 30u   /* Draco's limit */

/* Attributes present in a record (positions and indices always are). */
enum {
    PP_MESH_ATTR_NORMALS = 1u << 0,
    PP_MESH_ATTR_UVS = 1u << 1,
    PP_MESH_ATTR_SKIN = 1u << 2,     /* joints[4] + weights[4] */
    PP_MESH_ATTR_COLORS = 1u << 3,
    PP_MESH_ATTR_ALL_ = 0xFu
};

/* Quantisation bits per attribute. In a record: the bits the bake used, 0 = stored
 * unquantised (or attribute absent). In pp_draco_encode_desc: 0 = the default.
 * Joint indices and colours are integers and always stored exactly. */
typedef struct pp_mesh_quantization {
    uint8_t position_bits;
    uint8_t normal_bits;
    uint8_t uv_bits;
    uint8_t weight_bits;
} pp_mesh_quantization;

typedef struct pp_mesh_record {
    const char *name;            /* parse: points into the section bytes; write: copied */
    uint32_t vertex_count;       /* vertices the blob decodes to */
    uint32_t index_count;        /* indices the blob decodes to, multiple of 3 */
    uint32_t joint_count;        /* skeleton joints that joint indices refer to; 0 = unskinned */
    uint32_t attributes;         /* PP_MESH_ATTR_* */
    int32_t texture;             /* texture index in the pack, -1 none */
    int32_t material;            /* material index in the pack, -1 none */
    int32_t rigid_joint;         /* unskinned mesh parented to this joint, -1 none */
    uint32_t lod_level;          /* 0 = full detail; higher = coarser (<= PP_MESH_MAX_LOD) */
    pp_mesh_quantization quantization;
    pp_vec3 bounds_min, bounds_max;  /* of the source positions (decoded ones are within half a
                                      * quantisation step of them) */
    const void *blob;            /* Draco bytes: parse points into the section; write copies */
    uint64_t blob_size;
    uint64_t blob_offset;        /* from the section start; filled by parse, ignored by write */
} pp_mesh_record;

typedef struct pp_mesh_section {
    const uint8_t *bytes;        /* borrowed */
    uint64_t size;
    uint32_t mesh_count;
} pp_mesh_section;

/* Validates everything (see above). PP_ERR_TRUNCATED when the bytes end early,
 * PP_ERR_VERSION for another section version, PP_ERR_CORRUPT for a bad field (the
 * message names the record, the field and the allowed range), PP_ERR_LIMIT for more
 * than PP_MESH_MAX_RECORDS records. On failure *out is zeroed. */
pp_result pp_mesh_section_parse(const void *bytes, uint64_t size, pp_mesh_section *out,
                                pp_diag *diag);
/* Record index of a parsed section (index < mesh_count, else PP_ERR_INVALID_ARGUMENT). */
pp_result pp_mesh_section_record(const pp_mesh_section *section, uint32_t index,
                                 pp_mesh_record *out);
/* Index of the record with this name and LOD level, -1 when absent. */
int32_t pp_mesh_section_find(const pp_mesh_section *section, const char *name, uint32_t lod_level);

/* Size in bytes of the section pp_mesh_section_write would produce (validates records). */
pp_result pp_mesh_section_measure(const pp_mesh_record *records, uint32_t count, uint64_t *out_size,
                                  pp_diag *diag);
/* Writes the section (deterministic: same records, same bytes; padding is zero).
 * Checks every record first and writes nothing unless all are valid and the section
 * fits in capacity (PP_ERR_LIMIT otherwise). */
pp_result pp_mesh_section_write(const pp_mesh_record *records, uint32_t count, void *out,
                                uint64_t capacity, uint64_t *out_size, pp_diag *diag);

/* Checks a decoded or imported mesh: counts, indices < vertex_count, finite positions,
 * normals, uvs and weights, joints < joint_count when joints are present (joint_count 0
 * skips that check), weights >= 0 summing to 1 within weight_tolerance (<= 0: not
 * checked). PP_OK or PP_ERR_CORRUPT naming the mesh, vertex and attribute. */
pp_result pp_mesh_validate(const pp_mesh *mesh, uint32_t joint_count, float weight_tolerance,
                           pp_diag *diag);
/* Axis-aligned bounds of the positions (zero vectors for an empty mesh). */
void pp_mesh_bounds(const pp_mesh *mesh, pp_vec3 *out_min, pp_vec3 *out_max);
/* PP_MESH_ATTR_* flags of the arrays a mesh has. */
uint32_t pp_mesh_attributes(const pp_mesh *mesh);

#ifdef __cplusplus
}
#endif
#endif
