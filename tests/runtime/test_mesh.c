/* test_mesh.c: the MESH section (write, parse, every truncation and bad field) and
 * pp_mesh_validate. Pure C: no Draco (the blobs here are opaque bytes). */
#include "pp_mesh.h"
#include "pp_test.h"

#include <stdlib.h>
#include <string.h>

/* Little-endian field access for corrupting written sections. */
static void put_u32(uint8_t *p, uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = (uint8_t)(v >> (8 * i));
}
static void put_u64(uint8_t *p, uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = (uint8_t)(v >> (8 * i));
}
static uint32_t get_u32(const uint8_t *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static uint64_t get_u64(const uint8_t *p) { return (uint64_t)get_u32(p) | ((uint64_t)get_u32(p + 4) << 32); }

/* Record i starts here in a written section. */
static uint8_t *rec_at(uint8_t *b, uint32_t i) { return b + PP_MESH_SECTION_HEADER_SIZE + i * PP_MESH_RECORD_SIZE; }

enum { N_RECS = 3 };
static uint8_t blob_a[37], blob_b[120], blob_c[5];

static void make_records(pp_mesh_record r[N_RECS]) {
    for (size_t i = 0; i < sizeof blob_a; ++i) blob_a[i] = (uint8_t)(i * 7 + 1);
    for (size_t i = 0; i < sizeof blob_b; ++i) blob_b[i] = (uint8_t)(i * 13 + 5);
    for (size_t i = 0; i < sizeof blob_c; ++i) blob_c[i] = (uint8_t)(200 + i);
    memset(r, 0, sizeof(pp_mesh_record) * N_RECS);
    r[0] = (pp_mesh_record){.name = "knight", .vertex_count = 1234, .index_count = 3000, .joint_count = 24,
                            .attributes = PP_MESH_ATTR_NORMALS | PP_MESH_ATTR_UVS | PP_MESH_ATTR_SKIN,
                            .texture = 0, .material = 2, .rigid_joint = -1, .lod_level = 0,
                            .quantization = {14, 10, 12, 10},
                            .bounds_min = {-0.5f, 0.0f, -0.25f}, .bounds_max = {0.5f, 1.8f, 0.25f},
                            .blob = blob_a, .blob_size = sizeof blob_a};
    r[1] = (pp_mesh_record){.name = "snowball", .vertex_count = 386, .index_count = 2304, .joint_count = 0,
                            .attributes = PP_MESH_ATTR_NORMALS | PP_MESH_ATTR_UVS, .texture = -1,
                            .material = -1, .rigid_joint = -1, .lod_level = 0,
                            .quantization = {16, 10, 12, 0},
                            .bounds_min = {-1, -1, -1}, .bounds_max = {1, 1, 1},
                            .blob = blob_b, .blob_size = sizeof blob_b};
    r[2] = (pp_mesh_record){.name = "snowball", .vertex_count = 98, .index_count = 576, .joint_count = 24,
                            .attributes = 0, .texture = -1, .material = -1, .rigid_joint = 3, .lod_level = 1,
                            .quantization = {11, 0, 0, 0},
                            .bounds_min = {-1, -1, -1}, .bounds_max = {1, 1, 1},
                            .blob = blob_c, .blob_size = sizeof blob_c};
}

static uint8_t *write_section(const pp_mesh_record *r, uint32_t n, uint64_t *size) {
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_mesh_section_measure(r, n, size, &d), PP_OK);
    uint8_t *buf = malloc((size_t)*size);
    uint64_t written = 0;
    PP_CHECK_EQ_INT(pp_mesh_section_write(r, n, buf, *size, &written, &d), PP_OK);
    PP_CHECK_EQ_INT(written, *size);
    return buf;
}

static void same_record(const pp_mesh_record *a, const pp_mesh_record *b) {
    PP_CHECK(strcmp(a->name, b->name) == 0);
    PP_CHECK_EQ_INT(a->vertex_count, b->vertex_count);
    PP_CHECK_EQ_INT(a->index_count, b->index_count);
    PP_CHECK_EQ_INT(a->joint_count, b->joint_count);
    PP_CHECK_EQ_INT(a->attributes, b->attributes);
    PP_CHECK_EQ_INT(a->texture, b->texture);
    PP_CHECK_EQ_INT(a->material, b->material);
    PP_CHECK_EQ_INT(a->rigid_joint, b->rigid_joint);
    PP_CHECK_EQ_INT(a->lod_level, b->lod_level);
    PP_CHECK(memcmp(&a->quantization, &b->quantization, sizeof a->quantization) == 0);
    PP_CHECK(memcmp(&a->bounds_min, &b->bounds_min, sizeof(pp_vec3)) == 0);
    PP_CHECK(memcmp(&a->bounds_max, &b->bounds_max, sizeof(pp_vec3)) == 0);
    PP_CHECK_EQ_INT(a->blob_size, b->blob_size);
    PP_CHECK(memcmp(a->blob, b->blob, (size_t)a->blob_size) == 0);
}

static void test_roundtrip(void) {
    pp_mesh_record r[N_RECS];
    make_records(r);
    uint64_t size = 0;
    uint8_t *buf = write_section(r, N_RECS, &size);
    pp_mesh_section sec;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_mesh_section_parse(buf, size, &sec, &d), PP_OK);
    PP_CHECK_EQ_INT(sec.mesh_count, N_RECS);
    for (uint32_t i = 0; i < N_RECS; ++i) {
        pp_mesh_record got;
        PP_CHECK_EQ_INT(pp_mesh_section_record(&sec, i, &got), PP_OK);
        same_record(&r[i], &got);
        /* Zero-copy: the blob and name point into the section bytes, blobs 8-aligned. */
        PP_CHECK((const uint8_t *)got.blob >= buf && (const uint8_t *)got.blob + got.blob_size <= buf + size);
        PP_CHECK(got.blob_offset % 8 == 0);
        PP_CHECK((const uint8_t *)got.name > buf && (const uint8_t *)got.name < buf + size);
    }
    pp_mesh_record none;
    PP_CHECK_EQ_INT(pp_mesh_section_record(&sec, N_RECS, &none), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(pp_mesh_section_find(&sec, "knight", 0), 0);
    PP_CHECK_EQ_INT(pp_mesh_section_find(&sec, "snowball", 0), 1);
    PP_CHECK_EQ_INT(pp_mesh_section_find(&sec, "snowball", 1), 2);
    PP_CHECK_EQ_INT(pp_mesh_section_find(&sec, "snowball", 2), -1);
    PP_CHECK_EQ_INT(pp_mesh_section_find(&sec, "knigh", 0), -1);

    /* Deterministic: the same records give the same bytes. */
    uint64_t size2 = 0;
    uint8_t *buf2 = write_section(r, N_RECS, &size2);
    PP_CHECK(size == size2 && memcmp(buf, buf2, (size_t)size) == 0);
    free(buf2);
    free(buf);

    /* An empty section is valid. */
    uint64_t esize = 0;
    uint8_t *ebuf = write_section(NULL, 0, &esize);
    PP_CHECK_EQ_INT(esize, PP_MESH_SECTION_HEADER_SIZE);
    PP_CHECK_EQ_INT(pp_mesh_section_parse(ebuf, esize, &sec, &d), PP_OK);
    PP_CHECK_EQ_INT(sec.mesh_count, 0);
    free(ebuf);
}

static void test_every_truncation(void) {
    pp_mesh_record r[N_RECS];
    make_records(r);
    uint64_t size = 0;
    uint8_t *buf = write_section(r, N_RECS, &size);
    int rejected = 0;
    for (uint64_t n = 0; n < size; ++n) {
        /* A fresh copy of exactly n bytes, so ASan sees any read past the end. */
        uint8_t *cut = malloc(n ? (size_t)n : 1);
        memcpy(cut, buf, (size_t)n);
        pp_mesh_section sec;
        pp_diag d = {0};
        pp_result res = pp_mesh_section_parse(cut, n, &sec, &d);
        PP_CHECK_MSG(res == PP_ERR_TRUNCATED, "truncated to %llu of %llu bytes: %s (%s)",
                     (unsigned long long)n, (unsigned long long)size, pp_result_name(res), d.message);
        PP_CHECK(sec.mesh_count == 0 && sec.bytes == NULL);
        PP_CHECK(d.message[0] != '\0');
        rejected += res != PP_OK;
        free(cut);
    }
    PP_CHECK_EQ_INT(rejected, size);
    free(buf);
}

typedef void (*mutate_fn)(uint8_t *b, uint64_t size);

static void expect_rejected(const char *what, mutate_fn fn, pp_result expected) {
    pp_mesh_record r[N_RECS];
    make_records(r);
    uint64_t size = 0;
    uint8_t *buf = write_section(r, N_RECS, &size);
    fn(buf, size);
    pp_mesh_section sec;
    pp_diag d = {0};
    pp_result res = pp_mesh_section_parse(buf, size, &sec, &d);
    PP_CHECK_MSG(res == expected, "%s: got %s, expected %s (%s)", what, pp_result_name(res),
                 pp_result_name(expected), d.message);
    PP_CHECK_MSG(strstr(d.message, "MESH section") != NULL, "%s: message '%s' does not name the section", what,
                 d.message);
    free(buf);
}

static void m_version(uint8_t *b, uint64_t s) { (void)s; put_u32(b, 2); }
static void m_record_size(uint8_t *b, uint64_t s) { (void)s; put_u32(b + 8, 64); }
static void m_header_reserved(uint8_t *b, uint64_t s) { (void)s; put_u32(b + 12, 1); }
static void m_count_big(uint8_t *b, uint64_t s) { (void)s; put_u32(b + 4, 0xFFFFFFFFu); }
static void m_count_past(uint8_t *b, uint64_t s) { (void)s; put_u32(b + 4, 1000); }
static void m_name_in_header(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 1) + 0, 4); }
static void m_name_past_end(uint8_t *b, uint64_t s) { put_u32(rec_at(b, 1) + 0, (uint32_t)s); }
static void m_name_huge(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 1) + 0, 0xFFFFFFF0u); }
static void m_name_len0(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 4, 0); }
static void m_name_len_long(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 4, 1000); }
static void m_name_unterminated(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 4, 3); }
static void m_name_into_blob(uint8_t *b, uint64_t s) {
    (void)s; /* record 0's name moved into record 1's blob (whose bytes happen to end in 0 somewhere) */
    uint8_t *r1 = rec_at(b, 1);
    uint64_t off = get_u64(r1 + 72);
    b[off + 4] = 0;
    put_u32(rec_at(b, 0) + 0, (uint32_t)off);
    put_u32(rec_at(b, 0) + 4, 4);
}
static void m_blob_into_records(uint8_t *b, uint64_t s) { (void)s; put_u64(rec_at(b, 2) + 72, 20); }
static void m_blob_past_end(uint8_t *b, uint64_t s) { put_u64(rec_at(b, 2) + 72, s - 2); }
static void m_blob_offset_huge(uint8_t *b, uint64_t s) { (void)s; put_u64(rec_at(b, 0) + 72, UINT64_MAX - 3); }
static void m_blob_size_huge(uint8_t *b, uint64_t s) { (void)s; put_u64(rec_at(b, 0) + 80, UINT64_MAX); }
static void m_blob_size0(uint8_t *b, uint64_t s) { (void)s; put_u64(rec_at(b, 0) + 80, 0); }
static void m_blob_overlap(uint8_t *b, uint64_t s) {
    (void)s;
    put_u64(rec_at(b, 2) + 72, get_u64(rec_at(b, 1) + 72) + 8);
}
static void m_blob_over_name(uint8_t *b, uint64_t s) {
    (void)s;
    put_u64(rec_at(b, 2) + 72, get_u32(rec_at(b, 1) + 0));
}
static void m_vertex0(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 8, 0); }
static void m_index_not3(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 12, 3001); }
static void m_flags(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 20, 0x10); }
static void m_skin_no_joints(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 16, 0); }
static void m_texture(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 24, 0xFFFFFFFEu); }
static void m_rigid_range(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 2) + 32, 24); }
static void m_rigid_skinned(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 32, 1); }
static void m_lod(uint8_t *b, uint64_t s) { (void)s; rec_at(b, 0)[36] = 16; }
static void m_bits(uint8_t *b, uint64_t s) { (void)s; rec_at(b, 0)[37] = 31; }
static void m_bits_absent(uint8_t *b, uint64_t s) { (void)s; rec_at(b, 2)[38] = 10; }
static void m_reserved(uint8_t *b, uint64_t s) { (void)s; rec_at(b, 1)[42] = 1; }
static void m_reserved2(uint8_t *b, uint64_t s) { (void)s; rec_at(b, 1)[90] = 1; }
static void m_bounds_nan(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 48, 0x7FC00000u); }
static void m_bounds_inf(uint8_t *b, uint64_t s) { (void)s; put_u32(rec_at(b, 0) + 60, 0x7F800000u); }
static void m_bounds_order(uint8_t *b, uint64_t s) {
    (void)s;
    float big = 5.0f;
    uint32_t u;
    memcpy(&u, &big, 4);
    put_u32(rec_at(b, 0) + 44, u); /* min.x = 5 > max.x = 0.5 */
}
static void m_duplicate(uint8_t *b, uint64_t s) { (void)s; rec_at(b, 2)[36] = 0; }

static void test_bad_fields(void) {
    expect_rejected("version", m_version, PP_ERR_VERSION);
    expect_rejected("record size", m_record_size, PP_ERR_CORRUPT);
    expect_rejected("header reserved", m_header_reserved, PP_ERR_CORRUPT);
    expect_rejected("count 2^32-1", m_count_big, PP_ERR_LIMIT);
    expect_rejected("count past end", m_count_past, PP_ERR_TRUNCATED);
    expect_rejected("name in header", m_name_in_header, PP_ERR_CORRUPT);
    expect_rejected("name past end", m_name_past_end, PP_ERR_TRUNCATED);
    expect_rejected("name offset huge", m_name_huge, PP_ERR_TRUNCATED);
    expect_rejected("name length 0", m_name_len0, PP_ERR_CORRUPT);
    expect_rejected("name length 1000", m_name_len_long, PP_ERR_CORRUPT);
    expect_rejected("name unterminated", m_name_unterminated, PP_ERR_CORRUPT);
    expect_rejected("name inside a blob", m_name_into_blob, PP_ERR_CORRUPT);
    expect_rejected("blob over records", m_blob_into_records, PP_ERR_CORRUPT);
    expect_rejected("blob past end", m_blob_past_end, PP_ERR_TRUNCATED);
    expect_rejected("blob offset huge", m_blob_offset_huge, PP_ERR_TRUNCATED);
    expect_rejected("blob size huge", m_blob_size_huge, PP_ERR_TRUNCATED);
    expect_rejected("blob size 0", m_blob_size0, PP_ERR_CORRUPT);
    expect_rejected("blobs overlap", m_blob_overlap, PP_ERR_CORRUPT);
    expect_rejected("blob over a name", m_blob_over_name, PP_ERR_CORRUPT);
    expect_rejected("vertex_count 0", m_vertex0, PP_ERR_CORRUPT);
    expect_rejected("index_count 3001", m_index_not3, PP_ERR_CORRUPT);
    expect_rejected("unknown flags", m_flags, PP_ERR_CORRUPT);
    expect_rejected("skin without joints", m_skin_no_joints, PP_ERR_CORRUPT);
    expect_rejected("texture -2", m_texture, PP_ERR_CORRUPT);
    expect_rejected("rigid joint out of range", m_rigid_range, PP_ERR_CORRUPT);
    expect_rejected("rigid joint on skinned", m_rigid_skinned, PP_ERR_CORRUPT);
    expect_rejected("lod 16", m_lod, PP_ERR_CORRUPT);
    expect_rejected("31 bits", m_bits, PP_ERR_CORRUPT);
    expect_rejected("bits for absent normals", m_bits_absent, PP_ERR_CORRUPT);
    expect_rejected("reserved bytes", m_reserved, PP_ERR_CORRUPT);
    expect_rejected("reserved tail", m_reserved2, PP_ERR_CORRUPT);
    expect_rejected("NaN bounds", m_bounds_nan, PP_ERR_CORRUPT);
    expect_rejected("Inf bounds", m_bounds_inf, PP_ERR_CORRUPT);
    expect_rejected("min > max", m_bounds_order, PP_ERR_CORRUPT);
    expect_rejected("duplicate name+lod", m_duplicate, PP_ERR_CORRUPT);
}

/* Every single-byte change of header and records either parses into a section whose
 * records all lie inside the bytes, or is rejected; never a crash (run under ASan). */
static void test_byte_flips(void) {
    pp_mesh_record r[N_RECS];
    make_records(r);
    uint64_t size = 0;
    uint8_t *buf = write_section(r, N_RECS, &size);
    uint8_t *work = malloc((size_t)size);
    const uint64_t meta = PP_MESH_SECTION_HEADER_SIZE + N_RECS * PP_MESH_RECORD_SIZE;
    const uint8_t values[] = {0x00, 0x01, 0x7F, 0x80, 0xFF};
    int accepted = 0, rejected = 0;
    for (uint64_t at = 0; at < meta; ++at) {
        for (size_t v = 0; v < sizeof values; ++v) {
            memcpy(work, buf, (size_t)size);
            if (work[at] == values[v]) continue;
            work[at] = values[v];
            pp_mesh_section sec;
            pp_diag d = {0};
            if (pp_mesh_section_parse(work, size, &sec, &d) == PP_OK) {
                ++accepted;
                for (uint32_t i = 0; i < sec.mesh_count; ++i) {
                    pp_mesh_record g;
                    pp_mesh_section_record(&sec, i, &g);
                    PP_CHECK((const uint8_t *)g.blob >= work + meta &&
                             g.blob_offset + g.blob_size <= size);
                    PP_CHECK(strlen(g.name) >= 1);
                }
            } else {
                ++rejected;
                PP_CHECK(d.code != PP_OK && d.message[0]);
            }
        }
    }
    /* Sanity: most corruptions of metadata must be caught, some (e.g. a texture index)
     * are legitimately accepted. */
    PP_CHECK(rejected > accepted);
    PP_CHECK(accepted > 0);
    free(work);
    free(buf);
}

static void test_writer_rejects(void) {
    pp_mesh_record r[N_RECS];
    make_records(r);
    uint64_t size = 0;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_mesh_section_measure(r, N_RECS, &size, &d), PP_OK);
    uint8_t *buf = malloc((size_t)size);
    memset(buf, 0xAB, (size_t)size);
    uint64_t written = 99;
    /* Too small a buffer: nothing written. */
    PP_CHECK_EQ_INT(pp_mesh_section_write(r, N_RECS, buf, size - 1, &written, &d), PP_ERR_LIMIT);
    PP_CHECK_EQ_INT(written, 0);
    PP_CHECK(buf[0] == 0xAB && buf[size - 1] == 0xAB);
    /* Invalid records: nothing written, message names the record. */
    pp_mesh_record bad[N_RECS];
    memcpy(bad, r, sizeof bad);
    bad[1].index_count = 10;
    PP_CHECK_EQ_INT(pp_mesh_section_write(bad, N_RECS, buf, size, &written, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(strstr(d.message, "record 1") != NULL);
    PP_CHECK(buf[0] == 0xAB);
    memcpy(bad, r, sizeof bad);
    bad[2].lod_level = 0; /* duplicate of record 1 */
    PP_CHECK_EQ_INT(pp_mesh_section_write(bad, N_RECS, buf, size, &written, &d), PP_ERR_INVALID_ARGUMENT);
    memcpy(bad, r, sizeof bad);
    bad[0].bounds_max.y = NAN;
    PP_CHECK_EQ_INT(pp_mesh_section_write(bad, N_RECS, buf, size, &written, &d), PP_ERR_INVALID_ARGUMENT);
    memcpy(bad, r, sizeof bad);
    bad[0].name = "";
    PP_CHECK_EQ_INT(pp_mesh_section_measure(bad, N_RECS, &size, &d), PP_ERR_INVALID_ARGUMENT);
    memcpy(bad, r, sizeof bad);
    bad[0].blob = NULL;
    PP_CHECK_EQ_INT(pp_mesh_section_measure(bad, N_RECS, &size, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(buf[0] == 0xAB);
    free(buf);
}

static void test_validate(void) {
    float pos[4 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    uint16_t joints[4 * 4] = {0, 1, 0, 0, 1, 2, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0};
    float weights[4 * 4] = {0.5f, 0.5f, 0, 0, 0.25f, 0.75f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    pp_mesh m = {.name = "quad", .vertex_count = 4, .index_count = 6, .positions = pos, .joints = joints,
                 .weights = weights, .indices = idx, .texture = -1, .rigid_joint = -1};
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 1e-6f, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_mesh_attributes(&m), PP_MESH_ATTR_SKIN);
    pp_vec3 lo, hi;
    pp_mesh_bounds(&m, &lo, &hi);
    PP_CHECK(lo.x == 0 && lo.y == 0 && lo.z == 0 && hi.x == 1 && hi.y == 1 && hi.z == 1);

    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 3, 1e-6f, &d), PP_ERR_CORRUPT); /* joint 3 of 3 */
    PP_CHECK(strstr(d.message, "quad") && strstr(d.message, "vertex 3"));
    idx[4] = 4;
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 1e-6f, &d), PP_ERR_CORRUPT);
    idx[4] = 2;
    weights[5] = 0.7f;
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 1e-6f, &d), PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 0.0f, &d), PP_OK); /* sum not checked */
    weights[5] = 0.75f;
    pos[7] = NAN;
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 1e-6f, &d), PP_ERR_CORRUPT);
    PP_CHECK(strstr(d.message, "vertex 2") != NULL);
    pos[7] = 1;
    m.index_count = 5;
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 1e-6f, &d), PP_ERR_CORRUPT);
    m.index_count = 6;
    m.weights = NULL;
    PP_CHECK_EQ_INT(pp_mesh_validate(&m, 4, 1e-6f, &d), PP_ERR_CORRUPT); /* joints without weights */
}

int main(void) {
    PP_RUN(test_roundtrip);
    PP_RUN(test_every_truncation);
    PP_RUN(test_bad_fields);
    PP_RUN(test_byte_flips);
    PP_RUN(test_writer_rejects);
    PP_RUN(test_validate);
    return pp_test_finish();
}
