/* pp_mesh.c: the pack's MESH section (records + Draco blobs, never decoded here) and
 * checks on decoded meshes. Byte layout: schemas/pack.md (MESH). */
#include "pp_mesh.h"

#include <math.h>
#include <string.h>

/* Record field offsets (see schemas/pack.md (MESH)). */
enum {
    R_NAME_OFFSET = 0,
    R_NAME_LENGTH = 4,
    R_VERTEX_COUNT = 8,
    R_INDEX_COUNT = 12,
    R_JOINT_COUNT = 16,
    R_ATTRIBUTES = 20,
    R_TEXTURE = 24,
    R_MATERIAL = 28,
    R_RIGID_JOINT = 32,
    R_LOD_LEVEL = 36,
    R_POSITION_BITS = 37,
    R_NORMAL_BITS = 38,
    R_UV_BITS = 39,
    R_WEIGHT_BITS = 40,
    R_RESERVED0 = 41,  /* 3 bytes */
    R_BOUNDS_MIN = 44,
    R_BOUNDS_MAX = 56,
    R_RESERVED1 = 68,  /* u32 */
    R_BLOB_OFFSET = 72,
    R_BLOB_SIZE = 80,
    R_RESERVED2 = 88   /* 2 x u32 */
};

#define BLOB_ALIGN 8u

static int32_t rd_i32(const uint8_t *p) {
    uint32_t u = pp_rd_u32le(p);
    int32_t i;
    memcpy(&i, &u, sizeof i);
    return i;
}
static float rd_f32(const uint8_t *p) {
    uint32_t u = pp_rd_u32le(p);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}
static void wr_i32(uint8_t *p, int32_t v) {
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    pp_wr_u32le(p, u);
}
static void wr_f32(uint8_t *p, float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    pp_wr_u32le(p, u);
}


/* Field checks shared by parse and write. idx names the record in messages. */
static pp_result check_fields(const pp_mesh_record *r, uint32_t idx, const char *name_for_msg,
                              pp_diag *diag) {
    const char *nm = name_for_msg ? name_for_msg : "?";
    if (r->vertex_count == 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): vertex_count is 0", idx, nm);
    if (r->index_count < 3 || r->index_count % 3 != 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): index_count %u is not a positive multiple of 3",
                           idx, nm, r->index_count);
    if (r->attributes & ~(uint32_t)PP_MESH_ATTR_ALL_)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): unknown attribute flags 0x%x", idx, nm,
                           r->attributes & ~(uint32_t)PP_MESH_ATTR_ALL_);
    if (r->joint_count > PP_MESH_MAX_JOINTS)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): joint_count %u exceeds %u", idx, nm,
                           r->joint_count, PP_MESH_MAX_JOINTS);
    if ((r->attributes & PP_MESH_ATTR_SKIN) && r->joint_count == 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): skinned mesh with joint_count 0", idx, nm);
    if (r->texture < -1 || r->material < -1 || r->rigid_joint < -1)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): texture/material/rigid_joint below -1", idx, nm);
    if (r->rigid_joint >= 0) {
        if (r->attributes & PP_MESH_ATTR_SKIN)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u ('%s'): skinned mesh also names rigid_joint %d",
                               idx, nm, r->rigid_joint);
        if ((uint32_t)r->rigid_joint >= r->joint_count)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u ('%s'): rigid_joint %d out of range (joint_count %u)",
                               idx, nm, r->rigid_joint, r->joint_count);
    }
    if (r->lod_level > PP_MESH_MAX_LOD)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): lod_level %u exceeds %u", idx, nm,
                           r->lod_level, PP_MESH_MAX_LOD);
    const pp_mesh_quantization *q = &r->quantization;
    if (q->position_bits > PP_MESH_MAX_QUANT_BITS || q->normal_bits > PP_MESH_MAX_QUANT_BITS ||
        q->uv_bits > PP_MESH_MAX_QUANT_BITS || q->weight_bits > PP_MESH_MAX_QUANT_BITS)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): quantisation bits above %u", idx, nm,
                           PP_MESH_MAX_QUANT_BITS);
    if ((q->normal_bits && !(r->attributes & PP_MESH_ATTR_NORMALS)) ||
        (q->uv_bits && !(r->attributes & PP_MESH_ATTR_UVS)) ||
        (q->weight_bits && !(r->attributes & PP_MESH_ATTR_SKIN)))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): quantisation given for an absent attribute",
                           idx, nm);
    const float lo[3] = {r->bounds_min.x, r->bounds_min.y, r->bounds_min.z};
    const float hi[3] = {r->bounds_max.x, r->bounds_max.y, r->bounds_max.z};
    for (int k = 0; k < 3; ++k) {
        if (!isfinite(lo[k]) || !isfinite(hi[k]))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u ('%s'): bounds are not finite", idx, nm);
        if (lo[k] > hi[k])
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u ('%s'): bounds_min.%c %g > bounds_max.%c %g", idx,
                               nm, "xyz"[k], (double)lo[k], "xyz"[k], (double)hi[k]);
    }
    if (r->blob_size == 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record %u ('%s'): empty Draco blob", idx, nm);
    return PP_OK;
}

static pp_result check_unique(const pp_mesh_record *recs, uint32_t i, pp_diag *diag) {
    for (uint32_t j = 0; j < i; ++j)
        if (recs[j].lod_level == recs[i].lod_level && strcmp(recs[j].name, recs[i].name) == 0)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: records %u and %u both named '%s' at LOD %u", j, i,
                               recs[i].name, recs[i].lod_level);
    return PP_OK;
}

/* Decodes record i (bounds of offsets are checked by the caller). */
static void read_record(const uint8_t *base, uint64_t size, const uint8_t *rp, pp_mesh_record *r) {
    memset(r, 0, sizeof *r);
    r->name = (const char *)base + pp_rd_u32le(rp + R_NAME_OFFSET);
    r->vertex_count = pp_rd_u32le(rp + R_VERTEX_COUNT);
    r->index_count = pp_rd_u32le(rp + R_INDEX_COUNT);
    r->joint_count = pp_rd_u32le(rp + R_JOINT_COUNT);
    r->attributes = pp_rd_u32le(rp + R_ATTRIBUTES);
    r->texture = rd_i32(rp + R_TEXTURE);
    r->material = rd_i32(rp + R_MATERIAL);
    r->rigid_joint = rd_i32(rp + R_RIGID_JOINT);
    r->lod_level = rp[R_LOD_LEVEL];
    r->quantization.position_bits = rp[R_POSITION_BITS];
    r->quantization.normal_bits = rp[R_NORMAL_BITS];
    r->quantization.uv_bits = rp[R_UV_BITS];
    r->quantization.weight_bits = rp[R_WEIGHT_BITS];
    r->bounds_min = pp_v3(rd_f32(rp + R_BOUNDS_MIN), rd_f32(rp + R_BOUNDS_MIN + 4), rd_f32(rp + R_BOUNDS_MIN + 8));
    r->bounds_max = pp_v3(rd_f32(rp + R_BOUNDS_MAX), rd_f32(rp + R_BOUNDS_MAX + 4), rd_f32(rp + R_BOUNDS_MAX + 8));
    r->blob_offset = pp_rd_u64le(rp + R_BLOB_OFFSET);
    r->blob_size = pp_rd_u64le(rp + R_BLOB_SIZE);
    /* No pointer is formed from an offset before it is known to be inside the bytes. */
    r->blob = r->blob_offset <= size ? base + r->blob_offset : NULL;
}

pp_result pp_mesh_section_parse(const void *bytes, uint64_t size, pp_mesh_section *out,
                                pp_diag *diag) {
    memset(out, 0, sizeof *out);
    if (!bytes && size != 0)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "MESH section: NULL bytes");
    const uint8_t *b = (const uint8_t *)bytes;
    if (size < PP_MESH_SECTION_HEADER_SIZE)
        return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                           "MESH section: %llu bytes, shorter than its %u-byte header",
                           (unsigned long long)size, PP_MESH_SECTION_HEADER_SIZE);
    uint32_t version = pp_rd_u32le(b), count = pp_rd_u32le(b + 4), rec_size = pp_rd_u32le(b + 8),
             reserved = pp_rd_u32le(b + 12);
    if (version != PP_MESH_SECTION_VERSION)
        return pp_diag_set(diag, PP_ERR_VERSION, NULL, 0, 0,
                           "MESH section version %u, runtime expects %u: re-bake", version,
                           PP_MESH_SECTION_VERSION);
    if (rec_size != PP_MESH_RECORD_SIZE)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "MESH section: record size %u, expected %u", rec_size, PP_MESH_RECORD_SIZE);
    if (reserved != 0)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "MESH section: reserved header field is %u, expected 0",
                           reserved);
    if (count > PP_MESH_MAX_RECORDS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "MESH section: %u meshes, at most %u", count,
                           PP_MESH_MAX_RECORDS);
    /* count <= 4096, so this cannot overflow. */
    const uint64_t data_start = PP_MESH_SECTION_HEADER_SIZE + (uint64_t)count * PP_MESH_RECORD_SIZE;
    if (data_start > size)
        return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                           "MESH section: %u records need %llu bytes, section has %llu", count,
                           (unsigned long long)data_start, (unsigned long long)size);
    for (uint32_t i = 0; i < count; ++i) {
        const uint8_t *rp = b + PP_MESH_SECTION_HEADER_SIZE + (uint64_t)i * PP_MESH_RECORD_SIZE;
        uint32_t name_off = pp_rd_u32le(rp + R_NAME_OFFSET), name_len = pp_rd_u32le(rp + R_NAME_LENGTH);
        if (name_len == 0 || name_len > PP_MESH_MAX_NAME)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u: name length %u not in 1..%u", i, name_len,
                               PP_MESH_MAX_NAME);
        /* name bytes plus NUL must lie in the data area: [data_start, size). */
        if (name_off < data_start)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u: name offset %u points into the header/records "
                               "(data starts at %llu)",
                               i, name_off, (unsigned long long)data_start);
        if (name_off >= size || (uint64_t)name_len + 1 > size - name_off)
            return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                               "MESH section: record %u: name at offset %u (+%u) outside the data area "
                               "[%llu, %llu)",
                               i, name_off, name_len + 1, (unsigned long long)data_start,
                               (unsigned long long)size);
        const char *nm = (const char *)b + name_off;
        if (nm[name_len] != '\0' || memchr(nm, '\0', name_len) != NULL)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u: name is not a %u-byte NUL-terminated string", i,
                               name_len);
        if (rp[R_RESERVED0] || rp[R_RESERVED0 + 1] || rp[R_RESERVED0 + 2] || pp_rd_u32le(rp + R_RESERVED1) ||
            pp_rd_u32le(rp + R_RESERVED2) || pp_rd_u32le(rp + R_RESERVED2 + 4))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u ('%s'): reserved bytes are not zero", i, nm);
        pp_mesh_record r;
        read_record(b, size, rp, &r);
        pp_result res = check_fields(&r, i, nm, diag);
        if (res != PP_OK) return res;
        if (r.blob_offset < data_start)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "MESH section: record %u ('%s'): Draco blob offset %llu points into the "
                               "header/records (data starts at %llu)",
                               i, nm, (unsigned long long)r.blob_offset, (unsigned long long)data_start);
        if (r.blob_offset > size || r.blob_size > size - r.blob_offset)
            return pp_diag_set(diag, PP_ERR_TRUNCATED, NULL, 0, 0,
                               "MESH section: record %u ('%s'): Draco blob [offset %llu, size %llu] outside "
                               "the data area [%llu, %llu)",
                               i, nm, (unsigned long long)r.blob_offset, (unsigned long long)r.blob_size,
                               (unsigned long long)data_start, (unsigned long long)size);
        /* A name inside a blob means the offsets are scrambled. */
        for (uint32_t j = 0; j <= i; ++j) {
            const uint8_t *rq = b + PP_MESH_SECTION_HEADER_SIZE + (uint64_t)j * PP_MESH_RECORD_SIZE;
            uint64_t o2 = pp_rd_u64le(rq + R_BLOB_OFFSET), s2 = pp_rd_u64le(rq + R_BLOB_SIZE);
            uint64_t n2 = pp_rd_u32le(rq + R_NAME_OFFSET), l2 = (uint64_t)pp_rd_u32le(rq + R_NAME_LENGTH) + 1;
            /* blob i vs blob j (j < i), name i vs blob j, name j vs blob i */
            if (j < i && r.blob_offset < o2 + s2 && o2 < r.blob_offset + r.blob_size)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "MESH section: Draco blobs of records %u and %u overlap", j, i);
            if (j < i && name_off < o2 + s2 && o2 < (uint64_t)name_off + name_len + 1)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "MESH section: name of record %u overlaps the blob of record %u", i, j);
            if (n2 < r.blob_offset + r.blob_size && r.blob_offset < n2 + l2)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "MESH section: name of record %u overlaps the blob of record %u", j, i);
        }
    }
    /* Names unique per LOD (records are valid now, names are terminated). */
    for (uint32_t i = 1; i < count; ++i) {
        pp_mesh_record ri;
        read_record(b, size, b + PP_MESH_SECTION_HEADER_SIZE + (uint64_t)i * PP_MESH_RECORD_SIZE, &ri);
        for (uint32_t j = 0; j < i; ++j) {
            pp_mesh_record rj;
            read_record(b, size, b + PP_MESH_SECTION_HEADER_SIZE + (uint64_t)j * PP_MESH_RECORD_SIZE, &rj);
            if (ri.lod_level == rj.lod_level && strcmp(ri.name, rj.name) == 0)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "MESH section: records %u and %u both named '%s' at LOD %u", j, i,
                                   ri.name, ri.lod_level);
        }
    }
    out->bytes = b;
    out->size = size;
    out->mesh_count = count;
    return PP_OK;
}

pp_result pp_mesh_section_record(const pp_mesh_section *section, uint32_t index,
                                 pp_mesh_record *out) {
    if (!section || !section->bytes || index >= section->mesh_count) {
        if (out) memset(out, 0, sizeof *out);
        return PP_ERR_INVALID_ARGUMENT;
    }
    const uint8_t *rp = section->bytes + PP_MESH_SECTION_HEADER_SIZE + (uint64_t)index * PP_MESH_RECORD_SIZE;
    read_record(section->bytes, section->size, rp, out);
    return PP_OK;
}

int32_t pp_mesh_section_find(const pp_mesh_section *section, const char *name, uint32_t lod_level) {
    if (!section || !section->bytes || !name) return -1;
    for (uint32_t i = 0; i < section->mesh_count; ++i) {
        pp_mesh_record r;
        pp_mesh_section_record(section, i, &r);
        if (r.lod_level == lod_level && strcmp(r.name, name) == 0) return (int32_t)i;
    }
    return -1;
}

/* Validates all records for writing and computes the layout. */
static pp_result layout(const pp_mesh_record *records, uint32_t count, uint64_t *out_names_start,
                        uint64_t *out_blobs_start, uint64_t *out_size, pp_diag *diag) {
    if (count > PP_MESH_MAX_RECORDS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "MESH section: %u meshes, at most %u", count,
                           PP_MESH_MAX_RECORDS);
    if (count && !records)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "MESH section: NULL records");
    uint64_t names = 0, blobs = 0;
    for (uint32_t i = 0; i < count; ++i) {
        const pp_mesh_record *r = &records[i];
        if (!r->name || !r->name[0])
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "MESH section: record %u has no name", i);
        size_t len = strlen(r->name);
        if (len > PP_MESH_MAX_NAME)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "MESH section: record %u: name '%.40s...' longer than %u bytes", i, r->name,
                               PP_MESH_MAX_NAME);
        if (!r->blob)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                               "MESH section: record %u ('%s') has no Draco blob", i, r->name);
        /* A bad record handed to the writer is the caller's bad input: same message,
         * PP_ERR_INVALID_ARGUMENT. */
        if (check_fields(r, i, r->name, diag) != PP_OK || check_unique(records, i, diag) != PP_OK) {
            if (diag) diag->code = PP_ERR_INVALID_ARGUMENT;
            return PP_ERR_INVALID_ARGUMENT;
        }
        names += len + 1;
        if (r->blob_size > UINT64_MAX / 2 - blobs)
            return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "MESH section: blobs too large");
        /* Blobs start 8-aligned; nothing follows the last one, so any truncation
         * of a written section cuts into a blob and is detected. */
        blobs = (i + 1 < count) ? pp_align_up64(blobs + r->blob_size, BLOB_ALIGN) : blobs + r->blob_size;
    }
    uint64_t names_start = PP_MESH_SECTION_HEADER_SIZE + (uint64_t)count * PP_MESH_RECORD_SIZE;
    uint64_t blobs_start = pp_align_up64(names_start + names, BLOB_ALIGN);
    *out_names_start = names_start;
    *out_blobs_start = blobs_start;
    *out_size = blobs_start + blobs;
    return PP_OK;
}

pp_result pp_mesh_section_measure(const pp_mesh_record *records, uint32_t count, uint64_t *out_size,
                                  pp_diag *diag) {
    uint64_t ns, bs;
    *out_size = 0;
    return layout(records, count, &ns, &bs, out_size, diag);
}

pp_result pp_mesh_section_write(const pp_mesh_record *records, uint32_t count, void *out,
                                uint64_t capacity, uint64_t *out_size, pp_diag *diag) {
    uint64_t names_start, blobs_start, size;
    if (out_size) *out_size = 0;
    pp_result res = layout(records, count, &names_start, &blobs_start, &size, diag);
    if (res != PP_OK) return res;
    if (!out || size > capacity)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0,
                           "MESH section: needs %llu bytes, buffer holds %llu", (unsigned long long)size,
                           (unsigned long long)capacity);
    uint8_t *b = (uint8_t *)out;
    memset(b, 0, (size_t)size);
    pp_wr_u32le(b, PP_MESH_SECTION_VERSION);
    pp_wr_u32le(b + 4, count);
    pp_wr_u32le(b + 8, PP_MESH_RECORD_SIZE);
    uint64_t name_at = names_start, blob_at = blobs_start;
    for (uint32_t i = 0; i < count; ++i) {
        const pp_mesh_record *r = &records[i];
        uint8_t *rp = b + PP_MESH_SECTION_HEADER_SIZE + (uint64_t)i * PP_MESH_RECORD_SIZE;
        size_t len = strlen(r->name);
        memcpy(b + name_at, r->name, len + 1);
        pp_wr_u32le(rp + R_NAME_OFFSET, (uint32_t)name_at);
        pp_wr_u32le(rp + R_NAME_LENGTH, (uint32_t)len);
        name_at += len + 1;
        pp_wr_u32le(rp + R_VERTEX_COUNT, r->vertex_count);
        pp_wr_u32le(rp + R_INDEX_COUNT, r->index_count);
        pp_wr_u32le(rp + R_JOINT_COUNT, r->joint_count);
        pp_wr_u32le(rp + R_ATTRIBUTES, r->attributes);
        wr_i32(rp + R_TEXTURE, r->texture);
        wr_i32(rp + R_MATERIAL, r->material);
        wr_i32(rp + R_RIGID_JOINT, r->rigid_joint);
        rp[R_LOD_LEVEL] = (uint8_t)r->lod_level;
        rp[R_POSITION_BITS] = r->quantization.position_bits;
        rp[R_NORMAL_BITS] = r->quantization.normal_bits;
        rp[R_UV_BITS] = r->quantization.uv_bits;
        rp[R_WEIGHT_BITS] = r->quantization.weight_bits;
        wr_f32(rp + R_BOUNDS_MIN, r->bounds_min.x);
        wr_f32(rp + R_BOUNDS_MIN + 4, r->bounds_min.y);
        wr_f32(rp + R_BOUNDS_MIN + 8, r->bounds_min.z);
        wr_f32(rp + R_BOUNDS_MAX, r->bounds_max.x);
        wr_f32(rp + R_BOUNDS_MAX + 4, r->bounds_max.y);
        wr_f32(rp + R_BOUNDS_MAX + 8, r->bounds_max.z);
        pp_wr_u64le(rp + R_BLOB_OFFSET, blob_at);
        pp_wr_u64le(rp + R_BLOB_SIZE, r->blob_size);
        memcpy(b + blob_at, r->blob, (size_t)r->blob_size);
        blob_at = pp_align_up64(blob_at + r->blob_size, BLOB_ALIGN);
    }
    if (out_size) *out_size = size;
    return PP_OK;
}

uint32_t pp_mesh_attributes(const pp_mesh *mesh) {
    uint32_t a = 0;
    if (mesh->normals) a |= PP_MESH_ATTR_NORMALS;
    if (mesh->uvs) a |= PP_MESH_ATTR_UVS;
    if (mesh->joints && mesh->weights) a |= PP_MESH_ATTR_SKIN;
    if (mesh->colors) a |= PP_MESH_ATTR_COLORS;
    return a;
}

void pp_mesh_bounds(const pp_mesh *mesh, pp_vec3 *out_min, pp_vec3 *out_max) {
    pp_vec3 lo = pp_v3(0, 0, 0), hi = pp_v3(0, 0, 0);
    if (mesh->vertex_count && mesh->positions) {
        lo = hi = pp_v3(mesh->positions[0], mesh->positions[1], mesh->positions[2]);
        for (uint32_t v = 1; v < mesh->vertex_count; ++v) {
            const float *p = mesh->positions + (size_t)v * 3;
            lo = pp_v3(fminf(lo.x, p[0]), fminf(lo.y, p[1]), fminf(lo.z, p[2]));
            hi = pp_v3(fmaxf(hi.x, p[0]), fmaxf(hi.y, p[1]), fmaxf(hi.z, p[2]));
        }
    }
    *out_min = lo;
    *out_max = hi;
}

static bool all_finite(const float *v, size_t n, size_t *bad) {
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(v[i])) {
            *bad = i;
            return false;
        }
    return true;
}

pp_result pp_mesh_validate(const pp_mesh *mesh, uint32_t joint_count, float weight_tolerance,
                           pp_diag *diag) {
    const char *nm = mesh->name ? mesh->name : "(unnamed)";
    if (mesh->vertex_count == 0 || !mesh->positions)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "mesh '%s': no vertices", nm);
    if (mesh->index_count == 0 || mesh->index_count % 3 != 0 || !mesh->indices)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "mesh '%s': index_count %u is not a positive multiple of 3", nm, mesh->index_count);
    if ((mesh->joints == NULL) != (mesh->weights == NULL))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "mesh '%s': joints and weights must be both present or both absent", nm);
    for (uint32_t i = 0; i < mesh->index_count; ++i)
        if (mesh->indices[i] >= mesh->vertex_count)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "mesh '%s': index %u is %u, vertex_count is %u", nm, i, mesh->indices[i],
                               mesh->vertex_count);
    const size_t n = mesh->vertex_count;
    size_t bad = 0;
    if (!all_finite(mesh->positions, n * 3, &bad))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "mesh '%s': vertex %zu: position is not finite",
                           nm, bad / 3);
    if (mesh->normals && !all_finite(mesh->normals, n * 3, &bad))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "mesh '%s': vertex %zu: normal is not finite", nm,
                           bad / 3);
    if (mesh->uvs && !all_finite(mesh->uvs, n * 2, &bad))
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "mesh '%s': vertex %zu: uv is not finite", nm,
                           bad / 2);
    if (mesh->weights) {
        for (size_t v = 0; v < n; ++v) {
            const float *w = mesh->weights + v * 4;
            const uint16_t *j = mesh->joints + v * 4;
            double sum = 0.0;
            for (int k = 0; k < 4; ++k) {
                if (!isfinite(w[k]) || w[k] < 0.0f)
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "mesh '%s': vertex %zu: weight %d is %g (must be finite, >= 0)", nm, v,
                                       k, (double)w[k]);
                if (joint_count && j[k] >= joint_count)
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "mesh '%s': vertex %zu: joint %u out of range (skeleton has %u joints)",
                                       nm, v, (unsigned)j[k], joint_count);
                sum += w[k];
            }
            if (weight_tolerance > 0.0f && fabs(sum - 1.0) > weight_tolerance)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                   "mesh '%s': vertex %zu: skinning weights sum to %.9g, not 1", nm, v, sum);
        }
    }
    return PP_OK;
}
