/* puppet_bench.c: times the runtime animation core (sample, blend, local-to-model,
 * skinning) and prints ns per joint per stage and us per character update.
 *
 *   puppet-bench                                  fixture skeletons (41, 67 joints) x 1/3/4 clips
 *   puppet-bench PACK --clips a,b,c [--weights 0.2,0.5,0.3]
 *   puppet-bench PACK --clips a,b,c --source FILE.glb   + max model-space error vs the source
 *   puppet-bench --iterations N --mode fused|reference|decode --quiet [PACK --clips ...]
 *                                                 fixed work for valgrind --tool=callgrind
 *   puppet-bench --smoke                          tiny run + self-checks (ctest)
 *
 * Two paths are measured in the same run:
 *   reference: pp_sample_run per clip into scratch poses, pp_blend_run, pp_local_to_model_run
 *   fused:     pp_sync_blend_run (sample + blend in one pass), pp_local_to_model_run
 * A character update is sample + blend + local-to-model (skinning listed separately).
 * Each figure is the median over R batches of B updates (p10..p90 spread shown); the
 * phase advances every update, as in a game. Times are wall-clock (CLOCK_MONOTONIC). */
#define _POSIX_C_SOURCE 200809L
#include "fixtures.h"
#include "pp_pack.h"
#ifdef PP_BENCH_SOURCE_FIT
#include "pp_source_fit.h"
#endif
#include "pp_pack_write.h"
#include "pp_pose.h"
#include "pp_clip_compact.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAX_LAYERS 8
#define MAX_J 1024

typedef struct config {
    const char *label;
    const pp_skeleton *sk;
    pp_sync_clip layers[MAX_LAYERS];
    uint32_t layer_count;
} config;

typedef struct buffers {
    pp_transform scratch[MAX_LAYERS][MAX_J];
    pp_transform local[MAX_J];
    pp_mat4 model[MAX_J];
    pp_mat4 skin[MAX_J];
} buffers;

static buffers g_buf;
static volatile float g_sink;

typedef enum stage { ST_SAMPLE, ST_BLEND, ST_FUSED, ST_L2M, ST_SKIN, ST_REF_UPDATE, ST_FUSED_UPDATE, ST_COUNT } stage;
static const char *const stage_names[ST_COUNT] = {"sample", "blend", "fused", "l2m", "skin", "ref-update", "fused-update"};

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static float next_phase(float phase) {
    phase += 0.0137f;
    return phase >= 1.0f ? phase - 1.0f : phase;
}

static void do_sample(const config *c, float phase) {
    for (uint32_t i = 0; i < c->layer_count; ++i) {
        pp_sample_job sj = {c->layers[i].clip, pp_sync_clip_ratio(c->layers[i].clip, phase), g_buf.scratch[i], MAX_J};
        pp_sample_run(&sj);
    }
}
static void do_blend(const config *c) {
    pp_blend_layer bl[MAX_LAYERS];
    for (uint32_t i = 0; i < c->layer_count; ++i) {
        bl[i].pose = g_buf.scratch[i];
        bl[i].weight = c->layers[i].weight;
    }
    pp_blend_job bj = {bl, c->layer_count, c->sk->rest, c->sk->joint_count, g_buf.local};
    pp_blend_run(&bj);
}
static void do_fused(const config *c, float phase) {
    pp_sync_blend_job job = {c->sk, c->layers, c->layer_count, phase, g_buf.local, MAX_J, PP_SYNC_PHASE, NULL};
    pp_sync_blend_run(&job);
}
static void do_l2m(const config *c) {
    pp_local_to_model_job job = {c->sk, g_buf.local, g_buf.model, MAX_J, NULL};
    pp_local_to_model_run(&job);
}
static void do_skin(const config *c) {
    pp_skinning_job job = {c->sk, g_buf.model, g_buf.skin, MAX_J};
    pp_skinning_run(&job);
}

static void run_stage(const config *c, stage s, uint32_t n, float *phase) {
    float p = *phase;
    for (uint32_t k = 0; k < n; ++k) {
        switch (s) {
        case ST_SAMPLE: do_sample(c, p); break;
        case ST_BLEND: do_blend(c); break;
        case ST_FUSED: do_fused(c, p); break;
        case ST_L2M: do_l2m(c); break;
        case ST_SKIN: do_skin(c); break;
        case ST_REF_UPDATE: do_sample(c, p); do_blend(c); do_l2m(c); break;
        case ST_FUSED_UPDATE: do_fused(c, p); do_l2m(c); break;
        default: break;
        }
        p = next_phase(p);
    }
    *phase = p;
    g_sink = g_buf.model[c->sk->joint_count - 1].m[12] + g_buf.local[0].translation.y;
}

typedef struct stat3 { double median, p10, p90; } stat3;

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static stat3 measure(const config *c, stage s, uint32_t batches, uint32_t batch_size) {
    double *t = malloc(sizeof(double) * batches);
    stat3 r = {0, 0, 0};
    if (!t) return r;
    float phase = 0.0f;
    /* prime stage inputs (blend/l2m/skin read what earlier stages wrote) */
    run_stage(c, ST_REF_UPDATE, 4, &phase);
    do_skin(c);
    run_stage(c, s, batch_size, &phase); /* warm-up */
    for (uint32_t b = 0; b < batches; ++b) {
        double t0 = now_ns();
        run_stage(c, s, batch_size, &phase);
        t[b] = (now_ns() - t0) / (double)batch_size;
    }
    qsort(t, batches, sizeof(double), cmp_double);
    r.median = t[batches / 2];
    r.p10 = t[batches / 10];
    r.p90 = t[(batches * 9) / 10];
    free(t);
    return r;
}

/* Max distance (metres) between the fused and the reference pose in model space, every
 * joint's position after local-to-model, over 64 pseudo-random phases: phases on frames
 * would hide a fused path that weighs the layers differently between frames. */
static double path_difference(const config *c) {
    static pp_transform ref[MAX_J];
    static pp_mat4 mref[MAX_J];
    double worst = 0.0;
    uint32_t state = 0x9e3779b9u;
    for (int i = 0; i < 64; ++i) {
        state = state * 1664525u + 1013904223u;
        float phase = (float)(state >> 8) / 16777216.0f;
        do_sample(c, phase);
        do_blend(c);
        do_l2m(c);
        memcpy(ref, g_buf.local, sizeof(pp_transform) * c->sk->joint_count);
        memcpy(mref, g_buf.model, sizeof(pp_mat4) * c->sk->joint_count);
        do_fused(c, phase);
        do_l2m(c);
        for (uint32_t j = 0; j < c->sk->joint_count; ++j) {
            double d = (double)pp_v3_len(pp_v3_sub(pp_mat4_translation(&mref[j]), pp_mat4_translation(&g_buf.model[j])));
            if (!isfinite(d)) return INFINITY;
            if (d > worst) worst = d;
        }
    }
    return worst;
}

typedef struct row_result { double ref_update, fused_update; int sane; } row_result;

static row_result bench_config(const config *c, uint32_t batches, uint32_t batch_size, int quiet) {
    stat3 st[ST_COUNT];
    row_result rr = {0, 0, 1};
    for (int s = 0; s < ST_COUNT; ++s) st[s] = measure(c, (stage)s, batches, batch_size);
    const double nj = (double)c->sk->joint_count;
    for (int s = 0; s < ST_COUNT; ++s)
        if (!(st[s].median > 0.0) || !isfinite(st[s].median)) rr.sane = 0;
    double diff = path_difference(c);
    if (!(diff <= 1e-5)) rr.sane = 0; /* metres, model space (issue 15) */
    rr.ref_update = st[ST_REF_UPDATE].median;
    rr.fused_update = st[ST_FUSED_UPDATE].median;
    if (!quiet) {
        printf("%-22s %6u %5u | %7.2f %7.2f %7.2f %7.2f %7.2f | %6.3f [%5.3f..%5.3f] | %6.3f [%5.3f..%5.3f] | %5.2fx | %.1e\n",
               c->label, c->sk->joint_count, c->layer_count, st[ST_SAMPLE].median / nj, st[ST_BLEND].median / nj,
               st[ST_FUSED].median / nj, st[ST_L2M].median / nj, st[ST_SKIN].median / nj,
               st[ST_REF_UPDATE].median * 1e-3, st[ST_REF_UPDATE].p10 * 1e-3, st[ST_REF_UPDATE].p90 * 1e-3,
               st[ST_FUSED_UPDATE].median * 1e-3, st[ST_FUSED_UPDATE].p10 * 1e-3, st[ST_FUSED_UPDATE].p90 * 1e-3,
               st[ST_REF_UPDATE].median / st[ST_FUSED_UPDATE].median, diff);
        fflush(stdout);
    }
    (void)stage_names;
    return rr;
}

static void print_header(uint32_t batches, uint32_t batch_size) {
    printf("puppet-bench %s: median of %u batches x %u updates (p10..p90 in brackets)\n", PP_VERSION_STRING, batches,
           batch_size);
    printf("stages in ns per joint; updates in us per character (sample + blend + local-to-model)\n");
    printf("reference = pp_sample_run per clip + pp_blend_run + l2m; fused = pp_sync_blend_run + l2m\n\n");
    printf("%-22s %6s %5s | %7s %7s %7s %7s %7s | %-22s | %-22s | %6s | %s\n", "config", "joints", "clips", "sample",
           "blend", "fused", "l2m", "skin", "reference us", "fused us", "ratio", "max|diff| m");
}

/* ---- fixture configurations -------------------------------------------------------- */

static void fixture_config(config *c, const pp_fixture *f, uint32_t layers, char *label, size_t label_size) {
    /* clips: [1] walk, [2] run, [4] crouch walk, [0] idle */
    static const uint32_t idx[4] = {1, 2, 4, 0};
    static const float w3[3] = {0.2f, 0.5f, 0.3f}, w4[4] = {0.1f, 0.4f, 0.3f, 0.2f};
    c->sk = &f->skeleton;
    c->layer_count = layers;
    for (uint32_t i = 0; i < layers; ++i) {
        c->layers[i].clip = &f->clips[idx[i]];
        c->layers[i].weight = layers == 1 ? 1.0f : (layers == 3 ? w3[i] : w4[i]);
    }
    snprintf(label, label_size, "fixture-%u", f->skeleton.joint_count);
    c->label = label;
}

/* ---- pack mode ----------------------------------------------------------------------- */

static int parse_list(const char *s, char items[][128], int max) {
    int n = 0;
    while (s && *s && n < max) {
        const char *e = strchr(s, ',');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        if (len >= 128) len = 127;
        memcpy(items[n], s, len);
        items[n][len] = '\0';
        ++n;
        s = e ? e + 1 : NULL;
    }
    return n;
}

static int pack_config(config *c, const pp_pack *pack, const char *clips, const char *weights, const char *path) {
    char names[MAX_LAYERS][128], ws[MAX_LAYERS][128];
    int n = parse_list(clips, names, MAX_LAYERS);
    if (n <= 0) {
        fprintf(stderr, "puppet-bench: --clips needs at least one clip name\n");
        return 0;
    }
    int nw = weights ? parse_list(weights, ws, MAX_LAYERS) : 0;
    if (weights && nw != n) {
        fprintf(stderr, "puppet-bench: --weights has %d values for %d clips\n", nw, n);
        return 0;
    }
    c->sk = pp_pack_skeleton(pack);
    if (!c->sk || c->sk->joint_count == 0 || c->sk->joint_count > MAX_J) {
        fprintf(stderr, "puppet-bench: %s: skeleton missing or larger than %d joints\n", path, MAX_J);
        return 0;
    }
    c->layer_count = (uint32_t)n;
    for (int i = 0; i < n; ++i) {
        int32_t k = pp_pack_find_clip(pack, names[i]);
        if (k < 0) {
            fprintf(stderr, "puppet-bench: %s: no clip named '%s' (see puppet-info %s)\n", path, names[i], path);
            return 0;
        }
        c->layers[i].clip = pp_pack_clip(pack, (uint32_t)k);
        float w = 1.0f / (float)n;
        if (weights) {
            char *end = NULL;
            errno = 0;
            w = strtof(ws[i], &end);
            if (errno || !end || *end || !isfinite(w) || w < 0.0f) {
                fprintf(stderr, "puppet-bench: --weights: '%s' is not a finite weight >= 0\n", ws[i]);
                return 0;
            }
        }
        c->layers[i].weight = w;
    }
    c->label = "pack";
    /* Tiny nonzero keys (exporter noise such as 1e-30) make products underflow to
     * subnormals, which cost a microcode assist each on x86: point it out. */
    size_t tiny = 0, total = 0;
    for (uint32_t i = 0; i < c->layer_count; ++i) {
        const pp_clip *clip = c->layers[i].clip;
        const float *f = (const float *)(const void *)clip->frames;
        size_t nf = (size_t)clip->frame_count * clip->joint_count * 10;
        for (size_t k = 0; k < nf; ++k) tiny += f[k] != 0.0f && fabsf(f[k]) < 1e-15f;
        total += nf;
    }
    if (tiny)
        fprintf(stderr,
                "puppet-bench: note: %zu of %zu key values in these clips are nonzero but below 1e-15; their\n"
                "  products underflow to subnormal floats, which are slow on x86 (flush them to 0 at bake time)\n",
                tiny, total);
    return 1;
}

/* ---- compact clips (format 2) ---------------------------------------------------------- */

/* The CLPQ blob of a pack's clip, or NULL (frames stored as floats in CLIP). */
static const uint8_t *clip_blob(const pp_pack *pack, const pp_clip *clip, size_t *out_size) {
    *out_size = 0;
    uint64_t size = 0;
    const uint8_t *q = (const uint8_t *)pp_pack_section(pack, PP_SECTION_CLIPS_COMPACT, &size);
    if (!q || size < 16) return NULL;
    for (uint32_t i = 0; i < pp_pack_clip_count(pack); ++i) {
        if (pp_pack_clip(pack, i) != clip) continue;
        if (16u + 16u * (uint64_t)(i + 1) > size) return NULL;
        uint64_t off, len;
        memcpy(&off, q + 16 + 16 * i, 8);
        memcpy(&len, q + 16 + 16 * i + 8, 8);
        if (!len || off > size || len > size - off) return NULL;
        *out_size = (size_t)len;
        return q + off;
    }
    return NULL;
}

/* Decodes every compact clip of the configuration once (what the loader does); returns the
 * transforms decoded, 0 when none is compact. */
static uint64_t decode_all(const config *c, const pp_pack *pack, pp_transform *out, size_t cap) {
    uint64_t n = 0;
    for (uint32_t i = 0; i < c->layer_count; ++i) {
        const pp_clip *clip = c->layers[i].clip;
        size_t bytes = 0;
        const uint8_t *blob = clip_blob(pack, clip, &bytes);
        const size_t t = (size_t)clip->frame_count * clip->joint_count;
        if (!blob || t > cap || t == 0) continue;
        if (pp_clip_compact_decode(blob, bytes, clip->frame_count, clip->joint_count, NULL, out, NULL) == PP_OK)
            n += t;
        g_sink += out[t - 1].rotation.w;
    }
    return n;
}

static size_t decode_capacity(const config *c) {
    size_t cap = 0;
    for (uint32_t i = 0; i < c->layer_count; ++i) {
        size_t t = (size_t)c->layers[i].clip->frame_count * c->layers[i].clip->joint_count;
        if (t > cap) cap = t;
    }
    return cap;
}

/* ---- main ---------------------------------------------------------------------------- */

static void usage(FILE *o) {
    fprintf(o,
            "usage: puppet-bench [PACK --clips a,b,c [--weights 0.2,0.5,0.3] [--source FILE.glb]]\n"
            "                    [--batches N] [--batch-size N]\n"
            "                    [--iterations N [--mode fused|reference] [--joints N] [--layers N]]\n"
            "                    [--quiet] [--smoke]\n"
            "       puppet-bench --help | --version\n"
            "Times the animation core: sample, blend, local-to-model, skinning; fused vs reference.\n"
            "  (no PACK)            fixture skeletons of 41 and 67 joints with 1, 3 and 4 clips\n"
            "  PACK --clips LIST    a baked pack; LIST names its clips (comma separated)\n"
            "  --weights LIST       blend weights, one per clip (default: equal)\n"
            "  --source FILE.glb    with PACK: each clip's max model-space error against the glTF it was\n"
            "                       baked from (tinygltf's evaluation at and between the source keys)\n"
            "  --batches N          batches per figure (default 201); --batch-size N updates (default 200)\n"
            "  --iterations N       run N updates of one configuration and exit (for callgrind);\n"
            "                       without PACK: the 41-joint fixture with 3 clips (--joints/--layers change it)\n"
            "  --mode fused|reference|decode   path used by --iterations (default fused; decode: the\n"
            "                       load-time decoding of PACK's compact clips, for callgrind)\n"
            "  --joints N, --layers N   fixture size for --iterations (default 41 and 3)\n"
            "  --quiet              print nothing but errors\n"
            "  --smoke              tiny run with self-checks (fused == reference, sane numbers, pack round trip)\n"
            "  --help, --version\n"
            "Instructions per update: run --iterations N1 and N2 under callgrind and divide the\n"
            "difference of the totals by N2 - N1.\n"
            "exit codes: 0 ok, 1 bad pack or a failed self-check (--smoke), 2 usage error\n"
            "example: puppet-bench build/puppet.pack --clips idle,walk,run --weights 0.2,0.5,0.3\n");
}

static int smoke_pack(const pp_fixture *f) {
    char path[512];
    const char *tmp = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/puppet-bench-smoke-%ld.pack", tmp && tmp[0] ? tmp : "/tmp", (long)getpid());
    pp_diag d = {0};
    pp_pack_writer *w = NULL;
    int ok = 0;
    if (pp_pack_writer_create(NULL, &w, &d) != PP_OK) goto done;
    if (pp_pack_writer_set_skeleton(w, &f->skeleton, &d) != PP_OK) goto done;
    for (uint32_t i = 0; i < f->clip_count; ++i)
        if (pp_pack_writer_add_clip(w, &f->clips[i], NULL, &d) != PP_OK) goto done;
    if (pp_pack_writer_write_file(w, path, &d) != PP_OK) goto done;
    pp_pack *pack = NULL;
    if (pp_pack_load_file(path, NULL, &pack, &d) != PP_OK) goto done;
    config c;
    if (pack_config(&c, pack, "walk,run,crouch_walk", "0.2,0.5,0.3", path)) {
        row_result r = bench_config(&c, 5, 5, 0);
        ok = r.sane;
    }
    pp_pack_destroy(pack);
done:
    if (!ok && d.message[0]) fprintf(stderr, "puppet-bench --smoke: pack: %s\n", d.message);
    pp_pack_writer_destroy(w);
    remove(path);
    return ok;
}

/* --source: the max model-space error of the selected clips against the glTF they came
 * from (pp_source_fit: tinygltf's evaluation at and between the source keys). */
static int source_error(const config *c, const pp_pack *pack, const char *source) {
#ifdef PP_BENCH_SOURCE_FIT
    pp_source *src = NULL;
    pp_diag d = {0};
    if (pp_source_open(source, &src, &d) != PP_OK) {
        fprintf(stderr, "puppet-bench: --source: %s\n", d.message);
        return 0;
    }
    const pp_skeleton *sk = pp_pack_skeleton(pack);
    double worst = 0.0;
    for (uint32_t i = 0; i < c->layer_count; ++i) {
        pp_source_fit fit;
        if (pp_source_fit_clip(src, sk, c->layers[i].clip, NULL, &fit, &d) != PP_OK) {
            printf("  %-16s not compared: %s\n", c->layers[i].clip->name, d.message);
            continue;
        }
        printf("  %-16s vs source '%s': max %.4f mm in model space (joint %s; loop seam %.3f mm)\n",
               c->layers[i].clip->name, fit.animation, fit.max_error * 1e3, sk->joint_names[fit.worst_joint],
               fit.seam_error * 1e3);
        if (fit.max_error > worst) worst = fit.max_error;
    }
    printf("max model-space error against %s: %.4f mm\n", source, worst * 1e3);
    pp_source_close(src);
    return 1;
#else
    (void)c;
    (void)pack;
    fprintf(stderr, "puppet-bench: --source %s: built without the bake's import (pp_import)\n", source);
    return 0;
#endif
}

static int parse_u32(const char *s, uint32_t *out) {
    char *end = NULL;
    errno = 0;
    unsigned long v = strtoul(s ? s : "", &end, 10);
    if (!s || errno || !end || *end || v == 0 || v > 100000000ul) return 0;
    *out = (uint32_t)v;
    return 1;
}

int main(int argc, char **argv) {
    const char *pack_path = NULL, *clips = NULL, *weights = NULL, *mode = "fused", *source = NULL;
    uint32_t iterations = 0, batches = 201, batch_size = 200, joints = 41, layers = 3;
    int quiet = 0, smoke = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); return 0; }
        if (!strcmp(a, "--version")) { printf("puppet-bench %s\n", PP_VERSION_STRING); return 0; }
        if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) { quiet = 1; continue; }
        if (!strcmp(a, "--smoke")) { smoke = 1; continue; }
        int takes = !strcmp(a, "--clips") || !strcmp(a, "--weights") || !strcmp(a, "--iterations") ||
                    !strcmp(a, "--mode") || !strcmp(a, "--batches") || !strcmp(a, "--batch-size") ||
                    !strcmp(a, "--joints") || !strcmp(a, "--layers") || !strcmp(a, "--source");
        if (takes && !v) { fprintf(stderr, "puppet-bench: option '%s' needs a value (see puppet-bench --help)\n", a); return 2; }
        if (!strcmp(a, "--clips")) { clips = v; ++i; }
        else if (!strcmp(a, "--source")) { source = v; ++i; }
        else if (!strcmp(a, "--weights")) { weights = v; ++i; }
        else if (!strcmp(a, "--mode")) { mode = v; ++i; }
        else if (!strcmp(a, "--iterations") || !strcmp(a, "--batches") || !strcmp(a, "--batch-size") ||
                 !strcmp(a, "--joints") || !strcmp(a, "--layers")) {
            uint32_t *dst = !strcmp(a, "--iterations") ? &iterations
                          : !strcmp(a, "--batches")    ? &batches
                          : !strcmp(a, "--batch-size") ? &batch_size
                          : !strcmp(a, "--joints")     ? &joints : &layers;
            if (!parse_u32(v, dst)) { fprintf(stderr, "puppet-bench: %s: '%s' is not a positive integer\n", a, v); return 2; }
            ++i;
        } else if (a[0] == '-') {
            fprintf(stderr, "puppet-bench: unknown option '%s' (see puppet-bench --help)\n", a);
            return 2;
        } else if (!pack_path) {
            pack_path = a;
        } else {
            fprintf(stderr, "puppet-bench: unexpected argument '%s' (see puppet-bench --help)\n", a);
            return 2;
        }
    }
    if (strcmp(mode, "fused") && strcmp(mode, "reference") && strcmp(mode, "decode")) {
        fprintf(stderr, "puppet-bench: --mode must be fused, reference or decode, not '%s'\n", mode);
        return 2;
    }
    if (layers > 4 || joints < 12 || joints > MAX_J) {
        fprintf(stderr, "puppet-bench: --layers must be 1..4 and --joints 12..%d\n", MAX_J);
        return 2;
    }
    if (pack_path && !clips) {
        fprintf(stderr, "puppet-bench: %s: --clips is required with a pack\n", pack_path);
        return 2;
    }
    if (!pack_path && (clips || weights || source)) {
        fprintf(stderr, "puppet-bench: --clips/--weights need a PACK argument\n");
        return 2;
    }

    pp_pack *pack = NULL;
    config pc;
    if (pack_path) {
        pp_diag d = {0};
        if (pp_pack_load_file(pack_path, NULL, &pack, &d) != PP_OK) {
            fprintf(stderr, "puppet-bench: %s\n", d.message);
            return 1;
        }
        if (!pack_config(&pc, pack, clips, weights, pack_path)) {
            pp_pack_destroy(pack);
            return 1;
        }
    }

    if (iterations) {
        pp_fixture *f = NULL;
        config fc;
        char label[64];
        const config *c = &pc;
        if (!pack) {
            f = pp_fixture_create(&(pp_fixture_desc){.joint_count = joints});
            if (!f) { fprintf(stderr, "puppet-bench: out of memory\n"); return 1; }
            fixture_config(&fc, f, layers, label, sizeof label);
            c = &fc;
        }
        if (!strcmp(mode, "decode")) {
            /* the load-time decoding of the selected compact clips, iterations times */
            if (!pack) { fprintf(stderr, "puppet-bench: --mode decode needs a PACK\n"); return 2; }
            size_t cap = decode_capacity(c);
            pp_transform *buf = (pp_transform *)malloc((cap ? cap : 1) * sizeof *buf);
            if (!buf) { fprintf(stderr, "puppet-bench: out of memory\n"); return 1; }
            uint64_t tr = 0;
            double t0 = now_ns();
            for (uint32_t k = 0; k < iterations; ++k) tr += decode_all(c, pack, buf, cap);
            double t = now_ns() - t0;
            if (!quiet)
                printf("decode: %u decodings of the %u clips (%llu transforms each): %.3f us per decoding\n", iterations,
                       c->layer_count, (unsigned long long)(iterations ? tr / iterations : 0), t / (double)iterations * 1e-3);
            free(buf);
            pp_pack_destroy(pack);
            return tr || !iterations ? 0 : 1;
        }
        float phase = 0.0f;
        double t0 = now_ns();
        run_stage(c, !strcmp(mode, "fused") ? ST_FUSED_UPDATE : ST_REF_UPDATE, iterations, &phase);
        double t = now_ns() - t0;
        if (!quiet)
            printf("%s: %u updates of %u joints x %u clips: %.3f us per update\n", mode, iterations,
                   c->sk->joint_count, c->layer_count, t / (double)iterations * 1e-3);
        pp_fixture_destroy(f);
        pp_pack_destroy(pack);
        return 0;
    }

    if (smoke) { batches = 11; batch_size = 10; }
    if (!quiet) print_header(batches, batch_size);
    int sane = 1;
    if (pack) {
        row_result r = bench_config(&pc, batches, batch_size, quiet);
        sane = r.sane;
        if (!quiet) { /* what the selected clips cost to store (issue 15: clip bytes per second) */
            double bytes = 0.0, floats = 0.0, seconds = 0.0, cache = 0.0;
            uint32_t compact = 0;
            for (uint32_t i = 0; i < pc.layer_count; ++i) {
                const pp_clip *clip = pc.layers[i].clip;
                size_t blob = 0;
                const double fb = (double)clip->frame_count * clip->joint_count * sizeof(pp_transform);
                /* as stored: the CLIP entry, root motion, contacts, and the frames (floats or blob) */
                double extra = 64.0 + 12.0 * clip->contact_count;
                if (clip->root_motion) extra += (double)clip->frame_count * sizeof(pp_root_sample);
                if (clip_blob(pack, clip, &blob)) {
                    ++compact;
                    bytes += (double)blob + 16.0 + extra;
                    cache += fb;
                } else {
                    bytes += fb + extra;
                }
                floats += fb + extra;
                seconds += (double)clip->duration;
            }
            printf("\nclip data of these %u clips as stored (pack format %u, %u compact): %.0f bytes for %.2f s of "
                   "animation = %.1f KB per second (as float frames: %.0f bytes, %.1f KB/s)\n",
                   pc.layer_count, pp_pack_format_version(pack), compact, bytes, seconds,
                   seconds > 0.0 ? bytes / 1024.0 / seconds : 0.0, floats,
                   seconds > 0.0 ? floats / 1024.0 / seconds : 0.0);
            if (compact) {
                size_t cap = decode_capacity(&pc);
                pp_transform *buf = (pp_transform *)malloc((cap ? cap : 1) * sizeof *buf);
                double best = 0.0;
                uint64_t tr = 0;
                for (uint32_t b = 0; buf && b < 21; ++b) {
                    double t0 = now_ns();
                    tr = decode_all(&pc, pack, buf, cap);
                    double t = now_ns() - t0;
                    if (b == 0 || t < best) best = t;
                }
                free(buf);
                printf("clip decoding: at load, %.1f us for these %u compact clips (%llu joint transforms, best of 21), "
                       "0 per update; the decoded float frames the jobs read cost %.0f bytes (%.1f KB)\n",
                       best * 1e-3, compact, (unsigned long long)tr, cache, cache / 1024.0);
            } else {
                printf("clip decoding: none (float frames in CLIP; 0 instructions, 0 bytes of cache)\n");
            }
            for (uint32_t i = 0; i < pc.layer_count; ++i) {
                const pp_clip *clip = pc.layers[i].clip;
                size_t blob = 0;
                clip_blob(pack, clip, &blob);
                printf("  %-16s %4u frames at %6.2f Hz, %6zu bytes of frames%s\n", clip->name, clip->frame_count,
                       clip->duration > 0.0f ? (double)(clip->frame_count - 1) / (double)clip->duration : 0.0,
                       blob ? blob : (size_t)clip->frame_count * clip->joint_count * sizeof(pp_transform),
                       blob ? " (compact)" : " (floats)");
            }
        }
        if (source) sane &= source_error(&pc, pack, source);
        pp_pack_destroy(pack);
    } else {
        const uint32_t sizes[2] = {41, 67}, counts[3] = {1, 3, 4};
        for (int s = 0; s < 2; ++s) {
            pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = sizes[s]});
            if (!f) { fprintf(stderr, "puppet-bench: out of memory\n"); return 1; }
            for (int k = 0; k < 3; ++k) {
                config c;
                char label[64];
                fixture_config(&c, f, counts[k], label, sizeof label);
                row_result r = bench_config(&c, batches, batch_size, quiet);
                sane &= r.sane;
            }
            if (smoke && s == 0) sane &= smoke_pack(f);
            pp_fixture_destroy(f);
        }
    }
    if (!sane) {
        fprintf(stderr, "puppet-bench: insane result (non-positive time, non-finite pose, or fused != reference)\n");
        return 1;
    }
    return 0;
}
