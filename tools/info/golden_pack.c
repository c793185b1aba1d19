/* golden_pack.c: pp-golden-pack, writer of the hand-built golden v1 pack and of the pack
 * fuzz seed corpus.
 *
 *   pp-golden-pack OUT            the golden pack (tests/golden/pack_v1_gen.h)
 *   pp-golden-pack --corpus DIR   DIR/<name>.pack: small valid packs and broken variants
 *                                 (seeds for tests/fuzz/fuzz_pack.c, inputs of the
 *                                 puppet-info tool tests)
 *
 * The committed tests/golden/pack_v1.pack must equal what this generates (test_pack checks). */
#include "pp_crc32c.h"
#include "pp_pack_write.h"
#include "../../tests/golden/pack_v1_gen.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint32_t get32(const uint8_t *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static uint64_t get64(const uint8_t *p) { uint64_t v; memcpy(&v, p, 8); return v; }
static void put32(uint8_t *p, uint32_t v) { memcpy(p, &v, 4); }

static void fix_crcs(uint8_t *b) {
    uint32_t count = get32(b + 32);
    for (uint32_t i = 0; i < count; ++i) {
        uint8_t *e = b + 64 + 32 * i;
        put32(e + 24, pp_crc32c(b + get64(e + 8), (size_t)get64(e + 16)));
    }
    put32(b + 40, pp_crc32c(b + 64, 32u * count));
}

static size_t section_at(const uint8_t *b, uint32_t type, uint32_t *out_entry) {
    uint32_t count = get32(b + 32);
    for (uint32_t i = 0; i < count; ++i)
        if (get32(b + 64 + 32 * i) == type) {
            if (out_entry) *out_entry = i;
            return (size_t)get64(b + 64 + 32 * i + 8);
        }
    return 0;
}

static int emit(const char *dir, const char *name, const void *bytes, size_t size) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.pack", dir, name);
    pp_diag diag = {0};
    if (pp_file_write_atomic(path, bytes, size, &diag) != PP_OK) {
        fprintf(stderr, "pp-golden-pack: %s\n", diag.message);
        return 1;
    }
    return 0;
}

/* One joint, one single-frame clip, nothing else: the smallest useful pack. */
static pp_result minimal_writer(pp_pack_writer **out, pp_diag *diag) {
    pp_result r = pp_pack_writer_create(NULL, out, diag);
    if (r != PP_OK) return r;
    static const char *const names[1] = {"root"};
    static const int16_t parents[1] = {-1};
    pp_transform rest = pp_transform_identity();
    pp_skeleton sk = {1, parents, &rest, NULL, names};
    pp_clip clip = {"pose", 0.0f, 1, 1, 0, 0, 0.0f, 0.0f, &rest, NULL, 0, NULL};
    r = pp_pack_writer_set_skeleton(*out, &sk, diag);
    if (r == PP_OK) r = pp_pack_writer_add_clip(*out, &clip, NULL, diag);
    return r;
}

static int write_corpus(const char *dir) {
    pp_diag diag = {0};
    pp_pack_writer *w = NULL, *m = NULL;
    const void *gb = NULL, *mb = NULL;
    size_t gn = 0, mn = 0;
    if (golden_pack_v1_writer(NULL, &w, &diag) != PP_OK || pp_pack_writer_finish(w, &gb, &gn, &diag) != PP_OK ||
        minimal_writer(&m, &diag) != PP_OK || pp_pack_writer_finish(m, &mb, &mn, &diag) != PP_OK) {
        fprintf(stderr, "pp-golden-pack: %s\n", diag.message);
        pp_pack_writer_destroy(w);
        pp_pack_writer_destroy(m);
        return 1;
    }
    int bad = 0;
    bad |= emit(dir, "golden", gb, gn);
    bad |= emit(dir, "minimal", mb, mn);
    uint8_t *b = (uint8_t *)aligned_alloc(64, (gn + 63) & ~(size_t)63);
    uint32_t entry = 0;
    /* a flipped byte inside CLIP: checksum mismatch */
    memcpy(b, gb, gn);
    b[section_at(b, PP_SECTION_CLIPS, NULL) + 20] ^= 0x40u;
    bad |= emit(dir, "bad-checksum-clip", b, gn);
    /* half a pack */
    bad |= emit(dir, "truncated", gb, gn / 2);
    /* a future format */
    memcpy(b, gb, gn);
    put32(b + 8, 3);
    bad |= emit(dir, "format-3", b, gn);
    /* big-endian tag */
    memcpy(b, gb, gn);
    put32(b + 12, 0x0D0C0B0Au);
    bad |= emit(dir, "big-endian", b, gn);
    /* NaN in walk frame 2 joint 3 with valid checksums */
    memcpy(b, gb, gn);
    size_t clip = section_at(b, PP_SECTION_CLIPS, NULL);
    size_t frames = clip + (size_t)get64(b + clip + 16 + 64 + 32);
    put32(b + frames + (2 * 4 + 3) * 40, 0x7FC00000u);
    fix_crcs(b);
    bad |= emit(dir, "nan-rotation", b, gn);
    /* parent order broken, valid checksums */
    memcpy(b, gb, gn);
    size_t skel = section_at(b, PP_SECTION_SKELETON, NULL);
    b[skel + 32 + 2 * 2] = 3; /* joint 2's parent := 3 */
    fix_crcs(b);
    bad |= emit(dir, "bad-parent", b, gn);
    /* the unknown section marked required */
    memcpy(b, gb, gn);
    section_at(b, PP_FOURCC('Z', 'Z', 'T', 'S'), &entry);
    put32(b + 64 + 32 * entry + 4, get32(b + 64 + 32 * entry + 4) | PP_PACK_SECTION_REQUIRED);
    fix_crcs(b);
    bad |= emit(dir, "unknown-required", b, gn);
    /* blend space pointing past the clips */
    memcpy(b, gb, gn);
    size_t bspc = section_at(b, PP_SECTION_BLENDSPACE, NULL);
    size_t data = bspc + (size_t)get64(b + bspc + 16 + 16);
    put32(b + data + 2 * 4, 7); /* speed: clip of point 0 */
    fix_crcs(b);
    bad |= emit(dir, "bad-clip-index", b, gn);
    free(b);
    pp_pack_writer_destroy(w);
    pp_pack_writer_destroy(m);
    return bad;
}

int main(int argc, char **argv) {
    if (argc == 3 && strcmp(argv[1], "--corpus") == 0) return write_corpus(argv[2]);
    if (argc != 2 || argv[1][0] == '-') {
        int help = argc == 2 && strcmp(argv[1], "--help") == 0;
        fprintf(help ? stdout : stderr, "usage: pp-golden-pack OUT | --corpus DIR\n"
                "Writes the hand-built golden pack of format v1 to OUT, or the pack fuzz seeds to DIR.\n");
        return help ? 0 : 2;
    }
    pp_diag diag = {0};
    pp_pack_writer *w = NULL;
    pp_result r = golden_pack_v1_writer(NULL, &w, &diag);
    if (r == PP_OK) r = pp_pack_writer_write_file(w, argv[1], &diag);
    pp_pack_writer_destroy(w);
    if (r != PP_OK) {
        fprintf(stderr, "pp-golden-pack: %s\n", diag.message);
        return 1;
    }
    return 0;
}
