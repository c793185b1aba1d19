/* puppet-run: replays a phone trace through a runtime character, headless.
 *
 *   puppet-run PACK --sm SM.yaml --trace TRACE [--out FRAMES.jsonl] [--metrics]
 *              [--metrics-json PATH] [--dt SECONDS] [--bench N] [--quiet]
 *
 * Fixed timestep (default 1/60 s): step k is at trace start + k * dt, the trace is
 * interpolated there (pp_trace_sample_at), so the output depends only on the inputs:
 * bitwise identical on rerun. Frames (JSON lines, one per step): time, state, blend
 * parameters p, u and u', speed factor, root transform, world joint positions.
 * --metrics replays the same trace three times (lookup, baseline, thresholds) and prints
 * foot skate and speed tracking error side by side; --metrics-json writes them.
 * --bench N updates N characters on the trace and prints microseconds per character
 * update by stage. Output files are written atomically: a failed run leaves none.
 * Exit codes: 0 ok, 1 bad input (message on stderr), 2 bad usage, 3 metrics asked for and
 * nothing measured (the character never held, never on the ground: the table says n/a and why).
 */
#define _POSIX_C_SOURCE 200809L
#include "pp_character.h"
#include "pp_pack_write.h"
#include "pp_trace.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct strbuf { char *p; size_t len, cap; bool oom; } strbuf;

static void sb_printf(strbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sb_printf(strbuf *b, const char *fmt, ...) {
    if (b->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = b->cap - b->len;
        int k = vsnprintf(b->p ? b->p + b->len : NULL, room, fmt, ap);
        va_end(ap);
        if (k < 0) { b->oom = true; return; }
        if ((size_t)k < room) { b->len += (size_t)k; return; }
        size_t ncap = b->cap ? b->cap * 2 : 1u << 16;
        while (ncap - b->len <= (size_t)k) ncap *= 2;
        char *n = (char *)realloc(b->p, ncap);
        if (!n) { b->oom = true; return; }
        b->p = n;
        b->cap = ncap;
    }
}

/* Shortest round-trip-safe float text, deterministic. */
static void sb_float(strbuf *b, float v) {
    if (!isfinite(v)) { sb_printf(b, "null"); return; }
    sb_printf(b, "%.6g", (double)v);
}

static double clock_now(void *user) {
    (void)user;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void usage(FILE *f) {
    fprintf(f,
            "usage: puppet-run PACK --sm SM.yaml --trace TRACE [--out FRAMES.jsonl] [--metrics]\n"
            "                  [--metrics-json PATH] [--mapping NAME] [--dt SECONDS] [--bench N] [--quiet]\n"
            "Replays a phone trace (schemas/trace.md) through a character of PACK driven by the\n"
            "state machine SM.yaml, at a fixed timestep.\n"
            "  --out PATH           frames as JSON lines (time, state, p, u, u', speed factor,\n"
            "                       root transform, joint positions); written atomically\n"
            "  --metrics            foot skate and speed error for lookup, baseline, thresholds\n"
            "  --metrics-json PATH  the same as JSON {lookup, baseline, thresholds}\n"
            "  --mapping NAME       the u -> p map whose frames --out writes: lookup (default),\n"
            "                       baseline or thresholds\n"
            "  --dt SECONDS         fixed timestep (default 1/60)\n"
            "  --bench N            time N characters on the trace, per stage\n"
            "  --quiet              no summary on stdout\n"
            "  --help, --version\n"
            "Delivered speed is signed along the requested direction (a backwards walk is a\n"
            "negative speed). A figure with no samples reads n/a with the reason.\n"
            "Exit codes: 0 ok, 1 bad input, 2 usage, 3 --metrics asked and nothing was measured.\n");
}

static void write_frame(strbuf *b, const pp_character_frame *f) {
    sb_printf(b, "{\"t\":%.6f,\"state\":\"%s\",\"held\":%s,\"fade\":", f->time, f->state_name, f->held ? "true" : "false");
    sb_float(b, f->fade);
    sb_printf(b, ",\"p\":[");
    for (uint32_t i = 0; i < f->p_dim; ++i) { if (i) sb_printf(b, ","); sb_float(b, f->p[i]); }
    sb_printf(b, "],\"u\":[");
    sb_float(b, f->u[0]); sb_printf(b, ","); sb_float(b, f->u[1]);
    sb_printf(b, "],\"u_proj\":[");
    sb_float(b, f->u_projected[0]); sb_printf(b, ","); sb_float(b, f->u_projected[1]);
    sb_printf(b, "],\"inside\":%s,\"speed_factor\":", f->inside || f->p_dim == 0 ? "true" : "false");
    sb_float(b, f->speed_factor);
    sb_printf(b, ",\"requested_speed\":");
    sb_float(b, f->requested_speed);
    sb_printf(b, ",\"delivered_speed\":");
    if (f->has_delivered_speed) sb_float(b, f->delivered_speed); else sb_printf(b, "null");
    sb_printf(b, ",\"jump_fault\":\"%s\",\"root\":{\"position\":[", pp_jump_fault_name(f->jump_fault));
    sb_float(b, f->root_position.x); sb_printf(b, ","); sb_float(b, f->root_position.y); sb_printf(b, ",");
    sb_float(b, f->root_position.z);
    sb_printf(b, "],\"rotation\":[");
    sb_float(b, f->root_rotation.x); sb_printf(b, ","); sb_float(b, f->root_rotation.y); sb_printf(b, ",");
    sb_float(b, f->root_rotation.z); sb_printf(b, ","); sb_float(b, f->root_rotation.w);
    sb_printf(b, "]},\"contacts\":[");
    for (uint32_t k = 0; k < f->foot_count; ++k) sb_printf(b, "%s%d", k ? "," : "", f->foot_contact[k] ? 1 : 0);
    sb_printf(b, "],\"joints\":[");
    for (uint32_t j = 0; j < f->joint_count; ++j) {
        pp_vec3 p = pp_mat4_translation(&f->world[j]);
        sb_printf(b, "%s[", j ? "," : "");
        sb_float(b, p.x); sb_printf(b, ","); sb_float(b, p.y); sb_printf(b, ","); sb_float(b, p.z);
        sb_printf(b, "]");
    }
    sb_printf(b, "]}\n");
}

typedef struct run_result {
    pp_metrics_summary metrics;
    uint32_t state_changes;
    char states[512];        /* the state sequence, "locomotion>jump>..." */
    uint64_t frames, held_frames, loco_frames, contact_frames, moving_frames;
} run_result;

/* Why a figure has no samples (NULL when it has some): what a reader needs to trust an
 * empty table, instead of a 0.00 that looks like a perfect score. */
static const char *skate_na(const run_result *r) {
    /* a character nobody holds stands still: its planted feet measure nothing */
    if (!r->held_frames) return "never held: the trace never grabs the character (is the phone pointing at it?)";
    if (r->metrics.skate_samples) return NULL;
    if (!r->loco_frames) return "never in locomotion";
    if (!r->contact_frames) return "no foot on the ground in locomotion";
    return "no foot stayed on the ground two frames in a row";
}
static const char *speed_na(const run_result *r) {
    if (r->metrics.speed_samples) return NULL;
    if (!r->held_frames) return "never held: the trace never grabs the character (is the phone pointing at it?)";
    if (!r->moving_frames) return "never moved faster than 0.1 m/s in locomotion";
    return "no stance foot while moving";
}

static float g_p_smoothing = 0.0f;

static pp_result replay(const pp_character_def *def, const pp_trace *trace, double dt, pp_mapping mapping,
                        strbuf *frames_or_null, run_result *out, pp_diag *diag) {
    memset(out, 0, sizeof *out);
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.mapping = mapping;
    cd.p_smoothing = g_p_smoothing;
    pp_character *ch = NULL;
    pp_result r = pp_character_create(def, &cd, &ch, diag);
    if (r != PP_OK) return r;
    pp_metrics m;
    pp_metrics_init(&m, NULL);
    const double t0 = pp_trace_start(trace);
    uint32_t step_count = 0;
    r = pp_trace_step_count(trace, dt, &step_count, diag);
    const uint64_t steps = step_count;
    size_t slen = 0;
    for (uint64_t k = 0; k < steps && r == PP_OK; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(trace, t0 + (double)k * dt, &s);
        pp_character_frame f;
        r = pp_character_update(ch, &s, (float)dt, &f, NULL, diag);
        if (r != PP_OK) break;
        if (k == 0 || f.state_changed) {
            int n = snprintf(out->states + slen, sizeof out->states - slen, "%s%s", k ? ">" : "", f.state_name);
            if (n > 0 && (size_t)n < sizeof out->states - slen) slen += (size_t)n;
            if (k) out->state_changes++;
        }
        if (k > 0) pp_metrics_add(&m, &f, (float)dt);
        out->frames++;
        out->held_frames += f.held;
        out->loco_frames += f.p_dim > 0;
        for (uint32_t q = 0; q < f.foot_count && q < PP_CHARACTER_MAX_FEET; ++q)
            if (f.foot_contact[q]) { out->contact_frames++; break; }
        out->moving_frames += f.p_dim > 0 && f.requested_speed >= 0.1f;
        if (frames_or_null) write_frame(frames_or_null, &f);
    }
    if (r == PP_OK) r = pp_metrics_finish(&m, &out->metrics);
    pp_metrics_free(&m);
    pp_character_destroy(ch);
    return r;
}

static void json_metrics(strbuf *b, const char *name, const run_result *r, bool last) {
    const pp_metrics_summary *s = &r->metrics;
    const char *sk = skate_na(r), *sp = speed_na(r);
    if (sk || sp) {
        /* figures without samples are null, with the reason */
        sb_printf(b, "  \"%s\": {", name);
        if (sk) sb_printf(b, "\"foot_skate_mean_cm_s\": null, \"foot_skate_p95_cm_s\": null, \"skating_ratio\": null, "
                          "\"stance_skate_mean_cm_s\": null, \"stance_skate_p95_cm_s\": null, \"stance_skating_ratio\": null, "
                          "\"final_skate_mean_cm_s\": null, \"final_skate_p95_cm_s\": null, \"skate_na\": \"%s\", ", sk);
        else sb_printf(b, "\"foot_skate_mean_cm_s\": %.4f, \"foot_skate_p95_cm_s\": %.4f, \"skating_ratio\": %.4f, "
                       "\"stance_skate_mean_cm_s\": %.4f, \"stance_skate_p95_cm_s\": %.4f, \"stance_skating_ratio\": %.4f, "
                       "\"final_skate_mean_cm_s\": %.4f, \"final_skate_p95_cm_s\": %.4f, ",
                       s->foot_skate_mean_cm_s, s->foot_skate_p95_cm_s, s->skating_ratio, s->stance_skate_mean_cm_s,
                       s->stance_skate_p95_cm_s, s->stance_skating_ratio, s->final_skate_mean_cm_s, s->final_skate_p95_cm_s);
        if (sp) sb_printf(b, "\"speed_error_mean_pct\": null, \"speed_error_p95_pct\": null, \"speed_error_inside_pct\": null, "
                          "\"speed_error_outside_pct\": null, \"speed_na\": \"%s\", ", sp);
        else sb_printf(b, "\"speed_error_mean_pct\": %.4f, \"speed_error_p95_pct\": %.4f, \"speed_error_inside_pct\": %.4f, "
                       "\"speed_error_outside_pct\": %.4f, ", s->speed_error_mean_pct, s->speed_error_p95_pct,
                       s->speed_error_inside_pct, s->speed_error_outside_pct);
        sb_printf(b, "\"skate_samples\": %llu, \"speed_samples\": %llu}%s\n", (unsigned long long)s->skate_samples,
                  (unsigned long long)s->speed_samples, last ? "" : ",");
        return;
    }
    sb_printf(b,
              "  \"%s\": {\"foot_skate_mean_cm_s\": %.4f, \"foot_skate_p95_cm_s\": %.4f, \"skating_ratio\": %.4f, "
              "\"speed_error_mean_pct\": %.4f, \"speed_error_p95_pct\": %.4f, \"speed_error_inside_pct\": %.4f, "
              "\"speed_error_outside_pct\": %.4f, \"stance_skate_mean_cm_s\": %.4f, \"stance_skate_p95_cm_s\": %.4f, "
              "\"stance_skating_ratio\": %.4f, \"final_skate_mean_cm_s\": %.4f, \"final_skate_p95_cm_s\": %.4f, "
              "\"skate_samples\": %llu, \"speed_samples\": %llu}%s\n",
              name, s->foot_skate_mean_cm_s, s->foot_skate_p95_cm_s, s->skating_ratio, s->speed_error_mean_pct,
              s->speed_error_p95_pct, s->speed_error_inside_pct, s->speed_error_outside_pct, s->stance_skate_mean_cm_s,
              s->stance_skate_p95_cm_s, s->stance_skating_ratio, s->final_skate_mean_cm_s, s->final_skate_p95_cm_s,
              (unsigned long long)s->skate_samples, (unsigned long long)s->speed_samples, last ? "" : ",");
}

static int bench(const pp_character_def *def, const pp_trace *trace, double dt, uint32_t count) {
    pp_character **chs = (pp_character **)calloc(count, sizeof *chs);
    if (!chs) return 1;
    pp_diag d = {0};
    for (uint32_t i = 0; i < count; ++i) {
        pp_character_desc cd;
        memset(&cd, 0, sizeof cd);
        if (pp_character_create(def, &cd, &chs[i], &d) != PP_OK) {
            fprintf(stderr, "puppet-run: %s\n", d.message);
            for (uint32_t k = 0; k < i; ++k) pp_character_destroy(chs[k]);
            free(chs);
            return 1;
        }
    }
    pp_character_profile prof;
    memset(&prof, 0, sizeof prof);
    prof.now = clock_now;
    const double t0 = pp_trace_start(trace);
    uint32_t step_count = 0;
    if (pp_trace_step_count(trace, dt, &step_count, &d) != PP_OK) {
        fprintf(stderr, "puppet-run: %s\n", d.message);
        for (uint32_t i = 0; i < count; ++i) pp_character_destroy(chs[i]);
        free(chs);
        return 1;
    }
    const uint64_t steps = step_count;
    /* small counts replay the trace several times (fresh characters each time, not
     * timed) so that every figure averages at least ~200k updates */
    uint64_t per_rep = steps * count, reps = per_rep >= 200000 ? 1 : (200000 + per_rep - 1) / per_rep;
    double wall = 0.0, plain = 0.0;
    uint64_t loco = 0;
    for (int profiled = 1; profiled >= 0; --profiled)
        for (uint64_t rep = 0; rep < reps; ++rep) {
            for (uint32_t i = 0; i < count; ++i) {
                pp_character_destroy(chs[i]);
                chs[i] = NULL;
                pp_character_create(def, NULL, &chs[i], NULL);
            }
            double w0 = clock_now(NULL);
            for (uint64_t k = 0; k < steps; ++k) {
                pp_phone_sample s;
                pp_trace_sample_at(trace, t0 + (double)k * dt, &s);
                for (uint32_t i = 0; i < count; ++i) {
                    if (!chs[i]) continue;
                    if (profiled) {
                        pp_character_frame f;
                        pp_character_update(chs[i], &s, (float)dt, &f, &prof, NULL);
                        loco += f.p_dim > 0;
                    } else {
                        pp_character_update(chs[i], &s, (float)dt, NULL, NULL, NULL);
                    }
                }
            }
            if (profiled) wall += clock_now(NULL) - w0;
            else plain += clock_now(NULL) - w0;
        }
    const double n = (double)prof.updates;
    const uint32_t joints = pp_character_def_skeleton(def)->joint_count;
    printf("bench: %u character(s), %llu steps x %llu replays, %u joints, %.0f%% of updates in locomotion\n", count,
           (unsigned long long)steps, (unsigned long long)reps, joints, n > 0 ? 100.0 * (double)loco / n : 0.0);
    printf("  %-16s %12s %12s\n", "stage", "us/update", "ns/joint");
    double sum = 0.0;
    for (int s = 0; s < PP_STAGE_COUNT_; ++s) {
        double us = prof.seconds[s] / n * 1e6;
        sum += us;
        printf("  %-16s %12.3f %12.1f\n", pp_character_stage_name((pp_character_stage)s), us, us * 1e3 / joints);
    }
    printf("  %-16s %12.3f %12.1f   (sum of stages, profiled)\n", "total", sum, sum * 1e3 / joints);
    printf("  %-16s %12.3f %12.1f   (wall, profiled)\n", "wall", wall / n * 1e6, wall / n * 1e9 / joints);
    printf("  %-16s %12.3f %12.1f   (wall, no profiling clock reads)\n", "unprofiled", plain / n * 1e6,
           plain / n * 1e9 / joints);
    for (uint32_t i = 0; i < count; ++i) pp_character_destroy(chs[i]);
    free(chs);
    return 0;
}

int main(int argc, char **argv) {
    const char *pack_path = NULL, *sm_path = NULL, *trace_path = NULL, *out_path = NULL, *mjson = NULL;
    bool metrics = false, quiet = false;
    pp_mapping out_mapping = PP_MAPPING_LOOKUP;
    double dt = 1.0 / 60.0;
    long bench_n = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        bool has_next = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); return 0; }
        if (!strcmp(a, "--version")) { printf("puppet-run %s\n", PP_VERSION_STRING); return 0; }
        if (!strcmp(a, "--metrics")) metrics = true;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) quiet = true;
        else if (!strcmp(a, "--sm") && has_next) sm_path = argv[++i];
        else if (!strcmp(a, "--trace") && has_next) trace_path = argv[++i];
        else if (!strcmp(a, "--out") && has_next) out_path = argv[++i];
        else if (!strcmp(a, "--metrics-json") && has_next) mjson = argv[++i];
        else if (!strcmp(a, "--mapping") && has_next) {
            const char *name = argv[++i];
            int found = -1;
            for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
                if (!strcmp(name, pp_mapping_name((pp_mapping)m))) found = m;
            if (found < 0) {
                fprintf(stderr, "puppet-run: --mapping takes lookup, baseline or thresholds, not '%s'\n", name);
                return 2;
            }
            out_mapping = (pp_mapping)found;
        }
        else if (!strcmp(a, "--dt") && has_next) {
            char *e;
            dt = strtod(argv[++i], &e);
            if (*e || !(dt > 1e-5 && dt <= 0.5)) { fprintf(stderr, "puppet-run: --dt must be in (1e-5, 0.5]\n"); return 2; }
        } else if (!strcmp(a, "--p-smoothing") && has_next) {
            char *e;
            double v = strtod(argv[++i], &e);
            if (*e || !(v >= 0.0 && v <= 10.0)) { fprintf(stderr, "puppet-run: --p-smoothing takes 0..10 s\n"); return 2; }
            g_p_smoothing = (float)v;
        } else if (!strcmp(a, "--bench") && has_next) {
            char *e;
            bench_n = strtol(argv[++i], &e, 10);
            if (*e || bench_n < 1 || bench_n > 1000000) { fprintf(stderr, "puppet-run: --bench takes 1..1000000\n"); return 2; }
        } else if (a[0] == '-') {
            fprintf(stderr, "puppet-run: unknown or incomplete option '%s' (see --help)\n", a);
            return 2;
        } else if (!pack_path) pack_path = a;
        else { fprintf(stderr, "puppet-run: unexpected argument '%s'\n", a); return 2; }
    }
    if (!pack_path || !sm_path || !trace_path) {
        fprintf(stderr, "puppet-run: PACK, --sm and --trace are required\n");
        usage(stderr);
        return 2;
    }
    pp_diag d = {0};
    pp_pack *pack = NULL;
    pp_sm_def *sm = NULL;
    pp_character_def *def = NULL;
    pp_trace trace = {0};
    int rc = 1;
    strbuf frames = {0}, js = {0};
    {
        /* outputs checked first: regular files or new ones, never one of the inputs */
        const char *ins[3] = {pack_path, sm_path, trace_path};
        if (out_path && pp_file_check_output(out_path, ins, 3, &d) != PP_OK) goto done;
        if (mjson && pp_file_check_output(mjson, ins, 3, &d) != PP_OK) goto done;
    }
    if (pp_pack_load_file(pack_path, NULL, &pack, &d) != PP_OK) goto done;
    if (pp_sm_def_load_file(sm_path, NULL, &sm, &d) != PP_OK) goto done;
    if (pp_trace_load_file(trace_path, NULL, &trace, &d) != PP_OK) goto done;
    pp_character_def_desc dd = {0};
    dd.pack_name = pack_path;
    if (pp_character_def_create(pack, sm, &dd, &def, &d) != PP_OK) goto done;
    if (pp_character_def_warning(def)[0] && !quiet) fprintf(stderr, "puppet-run: warning: %s\n", pp_character_def_warning(def));
    if (bench_n > 0) {
        rc = bench(def, &trace, dt, (uint32_t)bench_n);
        goto done;
    }
    run_result res[PP_MAPPING_COUNT_];
    const bool want_metrics = metrics || mjson;
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
        if ((m == 0 || want_metrics || m == (int)out_mapping) &&
            replay(def, &trace, dt, (pp_mapping)m, out_path && m == (int)out_mapping ? &frames : NULL, &res[m], &d) != PP_OK)
            goto done;
    if (frames.oom || js.oom) { pp_diag_set(&d, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory"); goto done; }
    if (mjson) {
        sb_printf(&js, "{\n");
        for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
            json_metrics(&js, pp_mapping_name((pp_mapping)m), &res[m], m == PP_MAPPING_COUNT_ - 1);
        sb_printf(&js, "}\n");
        if (js.oom) { pp_diag_set(&d, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory"); goto done; }
    }
    /* every output is complete before any is written */
    if (out_path && pp_file_write_atomic(out_path, frames.p ? frames.p : "", frames.len, &d) != PP_OK) goto done;
    if (mjson && pp_file_write_atomic(mjson, js.p, js.len, &d) != PP_OK) goto done;
    if (!quiet) {
        printf("%s: %u samples, %.2f s, dt %.4f s; states: %s\n", trace_path, trace.sample_count,
               pp_trace_end(&trace) - pp_trace_start(&trace), dt, res[0].states);
        if (want_metrics) {
            printf("  %-11s %11s %10s %8s %12s %11s %10s %10s %10s\n", "mapping", "skate mean", "skate p95", "skating",
                   "stance mean", "stance p95", "speed err", "speed err", "after IK");
            printf("  %-11s %11s %10s %8s %12s %11s %10s %10s %10s\n", "", "cm/s", "cm/s", "ratio", "cm/s", "cm/s",
                   "mean %", "p95 %", "cm/s");
            for (int m = 0; m < PP_MAPPING_COUNT_; ++m) {
                const pp_metrics_summary *s = &res[m].metrics;
                char c[9][16];
                const bool nsk = skate_na(&res[m]) != NULL, nsp = speed_na(&res[m]) != NULL;
                const double v[9] = {s->foot_skate_mean_cm_s, s->foot_skate_p95_cm_s, s->skating_ratio,
                                     s->stance_skate_mean_cm_s, s->stance_skate_p95_cm_s, s->speed_error_mean_pct,
                                     s->speed_error_p95_pct, s->final_skate_mean_cm_s, 0.0};
                for (int q = 0; q < 8; ++q) {
                    const bool na = (q == 5 || q == 6) ? nsp : nsk;
                    if (na) snprintf(c[q], sizeof c[q], "n/a");
                    else snprintf(c[q], sizeof c[q], q == 2 ? "%.3f" : "%.2f", v[q]);
                }
                printf("  %-11s %11s %10s %8s %12s %11s %10s %10s %10s\n", pp_mapping_name((pp_mapping)m), c[0], c[1],
                       c[2], c[3], c[4], c[5], c[6], c[7]);
            }
            if (skate_na(&res[0])) printf("  foot skate n/a: %s\n", skate_na(&res[0]));
            if (speed_na(&res[0])) printf("  speed error n/a: %s\n", speed_na(&res[0]));
            double l = res[0].metrics.foot_skate_mean_cm_s;
            double ls = res[0].metrics.stance_skate_mean_cm_s;
            if (l > 0 && ls > 0 && !skate_na(&res[0]))
                printf("  mean skate relative to lookup: baseline %.1fx (stance %.1fx), thresholds %.1fx (stance %.1fx)\n",
                       res[1].metrics.foot_skate_mean_cm_s / l, res[1].metrics.stance_skate_mean_cm_s / ls,
                       res[2].metrics.foot_skate_mean_cm_s / l, res[2].metrics.stance_skate_mean_cm_s / ls);
        }
    }
    rc = 0;
    if (want_metrics && skate_na(&res[0]) && speed_na(&res[0])) {
        /* metrics asked for and nothing measured: a table of n/a is not a result */
        fprintf(stderr, "puppet-run: metrics: nothing was measured (foot skate: %s; speed error: %s)\n",
                skate_na(&res[0]), speed_na(&res[0]));
        rc = 3;
    }
done:
    if (rc != 0 && d.message[0]) fprintf(stderr, "puppet-run: %s\n", d.message);
    free(frames.p);
    free(js.p);
    pp_trace_free(&trace);
    pp_character_def_destroy(def);
    pp_sm_def_destroy(sm);
    pp_pack_destroy(pack);
    return rc;
}
