/* fixture_pack.c: pp-fixture-pack OUT [--joints N] [--root-motion] writes a pack made from the
 * test fixtures (tests/support/fixtures.h): the fixture skeleton, its clips (idle, walk,
 * run, crouch idle, crouch walk), a 1D speed blend space and a 2D speed x height blend
 * space. `make demo` uses it until the bake exists. */
#include "fixtures.h"
#include "pp_pack_write.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f) {
    fprintf(f, "usage: pp-fixture-pack OUT [--joints N] [--root-motion]\n"
               "Writes a pack built from the test fixtures (default 41 joints, in-place clips) to OUT,\n"
               "atomically. Exit status: 0 ok, 1 failure, 2 usage error.\n");
}

int main(int argc, char **argv) {
    const char *out = NULL;
    pp_fixture_desc fd = {.joint_count = 41};
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--joints") == 0 && i + 1 < argc) {
            char *end = NULL;
            long n = strtol(argv[++i], &end, 10);
            if (!end || *end || n < 12 || n > PP_MAX_JOINTS) {
                fprintf(stderr, "pp-fixture-pack: --joints wants 12..%d, got '%s'\n", PP_MAX_JOINTS, argv[i]);
                return 2;
            }
            fd.joint_count = (uint32_t)n;
        } else if (strcmp(argv[i], "--root-motion") == 0) {
            fd.root_motion = 1;
        } else if (argv[i][0] == '-' || out) {
            fprintf(stderr, "pp-fixture-pack: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else {
            out = argv[i];
        }
    }
    if (!out) {
        usage(stderr);
        return 2;
    }
    pp_fixture *f = pp_fixture_create(&fd);
    if (!f) {
        fprintf(stderr, "pp-fixture-pack: cannot build the fixtures\n");
        return 1;
    }
    pp_diag diag = {0};
    pp_pack_writer *w = NULL;
    pp_result r = pp_pack_writer_create(NULL, &w, &diag);
    if (r == PP_OK) r = pp_pack_writer_set_skeleton(w, &f->skeleton, &diag);
    for (uint32_t c = 0; r == PP_OK && c < f->clip_count; ++c) r = pp_pack_writer_add_clip(w, &f->clips[c], NULL, &diag);
    /* clips: 0 idle, 1 walk, 2 run, 3 crouch idle, 4 crouch walk */
    static const float p1[3] = {0.0f, 0.5f, 1.0f};
    static const uint32_t c1[3] = {0, 1, 2}, s1[4] = {0, 1, 1, 2};
    static const float p2[10] = {0, 1, 0.5f, 1, 1, 1, 0, 0, 0.5f, 0};
    static const uint32_t c2[5] = {0, 1, 2, 3, 4};
    static const uint32_t s2[9] = {3, 4, 0, 4, 1, 0, 4, 2, 1};
    pp_blendspace speed = {"speed", 1, 3, p1, c1, 2, s1};
    pp_blendspace speed_height = {"speed_height", 2, 5, p2, c2, 3, s2};
    if (f->clip_count < 5) {
        fprintf(stderr, "pp-fixture-pack: fixtures have %u clips, need 5\n", f->clip_count);
        r = PP_ERR_INTERNAL;
    }
    if (r == PP_OK) r = pp_pack_writer_add_blendspace(w, &speed, NULL, &diag);
    if (r == PP_OK) r = pp_pack_writer_add_blendspace(w, &speed_height, NULL, &diag);
    static const char meta[] = "made by pp-fixture-pack from tests/support/fixtures.c";
    if (r == PP_OK) r = pp_pack_writer_add_section(w, PP_SECTION_META, meta, sizeof meta, 0, &diag);
    if (r == PP_OK) r = pp_pack_writer_write_file(w, out, &diag);
    pp_pack_writer_destroy(w);
    pp_fixture_destroy(f);
    if (r != PP_OK) {
        if (r != PP_ERR_INTERNAL) fprintf(stderr, "pp-fixture-pack: %s\n", diag.message);
        return 1;
    }
    return 0;
}
