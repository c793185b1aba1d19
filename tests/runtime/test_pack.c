/* test_pack.c: the pack writer and loader (format v1, and v2's compact clips, CLPQ).
 *
 * Round trip field by field; determinism; every header field and table field corrupted
 * in turn; truncation at every byte; every byte flipped; content errors (NaN, parents,
 * indices) through the writer and through patched bytes with fixed checksums; a failing
 * allocator walking every error path without leaks; the committed golden v1 pack; atomic
 * writes that leave the old file intact.
 */
#define _POSIX_C_SOURCE 200809L

#include "fixtures.h"
#include "pp_crc32c.h"
#include "pp_pack.h"
#include "pp_pack_write.h"
#include "pp_test.h"
#include "../golden/pack_v1_gen.h"

#include <dirent.h>
#include <stdio.h>
#include <math.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/time.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- helpers ---- */
static uint32_t get32(const uint8_t *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static uint64_t get64(const uint8_t *p) { uint64_t v; memcpy(&v, p, 8); return v; }
static void put32(uint8_t *p, uint32_t v) { memcpy(p, &v, 4); }
static void put64(uint8_t *p, uint64_t v) { memcpy(p, &v, 8); }

/* A 64-byte aligned private copy of bytes (plus room to grow by `extra`). */
static uint8_t *copy_bytes(const void *bytes, size_t size, size_t extra) {
    size_t n = (size + extra + 63) & ~(size_t)63;
    uint8_t *p = (uint8_t *)aligned_alloc(64, n ? n : 64);
    memset(p, 0, n ? n : 64);
    memcpy(p, bytes, size);
    return p;
}

static pp_result load_bytes(const uint8_t *b, size_t n, pp_diag *diag) {
    pp_pack *pk = NULL;
    pp_result r = pp_pack_load_memory(b, n, NULL, &pk, diag);
    if ((r == PP_OK) != (pk != NULL)) pp_test_fail_(__FILE__, __LINE__, "out_pack inconsistent with result");
    pp_pack_destroy(pk);
    return r;
}

/* Recomputes every section checksum and the table checksum (for content-level tests). */
static void fix_crcs(uint8_t *b) {
    uint32_t count = get32(b + 32);
    for (uint32_t i = 0; i < count; ++i) {
        uint8_t *e = b + 64 + 32 * i;
        put32(e + 24, pp_crc32c(b + get64(e + 8), (size_t)get64(e + 16)));
    }
    put32(b + 40, pp_crc32c(b + 64, 32u * count));
}

/* Offset of the first section of a type (0 if none). */
static size_t section_offset(const uint8_t *b, uint32_t type, size_t *out_size) {
    uint32_t count = get32(b + 32);
    for (uint32_t i = 0; i < count; ++i) {
        const uint8_t *e = b + 64 + 32 * i;
        if (get32(e) == type) {
            if (out_size) *out_size = (size_t)get64(e + 16);
            return (size_t)get64(e + 8);
        }
    }
    return 0;
}

static uint8_t *golden_bytes(size_t *out_size) {
    pp_pack_writer *w = NULL;
    pp_diag diag = {0};
    if (golden_pack_v1_writer(NULL, &w, &diag) != PP_OK) {
        pp_test_fail_(__FILE__, __LINE__, "golden writer: %s", diag.message);
        return NULL;
    }
    const void *bytes = NULL;
    size_t size = 0;
    pp_result r = pp_pack_writer_finish(w, &bytes, &size, &diag);
    PP_CHECK_MSG(r == PP_OK, "finish: %s", diag.message);
    uint8_t *copy = r == PP_OK ? copy_bytes(bytes, size, 64) : NULL;
    pp_pack_writer_destroy(w);
    *out_size = size;
    return copy;
}

static int temp_dir(char *out, size_t n) {
    snprintf(out, n, "%s/test-tmp", PP_BINARY_DIR);
    mkdir(out, 0755);
    snprintf(out, n, "%s/test-tmp/pack-XXXXXX", PP_BINARY_DIR);
    return mkdtemp(out) != NULL;
}

static int count_dir_entries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) ++n;
    closedir(d);
    return n;
}

static uint8_t *read_file(const char *path, size_t *out_size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *p = (uint8_t *)aligned_alloc(64, ((size_t)n + 64) & ~(size_t)63);
    size_t got = fread(p, 1, (size_t)n, f);
    fclose(f);
    *out_size = got;
    return p;
}

/* ---- counting / failing allocator ---- */
typedef struct counting {
    long calls, live, fail_at; /* fail_at < 0: never */
} counting;
static void *count_alloc(size_t size, size_t align, void *user) {
    counting *c = (counting *)user;
    if (c->fail_at >= 0 && c->calls++ == c->fail_at) return NULL;
    if (align < sizeof(void *)) align = sizeof(void *);
    void *p = aligned_alloc(align, (size + align - 1) & ~(align - 1));
    if (p) c->live++;
    return p;
}
static void count_free(void *p, void *user) {
    counting *c = (counting *)user;
    if (p) c->live--;
    free(p);
}

/* ---- tests ---- */
static void check_clip_equal(const pp_clip *a, const pp_clip *b, uint32_t joints) {
    PP_CHECK(strcmp(a->name, b->name) == 0);
    PP_CHECK(a->duration == b->duration);
    PP_CHECK_EQ_INT(a->frame_count, b->frame_count);
    PP_CHECK_EQ_INT(a->joint_count, b->joint_count);
    PP_CHECK_EQ_INT(a->flags, b->flags);
    PP_CHECK_EQ_INT(a->root_joint, b->root_joint);
    PP_CHECK(a->sync_phase == b->sync_phase);
    PP_CHECK(a->speed == b->speed);
    PP_CHECK(memcmp(a->frames, b->frames, sizeof(pp_transform) * a->frame_count * joints) == 0);
    PP_CHECK((a->root_motion == NULL) == (b->root_motion == NULL));
    if (a->root_motion && b->root_motion)
        PP_CHECK(memcmp(a->root_motion, b->root_motion, sizeof(pp_root_sample) * a->frame_count) == 0);
    PP_CHECK_EQ_INT(a->contact_count, b->contact_count);
    if (a->contact_count && b->contacts)
        PP_CHECK(memcmp(a->contacts, b->contacts, sizeof(pp_contact) * a->contact_count) == 0);
}

static void test_round_trip_fixture(void) {
    pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41, .root_motion = 1, .seed = 3});
    PP_CHECK(f != NULL);
    if (!f) return;
    pp_diag diag = {0};
    pp_pack_writer *w = NULL;
    PP_CHECK(pp_pack_writer_create(NULL, &w, &diag) == PP_OK);
    PP_CHECK_MSG(pp_pack_writer_set_skeleton(w, &f->skeleton, &diag) == PP_OK, "%s", diag.message);
    for (uint32_t c = 0; c < f->clip_count; ++c) {
        uint32_t idx = 99;
        PP_CHECK_MSG(pp_pack_writer_add_clip(w, &f->clips[c], &idx, &diag) == PP_OK, "%s", diag.message);
        PP_CHECK_EQ_INT(idx, c);
    }
    static const float pts[10] = {0, 1, 0.5f, 1, 1, 1, 0, 0, 0.5f, 0};
    static const uint32_t clips[5] = {0, 1, 2, 3, 4};
    static const uint32_t tris[9] = {3, 4, 0, 4, 1, 0, 4, 2, 1};
    pp_blendspace bs = {"locomotion", 2, 5, pts, clips, 3, tris};
    PP_CHECK_MSG(pp_pack_writer_add_blendspace(w, &bs, NULL, &diag) == PP_OK, "%s", diag.message);
    static const uint8_t raw[100] = {7, 7, 7};
    PP_CHECK(pp_pack_writer_add_section(w, PP_SECTION_LOOKUP, raw, sizeof raw, 0x10000u, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_add_section(w, PP_SECTION_BORDER, NULL, 0, 0, &diag) == PP_OK);
    uint32_t s_off = 0, s_off2 = 1;
    PP_CHECK(pp_pack_writer_add_string(w, "custom string", &s_off, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_add_string(w, "custom string", &s_off2, &diag) == PP_OK);
    PP_CHECK_EQ_INT(s_off, s_off2);
    const void *bytes = NULL;
    size_t size = 0;
    PP_CHECK_MSG(pp_pack_writer_finish(w, &bytes, &size, &diag) == PP_OK, "%s", diag.message);
    PP_CHECK(((uintptr_t)bytes & 63u) == 0);
    if (!bytes) goto done;

    pp_pack *pk = NULL;
    PP_CHECK_MSG(pp_pack_load_memory(bytes, size, NULL, &pk, &diag) == PP_OK, "%s", diag.message);
    if (!pk) goto done;
    const pp_skeleton *sk = pp_pack_skeleton(pk);
    PP_CHECK_EQ_INT(sk->joint_count, f->skeleton.joint_count);
    for (uint32_t j = 0; j < sk->joint_count; ++j) {
        PP_CHECK_EQ_INT(sk->parents[j], f->skeleton.parents[j]);
        PP_CHECK(strcmp(sk->joint_names[j], f->skeleton.joint_names[j]) == 0);
    }
    PP_CHECK(memcmp(sk->rest, f->skeleton.rest, sizeof(pp_transform) * sk->joint_count) == 0);
    PP_CHECK((sk->inverse_bind != NULL) == (f->skeleton.inverse_bind != NULL));
    if (sk->inverse_bind && f->skeleton.inverse_bind)
        PP_CHECK(memcmp(sk->inverse_bind, f->skeleton.inverse_bind, sizeof(pp_mat4) * sk->joint_count) == 0);
    /* zero-copy: the views point into the caller's bytes */
    PP_CHECK((const uint8_t *)sk->rest > (const uint8_t *)bytes &&
             (const uint8_t *)sk->rest < (const uint8_t *)bytes + size);
    PP_CHECK_EQ_INT(pp_pack_clip_count(pk), f->clip_count);
    for (uint32_t c = 0; c < f->clip_count; ++c) check_clip_equal(pp_pack_clip(pk, c), &f->clips[c], sk->joint_count);
    PP_CHECK(pp_pack_clip(pk, f->clip_count) == NULL);
    PP_CHECK_EQ_INT(pp_pack_find_clip(pk, f->clips[2].name), 2);
    PP_CHECK_EQ_INT(pp_pack_find_clip(pk, "no such clip"), -1);
    PP_CHECK_EQ_INT(pp_pack_blendspace_count(pk), 1);
    const pp_blendspace *lb = pp_pack_blendspace(pk, 0);
    PP_CHECK(lb && strcmp(lb->name, "locomotion") == 0 && lb->dim == 2 && lb->point_count == 5 &&
             lb->simplex_count == 3);
    if (lb) {
        PP_CHECK(memcmp(lb->points, pts, sizeof pts) == 0);
        PP_CHECK(memcmp(lb->clips, clips, sizeof clips) == 0);
        PP_CHECK(memcmp(lb->simplices, tris, sizeof tris) == 0);
    }
    PP_CHECK_EQ_INT(pp_pack_find_blendspace(pk, "locomotion"), 0);
    PP_CHECK(pp_pack_blendspace(pk, 1) == NULL);
    PP_CHECK_EQ_INT(pp_pack_section_count(pk), 6);
    uint64_t rs = 0;
    const uint8_t *look = (const uint8_t *)pp_pack_section(pk, PP_SECTION_LOOKUP, &rs);
    PP_CHECK(look && rs == sizeof raw && memcmp(look, raw, sizeof raw) == 0);
    PP_CHECK(pp_pack_section(pk, PP_SECTION_BORDER, &rs) != NULL && rs == 0);
    PP_CHECK(pp_pack_section(pk, PP_SECTION_MESH, &rs) == NULL && rs == 0);
    const pp_pack_section_info *si = pp_pack_section_info_at(pk, 4);
    PP_CHECK(si && si->type == PP_SECTION_LOOKUP && si->flags == 0x10000u && si->offset % 64 == 0 &&
             si->checksum == pp_crc32c(raw, sizeof raw));
    PP_CHECK(pp_pack_section_info_at(pk, 6) == NULL);
    PP_CHECK(pp_pack_string(pk, s_off) && strcmp(pp_pack_string(pk, s_off), "custom string") == 0);
    PP_CHECK(pp_pack_string(pk, 0xFFFFFFu) == NULL);
    char tn[5];
    PP_CHECK(strcmp(pp_section_type_name(PP_SECTION_CLIPS, tn), "CLIP") == 0);
    PP_CHECK(strcmp(pp_section_type_name(0x01414141u, tn), "AAA?") == 0);
    pp_pack_destroy(pk);
done:
    pp_pack_writer_destroy(w);
    pp_fixture_destroy(f);
}

static void test_deterministic(void) {
    size_t a_size = 0, b_size = 0;
    uint8_t *a = golden_bytes(&a_size), *b = golden_bytes(&b_size);
    PP_CHECK(a && b && a_size == b_size && memcmp(a, b, a_size) == 0);
    /* finishing twice from one writer gives the same bytes too */
    pp_pack_writer *w = NULL;
    pp_diag diag = {0};
    PP_CHECK(golden_pack_v1_writer(NULL, &w, &diag) == PP_OK);
    const void *p1, *p2;
    size_t n1, n2;
    PP_CHECK(pp_pack_writer_finish(w, &p1, &n1, &diag) == PP_OK);
    uint8_t *c1 = copy_bytes(p1, n1, 0);
    PP_CHECK(pp_pack_writer_finish(w, &p2, &n2, &diag) == PP_OK);
    PP_CHECK(n1 == n2 && memcmp(c1, p2, n1) == 0 && n1 == a_size && memcmp(c1, a, n1) == 0);
    free(c1);
    pp_pack_writer_destroy(w);
    free(a);
    free(b);
}

typedef struct field_case {
    const char *what;
    size_t offset, width; /* width 4 or 8, or 1 for a single byte */
    uint64_t value;
    pp_result expect;
} field_case;

static void test_header_fields(void) {
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    if (!g) return;
    const field_case cases[] = {
        {"magic byte 0", 0, 1, 'Q', PP_ERR_BAD_MAGIC},
        {"magic byte 3", 3, 1, 'X', PP_ERR_BAD_MAGIC},
        {"magic CR (text-mode copy)", 4, 1, 0x0A, PP_ERR_BAD_MAGIC},
        {"magic byte 7", 7, 1, 0x0D, PP_ERR_BAD_MAGIC},
        {"version 3", 8, 4, 3, PP_ERR_VERSION},
        {"version 0", 8, 4, 0, PP_ERR_VERSION},
        {"version 2 (a format-1 pack is a valid format 2)", 8, 4, 2, PP_OK},
        {"version 0", 8, 4, 0, PP_ERR_VERSION},
        {"endian tag swapped", 12, 4, 0x0D0C0B0Au, PP_ERR_ENDIAN},
        {"endian tag garbage", 12, 4, 0x12345678u, PP_ERR_ENDIAN},
        {"check float 370.25", 16, 4, 0x43B92000u, PP_ERR_ENDIAN},
        {"check float NaN", 16, 4, 0x7FC00000u, PP_ERR_ENDIAN},
        {"header size 128", 20, 4, 128, PP_ERR_CORRUPT},
        {"header size 0", 20, 4, 0, PP_ERR_CORRUPT},
        {"total size + 1", 24, 8, n + 1, PP_ERR_TRUNCATED},
        {"total size huge", 24, 8, UINT64_MAX, PP_ERR_TRUNCATED},
        {"total size - 1", 24, 8, n - 1, PP_ERR_CORRUPT},
        {"section count 0", 32, 4, 0, PP_ERR_CORRUPT},
        {"section count 257", 32, 4, 257, PP_ERR_CORRUPT},
        {"section count 5", 32, 4, 5, PP_ERR_CHECKSUM},
        {"section count huge", 32, 4, 0xFFFFFFFFu, PP_ERR_CORRUPT},
        {"table offset 128", 36, 4, 128, PP_ERR_CORRUPT},
        {"table checksum", 40, 4, 0xDEADBEEFu, PP_ERR_CHECKSUM},
        {"header flags", 44, 4, 1, PP_ERR_UNSUPPORTED},
        {"reserved 48", 48, 1, 1, PP_ERR_CORRUPT},
        {"reserved 63", 63, 1, 0x80, PP_ERR_CORRUPT},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const field_case *fc = &cases[i];
        uint8_t *b = copy_bytes(g, n, 0);
        if (fc->width == 1) b[fc->offset] = (uint8_t)fc->value;
        else if (fc->width == 4) put32(b + fc->offset, (uint32_t)fc->value);
        else put64(b + fc->offset, fc->value);
        pp_diag diag = {0};
        pp_result r = load_bytes(b, n, &diag);
        PP_CHECK_MSG(r == fc->expect, "%s: got %s, expected %s (%s)", fc->what, pp_result_name(r),
                     pp_result_name(fc->expect), diag.message);
        PP_CHECK_MSG(r == PP_OK || diag.code == r, "%s: diag.code not set", fc->what);
        PP_CHECK_MSG(r == PP_OK || diag.message[0] != '\0', "%s: no message", fc->what);
        free(b);
    }
    /* the messages users see */
    uint8_t *b = copy_bytes(g, n, 0);
    put32(b + 8, 3);
    pp_diag diag = {0};
    load_bytes(b, n, &diag);
    PP_CHECK_MSG(strstr(diag.message, "pack format 3, runtime expects 1..2: re-bake") != NULL, "%s", diag.message);
    memcpy(b, g, n);
    b[5] = 0x0D; /* "\r\r" as a text-mode conversion could make it */
    load_bytes(b, n, &diag);
    PP_CHECK_MSG(strstr(diag.message, "line endings") != NULL, "%s", diag.message);
    /* not a pack at all */
    static const char text[] = "hello, this is not a pack";
    memcpy(b, text, sizeof text);
    PP_CHECK(load_bytes(b, sizeof text, &diag) == PP_ERR_BAD_MAGIC);
    /* trailing bytes after total_size */
    memcpy(b, g, n);
    free(b);
    b = copy_bytes(g, n, 64);
    PP_CHECK(load_bytes(b, n + 1, &diag) == PP_ERR_CORRUPT);
    /* diag is optional */
    pp_pack *none = (pp_pack *)&diag;
    PP_CHECK(pp_pack_load_memory(g, n / 2, NULL, &none, NULL) == PP_ERR_TRUNCATED && none == NULL);
    PP_CHECK(pp_pack_load_memory(NULL, n, NULL, &none, NULL) == PP_ERR_INVALID_ARGUMENT);
    /* misaligned memory */
    memmove(b + 4, b, n);
    PP_CHECK(load_bytes(b + 4, n, &diag) == PP_ERR_INVALID_ARGUMENT);
    free(b);
    free(g);
}

/* Section table entries: each field corrupted, with the table checksum fixed so that the
 * field's own check is reached (the unfixed variants are caught by the table checksum). */
static void test_table_fields(void) {
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    if (!g) return;
    uint32_t count = get32(g + 32);
    PP_CHECK_EQ_INT(count, 6);
    typedef struct { const char *what; uint32_t entry, field, width; uint64_t value; pp_result expect; } tcase;
    const uint64_t skel_off = get64(g + 64 + 32 * 1 + 8);
    const tcase cases[] = {
        {"STRS type non-printable", 0, 0, 4, 0x00535254u, PP_ERR_CORRUPT},
        {"SKEL renamed to unknown: missing SKEL", 1, 0, 4, PP_FOURCC('X', 'K', 'E', 'L'), PP_ERR_CORRUPT},
        {"CLIP renamed to SKEL: duplicate", 2, 0, 4, PP_SECTION_SKELETON, PP_ERR_CORRUPT},
        {"SKEL reserved flag bit", 1, 4, 4, 2, PP_ERR_CORRUPT},
        {"SKEL offset misaligned", 1, 8, 8, skel_off + 8, PP_ERR_CORRUPT},
        {"SKEL offset into table", 1, 8, 8, 64, PP_ERR_CORRUPT},
        {"SKEL offset past the end", 1, 8, 8, 1u << 30, PP_ERR_CORRUPT},
        {"SKEL size past the end", 1, 16, 8, UINT64_MAX - 8, PP_ERR_CORRUPT},
        {"SKEL size overlaps next", 1, 16, 8, 4096, PP_ERR_CORRUPT},
        {"SKEL checksum", 1, 24, 4, 0x1234u, PP_ERR_CHECKSUM},
        {"SKEL reserved", 1, 28, 4, 1, PP_ERR_CORRUPT},
        {"unknown section marked required", 5, 4, 4, PP_PACK_SECTION_REQUIRED, PP_ERR_UNSUPPORTED},
        {"last section shorter than the file", 5, 16, 8, 4, PP_ERR_CORRUPT},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const tcase *tc = &cases[i];
        uint8_t *b = copy_bytes(g, n, 0);
        uint8_t *e = b + 64 + 32 * tc->entry + tc->field;
        if (tc->width == 4) put32(e, (uint32_t)tc->value);
        else put64(e, tc->value);
        pp_diag diag = {0};
        PP_CHECK(load_bytes(b, n, &diag) == PP_ERR_CHECKSUM); /* table checksum first */
        put32(b + 40, pp_crc32c(b + 64, 32u * count));
        pp_result r = load_bytes(b, n, &diag);
        PP_CHECK_MSG(r == tc->expect, "%s: got %s, expected %s (%s)", tc->what, pp_result_name(r),
                     pp_result_name(tc->expect), diag.message);
        free(b);
    }
    /* an unknown optional section is skipped: ZZTS loads (it is in the golden pack) */
    pp_diag diag = {0};
    PP_CHECK(load_bytes(g, n, &diag) == PP_OK);
    free(g);
}

static void test_truncation_every_byte(void) {
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    if (!g) return;
    int ok = 0, wrong = 0;
    for (size_t len = 0; len < n; ++len) {
        uint8_t *b = copy_bytes(g, len, 0);
        pp_diag diag = {0};
        pp_result r = load_bytes(b, len, &diag);
        if (r == PP_OK) ++ok;
        else if (r != PP_ERR_TRUNCATED) {
            ++wrong;
            if (wrong < 4) pp_test_fail_(__FILE__, __LINE__, "len %zu: %s (%s)", len, pp_result_name(r), diag.message);
        }
        free(b);
    }
    PP_CHECK_EQ_INT(ok, 0);
    PP_CHECK_EQ_INT(wrong, 0);
    free(g);
}

static void test_flip_every_byte(void) {
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    if (!g) return;
    uint8_t *b = copy_bytes(g, n, 0);
    int ok = 0, section_not_checksum = 0;
    uint32_t count = get32(g + 32);
    for (size_t i = 0; i < n; ++i) {
        b[i] ^= 0xA5u;
        pp_diag diag = {0};
        pp_result r = load_bytes(b, n, &diag);
        if (r == PP_OK) {
            ++ok;
            pp_test_fail_(__FILE__, __LINE__, "flip at %zu loaded", i);
        }
        /* inside a section: checksum mismatch naming the section */
        for (uint32_t s = 0; s < count; ++s) {
            size_t off = (size_t)get64(g + 64 + 32 * s + 8), sz = (size_t)get64(g + 64 + 32 * s + 16);
            if (i >= off && i < off + sz) {
                char tn[5], want[64];
                snprintf(want, sizeof want, "section %s: checksum mismatch", pp_section_type_name(get32(g + 64 + 32 * s), tn));
                if (r != PP_ERR_CHECKSUM || !strstr(diag.message, want)) ++section_not_checksum;
            }
        }
        b[i] = g[i];
    }
    PP_CHECK_EQ_INT(ok, 0);
    PP_CHECK_EQ_INT(section_not_checksum, 0);
    free(b);
    free(g);
}

/* Content errors with valid checksums: patched bytes, then fix_crcs. */
static void test_content_patched(void) {
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    if (!g) return;
    size_t strs_size = 0, skel_size = 0, clip_size = 0, bspc_size = 0;
    size_t strs = section_offset(g, PP_SECTION_STRINGS, &strs_size);
    size_t skel = section_offset(g, PP_SECTION_SKELETON, &skel_size);
    size_t clip = section_offset(g, PP_SECTION_CLIPS, &clip_size);
    size_t bspc = section_offset(g, PP_SECTION_BLENDSPACE, &bspc_size);
    PP_CHECK(strs && skel && clip && bspc);
    const size_t parents = skel + 16 + 16;         /* 4 joints: names 16 bytes -> parents at 32 */
    const size_t rest = parents + 16;              /* 8 bytes of parents padded to 16 */
    const size_t clip1 = clip + 16 + 64;           /* entry of "walk" */
    const size_t walk_frames = clip + (size_t)get64(g + clip1 + 32);
    const size_t bs1 = bspc + 16 + 32;             /* entry of "speed_height" */
    const size_t bs1_data = bspc + (size_t)get64(g + bs1 + 16);
    typedef struct { const char *what; size_t at; uint32_t value; pp_result expect; const char *msg; } pcase;
    const float nan = (float)NAN;
    uint32_t nan_bits, inf_bits, two_bits, half_bits, one_bits;
    memcpy(&nan_bits, &nan, 4);
    inf_bits = 0x7F800000u;
    two_bits = 0x40000000u;
    half_bits = 0x3F000000u;
    one_bits = 0x3F800000u;
    const pcase cases[] = {
        {"STRS not terminated", strs + strs_size - 1, 'x', PP_ERR_CORRUPT, "NUL-terminated"},
        {"STRS first byte", strs, 'x', PP_ERR_CORRUPT, "STRS"},
        {"joint name offset out of STRS", skel + 16, 0x7FFFFFFFu, PP_ERR_CORRUPT, "joint 0"},
        {"joint name empty", skel + 16 + 4, 0, PP_ERR_CORRUPT, "empty name"},
        {"joint names duplicate", skel + 16 + 4, get32(g + skel + 16), PP_ERR_CORRUPT, "used by joints"},
        {"joint count 0", skel, 0, PP_ERR_CORRUPT, "joint count"},
        {"joint count 5", skel, 5, PP_ERR_CORRUPT, "SKEL"},
        {"skeleton flags", skel + 4, 3, PP_ERR_CORRUPT, "flags"},
        {"parent after child", parents, 0x00020001u, PP_ERR_CORRUPT, "parent"},   /* joint 0 parent 1 */
        {"parent -2", parents, 0x0000FFFEu, PP_ERR_CORRUPT, "parent -2"},
        {"rest rotation NaN", rest + 40 + 4, nan_bits, PP_ERR_CORRUPT, "rest pose rotation is NaN"},
        {"rest rotation not unit", rest + 12, two_bits, PP_ERR_CORRUPT, "unit quaternion"},
        {"rest scale infinite", rest + 36, inf_bits, PP_ERR_CORRUPT, "scale is infinite"},
        {"clip count too large", clip, 1000, PP_ERR_CORRUPT, "CLIP"},
        {"clip name out of STRS", clip1, 0xFFFFFFF0u, PP_ERR_CORRUPT, "clip 1"},
        {"clip names duplicate", clip1, get32(g + clip + 16), PP_ERR_CORRUPT, "clip name 'idle'"},
        {"clip unknown flags", clip1 + 4, 8, PP_ERR_CORRUPT, "unknown flags"},
        {"clip duration NaN", clip1 + 8, nan_bits, PP_ERR_CORRUPT, "duration"},
        {"clip duration 0", clip1 + 8, 0, PP_ERR_CORRUPT, "duration"},
        {"clip frames 0", clip1 + 12, 0, PP_ERR_CORRUPT, "no frames"},
        {"clip frames huge", clip1 + 12, 0x7FFFFFFFu, PP_ERR_CORRUPT, "frames"},
        {"clip joint count", clip1 + 16, 3, PP_ERR_CORRUPT, "'walk': 3 joints, the skeleton has 4"},
        {"clip root joint", clip1 + 20, 4, PP_ERR_CORRUPT, "root joint"},
        {"clip sync phase 1", clip1 + 24, one_bits, PP_ERR_CORRUPT, "sync_phase"},
        {"clip speed -inf", clip1 + 28, 0xFF800000u, PP_ERR_CORRUPT, "speed"},
        {"clip frames misaligned", clip1 + 32, (uint32_t)get64(g + clip1 + 32) + 4, PP_ERR_CORRUPT, "frames"},
        {"clip frames over entries", clip1 + 32, 16, PP_ERR_CORRUPT, "frames"},
        {"clip root motion out", clip1 + 40, 0x7FFFFFF0u, PP_ERR_CORRUPT, "root motion"},
        {"clip root motion missing", clip1 + 40, 0, PP_ERR_CORRUPT, "no root motion track"},
        {"clip contacts offset 0", clip1 + 48, 0, PP_ERR_CORRUPT, "contact"},
        {"clip contacts count", clip1 + 56, 100000, PP_ERR_CORRUPT, "contacts"},
        {"clip reserved", clip1 + 60, 1, PP_ERR_CORRUPT, "reserved"},
        {"clip frame 2 joint 3 rotation NaN", walk_frames + (2 * 4 + 3) * 40, nan_bits, PP_ERR_CORRUPT,
         "clip 'walk': frame 2 joint 3 ('leg_r'): rotation is NaN"},
        {"clip translation inf", walk_frames + 16, inf_bits, PP_ERR_CORRUPT, "translation is infinite"},
        {"blend space count", bspc, 9, PP_ERR_CORRUPT, "BSPC"},
        {"blend space dim 4", bs1 + 4, 4, PP_ERR_CORRUPT, "dimension 4"},
        {"blend space points 0", bs1 + 8, 0, PP_ERR_CORRUPT, "points"},
        {"blend space points 65", bs1 + 8, 65, PP_ERR_CORRUPT, "points"},
        {"blend space simplices huge", bs1 + 12, 0x40000000u, PP_ERR_CORRUPT, "outside"},
        {"blend space data misaligned", bs1 + 16, (uint32_t)get64(g + bs1 + 16) + 4, PP_ERR_CORRUPT, "outside"},
        {"blend space flags", bs1 + 24, 1, PP_ERR_CORRUPT, "flags"},
        {"blend space point NaN", bs1_data + 4, nan_bits, PP_ERR_CORRUPT, "point 0 coordinate 1 is NaN"},
        {"blend space clip index", bs1_data + 6 * 4 + 8, 3, PP_ERR_CORRUPT, "uses clip 3, the pack has 3 clips"},
        {"blend space simplex index", bs1_data + 9 * 4, 3, PP_ERR_CORRUPT, "simplex 0 uses point 3"},
        {"blend space simplex repeats", bs1_data + 9 * 4, 1, PP_ERR_CORRUPT, "repeats point 1"},
        {"padding between sections", skel - 4, 1, PP_ERR_CORRUPT, "padding"},
        {"control: a legal change", walk_frames + 16, half_bits, PP_OK, ""},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const pcase *pc = &cases[i];
        uint8_t *b = copy_bytes(g, n, 0);
        put32(b + pc->at, pc->value);
        fix_crcs(b);
        pp_diag diag = {0};
        pp_result r = load_bytes(b, n, &diag);
        PP_CHECK_MSG(r == pc->expect, "%s: got %s, expected %s (%s)", pc->what, pp_result_name(r),
                     pp_result_name(pc->expect), diag.message);
        PP_CHECK_MSG(strstr(diag.message, pc->msg) != NULL, "%s: message '%s' lacks '%s'", pc->what, diag.message,
                     pc->msg);
        free(b);
    }
    free(g);
}

/* The writer refuses what the loader would refuse, with the loader's message. */
static void test_writer_validates(void) {
    pp_transform rest[3] = {pp_transform_identity(), pp_transform_identity(), pp_transform_identity()};
    const char *names[3] = {"a", "b", "c"};
    int16_t parents[3] = {-1, 0, 1};
    pp_skeleton sk = {3, parents, rest, NULL, names};
    pp_transform frames[6];
    for (int i = 0; i < 6; ++i) frames[i] = pp_transform_identity();
    pp_clip clip = {"walk", 1.0f, 2, 3, PP_CLIP_LOOP, 0, 0.0f, 1.0f, frames, NULL, 0, NULL};
    pp_diag diag = {0};
    const void *bytes;
    size_t size;
    pp_pack_writer *w = NULL;

    PP_CHECK(pp_pack_writer_create(NULL, &w, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_finish(w, &bytes, &size, &diag) == PP_ERR_INVALID_ARGUMENT); /* no skeleton */
    PP_CHECK(pp_pack_writer_set_skeleton(w, &sk, &diag) == PP_OK);
    frames[3].rotation.y = (float)NAN;
    PP_CHECK(pp_pack_writer_add_clip(w, &clip, NULL, &diag) == PP_OK); /* copied; checked at finish */
    frames[3].rotation.y = 0.0f;
    PP_CHECK(pp_pack_writer_finish(w, &bytes, &size, &diag) == PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(diag.message, "clip 'walk': frame 1 joint 0 ('a'): rotation is NaN") != NULL, "%s",
                 diag.message);
    pp_pack_writer_destroy(w);

    /* parent order */
    PP_CHECK(pp_pack_writer_create(NULL, &w, &diag) == PP_OK);
    parents[1] = 2;
    PP_CHECK(pp_pack_writer_set_skeleton(w, &sk, &diag) == PP_OK);
    parents[1] = 0;
    PP_CHECK(pp_pack_writer_finish(w, &bytes, &size, &diag) == PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(diag.message, "joint 'b' (1): parent 2") != NULL, "%s", diag.message);
    /* replacing the skeleton fixes it */
    PP_CHECK(pp_pack_writer_set_skeleton(w, &sk, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_finish(w, &bytes, &size, &diag) == PP_OK);
    /* blend space pointing at a missing clip */
    static const float pts[2] = {0, 1};
    static const uint32_t cl[2] = {0, 1}, sx[2] = {0, 1};
    pp_blendspace bs = {"speed", 1, 2, pts, cl, 1, sx};
    PP_CHECK(pp_pack_writer_add_clip(w, &clip, NULL, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_add_blendspace(w, &bs, NULL, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_finish(w, &bytes, &size, &diag) == PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(diag.message, "blend space 'speed': point 1 uses clip 1") != NULL, "%s", diag.message);
    /* structural refusals at add time */
    pp_clip bad = clip;
    bad.joint_count = 2;
    PP_CHECK(pp_pack_writer_add_clip(w, &bad, NULL, &diag) == PP_OK); /* joint mismatch: at finish */
    bad = clip;
    bad.frames = NULL;
    PP_CHECK(pp_pack_writer_add_clip(w, &bad, NULL, &diag) == PP_ERR_INVALID_ARGUMENT);
    bad = clip;
    bad.name = NULL;
    PP_CHECK(pp_pack_writer_add_clip(w, &bad, NULL, &diag) == PP_ERR_INVALID_ARGUMENT);
    pp_blendspace bbs = bs;
    bbs.dim = 0;
    PP_CHECK(pp_pack_writer_add_blendspace(w, &bbs, NULL, &diag) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_pack_writer_add_section(w, PP_SECTION_CLIPS, "x", 1, 0, &diag) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_pack_writer_add_section(w, 0x00000041u, "x", 1, 0, &diag) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_pack_writer_add_section(w, PP_SECTION_META, "x", 1, 2, &diag) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_pack_writer_add_section(w, PP_SECTION_META, NULL, 1, 0, &diag) == PP_ERR_INVALID_ARGUMENT);
    pp_skeleton bsk = sk;
    bsk.joint_count = PP_MAX_JOINTS + 1;
    PP_CHECK(pp_pack_writer_set_skeleton(w, &bsk, &diag) == PP_ERR_LIMIT);
    pp_pack_writer_destroy(w);
}

static void test_failing_allocator(void) {
    /* Writer + finish + load: fail the Nth allocation for every N until a run succeeds. */
    long n_needed = -1;
    for (long fail_at = 0; fail_at < 10000; ++fail_at) {
        counting c = {0, 0, fail_at};
        pp_allocator al = {count_alloc, count_free, &c};
        pp_pack_writer *w = NULL;
        pp_diag diag = {0};
        pp_result r = golden_pack_v1_writer(&al, &w, &diag);
        const void *bytes = NULL;
        size_t size = 0;
        pp_pack *pk = NULL;
        if (r == PP_OK) r = pp_pack_writer_finish(w, &bytes, &size, &diag);
        if (r == PP_OK) {
            pp_pack_desc d = {al, false};
            r = pp_pack_load_memory(bytes, size, &d, &pk, &diag);
        }
        PP_CHECK_MSG(r == PP_OK || r == PP_ERR_OUT_OF_MEMORY, "fail_at %ld: %s", fail_at, pp_result_name(r));
        PP_CHECK_MSG(r == PP_OK || diag.code == PP_ERR_OUT_OF_MEMORY, "fail_at %ld: diag", fail_at);
        pp_pack_destroy(pk);
        pp_pack_writer_destroy(w);
        PP_CHECK_MSG(c.live == 0, "fail_at %ld: %ld allocations leaked", fail_at, c.live);
        if (r == PP_OK) {
            n_needed = fail_at;
            break;
        }
    }
    PP_CHECK(n_needed > 5); /* the writer really allocates along the way */

    /* load_file: mmap and read paths */
    char dir[512], path[600];
    PP_CHECK(temp_dir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/g.pack", dir);
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    pp_diag diag = {0};
    PP_CHECK(g && pp_file_write_atomic(path, g, n, &diag) == PP_OK);
    for (int no_mmap = 0; no_mmap < 2; ++no_mmap) {
        int succeeded = 0;
        for (long fail_at = 0; fail_at < 4 && !succeeded; ++fail_at) {
            counting c = {0, 0, fail_at};
            pp_pack_desc d = {{count_alloc, count_free, &c}, no_mmap != 0};
            pp_pack *pk = NULL;
            pp_result r = pp_pack_load_file(path, &d, &pk, &diag);
            PP_CHECK(r == PP_OK || r == PP_ERR_OUT_OF_MEMORY);
            if (r == PP_OK) {
                succeeded = 1;
                PP_CHECK_EQ_INT(pp_pack_clip_count(pk), 3);
                PP_CHECK_EQ_INT(c.live, no_mmap ? 2 : 1); /* views (+ file bytes) */
            }
            pp_pack_destroy(pk);
            PP_CHECK_EQ_INT(c.live, 0);
        }
        PP_CHECK(succeeded);
    }
    unlink(path);
    rmdir(dir);
    free(g);
}

static void test_golden(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/tests/golden/pack_v1.pack", PP_SOURCE_DIR);
    size_t n = 0;
    uint8_t *file = read_file(path, &n);
    PP_CHECK_MSG(file != NULL, "missing committed golden pack %s", path);
    if (!file) return;
    /* regenerating gives the same bytes */
    size_t gn = 0;
    uint8_t *gen = golden_bytes(&gn);
    PP_CHECK_MSG(gen && gn == n && memcmp(gen, file, n) == 0,
                 "regenerated golden pack differs from %s: the writer changed format v1", path);
    free(gen);
    for (int no_mmap = 0; no_mmap < 2; ++no_mmap) {
        pp_pack_desc d = {{0}, no_mmap != 0};
        pp_pack *pk = NULL;
        pp_diag diag = {0};
        PP_CHECK_MSG(pp_pack_load_file(path, &d, &pk, &diag) == PP_OK, "%s", diag.message);
        if (!pk) continue;
        const pp_skeleton *sk = pp_pack_skeleton(pk);
        PP_CHECK_EQ_INT(sk->joint_count, 4);
        for (uint32_t j = 0; j < 4; ++j) {
            PP_CHECK(strcmp(sk->joint_names[j], golden_joint_names[j]) == 0);
            PP_CHECK_EQ_INT(sk->parents[j], golden_parents[j]);
        }
        PP_CHECK(sk->rest[1].rotation.w == 1.0f && sk->rest[2].rotation.x == 0.6f && sk->rest[2].rotation.w == 0.8f);
        PP_CHECK(sk->rest[2].translation.x == 0.125f && sk->rest[2].translation.y == -0.5f);
        PP_CHECK(sk->inverse_bind && sk->inverse_bind[3].m[13] == -1.5f && sk->inverse_bind[3].m[0] == 1.0f);
        PP_CHECK_EQ_INT(pp_pack_clip_count(pk), 3);
        const pp_clip *walk = pp_pack_clip(pk, (uint32_t)pp_pack_find_clip(pk, "walk"));
        PP_CHECK(walk != NULL);
        if (walk) {
            PP_CHECK(walk->duration == 1.25f && walk->frame_count == 5 && walk->joint_count == 4);
            PP_CHECK(walk->flags == (PP_CLIP_LOOP | PP_CLIP_ROOT_MOTION) && walk->root_joint == 1);
            PP_CHECK(walk->sync_phase == 0.25f && walk->speed == 1.5f);
            PP_CHECK(walk->root_motion && walk->root_motion[4].position.z == 1.875f && walk->root_motion[2].yaw == 0.125f);
            PP_CHECK(walk->contact_count == 2 && walk->contacts[0].joint == 2 && walk->contacts[0].start == 0.75f);
            PP_CHECK(walk->frames[2 * 4 + 0].translation.z == 0.25f);      /* root z = f/8 */
            PP_CHECK(walk->frames[1 * 4 + 1].rotation.y == 0.28f);         /* qa[(1+1)%4] */
            PP_CHECK(memcmp(&walk->frames[0], &walk->frames[4 * 4], 4 * sizeof(pp_transform)) == 0);
            PP_CHECK(walk->frames[3 * 4 + 2].scale.y == 1.25f);
        }
        const pp_clip *jump = pp_pack_clip(pk, 2);
        PP_CHECK(jump && strcmp(jump->name, "jump") == 0 && jump->flags == 0 && jump->root_motion == NULL &&
                 jump->contacts == NULL && jump->frame_count == 3 && jump->duration == 0.5f);
        PP_CHECK_EQ_INT(pp_pack_blendspace_count(pk), 2);
        const pp_blendspace *b2 = pp_pack_blendspace(pk, (uint32_t)pp_pack_find_blendspace(pk, "speed_height"));
        PP_CHECK(b2 && b2->dim == 2 && b2->point_count == 3 && b2->simplex_count == 1 && b2->points[4] == 0.5f &&
                 b2->clips[2] == 2 && b2->simplices[2] == 2);
        PP_CHECK_EQ_INT(pp_pack_section_count(pk), 6);
        uint64_t ms = 0;
        const char *meta = (const char *)pp_pack_section(pk, PP_SECTION_META, &ms);
        PP_CHECK(meta && ms > 10 && strncmp(meta, "golden pack v1", 14) == 0);
        const pp_pack_section_info *z = pp_pack_section_info_at(pk, 5);
        PP_CHECK(z && z->type == PP_FOURCC('Z', 'Z', 'T', 'S') && z->flags == 0x00050000u && z->size == 5);
        pp_pack_destroy(pk);
    }
    free(file);
}

static void test_atomic_write(void) {
    char dir[512], path[600], sub[600], missing[700];
    PP_CHECK(temp_dir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/puppet.pack", dir);
    size_t n = 0;
    uint8_t *g = golden_bytes(&n);
    if (!g) return;
    pp_diag diag = {0};
    static const char old[] = "the old pack";
    PP_CHECK(pp_file_write_atomic(path, old, sizeof old, &diag) == PP_OK);

    /* 1. a failing write (file size limit): the old file stays, no temp file remains */
    struct rlimit saved, lim;
    getrlimit(RLIMIT_FSIZE, &saved);
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
    lim = saved;
    lim.rlim_cur = 256;
    PP_CHECK(setrlimit(RLIMIT_FSIZE, &lim) == 0);
    pp_result r = pp_file_write_atomic(path, g, n, &diag);
    setrlimit(RLIMIT_FSIZE, &saved);
    signal(SIGXFSZ, prev);
    PP_CHECK_MSG(r == PP_ERR_IO, "write past RLIMIT_FSIZE: %s", pp_result_name(r));
    PP_CHECK_MSG(strstr(diag.message, "write failed") != NULL, "%s", diag.message);
    size_t got = 0;
    uint8_t *now = read_file(path, &got);
    PP_CHECK(now && got == sizeof old && memcmp(now, old, sizeof old) == 0);
    free(now);
    PP_CHECK_EQ_INT(count_dir_entries(dir), 1);

    /* 2. the target is a directory (issue 17: refused before any temp file, where it was
     * a failed rename), a FIFO or a symlink: refused, left as it was, nothing behind */
    snprintf(sub, sizeof sub, "%s/taken", dir);
    PP_CHECK(mkdir(sub, 0755) == 0);
    snprintf(missing, sizeof missing, "%s/keep", sub);
    PP_CHECK(pp_file_write_atomic(missing, old, sizeof old, &diag) == PP_OK);
    PP_CHECK(pp_file_write_atomic(sub, g, n, &diag) == PP_ERR_IO);
    PP_CHECK_MSG(strstr(diag.message, "the output is a directory, not a regular file") != NULL, "%s", diag.message);
    PP_CHECK_EQ_INT(count_dir_entries(dir), 2); /* puppet.pack + taken/ */
    PP_CHECK_EQ_INT(count_dir_entries(sub), 1);
    {
        char special[1200];
        snprintf(special, sizeof special, "%s/fifo", sub);
        PP_CHECK(mkfifo(special, 0644) == 0);
        PP_CHECK(pp_file_write_atomic(special, g, n, &diag) == PP_ERR_IO);
        PP_CHECK_MSG(strstr(diag.message, "the output is a FIFO") != NULL, "%s", diag.message);
        struct stat st;
        PP_CHECK(lstat(special, &st) == 0 && S_ISFIFO(st.st_mode));
        unlink(special);
        snprintf(special, sizeof special, "%s/link", sub);
        PP_CHECK(symlink("keep", special) == 0);
        PP_CHECK(pp_file_write_atomic(special, g, n, &diag) == PP_ERR_IO);
        PP_CHECK_MSG(strstr(diag.message, "the output is a symbolic link") != NULL, "%s", diag.message);
        PP_CHECK(lstat(special, &st) == 0 && S_ISLNK(st.st_mode));
        unlink(special);
        PP_CHECK(pp_file_write_atomic("/dev/null", g, n, &diag) == PP_ERR_IO);
        PP_CHECK_MSG(strstr(diag.message, "a character device") != NULL, "%s", diag.message);
        PP_CHECK(pp_file_write_atomic("", g, n, &diag) == PP_ERR_INVALID_ARGUMENT);
        PP_CHECK_MSG(strstr(diag.message, "the output path is empty") != NULL, "%s", diag.message);
        /* the same file as an input (another name for it, a hard link) */
        const char *inputs[2] = {NULL, missing};
        snprintf(special, sizeof special, "%s/hard", sub);
        PP_CHECK(link(missing, special) == 0);
        PP_CHECK(pp_file_check_output(special, inputs, 2, &diag) == PP_ERR_INVALID_ARGUMENT);
        PP_CHECK_MSG(strstr(diag.message, "the output is the input") != NULL, "%s", diag.message);
        PP_CHECK(pp_file_check_output(path, inputs, 2, &diag) == PP_OK);
        unlink(special);
        /* a temp file left by a killed write (our pattern, a minute old) goes with the next
         * write; a fresh one (a write in progress) and other names stay */
        char stale[1200], fresh[1200], other[1200];
        snprintf(stale, sizeof stale, "%s/.keep.tmp-Ab12Cd", sub);
        snprintf(fresh, sizeof fresh, "%s/.keep.tmp-Ef34Gh", sub);
        snprintf(other, sizeof other, "%s/.keep.tmp-toolong", sub);
        const char *made[3] = {stale, fresh, other};
        for (int k = 0; k < 3; ++k) {
            FILE *tf = fopen(made[k], "wb");
            PP_CHECK(tf != NULL);
            if (tf) fclose(tf);
        }
        struct timespec ts[2];
        ts[0].tv_sec = ts[1].tv_sec = time(NULL) - 2 * PP_FILE_STALE_TEMP_SECONDS;
        ts[0].tv_nsec = ts[1].tv_nsec = 0;
        PP_CHECK(utimensat(AT_FDCWD, stale, ts, 0) == 0 && utimensat(AT_FDCWD, other, ts, 0) == 0);
        PP_CHECK(pp_file_write_atomic(missing, old, sizeof old, &diag) == PP_OK);
        PP_CHECK(access(stale, F_OK) != 0);
        PP_CHECK(access(fresh, F_OK) == 0 && access(other, F_OK) == 0);
        unlink(fresh);
        unlink(other);
    }

    /* 3. the directory does not exist */
    snprintf(missing, sizeof missing, "%s/no/such/dir/x.pack", dir);
    PP_CHECK(pp_file_write_atomic(missing, g, n, &diag) == PP_ERR_IO);

    /* 4. a failing finish (bad content) through write_file leaves the old file too */
    pp_pack_writer *w = NULL;
    PP_CHECK(pp_pack_writer_create(NULL, &w, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_write_file(w, path, &diag) == PP_ERR_INVALID_ARGUMENT); /* no skeleton */
    pp_pack_writer_destroy(w);
    now = read_file(path, &got);
    PP_CHECK(now && got == sizeof old && memcmp(now, old, sizeof old) == 0);
    free(now);

    /* 5. success replaces the file; it loads */
    PP_CHECK(golden_pack_v1_writer(NULL, &w, &diag) == PP_OK);
    PP_CHECK(pp_pack_writer_write_file(w, path, &diag) == PP_OK);
    pp_pack_writer_destroy(w);
    now = read_file(path, &got);
    PP_CHECK(now && got == n && memcmp(now, g, n) == 0);
    free(now);
    PP_CHECK_EQ_INT(count_dir_entries(dir), 2);
    pp_pack *pk = NULL;
    PP_CHECK(pp_pack_load_file(path, NULL, &pk, &diag) == PP_OK);
    pp_pack_destroy(pk);

    /* load_file errors carry the path */
    snprintf(missing, sizeof missing, "%s/absent.pack", dir);
    PP_CHECK(pp_pack_load_file(missing, NULL, &pk, &diag) == PP_ERR_IO && pk == NULL);
    PP_CHECK(strstr(diag.message, "absent.pack") != NULL);
    PP_CHECK(pp_pack_load_file(sub, NULL, &pk, &diag) == PP_ERR_IO);
    pp_pack_desc read_desc = {{0}, true};
    PP_CHECK(pp_pack_load_file(sub, &read_desc, &pk, &diag) == PP_ERR_IO);
    PP_CHECK_MSG(strstr(diag.message, "not a regular file") != NULL, "%s", diag.message);
    PP_CHECK(pp_pack_load_file(missing, &read_desc, &pk, &diag) == PP_ERR_IO);
    uint8_t *trunc = copy_bytes(g, n, 0);
    PP_CHECK(pp_file_write_atomic(path, trunc, n / 2, &diag) == PP_OK);
    for (int no_mmap = 0; no_mmap < 2; ++no_mmap) {
        pp_pack_desc d = {{0}, no_mmap != 0};
        PP_CHECK(pp_pack_load_file(path, &d, &pk, &diag) == PP_ERR_TRUNCATED);
        PP_CHECK(strncmp(diag.message, path, strlen(path)) == 0);
    }
    PP_CHECK(pp_file_write_atomic(path, trunc, 10, &diag) == PP_OK);
    PP_CHECK(pp_pack_load_file(path, NULL, &pk, &diag) == PP_ERR_TRUNCATED);
    free(trunc);

    snprintf(missing, sizeof missing, "%s/taken/keep", dir);
    unlink(missing);
    rmdir(sub);
    unlink(path);
    rmdir(dir);
    free(g);
}


/* ---- format 2: compact clips (CLPQ) ---- */

/* A hand-made compact blob (pp_clip_compact.h) for a clip of `frames` frames of `joints`
 * joints at stride `stride`: every track constant except joint 1's rotation (bits, 4
 * components, or 3 with w rebuilt) and joint 0's translation (12 bits). */
typedef struct blob_spec { uint32_t frames, joints, stride, rot_bits; int w_rebuilt; } blob_spec;

static const float k_rot_min[4] = {-0.5f, -0.5f, -0.5f, 0.5f}, k_rot_ext[4] = {1.0f, 1.0f, 1.0f, 0.5f};
static const float k_tr_min[3] = {-1.0f, 0.0f, -1.0f}, k_tr_ext[3] = {2.0f, 1.0f, 2.0f};

static uint32_t rot_q(uint32_t key, uint32_t c, uint32_t bits) { return (key * 37u + c * 11u + 3u) % (1u << bits); }
static uint32_t tr_q(uint32_t key, uint32_t c) { return (key * 97u + c * 13u) % 4096u; }

static size_t make_blob(const blob_spec *b, uint8_t *out, size_t cap) {
    const uint32_t keys = (b->frames - 1) / b->stride + 1, tracks = 3 * b->joints;
    const uint32_t rm = b->w_rebuilt ? 3u : 4u;
    size_t P = (16 + tracks + 3) & ~(size_t)3;
    size_t floats = 0;
    for (uint32_t t = 0; t < tracks; ++t) {
        if (t == 3) floats += 2 * rm;            /* joint 1 rotation */
        else if (t == 1) floats += 6;            /* joint 0 translation */
        else floats += t % 3 == 0 ? 4 : 3;
    }
    const uint64_t bits = (uint64_t)keys * (rm * b->rot_bits + 3u * 12u);
    const size_t size = P + floats * 4 + (size_t)((bits + 7) / 8);
    if (size > cap) return 0;
    memset(out, 0, size);
    put32(out, b->stride);
    put32(out + 4, keys);
    put32(out + 8, b->joints);
    for (uint32_t t = 0; t < tracks; ++t)
        out[16 + t] = t == 3 ? (uint8_t)(b->rot_bits | (b->w_rebuilt ? 0x20u : 0u)) : t == 1 ? 12u : 0u;
    size_t at = P;
    for (uint32_t t = 0; t < tracks; ++t) {
        float v[8];
        uint32_t n;
        if (t == 3) {
            for (uint32_t c = 0; c < rm; ++c) { v[c] = k_rot_min[c]; v[rm + c] = k_rot_ext[c]; }
            n = 2 * rm;
        } else if (t == 1) {
            for (uint32_t c = 0; c < 3; ++c) { v[c] = k_tr_min[c]; v[3 + c] = k_tr_ext[c]; }
            n = 6;
        } else if (t % 3 == 0) {
            v[0] = 0.0f; v[1] = 0.0f; v[2] = 0.0f; v[3] = 1.0f; n = 4;
        } else if (t % 3 == 1) {
            v[0] = 0.1f * (float)(t / 3); v[1] = 0.25f; v[2] = 0.0f; n = 3;
        } else {
            v[0] = 1.0f; v[1] = 1.0f; v[2] = 1.0f; n = 3;
        }
        memcpy(out + at, v, 4 * n);
        at += 4 * n;
    }
    uint64_t pos = 0;
    for (uint32_t k = 0; k < keys; ++k) {
        /* track order: joint 0 translation (t = 1) comes before joint 1 rotation (t = 3) */
        for (uint32_t c = 0; c < 3; ++c)
            for (uint32_t i = 0; i < 12; ++i, ++pos)
                if ((tr_q(k, c) >> i) & 1u) out[at + (pos >> 3)] |= (uint8_t)(1u << (pos & 7u));
        for (uint32_t c = 0; c < rm; ++c)
            for (uint32_t i = 0; i < b->rot_bits; ++i, ++pos)
                if ((rot_q(k, c, b->rot_bits) >> i) & 1u) out[at + (pos >> 3)] |= (uint8_t)(1u << (pos & 7u));
    }
    return size;
}

/* What the decoder must produce at key k: joint 1's rotation and joint 0's translation. */
static pp_quat expect_rot(const blob_spec *b, uint32_t k) {
    const uint32_t rm = b->w_rebuilt ? 3u : 4u;
    const float scale = 1.0f / (float)((1u << b->rot_bits) - 1u);
    float v[4];
    for (uint32_t c = 0; c < rm; ++c) v[c] = k_rot_min[c] + k_rot_ext[c] * ((float)rot_q(k, c, b->rot_bits) * scale);
    if (rm == 3) {
        float w2 = 1.0f - (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        v[3] = w2 > 0.0f ? sqrtf(w2) : 0.0f;
    }
    float len = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    return (pp_quat){v[0] / len, v[1] / len, v[2] / len, v[3] / len};
}

static const blob_spec k_walk_blob = {5, 4, 2, 8, 0}; /* golden walk: 5 frames, keys 0, 2, 4 */
static const blob_spec k_jump_blob = {3, 4, 1, 10, 1}; /* golden jump: 3 frames, every frame a key */

/* The golden pack with walk and jump compact: format 2. */
static uint8_t *compact_bytes(size_t *out_size) {
    pp_pack_writer *w = NULL;
    pp_diag diag = {0};
    *out_size = 0;
    if (golden_pack_v1_writer(NULL, &w, &diag) != PP_OK) return NULL;
    uint8_t blob[512];
    size_t n = make_blob(&k_walk_blob, blob, sizeof blob);
    PP_CHECK(n > 0);
    PP_CHECK_EQ_INT(pp_pack_writer_set_clip_compact(w, 1, blob, n, &diag), PP_OK);
    n = make_blob(&k_jump_blob, blob, sizeof blob);
    PP_CHECK(n > 0);
    PP_CHECK_EQ_INT(pp_pack_writer_set_clip_compact(w, 2, blob, n, &diag), PP_OK);
    const void *bytes = NULL;
    size_t size = 0;
    pp_result r = pp_pack_writer_finish(w, &bytes, &size, &diag);
    PP_CHECK_MSG(r == PP_OK, "finish: %s", diag.message);
    uint8_t *copy = r == PP_OK ? copy_bytes(bytes, size, 64) : NULL;
    pp_pack_writer_destroy(w);
    *out_size = size;
    return copy;
}

static void test_compact_round_trip(void) {
    size_t n = 0, gn = 0;
    uint8_t *b = compact_bytes(&n), *g = golden_bytes(&gn);
    if (!b || !g) { free(b); free(g); return; }
    PP_CHECK_EQ_INT((int)get32(b + 8), 2);
    PP_CHECK_EQ_INT((int)get32(g + 8), 1); /* no compact clip: still format 1 */
    PP_CHECK_MSG(n < gn, "compact pack %zu bytes, floats %zu", n, gn);
    pp_pack *pk = NULL, *gk = NULL;
    pp_diag diag = {0};
    PP_CHECK_EQ_INT(pp_pack_load_memory(b, n, NULL, &pk, &diag), PP_OK);
    PP_CHECK_EQ_INT(pp_pack_load_memory(g, gn, NULL, &gk, &diag), PP_OK);
    if (pk && gk) {
        PP_CHECK_EQ_INT((int)pp_pack_format_version(pk), 2);
        PP_CHECK_EQ_INT((int)pp_pack_format_version(gk), 1);
        /* idle stays floats: identical */
        check_clip_equal(pp_pack_clip(pk, 0), pp_pack_clip(gk, 0), 4);
        const blob_spec *specs[2] = {&k_walk_blob, &k_jump_blob};
        for (uint32_t ci = 1; ci < 3; ++ci) {
            const pp_clip *c = pp_pack_clip(pk, ci), *gc = pp_pack_clip(gk, ci);
            const blob_spec *bs = specs[ci - 1];
            /* everything but the frames as in the float pack */
            PP_CHECK_EQ_INT((int)c->frame_count, (int)gc->frame_count);
            PP_CHECK_EQ_INT((int)c->contact_count, (int)gc->contact_count);
            PP_CHECK((c->root_motion != NULL) == (gc->root_motion != NULL));
            for (uint32_t f = 0; f < c->frame_count; ++f) {
                const pp_transform *t = c->frames + (size_t)f * 4;
                PP_CHECK_NEAR(t[2].translation.x, 0.2, 1e-6);
                PP_CHECK_NEAR(t[3].scale.y, 1.0, 0);
                PP_CHECK_NEAR(t[0].rotation.w, 1.0, 0);
                if (f % bs->stride) continue;
                const uint32_t k = f / bs->stride;
                pp_quat q = expect_rot(bs, k);
                PP_CHECK_NEAR(t[1].rotation.x, q.x, 1e-6);
                PP_CHECK_NEAR(t[1].rotation.y, q.y, 1e-6);
                PP_CHECK_NEAR(t[1].rotation.z, q.z, 1e-6);
                PP_CHECK_NEAR(t[1].rotation.w, q.w, 1e-6);
                PP_CHECK_NEAR(t[0].translation.z, k_tr_min[2] + k_tr_ext[2] * ((float)tr_q(k, 2) / 4095.0f), 1e-6);
            }
            if (bs->stride == 2) {
                /* frame 1 between keys 0 and 1: translation the mean, rotation the nlerp */
                const pp_transform *t0 = c->frames, *t1 = c->frames + 4, *t2 = c->frames + 8;
                PP_CHECK_NEAR(t1[0].translation.x, 0.5f * (t0[0].translation.x + t2[0].translation.x), 1e-6);
                pp_quat a = t0[1].rotation, q = t2[1].rotation;
                float sg = pp_quat_dot(a, q) < 0.0f ? -1.0f : 1.0f;
                pp_quat m = {a.x + sg * q.x, a.y + sg * q.y, a.z + sg * q.z, a.w + sg * q.w};
                float len = sqrtf(pp_quat_dot(m, m));
                PP_CHECK_NEAR(t1[1].rotation.y, m.y / len, 1e-5);
            }
        }
    }
    pp_pack_destroy(pk);
    pp_pack_destroy(gk);
    /* the golden v1 pack still loads (test_golden checks it byte for byte) */
    free(b);
    free(g);
}

static void test_compact_truncation_and_flips(void) {
    size_t n = 0;
    uint8_t *b = compact_bytes(&n);
    if (!b) return;
    uint32_t bad = 0;
    for (size_t cut = 0; cut < n; ++cut) {
        pp_diag diag = {0};
        if (load_bytes(b, cut, &diag) != PP_ERR_TRUNCATED && cut >= 8) ++bad;
    }
    PP_CHECK_MSG(bad == 0, "%u cuts of the format-2 pack did not report PP_ERR_TRUNCATED", bad);
    /* every byte of CLPQ flipped, checksums fixed: refused or loaded, never a crash */
    size_t cs = 0;
    size_t co = section_offset(b, PP_SECTION_CLIPS_COMPACT, &cs);
    PP_CHECK(co > 0 && cs > 0);
    uint32_t refused = 0;
    for (size_t i = co; i < co + cs; ++i)
        for (uint32_t bit = 0; bit < 8; bit += 3) {
            uint8_t *c = copy_bytes(b, n, 0);
            c[i] ^= (uint8_t)(1u << bit);
            fix_crcs(c);
            pp_diag diag = {0};
            pp_result r = load_bytes(c, n, &diag);
            if (r != PP_OK) {
                ++refused;
                PP_CHECK_MSG(r == PP_ERR_CORRUPT || r == PP_ERR_VERSION || r == PP_ERR_LIMIT, "byte %zu: %s (%s)", i,
                             pp_result_name(r), diag.message);
                PP_CHECK_MSG(diag.message[0] != '\0', "byte %zu: no message", i);
            }
            free(c);
        }
    printf("  CLPQ (%zu bytes): %u of %zu single-bit flips refused, the rest decode to valid frames\n", cs, refused,
           ((cs * 3)));
    PP_CHECK(refused > 0);
    free(b);
}

typedef struct clpq_case { const char *what; size_t off; uint32_t width; uint64_t value; pp_result expect; const char *msg; } clpq_case;

static void test_compact_fields(void) {
    size_t n = 0;
    uint8_t *b = compact_bytes(&n);
    if (!b) return;
    size_t cs = 0;
    const size_t q = section_offset(b, PP_SECTION_CLIPS_COMPACT, &cs);
    const size_t walk = q + (size_t)get64(b + q + 16 + 16 * 1), jump = q + (size_t)get64(b + q + 16 + 16 * 2);
    const size_t walk_size = (size_t)get64(b + q + 16 + 16 * 1 + 8);
    const size_t walk_P = (16 + 12 + 3) & ~(size_t)3; /* 4 joints: 12 kinds */
    const size_t nan_word = walk_P + 4 * 4 + 0;        /* joint 0's translation min x (after joint 0's rotation) */
    const clpq_case cases[] = {
        {"CLPQ version 2", q, 4, 2, PP_ERR_VERSION, "section CLPQ version 2"},
        {"CLPQ clip count", q + 4, 4, 2, PP_ERR_CORRUPT, "section CLPQ: 2 clips"},
        {"CLPQ reserved", q + 8, 4, 1, PP_ERR_CORRUPT, "reserved"},
        {"idle: blob for a float clip", q + 16, 8, 64, PP_ERR_CORRUPT, "frames in CLIP and a compact blob"},
        {"walk: blob offset misaligned", q + 32, 8, get64(b + q + 32) + 4, PP_ERR_CORRUPT, "outside section CLPQ"},
        {"walk: blob offset past the end", q + 32, 8, 1u << 20, PP_ERR_CORRUPT, "outside section CLPQ"},
        {"walk: blob size huge", q + 40, 8, UINT64_MAX, PP_ERR_CORRUPT, "outside section CLPQ"},
        {"walk: blob one byte short", q + 40, 8, walk_size - 1, PP_ERR_CORRUPT, "its tracks need"},
        {"walk: no blob", q + 40, 8, 0, PP_ERR_CORRUPT, "outside section CLPQ"},
        {"walk: stride 0", walk, 4, 0, PP_ERR_CORRUPT, "stride 0"},
        {"walk: stride 3 (4 frames apart)", walk, 4, 3, PP_ERR_CORRUPT, "do not fit 5 frames"},
        {"walk: key count", walk + 4, 4, 5, PP_ERR_CORRUPT, "do not fit 5 frames"},
        {"walk: joint count", walk + 8, 4, 3, PP_ERR_CORRUPT, "3 joints, the clip has 4"},
        {"walk: head reserved", walk + 12, 4, 1, PP_ERR_CORRUPT, "reserved"},
        {"walk: kind with bit 6", walk + 16, 1, 0x40, PP_ERR_CORRUPT, "unknown track kind"},
        {"walk: 17 bits", walk + 16 + 3, 1, 17, PP_ERR_CORRUPT, "unknown track kind"},
        {"walk: w rebuilt on a translation", walk + 16 + 1, 1, 12 | 0x20, PP_ERR_CORRUPT, "unknown track kind"},
        {"walk: w rebuilt on a constant", walk + 16 + 0, 1, 0x20, PP_ERR_CORRUPT, "unknown track kind"},
        {"walk: translation min NaN", walk + nan_word, 4, 0x7FC00000u, PP_ERR_CORRUPT, "quantisation range"},
        {"walk: translation extent negative", walk + nan_word + 12, 4, 0xBF800000u, PP_ERR_CORRUPT, "quantisation range"},
        {"walk: translation extent infinite", walk + nan_word + 12, 4, 0x7F800000u, PP_ERR_CORRUPT, "quantisation range"},
        {"walk: translation past 1e6", walk + nan_word, 4, 0x4B000000u /* 8388608 */, PP_ERR_CORRUPT, "quantisation range"},
        {"walk: constant rotation zero", walk + walk_P + 12, 4, 0, PP_ERR_CORRUPT, "zero-length rotation"},
        {"walk: constant rotation above 1.01", walk + walk_P + 12, 4, 0x40000000u /* 2 */, PP_ERR_CORRUPT, "constant value"},
        {"jump: rotation range above 1.01", jump + ((16 + 12 + 3) & ~(size_t)3) + 4 * (4 + 6) + 12, 4, 0x3FC00000u /* 1.5 */,
         PP_ERR_CORRUPT, "quantisation range"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const clpq_case *cc = &cases[i];
        uint8_t *c = copy_bytes(b, n, 0);
        if (cc->width == 1) c[cc->off] = (uint8_t)cc->value;
        else if (cc->width == 4) put32(c + cc->off, (uint32_t)cc->value);
        else put64(c + cc->off, cc->value);
        fix_crcs(c);
        pp_diag diag = {0};
        pp_result r = load_bytes(c, n, &diag);
        PP_CHECK_MSG(r == cc->expect, "%s: got %s, expected %s (%s)", cc->what, pp_result_name(r),
                     pp_result_name(cc->expect), diag.message);
        PP_CHECK_MSG(r == PP_OK || strstr(diag.message, cc->msg) != NULL, "%s: message '%s' lacks '%s'", cc->what,
                     diag.message, cc->msg);
        free(c);
    }
    /* the last byte's unused bits must be zero */
    {
        uint8_t *c = copy_bytes(b, n, 0);
        c[walk + walk_size - 1] |= 0x80u;
        fix_crcs(c);
        pp_diag diag = {0};
        pp_result r = load_bytes(c, n, &diag);
        /* walk: 3 keys x (32 + 36) bits = 204 bits: the last byte holds 4 */
        PP_CHECK_MSG(r == PP_ERR_CORRUPT && strstr(diag.message, "past the last key"), "%s", diag.message);
        free(c);
    }
    /* a compact clip in a format-1 pack: frames_offset 0 is refused as in format 1 */
    {
        uint8_t *c = copy_bytes(b, n, 0);
        put32(c + 8, 1);
        fix_crcs(c);
        pp_diag diag = {0};
        PP_CHECK_EQ_INT(load_bytes(c, n, &diag), PP_ERR_UNSUPPORTED); /* CLPQ is REQUIRED and unknown to format 1 */
        free(c);
    }
    /* CLPQ renamed (an unknown optional section): the compact clips have no frames */
    {
        uint8_t *c = copy_bytes(b, n, 0);
        uint32_t count = get32(c + 32);
        for (uint32_t i = 0; i < count; ++i)
            if (get32(c + 64 + 32 * i) == PP_SECTION_CLIPS_COMPACT) {
                put32(c + 64 + 32 * i, PP_FOURCC('Z', 'Z', 'Q', 'Q'));
                put32(c + 64 + 32 * i + 4, 0);
            }
        fix_crcs(c);
        pp_diag diag = {0};
        pp_result r = load_bytes(c, n, &diag);
        PP_CHECK_MSG(r == PP_ERR_CORRUPT && strstr(diag.message, "no section CLPQ"), "%s", diag.message);
        free(c);
    }
    free(b);
}

/* The format-2 seed of the pack fuzz corpus (tests/fuzz/corpus/pack/compact-v2.pack) is
 * this pack: it must still load, byte for byte what the writer makes. */
static void test_compact_corpus_seed(void) {
    size_t n = 0, fn = 0;
    uint8_t *b = compact_bytes(&n);
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/fuzz/corpus/pack/compact-v2.pack", PP_SOURCE_DIR);
    uint8_t *f = read_file(path, &fn);
    if (getenv("PP_WRITE_CORPUS") && b) {
        FILE *o = fopen(path, "wb");
        if (o) { fwrite(b, 1, n, o); fclose(o); }
    }
    PP_CHECK_MSG(f != NULL, "%s missing (PP_WRITE_CORPUS=1 test_pack writes it)", path);
    if (b && f) PP_CHECK_MSG(fn == n && memcmp(b, f, n) == 0, "%s differs from the writer's format-2 pack", path);
    free(b);
    free(f);
}

int main(void) {
    PP_RUN(test_round_trip_fixture);
    PP_RUN(test_deterministic);
    PP_RUN(test_header_fields);
    PP_RUN(test_table_fields);
    PP_RUN(test_truncation_every_byte);
    PP_RUN(test_flip_every_byte);
    PP_RUN(test_content_patched);
    PP_RUN(test_writer_validates);
    PP_RUN(test_failing_allocator);
    PP_RUN(test_golden);
    PP_RUN(test_atomic_write);
    PP_RUN(test_compact_round_trip);
    PP_RUN(test_compact_truncation_and_flips);
    PP_RUN(test_compact_fields);
    PP_RUN(test_compact_corpus_seed);
    return pp_test_finish();
}
