/* test_locomotion.c: the character on a pack made here from the fixtures with a lookup
 * table measured by bake/pp_probe.h: name binding errors, speed-true locomotion inside
 * the border (delivered within 3% of requested), foot skate against the two baselines,
 * projection + speed-up beyond the border, facing, the scenario traces' state
 * sequences, and determinism. */
#include "pp_test.h"
#include "character_fixture.h"
#include "pp_trace.h"
#include "pp_probe.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static cf_pack g_pack;
static pp_sm_def *g_sm;
static pp_character_def *g_def;

static void trace_path(const char *name, char *out, size_t cap) {
    snprintf(out, cap, "%s/content/puppet/traces/%s.trace", PP_SOURCE_DIR, name);
}

static int cmp_float_asc(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static pp_sm_def *load_sm(const char *text, pp_diag *d) {
    pp_sm_def *sm = NULL;
    if (pp_sm_def_load_memory(text, strlen(text), "test.sm.yaml", NULL, &sm, d) != PP_OK) return NULL;
    return sm;
}

static void test_bind_errors(void) {
    pp_diag d = {0};
    const char *bad_clip =
        "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion}\n  rag: {logic: ragdoll}\n"
        "  jump: {logic: jump, params: {clip: run, landing_clip: crouch_idel}}\n";
    pp_sm_def *sm = load_sm(bad_clip, &d);
    PP_CHECK_MSG(sm != NULL, "%s", d.message);
    if (!sm) return;
    pp_character_def *def = NULL;
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, sm, NULL, &def, &d), PP_ERR_NOT_FOUND);
    PP_CHECK(def == NULL);
    /* positioned like the loader's errors, at the param's value, with a suggestion and
     * the valid names */
    PP_CHECK_MSG(strstr(d.message, "test.sm.yaml:6:57: error: state 'jump': landing_clip 'crouch_idel' is not a clip of") &&
                     strstr(d.message, "(did you mean 'crouch_idle'?)") &&
                     strstr(d.message, "idle, walk, run, crouch_idle, crouch_walk"),
                 "message: %s", d.message);
    PP_CHECK_EQ_INT(d.line, 6);
    PP_CHECK_EQ_INT(d.col, 57);
    pp_sm_def_destroy(sm);

    const char *bad_bs = "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion, params: {blendspace: loco2}}\n"
                         "  rag: {logic: ragdoll}\n";
    sm = load_sm(bad_bs, &d);
    if (!sm) return;
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, sm, NULL, &def, &d), PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "test.sm.yaml:4:50: error: state 'loco': blendspace 'loco2' is not a blend space") &&
                     strstr(d.message, "its blend spaces are locomotion"),
                 "%s", d.message);
    pp_sm_def_destroy(sm);
    /* a defaulted name that the pack lacks: positioned at the state, and said so */
    const char *bad_default = "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion}\n  rag: {logic: ragdoll}\n"
                              "  up: {logic: get_up, params: {face_down_clip: idle}}\n";
    sm = load_sm(bad_default, &d);
    if (!sm) return;
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, sm, NULL, &def, &d), PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "test.sm.yaml:6:3: error: state 'up': face_up_clip 'get_up'") &&
                     strstr(d.message, "(the default: the state does not set it)"),
                 "%s", d.message);
    pp_sm_def_destroy(sm);

    /* stride_match between 0 and 1 is neither off nor a play-rate bound: the loader
     * refuses it, at its value (parameter checks live in one place, pp_sm) */
    const char *bad_stride = "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion, params: {stride_match: 0.5}}\n"
                             "  rag: {logic: ragdoll}\n";
    sm = load_sm(bad_stride, &d);
    PP_CHECK(sm == NULL);
    PP_CHECK_EQ_INT(d.code, PP_ERR_SCHEMA);
    PP_CHECK_MSG(strstr(d.message, "test.sm.yaml:4:52: error: states.loco.params.stride_match = 0.5: 0 (off) or a "
                                   "value in [1, 8]"),
                 "%s", d.message);
    pp_sm_def_destroy(sm);
    /* a pack without lookup table */
    cf_pack plain;
    PP_CHECK_EQ_INT(cf_pack_create(&plain, 0, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_character_def_create(plain.pack, g_sm, NULL, &def, &d), PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "no lookup table"), "%s", d.message);
    cf_pack_destroy(&plain);
}

/* Replays a trace; per-segment mean requested / delivered speed. */
typedef struct segment {
    double t0, t1;
    double req, del; int n, nd; double factor; int outside;
    float values[1024];        /* delivered speed per frame (median = how the probes measure) */
} segment;

static double seg_median(segment *s) { return pp_median(s->values, (uint32_t)s->nd); }

static pp_result replay_segments(const char *name, pp_mapping m, segment *segs, int nseg, pp_metrics_summary *sum,
                                 char *states, size_t cap) {
    char path[512];
    trace_path(name, path, sizeof path);
    pp_trace tr;
    pp_diag d = {0};
    pp_result r = pp_trace_load_file(path, NULL, &tr, &d);
    if (r != PP_OK) { printf("%s\n", d.message); return r; }
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.mapping = m;
    pp_character *ch = NULL;
    r = pp_character_create(g_def, &cd, &ch, &d);
    pp_metrics met;
    pp_metrics_init(&met, NULL);
    const double dt = 1.0 / 60.0, t0 = pp_trace_start(&tr);
    const uint64_t steps = (uint64_t)floor((pp_trace_end(&tr) - t0) / dt) + 1;
    size_t used = 0;
    states[0] = '\0';
    for (uint64_t k = 0; k < steps && r == PP_OK; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, t0 + (double)k * dt, &s);
        pp_character_frame f;
        r = pp_character_update(ch, &s, (float)dt, &f, NULL, &d);
        if (r != PP_OK) break;
        if (k == 0 || f.state_changed) {
            int n = snprintf(states + used, cap - used, "%s%s", k ? ">" : "", f.state_name);
            if (n > 0 && (size_t)n < cap - used) used += (size_t)n;
        }
        if (k) pp_metrics_add(&met, &f, (float)dt);
        for (int i = 0; i < nseg; ++i)
            if (s.time >= segs[i].t0 && s.time < segs[i].t1) {
                segs[i].req += f.requested_speed;
                segs[i].n++;
                segs[i].factor += f.speed_factor;
                segs[i].outside += !f.inside;
                if (f.has_delivered_speed && segs[i].nd < 1024) {
                    segs[i].del += f.delivered_speed;
                    segs[i].values[segs[i].nd++] = f.delivered_speed;
                }
            }
    }
    if (r == PP_OK) r = pp_metrics_finish(&met, sum);
    pp_metrics_free(&met);
    pp_character_destroy(ch);
    pp_trace_free(&tr);
    return r;
}

/* Segments of speed_sweep.trace where the requested speed holds (see make_traces.py). */
static const double k_segments[6][2] = {{2.5, 5}, {6.5, 9}, {10.5, 13}, {18.5, 21}, {22.5, 25}, {26.5, 29}};

static void test_speed_sweep(void) {
    static segment segs[PP_MAPPING_COUNT_][6];
    pp_metrics_summary sum[PP_MAPPING_COUNT_];
    char states[256];
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m) {
        for (int i = 0; i < 6; ++i) {
            memset(&segs[m][i], 0, sizeof segs[m][i]);
            segs[m][i].t0 = k_segments[i][0];
            segs[m][i].t1 = k_segments[i][1];
        }
        PP_CHECK_EQ_INT(replay_segments("speed_sweep", (pp_mapping)m, segs[m], 6, &sum[m], states, sizeof states), PP_OK);
        PP_CHECK_MSG(strcmp(states, "locomotion") == 0, "states %s", states);
    }
    for (int i = 0; i < 6; ++i) {
        segment *g = &segs[0][i];
        double req = g->req / g->n, del = seg_median(g), base = seg_median(&segs[1][i]);
        double err = 100.0 * (del - req) / req;
        printf("  segment %4.1f-%4.1f s: requested %.3f m/s, delivered %.3f m/s (%+6.2f%%; baseline %+6.2f%%)\n", g->t0,
               g->t1, req, del, err, 100.0 * (base - req) / req);
        PP_CHECK_EQ_INT(g->outside, 0);
        PP_CHECK(g->nd > g->n / 4);
        /* 3% where the probes are dense enough; the fixture's slow blends (idle + a little
         * walk) change speed by 0.09 m/s per probe step of p (1/32): 10% there */
        double tol = req >= 0.34 ? 3.0 : 10.0;
        PP_CHECK_MSG(fabs(err) <= tol, "segment %d: delivered %.4f vs requested %.4f (%.2f%% > %.0f%%)", i, del, req,
                     err, tol);
        PP_CHECK(fabs(del - req) < fabs(base - req) || req > 1.0);
    }
    /* bake and play agree (one stance-foot rule, runtime/pp_stance.h): at 1.4 m/s the
     * lookup plays the walk alone, and the character's delivered speed (median over the
     * hold) is the speed the bake's probe measures for the walk */
    {
        const pp_fixture *fx = g_pack.fixture;
        pp_measurement wm;
        pp_diag md = {0};
        PP_CHECK_EQ_INT(pp_probe_measure_clip(&fx->skeleton, &fx->clips[1], (const int32_t[]){fx->left_foot, fx->right_foot},
                                              2, &wm, &md), PP_OK);
        const double play = seg_median(&segs[0][1]);
        printf("  walk: bake %.4f m/s (stance foot), play %.4f m/s (delivered, median)\n", (double)wm.ground_speed, play);
        PP_CHECK_MSG(fabs(play - (double)wm.ground_speed) <= 0.005 * (double)wm.ground_speed,
                     "bake %.4f vs play %.4f m/s", (double)wm.ground_speed, play);
        PP_CHECK_NEAR(wm.ground_forward, wm.ground_speed, 1e-3 * (double)wm.ground_speed);   /* walks +Z */
        PP_CHECK_NEAR(wm.ground_lateral, 0.0, 1e-3);
    }
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
        printf("  %-10s skate mean %6.2f cm/s p95 %6.2f ratio %.3f | stance %6.2f cm/s | speed error %6.2f%%\n",
               pp_mapping_name((pp_mapping)m), sum[m].foot_skate_mean_cm_s, sum[m].foot_skate_p95_cm_s,
               sum[m].skating_ratio, sum[m].stance_skate_mean_cm_s, sum[m].speed_error_mean_pct);
    PP_CHECK(sum[0].skate_samples > 1000);
    /* the fixture is a hard case (its idle labels both feet in contact while the walk
     * swings one): the lookup must still beat both baselines on every measure */
    PP_CHECK_MSG(sum[0].stance_skate_mean_cm_s * 2.0 <= sum[1].stance_skate_mean_cm_s, "stance skate %.2f vs %.2f",
                 sum[0].stance_skate_mean_cm_s, sum[1].stance_skate_mean_cm_s);
    PP_CHECK(sum[0].stance_skate_mean_cm_s < sum[2].stance_skate_mean_cm_s);
    PP_CHECK(sum[0].foot_skate_mean_cm_s < sum[1].foot_skate_mean_cm_s);
    PP_CHECK(sum[0].foot_skate_mean_cm_s < sum[2].foot_skate_mean_cm_s);
    /* delivered speed is signed along the requested direction: a contact foot that the
     * fixture's idle-dominated slow blends drag forward counts against every mapping (it
     * was hidden by the magnitude before: lookup 37% against baseline 71% since) */
    PP_CHECK_MSG(sum[0].speed_error_mean_pct * 1.6 < sum[1].speed_error_mean_pct, "speed error %.2f vs %.2f",
                 sum[0].speed_error_mean_pct, sum[1].speed_error_mean_pct);
    PP_CHECK(sum[0].speed_error_mean_pct < sum[2].speed_error_mean_pct);
}

static void test_scenarios(void) {
    static const struct { const char *trace; const char *states; pp_jump_fault fault; } cases[] = {
        {"crouched_walk", "locomotion", PP_JUMP_OK},
        {"jump_valid", "locomotion>jump>locomotion", PP_JUMP_OK},
        {"jump_turn", "locomotion>jump>ragdoll", PP_JUMP_TURNED},
        {"jump_rise_twice", "locomotion>jump>ragdoll", PP_JUMP_ROSE_AGAIN},
        {"jump_stop", "locomotion>jump>ragdoll", PP_JUMP_STOPPED},
        {"lift_hold", "locomotion>ragdoll", PP_JUMP_OK},
        {"drop_get_up", "locomotion>ragdoll>get_up>locomotion", PP_JUMP_OK},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char path[512], states[256];
        trace_path(cases[i].trace, path, sizeof path);
        pp_metrics_summary s;
        pp_diag d = {0};
        pp_jump_fault fault;
        PP_CHECK_EQ_INT(cf_replay(g_def, path, PP_MAPPING_LOOKUP, &s, states, sizeof states, &fault, &d), PP_OK);
        printf("  %-16s %-40s jump fault %-10s skate %5.2f cm/s, speed error %5.2f%%\n", cases[i].trace, states,
               pp_jump_fault_name(fault), s.foot_skate_mean_cm_s, s.speed_error_mean_pct);
        PP_CHECK_EQ_INT(fault, cases[i].fault);
        PP_CHECK(s.skate_samples > 0);
        PP_CHECK_MSG(strcmp(states, cases[i].states) == 0, "%s: states %s, expected %s",
                     cases[i].trace, states, cases[i].states);
    }
}


/* Transitions (pp_sm_blend): the paper machine on jump_valid (locomotion > jump >
 * locomotion) blended both ways. The velocity change of the pose (in the character's
 * frame) on entering the first frame of a new state, max over joints of
 * |x(k) - 2 x(k-1) + x(k-2)|: freezing the last pose stops every joint at once, while
 * inertialization carries the old motion on, so it must be clearly smaller at every
 * switch. Also reported: the peak over the blend (k-2 .. k+3), where both remove an
 * offset of the same size in the same time. */
static double g_run_max; /* the largest second difference over the whole run (take-off, landing) */
static double transition_peak(const char *blend, double *overall_p50, int *switches, double *entry) {
    size_t n = strlen(cf_sm_text);
    char *text = malloc(n + 64);
    const char *after = strstr(cf_sm_text, "version: 1\n");
    PP_CHECK(after != NULL);
    if (!after || !text) { free(text); return 0.0; }
    size_t head = (size_t)(after - cf_sm_text) + strlen("version: 1\n");
    memcpy(text, cf_sm_text, head);
    int w = snprintf(text + head, 64, "blend: %s\n", blend);
    memcpy(text + head + (size_t)w, cf_sm_text + head, n - head + 1);
    pp_diag d = {0};
    pp_sm_def *sm = load_sm(text, &d);
    free(text);
    PP_CHECK_MSG(sm != NULL, "%s", d.message);
    if (!sm) return 0.0;
    PP_CHECK_EQ_INT(pp_sm_def_blend(sm), strcmp(blend, "crossfade") == 0 ? PP_SM_BLEND_CROSSFADE : PP_SM_BLEND_INERTIALIZE);
    pp_character_def *def = NULL;
    pp_character *ch = NULL;
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, sm, NULL, &def, &d), PP_OK);
    if (def) PP_CHECK_EQ_INT(pp_character_create(def, NULL, &ch, &d), PP_OK);
    char path[512];
    trace_path("jump_valid", path, sizeof path);
    pp_trace tr;
    PP_CHECK_EQ_INT(pp_trace_load_file(path, NULL, &tr, &d), PP_OK);
    enum { MAXF = 4096, MAXJ = 64 };
    static pp_vec3 pos[MAXF][MAXJ];
    static bool changed[MAXF];
    static float acc[MAXF];
    uint32_t frames = 0, nj = 0;
    const double dt = 1.0 / 60.0, t0 = pp_trace_start(&tr);
    while (ch && frames < MAXF && t0 + frames * dt <= pp_trace_end(&tr)) {
        pp_phone_sample smp;
        pp_trace_sample_at(&tr, t0 + frames * dt, &smp);
        pp_character_frame f;
        if (pp_character_update(ch, &smp, (float)dt, &f, NULL, &d) != PP_OK) { PP_CHECK(0); break; }
        nj = f.joint_count < MAXJ ? f.joint_count : MAXJ;
        /* in the character's frame: the pose, not the root's own travel */
        const pp_quat inv = pp_quat_conjugate(f.root_rotation);
        for (uint32_t j = 0; j < nj; ++j)
            pos[frames][j] = pp_quat_rotate(inv, pp_v3_sub(pp_mat4_translation(&f.world[j]), f.root_position));
        changed[frames] = f.state_changed;
        ++frames;
    }
    double peak = 0.0;
    *switches = 0;
    for (int q = 0; q < 8; ++q) entry[q] = 0.0;
    for (uint32_t k = 1; k + 1 < frames; ++k) {
        float a = 0.0f;
        for (uint32_t j = 0; j < nj; ++j) {
            pp_vec3 s2 = pp_v3_add(pp_v3_sub(pos[k + 1][j], pp_v3_scale(pos[k][j], 2.0f)), pos[k - 1][j]);
            a = fmaxf(a, pp_v3_len(s2));
        }
        acc[k] = a;
        if (a > g_run_max) g_run_max = a;
    }
    for (uint32_t k = 1; k + 1 < frames; ++k) {
        if (!changed[k]) continue;
        if (*switches < 8 && k >= 2) entry[*switches] = acc[k - 1];
        ++*switches;
        for (uint32_t q = k > 2 ? k - 2 : 1; q <= k + 3 && q + 1 < frames; ++q) peak = fmax(peak, acc[q]);
        if (getenv("PP_DEBUG_TRANSITIONS"))
            for (uint32_t q = k > 4 ? k - 4 : 1; q <= k + 8 && q + 1 < frames; ++q)
                printf("    %s frame %u%s: %.2f mm\n", blend, q, q == k ? " (switch)" : "", acc[q] * 1000.0);
    }
    qsort(acc + 1, frames - 2, sizeof(float), cmp_float_asc);
    *overall_p50 = acc[1 + (frames - 2) / 2];
    pp_trace_free(&tr);
    pp_character_destroy(ch);
    pp_character_def_destroy(def);
    pp_sm_def_destroy(sm);
    return peak;
}

static void test_transitions(void) {
    double p50_x = 0.0, p50_i = 0.0, ex[8], ei[8];
    int sw_x = 0, sw_i = 0;
    g_run_max = 0.0;
    double x = transition_peak("crossfade", &p50_x, &sw_x, ex);
    g_run_max = 0.0;
    double i = transition_peak("inertialize", &p50_i, &sw_i, ei);
    /* take-off and landing switch clips inside the jump (stage_blend) and mid_jump's ratio
     * is rate-limited: the take-off alone was a 370 mm second difference without them;
     * the whole run's largest is 142 mm now */
    printf("  jump_valid: largest second difference over the run %.1f mm\n", g_run_max * 1000.0);
    PP_CHECK_MSG(g_run_max < 0.2, "a pop of %.1f mm", g_run_max * 1000.0);
    printf("  jump_valid: %d switches; peak |second difference| over the blends: crossfade %.2f mm, "
           "inertialize %.2f mm (median over all frames %.2f / %.2f mm)\n", sw_x, x * 1000.0, i * 1000.0,
           p50_x * 1000.0, p50_i * 1000.0);
    PP_CHECK(sw_x >= 2 && sw_x == sw_i);
    for (int k = 0; k < sw_x && k < 8; ++k) {
        printf("  switch %d: velocity change entering the new state: crossfade %.2f mm/frame, inertialize %.2f\n", k,
               ex[k] * 1000.0, ei[k] * 1000.0);
        PP_CHECK_MSG(ei[k] < 0.7 * ex[k], "switch %d: inertialize %.4f vs crossfade %.4f", k, ei[k], ex[k]);
    }
}

/* Facing: walking along +X turns the character from +Z towards +X at no more than
 * turn_rate (10 rad/s) per second; standing still keeps the facing; the root follows the
 * target on the ground. Samples made here (no trace file). */
static void test_facing_and_root(void) {
    pp_character *ch = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_character_create(g_def, NULL, &ch, &d), PP_OK);
    if (!ch) return;
    const float dt = 1.0f / 60.0f;
    float x = 0.0f, prev_yaw = 0.0f, max_step = 0.0f, yaw_at_stop = 0.0f, drift = 0.0f, max_root_err = 0.0f;
    bool ok = true;
    for (int k = 0; k < 300 && ok; ++k) {
        const float t = (float)k * dt;
        float v = t < 1.0f ? 0.0f : (t < 3.0f ? 1.0f : 0.0f);
        x += v * dt;
        pp_phone_sample s;
        s.time = t;
        s.position = pp_v3(x, 1.2f, -1.0f);
        s.orientation = (pp_quat){0.0f, 1.0f, 0.0f, 0.0f};
        s.touch = t >= 0.2f;
        pp_character_frame f;
        ok = pp_character_update(ch, &s, dt, &f, NULL, &d) == PP_OK;
        PP_CHECK(ok);
        if (k == 0) { prev_yaw = f.yaw; continue; }
        float step = fabsf(f.yaw - prev_yaw);
        if (step > max_step) max_step = step;
        prev_yaw = f.yaw;
        if (t > 1.5f && t < 3.0f && fabsf(f.root_position.x - x) > max_root_err) max_root_err = fabsf(f.root_position.x - x);
        if (t >= 3.5f && yaw_at_stop == 0.0f) yaw_at_stop = f.yaw;
        if (t > 3.5f) drift = fmaxf(drift, fabsf(f.yaw - yaw_at_stop));
        if (t < 0.9f) PP_CHECK_NEAR(f.yaw, 0.0, 1e-6);
        PP_CHECK_NEAR(f.root_position.y, 0.0, 1e-6);
        PP_CHECK(f.held == (t >= 0.2f));
    }
    printf("  facing: max turn %.4f rad/frame (limit %.4f), yaw after walking %.3f rad, root lag %.3f m\n", max_step,
           10.0 * dt, yaw_at_stop, max_root_err);
    PP_CHECK(max_step <= 10.0f * dt + 1e-4f);
    PP_CHECK_NEAR(yaw_at_stop, PP_PI / 2, 0.02);
    PP_CHECK(drift < 1e-6f);
    PP_CHECK(max_root_err < 0.05f);
    /* a sample going back in time is rejected by the stick, the character keeps its state */
    pp_phone_sample bad = {1.0, {0, 1.2f, -1}, {0, 1, 0, 0}, true};
    pp_character_frame f;
    PP_CHECK_EQ_INT(pp_character_update(ch, &bad, dt, &f, NULL, &d), PP_ERR_CORRUPT);
    PP_CHECK_EQ_INT(pp_character_update(ch, &bad, 0.0f, &f, NULL, &d), PP_ERR_INVALID_ARGUMENT);
    pp_character_destroy(ch);
}

/* Hot reload: rebinding onto a def made from edited text keeps the state when it still
 * exists, else moves to the new default; the old defs can be destroyed right away. */
static void test_rebind(void) {
    pp_diag d = {0};
    static char edited[4096];
    snprintf(edited, sizeof edited, "%s", cf_sm_text);
    char *states = strstr(edited, "states:\n");
    PP_CHECK(states != NULL);
    if (!states) return;
    /* add a state after "states:" */
    static char text2[4200];
    size_t head = (size_t)(states - edited) + strlen("states:\n");
    snprintf(text2, sizeof text2, "%.*s  wave: {logic: clip, params: {clip: walk, loop: true}}\n%s", (int)head, edited,
             edited + head);
    pp_sm_def *sm2 = load_sm(text2, &d);
    PP_CHECK_MSG(sm2 != NULL, "%s", d.message);
    const char *text3 = "version: 1\ndefault: limp\nstates:\n  limp: {logic: ragdoll}\n";
    pp_sm_def *sm3 = load_sm(text3, &d);
    PP_CHECK_MSG(sm3 != NULL, "%s", d.message);
    if (!sm2 || !sm3) return;
    pp_character_def *def1 = NULL, *def2 = NULL, *def3 = NULL;
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, g_sm, NULL, &def1, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, sm2, NULL, &def2, &d), PP_OK);
    PP_CHECK_EQ_INT(pp_character_def_create(g_pack.pack, sm3, NULL, &def3, &d), PP_OK);
    pp_character *ch = NULL;
    PP_CHECK_EQ_INT(pp_character_create(def1, NULL, &ch, &d), PP_OK);
    if (!ch || !def2 || !def3) return;
    pp_phone_sample s = {0.0, {0, 1.2f, -1}, {0, 1, 0, 0}, true};
    pp_character_frame f;
    int k = 0;
    for (; k < 60; ++k) {
        s.time = k / 60.0;
        s.position.z = -1.0f + 0.01f * (float)k;
        PP_CHECK_EQ_INT(pp_character_update(ch, &s, 1.0f / 60.0f, &f, NULL, &d), PP_OK);
    }
    pp_sm_step step;
    PP_CHECK_EQ_INT(pp_character_rebind(ch, def2, &step, &d), PP_OK);
    pp_character_def_destroy(def1);
    PP_CHECK(!step.changed);
    for (; k < 120; ++k) {
        s.time = k / 60.0;
        s.position.z = -1.0f + 0.01f * (float)k;
        PP_CHECK_EQ_INT(pp_character_update(ch, &s, 1.0f / 60.0f, &f, NULL, &d), PP_OK);
    }
    PP_CHECK(strcmp(f.state_name, "locomotion") == 0);
    PP_CHECK(f.requested_speed > 0.3f);
    PP_CHECK_EQ_INT(pp_character_rebind(ch, def3, &step, &d), PP_OK);
    pp_character_def_destroy(def2);
    PP_CHECK(step.changed && step.cause == PP_SM_CAUSE_RELOAD);
    for (; k < 180; ++k) {
        s.time = k / 60.0;
        PP_CHECK_EQ_INT(pp_character_update(ch, &s, 1.0f / 60.0f, &f, NULL, &d), PP_OK);
    }
    PP_CHECK(strcmp(f.state_name, "limp") == 0);
    pp_character_destroy(ch);
    pp_character_def_destroy(def3);
    pp_sm_def_destroy(sm2);
    pp_sm_def_destroy(sm3);
}

int main(void) {
    pp_diag d = {0};
    pp_result r = cf_pack_create(&g_pack, 1, &d);
    if (r != PP_OK) { printf("fixture pack: %s\n", d.message); return 1; }
    /* for puppet-run runs by hand and test_determinism */
    if (cf_pack_write(&g_pack, PP_BINARY_DIR "/test-tmp/character/fixture.pack", &d) != PP_OK)
        printf("note: %s\n", d.message);
    if (!g_pack.pack) return 1;
    g_sm = load_sm(cf_sm_text, &d);
    if (!g_sm) { printf("sm: %s\n", d.message); return 1; }
    if (pp_character_def_create(g_pack.pack, g_sm, NULL, &g_def, &d) != PP_OK) { printf("def: %s\n", d.message); return 1; }
    PP_RUN(test_bind_errors);
    PP_RUN(test_speed_sweep);
    PP_RUN(test_scenarios);
    PP_RUN(test_transitions);
    PP_RUN(test_facing_and_root);
    PP_RUN(test_rebind);
    pp_character_def_destroy(g_def);
    pp_sm_def_destroy(g_sm);
    cf_pack_destroy(&g_pack);
    return pp_test_finish();
}
