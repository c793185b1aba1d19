/* test_determinism.c: same inputs, same bytes. Two in-process replays of a trace give
 * bitwise identical frames (world matrices); two puppet-run runs give identical frame and
 * metrics files; a run that fails (bad trace line, unknown clip) writes no output and
 * exits non-zero with a positioned message; --help/--version work. */
#include "pp_test.h"
#include "character_fixture.h"
#include "pp_trace.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#define TMP PP_BINARY_DIR "/test-tmp/character/"

static cf_pack g_pack;
static pp_sm_def *g_sm;
static pp_character_def *g_def;

static void test_in_process(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/content/puppet/traces/jump_valid.trace", PP_SOURCE_DIR);
    pp_trace tr;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_trace_load_file(path, NULL, &tr, &d), PP_OK);
    pp_character *a = NULL, *b = NULL;
    PP_CHECK_EQ_INT(pp_character_create(g_def, NULL, &a, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_character_create(g_def, NULL, &b, &d), PP_OK);
    if (!a || !b) return;
    const uint32_t n = pp_character_def_skeleton(g_def)->joint_count;
    int mismatches = 0, moved = 0;
    pp_vec3 first = {0, 0, 0};
    for (int k = 0; k < 400; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, (double)k / 60.0, &s);
        pp_character_frame fa, fb;
        PP_CHECK_EQ_INT(pp_character_update(a, &s, 1.0f / 60.0f, &fa, NULL, &d), PP_OK);
        PP_CHECK_EQ_INT(pp_character_update(b, &s, 1.0f / 60.0f, &fb, NULL, &d), PP_OK);
        if (memcmp(fa.world, fb.world, sizeof(pp_mat4) * n) != 0 || fa.state != fb.state ||
            memcmp(fa.p, fb.p, sizeof fa.p) != 0)
            mismatches++;
        if (k == 0) first = fa.root_position;
        else moved += fa.root_position.z != first.z;
    }
    PP_CHECK_EQ_INT(mismatches, 0);
    PP_CHECK(moved > 100);   /* the trace does move the character: the comparison means something */
    pp_character_destroy(a);
    pp_character_destroy(b);
    pp_trace_free(&tr);
}

static long file_bytes(const char *path, char **out) {
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    *out = (char *)malloc((size_t)n + 1);
    if (!*out || fread(*out, 1, (size_t)n, f) != (size_t)n) n = -1;
    fclose(f);
    return n;
}

static int run(const char *args) {
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' %s", PP_PUPPET_RUN, args);
    int rc = system(cmd);
    return rc;
}

static void write_text(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    if (!f) return;
    fputs(text, f);
    fclose(f);
}

static void test_puppet_run(void) {
    write_text(TMP "det.sm.yaml", cf_sm_text);
    char args[1536];
    for (int i = 0; i < 2; ++i) {
        snprintf(args, sizeof args,
                 "'%sdet.pack' --sm '%sdet.sm.yaml' --trace '%s/content/puppet/traces/jump_valid.trace' --out "
                 "'%sframes%d.jsonl' --metrics-json '%smetrics%d.json' --quiet",
                 TMP, TMP, PP_SOURCE_DIR, TMP, i, TMP, i);
        PP_CHECK_EQ_INT(run(args), 0);
    }
    char *a = NULL, *b = NULL;
    long na = file_bytes(TMP "frames0.jsonl", &a), nb = file_bytes(TMP "frames1.jsonl", &b);
    PP_CHECK(na > 10000 && na == nb);
    if (na > 0 && na == nb) PP_CHECK(memcmp(a, b, (size_t)na) == 0);
    if (a) PP_CHECK(strstr(a, "\"state\":\"jump\"") != NULL && strstr(a, "\"joints\":[[") != NULL);
    free(a);
    free(b);
    a = b = NULL;
    na = file_bytes(TMP "metrics0.json", &a);
    nb = file_bytes(TMP "metrics1.json", &b);
    PP_CHECK(na > 100 && na == nb);
    if (na > 0 && na == nb) PP_CHECK(memcmp(a, b, (size_t)na) == 0);
    if (a)
        PP_CHECK(strstr(a, "\"lookup\"") && strstr(a, "\"baseline\"") && strstr(a, "\"thresholds\"") &&
                 strstr(a, "\"foot_skate_mean_cm_s\"") && strstr(a, "\"foot_skate_p95_cm_s\"") &&
                 strstr(a, "\"skating_ratio\"") && strstr(a, "\"speed_error_mean_pct\""));
    free(a);
    free(b);
}

/* --mapping writes another mapping's frames: the same states and times, other poses;
 * an unknown name is a usage error that writes nothing. */
static void test_puppet_run_mapping(void) {
    char args[1536];
    snprintf(args, sizeof args,
             "'%sdet.pack' --sm '%sdet.sm.yaml' --trace '%s/content/puppet/traces/jump_valid.trace' --out "
             "'%sframes_base.jsonl' --mapping baseline --quiet",
             TMP, TMP, PP_SOURCE_DIR, TMP);
    PP_CHECK_EQ_INT(run(args), 0);
    char *a = NULL, *b = NULL;
    long na = file_bytes(TMP "frames0.jsonl", &a), nb = file_bytes(TMP "frames_base.jsonl", &b);
    PP_CHECK(na > 10000 && nb > 10000);
    if (na > 0 && nb > 0) PP_CHECK(na != nb || memcmp(a, b, (size_t)na) != 0);
    if (b) PP_CHECK(strstr(b, "\"state\":\"jump\"") != NULL);
    free(a);
    free(b);
    remove(TMP "never.jsonl");
    snprintf(args, sizeof args,
             "'%sdet.pack' --sm '%sdet.sm.yaml' --trace '%s/content/puppet/traces/jump_valid.trace' --out "
             "'%snever.jsonl' --mapping linear 2> '%sbad.err'",
             TMP, TMP, PP_SOURCE_DIR, TMP, TMP);
    int rc = run(args);
    PP_CHECK(rc != 0 && WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
    FILE *f = fopen(TMP "never.jsonl", "rb");
    PP_CHECK(f == NULL);
    if (f) fclose(f);
    char *err = NULL;
    if (file_bytes(TMP "bad.err", &err) > 0)
        PP_CHECK_MSG(strstr(err, "--mapping takes lookup, baseline or thresholds, not 'linear'") != NULL, "%s", err);
    free(err);
}

static void test_failed_runs_write_nothing(void) {
    write_text(TMP "bad.trace", "puppet-trace 1\n0 0 1.2 -1 0 1 0 0 0\n0.1 0 1.2 -1 0 1 0 0 maybe\n");
    remove(TMP "never.jsonl");
    remove(TMP "bad.err");
    char args[1536];
    snprintf(args, sizeof args,
             "'%sdet.pack' --sm '%sdet.sm.yaml' --trace '%sbad.trace' --out '%snever.jsonl' 2> '%sbad.err'", TMP,
             TMP, TMP, TMP, TMP);
    PP_CHECK(run(args) != 0);
    FILE *f = fopen(TMP "never.jsonl", "rb");
    PP_CHECK(f == NULL);
    if (f) fclose(f);
    char *err = NULL;
    if (file_bytes(TMP "bad.err", &err) > 0) PP_CHECK_MSG(strstr(err, "bad.trace:3:22: error:") != NULL, "%s", err);
    free(err);
    /* unknown clip in the machine */
    write_text(TMP "badclip.sm.yaml",
               "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion}\n  rag: {logic: ragdoll}\n"
               "  up: {logic: get_up, params: {face_up_clip: get_upp}}\n");
    snprintf(args, sizeof args,
             "'%sdet.pack' --sm '%sbadclip.sm.yaml' --trace '%s/content/puppet/traces/jump_valid.trace' --out "
             "'%snever.jsonl' 2> '%sbad.err'",
             TMP, TMP, PP_SOURCE_DIR, TMP, TMP);
    PP_CHECK(run(args) != 0);
    f = fopen(TMP "never.jsonl", "rb");
    PP_CHECK(f == NULL);
    if (f) fclose(f);
    err = NULL;
    if (file_bytes(TMP "bad.err", &err) > 0)
        PP_CHECK_MSG(strstr(err, "badclip.sm.yaml:6:46: error: state 'up': face_up_clip 'get_upp' is not a clip of") != NULL,
                     "%s", err);
    free(err);
    PP_CHECK(run("--help > /dev/null") == 0);
    PP_CHECK(run("--version > /dev/null") == 0);
    PP_CHECK(run("--bogus 2> /dev/null") != 0);
}

/* An allocator that fails the Nth allocation: every error path of def and character
 * creation returns a code and leaks nothing (ASan's leak check in the sanitizer build). */
typedef struct failing { int countdown; int calls; } failing;
static void *failing_alloc(size_t size, size_t align, void *user) {
    failing *f = (failing *)user;
    f->calls++;
    if (f->countdown-- == 0) return NULL;
    size_t rounded = (size + align - 1) / align * align;
    return aligned_alloc(align, rounded ? rounded : align);
}
static void failing_free(void *p, void *user) {
    (void)user;
    free(p);
}

static void test_allocation_failures(void) {
    int succeeded = 0;
    for (int n = 0; n < 12; ++n) {
        failing st = {n, 0};
        pp_character_def_desc dd;
        memset(&dd, 0, sizeof dd);
        dd.allocator.alloc = failing_alloc;
        dd.allocator.free = failing_free;
        dd.allocator.user = &st;
        pp_character_def *def = NULL;
        pp_diag d = {0};
        pp_result r = pp_character_def_create(g_pack.pack, g_sm, &dd, &def, &d);
        PP_CHECK(r == PP_OK || r == PP_ERR_OUT_OF_MEMORY);
        PP_CHECK((r == PP_OK) == (def != NULL));
        if (!def) continue;
        pp_character_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.allocator = dd.allocator;
        pp_character *ch = NULL;
        r = pp_character_create(def, &cd, &ch, &d);
        PP_CHECK(r == PP_OK || r == PP_ERR_OUT_OF_MEMORY);
        PP_CHECK((r == PP_OK) == (ch != NULL));
        if (ch) {
            pp_phone_sample s = {0.0, {0, 1.2f, -1}, {0, 1, 0, 0}, false};
            PP_CHECK_EQ_INT(pp_character_update(ch, &s, 1.0f / 60.0f, NULL, NULL, &d), PP_OK);
            succeeded++;
        }
        pp_character_destroy(ch);
        pp_character_def_destroy(def);
    }
    PP_CHECK(succeeded > 0 && succeeded < 12);   /* some failed, the later ones got through */
}

int main(void) {
    pp_diag d = {0};
    if (cf_pack_create(&g_pack, 1, &d) != PP_OK) { printf("fixture pack: %s\n", d.message); return 1; }
    /* written first: writing reloads the pack (the def must bind the final one) */
    if (cf_pack_write(&g_pack, TMP "det.pack", &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    if (pp_sm_def_load_memory(cf_sm_text, strlen(cf_sm_text), "test.sm.yaml", NULL, &g_sm, &d) != PP_OK) {
        printf("%s\n", d.message);
        return 1;
    }
    if (pp_character_def_create(g_pack.pack, g_sm, NULL, &g_def, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    PP_RUN(test_in_process);
    PP_RUN(test_puppet_run);
    PP_RUN(test_puppet_run_mapping);
    PP_RUN(test_failed_runs_write_nothing);
    PP_RUN(test_allocation_failures);
    pp_character_def_destroy(g_def);
    pp_sm_def_destroy(g_sm);
    cf_pack_destroy(&g_pack);
    return pp_test_finish();
}
