/* test_puppet.c: the default puppet as puppet-bake bakes it (content/puppet/
 * puppet.bake.yaml; the ctest fixture runtime/character/bake_puppet writes it to the
 * build tree): speed-true locomotion on the speed sweep (delivered within 3% of requested
 * in every hold inside the border), foot skate against the baselines, pushing beyond the
 * fastest run (projection + speed-up). Skips when the pack is absent. */
#include "pp_test.h"
#include "character_fixture.h"
#include "pp_trace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pp_pack *g_pack;
static pp_sm_def *g_sm, *g_sm_raw, *g_sm_noik;
static pp_character_def *g_def;      /* content/puppet/traces/locomotion_only.sm.yaml */
static pp_character_def *g_def_raw;  /* the same without stride matching: the lookup alone */
static pp_character_def *g_def_noik; /* the machine as authored without foot IK */

static int cmp_float(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

typedef struct hold { double t0, t1; double req_sum; int n, nd, outside; double factor_sum; float del[1024]; } hold;

enum { JERK_JOINTS = 64 };
static void replay(const pp_character_def *def, const char *trace, pp_mapping m, hold *holds, int nh,
                   pp_metrics_summary *sum, double *jerk_or_null) {
    static pp_vec3 hist[3][JERK_JOINTS];
    double jerk = 0.0;
    char path[512];
    snprintf(path, sizeof path, "%s/content/puppet/traces/%s.trace", PP_SOURCE_DIR, trace);
    pp_trace tr;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_trace_load_file(path, NULL, &tr, &d), PP_OK);
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.mapping = m;
    pp_character *ch = NULL;
    PP_CHECK_EQ_INT(pp_character_create(def, &cd, &ch, &d), PP_OK);
    if (!ch) return;
    pp_metrics met;
    pp_metrics_init(&met, NULL);
    const double dt = 1.0 / 60.0, t0 = pp_trace_start(&tr);
    const uint64_t steps = (uint64_t)floor((pp_trace_end(&tr) - t0) / dt) + 1;
    for (uint64_t k = 0; k < steps; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, t0 + (double)k * dt, &s);
        pp_character_frame f;
        if (pp_character_update(ch, &s, (float)dt, &f, NULL, &d) != PP_OK) { PP_CHECK(0); break; }
        PP_CHECK(strcmp(f.state_name, "locomotion") == 0);
        if (k) pp_metrics_add(&met, &f, (float)dt);
        /* largest second difference of a joint in the character's frame (pops) */
        const uint32_t nj = f.joint_count < JERK_JOINTS ? f.joint_count : JERK_JOINTS;
        const pp_quat inv = pp_quat_conjugate(f.root_rotation);
        for (uint32_t j = 0; j < nj; ++j) {
            hist[0][j] = hist[1][j];
            hist[1][j] = hist[2][j];
            hist[2][j] = pp_quat_rotate(inv, pp_v3_sub(pp_mat4_translation(&f.world[j]), f.root_position));
            if (k >= 2) {
                pp_vec3 a = pp_v3_add(pp_v3_sub(hist[2][j], pp_v3_scale(hist[1][j], 2.0f)), hist[0][j]);
                jerk = fmax(jerk, (double)pp_v3_len(a));
            }
        }
        for (int i = 0; i < nh; ++i)
            if (s.time >= holds[i].t0 && s.time < holds[i].t1) {
                holds[i].req_sum += f.requested_speed;
                holds[i].n++;
                holds[i].outside += !f.inside;
                holds[i].factor_sum += f.speed_factor;
                if (f.has_delivered_speed && holds[i].nd < 1024) holds[i].del[holds[i].nd++] = f.delivered_speed;
            }
    }
    PP_CHECK_EQ_INT(pp_metrics_finish(&met, sum), PP_OK);
    if (jerk_or_null) *jerk_or_null = jerk;
    pp_metrics_free(&met);
    pp_character_destroy(ch);
    pp_trace_free(&tr);
}

static double median(hold *h) {
    if (!h->nd) return 0.0;
    qsort(h->del, (size_t)h->nd, sizeof(float), cmp_float);
    return h->del[h->nd / 2];
}

static void test_speed_sweep(void) {
    static const double spans[6][2] = {{2.5, 5}, {6.5, 9}, {10.5, 13}, {18.5, 21}, {22.5, 25}, {26.5, 29}};
    static hold holds[PP_MAPPING_COUNT_][6], unused[6];
    pp_metrics_summary sum[PP_MAPPING_COUNT_], raw[PP_MAPPING_COUNT_];
    /* speeds: the lookup alone (no stride matching, which would warp the play rate
     * towards the requested speed); skate: the machine as authored */
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m) {
        memset(holds[m], 0, sizeof holds[m]);
        for (int i = 0; i < 6; ++i) { holds[m][i].t0 = spans[i][0]; holds[m][i].t1 = spans[i][1]; }
        replay(g_def_raw, "speed_sweep", (pp_mapping)m, holds[m], 6, &raw[m], NULL);
        replay(g_def, "speed_sweep", (pp_mapping)m, unused, 0, &sum[m], NULL);
    }
    for (int i = 0; i < 6; ++i) {
        hold *h = &holds[0][i];
        double req = h->req_sum / h->n, del = median(h), err = 100.0 * (del - req) / req;
        double base = median(&holds[1][i]), thr = median(&holds[2][i]);
        printf("  hold %4.1f-%4.1f s: requested %.3f, delivered %.3f m/s (%+5.2f%%); baseline %+6.2f%%, thresholds "
               "%+6.2f%%\n", h->t0, h->t1, req, del, err, 100.0 * (base - req) / req, 100.0 * (thr - req) / req);
        PP_CHECK_EQ_INT(h->outside, 0);
        PP_CHECK(h->nd > h->n / 4);
        PP_CHECK_MSG(fabs(err) <= 3.0, "hold %d: delivered %.4f vs requested %.4f (%+.2f%%)", i, del, req, err);
    }
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
        printf("  %-10s skate mean %6.2f p95 %6.2f cm/s ratio %.3f | stance %6.2f cm/s | speed error %6.2f%%\n",
               pp_mapping_name((pp_mapping)m), sum[m].foot_skate_mean_cm_s, sum[m].foot_skate_p95_cm_s,
               sum[m].skating_ratio, sum[m].stance_skate_mean_cm_s, sum[m].speed_error_mean_pct);
    printf("  without stride matching: skate mean lookup %.2f, baseline %.2f (%.2fx), thresholds %.2f cm/s\n",
           raw[0].foot_skate_mean_cm_s, raw[1].foot_skate_mean_cm_s,
           raw[1].foot_skate_mean_cm_s / raw[0].foot_skate_mean_cm_s, raw[2].foot_skate_mean_cm_s);
    /* the mapping alone (no stride matching for any): measured 5.5x and 4.4x */
    PP_CHECK(raw[0].foot_skate_mean_cm_s * 4.5 <= raw[1].foot_skate_mean_cm_s);
    PP_CHECK(raw[0].foot_skate_mean_cm_s * 3.0 <= raw[2].foot_skate_mean_cm_s);
    printf("  baseline / lookup mean skate: %.2fx (target 5x), thresholds / lookup: %.2fx\n",
           sum[1].foot_skate_mean_cm_s / sum[0].foot_skate_mean_cm_s,
           sum[2].foot_skate_mean_cm_s / sum[0].foot_skate_mean_cm_s);
    PP_CHECK(sum[0].skate_samples > 1000);
    /* The target: 5x against the linear baseline, every mapping with the same
     * runtime (stride matching, contact model). Measured 5.4x (1.45 vs 7.80 cm/s). It
     * was 5.3x (2.97 vs 15.74) when a majority vote held the swinging foot of the
     * baselines' idle-heavy blends "planted"; with the contact rule of PP_SYNC_CONTACTS
     * (pp_pose.h) it fell to 4.7x, until stride matching counted the planted foot's
     * drift from the changing blend weights as well as the phase step. Thresholds: 3.8x. */
    PP_CHECK_MSG(sum[0].foot_skate_mean_cm_s * 5.0 <= sum[1].foot_skate_mean_cm_s, "lookup %.2f vs baseline %.2f",
                 sum[0].foot_skate_mean_cm_s, sum[1].foot_skate_mean_cm_s);
    PP_CHECK(sum[0].foot_skate_mean_cm_s * 2.5 < sum[2].foot_skate_mean_cm_s);
    PP_CHECK(sum[0].stance_skate_mean_cm_s * 3.0 < sum[1].stance_skate_mean_cm_s);
    PP_CHECK(sum[0].foot_skate_mean_cm_s < 1.8);
    /* skating frames (contact foot above 0.5 m/s) are rare for all three (~0.1-0.2%) */
    PP_CHECK(sum[0].skating_ratio < 0.005);
    PP_CHECK(raw[0].speed_error_mean_pct * 5.0 < raw[1].speed_error_mean_pct);
    PP_CHECK(raw[0].speed_error_mean_pct < raw[2].speed_error_mean_pct);
}


/* Foot IK (foot_ik in locomotion_only.sm.yaml): the skate figures above measure the
 * animation; the output pose's planted feet stay put with the lookup (0.15 cm/s from
 * 1.45), while the baselines' locks slide: their idle-heavy blends lock a foot the walk
 * is swinging, and the leg cannot follow (baseline 4.08, thresholds 3.19). The IK must
 * not add pops: the largest second difference of a joint stays within 2x of the same
 * run without IK. */
static void test_foot_ik(void) {
    pp_metrics_summary s[PP_MAPPING_COUNT_], n0;
    double jerk_ik = 0.0, jerk_no = 0.0, j2;
    hold none[1];
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
        replay(g_def, "speed_sweep", (pp_mapping)m, none, 0, &s[m], m == 0 ? &jerk_ik : &j2);
    replay(g_def_noik, "speed_sweep", PP_MAPPING_LOOKUP, none, 0, &n0, &jerk_no);
    printf("  after foot IK: lookup %.2f cm/s (animation %.2f), baseline %.2f (%.1fx), thresholds %.2f (%.1fx)\n",
           s[0].final_skate_mean_cm_s, s[0].foot_skate_mean_cm_s, s[1].final_skate_mean_cm_s,
           s[1].final_skate_mean_cm_s / fmax(s[0].final_skate_mean_cm_s, 1e-6), s[2].final_skate_mean_cm_s,
           s[2].final_skate_mean_cm_s / fmax(s[0].final_skate_mean_cm_s, 1e-6));
    printf("  largest joint second difference: %.1f mm with foot IK, %.1f mm without\n", jerk_ik * 1000.0,
           jerk_no * 1000.0);
    PP_CHECK(n0.final_skate_mean_cm_s == n0.foot_skate_mean_cm_s);   /* no IK: output == animation */
    PP_CHECK(s[0].final_skate_mean_cm_s < 0.3 * s[0].foot_skate_mean_cm_s);
    PP_CHECK(s[0].final_skate_mean_cm_s < 1.5);
    PP_CHECK(s[0].final_skate_mean_cm_s * 5.0 < s[1].final_skate_mean_cm_s);
    PP_CHECK(s[0].final_skate_mean_cm_s * 5.0 < s[2].final_skate_mean_cm_s);
    PP_CHECK_MSG(jerk_ik < 2.0 * jerk_no, "foot IK pops: %.4f vs %.4f", jerk_ik, jerk_no);
}

static void test_beyond_the_border(void) {
    hold h[2];
    memset(h, 0, sizeof h);
    h[0].t0 = 2.5; h[0].t1 = 4.0;   /* 1.4 m/s: inside */
    h[1].t0 = 5.5; h[1].t1 = 8.0;   /* 2.4 m/s: beyond the fastest run */
    pp_metrics_summary sum;
    replay(g_def_raw, "beyond_run", PP_MAPPING_LOOKUP, h, 2, &sum, NULL);
    PP_CHECK_EQ_INT(h[0].outside, 0);
    PP_CHECK_NEAR(h[0].factor_sum / h[0].n, 1.0, 1e-6);
    PP_CHECK_EQ_INT(h[1].outside, h[1].n);
    double factor = h[1].factor_sum / h[1].n, req = h[1].req_sum / h[1].n, del = median(&h[1]);
    printf("  beyond: requested %.3f m/s, speed factor %.3f, delivered %.3f m/s (%+.2f%%)\n", req, factor, del,
           100.0 * (del - req) / req);
    PP_CHECK(factor > 1.3 && factor < 2.0);
    PP_CHECK_MSG(fabs(del - req) <= 0.03 * req, "delivered %.3f vs %.3f", del, req);
}

int main(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/test-tmp/character/puppet.pack", PP_BINARY_DIR);
    FILE *f = fopen(path, "rb");
    if (!f) pp_test_skip("no baked puppet (runtime/character/bake_puppet makes it with puppet-bake)");
    fclose(f);
    pp_diag d = {0};
    if (pp_pack_load_file(path, NULL, &g_pack, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    char sm[512];
    snprintf(sm, sizeof sm, "%s/content/puppet/traces/locomotion_only.sm.yaml", PP_SOURCE_DIR);
    if (pp_sm_def_load_file(sm, NULL, &g_sm, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    if (pp_character_def_create(g_pack, g_sm, NULL, &g_def, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    /* the same machine with stride_match 0 */
    FILE *sf = fopen(sm, "rb");
    if (!sf) return 1;
    static char text[16384];
    size_t n = fread(text, 1, sizeof text - 1, sf);
    fclose(sf);
    text[n] = 0;
    char *at = strstr(text, "stride_match: 1.5");
    PP_CHECK_MSG(at != NULL, "%s: no 'stride_match: 1.5'", sm);
    if (!at) return pp_test_finish();
    memcpy(at, "stride_match: 0  ", 17);
    if (pp_sm_def_load_memory(text, n, sm, NULL, &g_sm_raw, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    if (pp_character_def_create(g_pack, g_sm_raw, NULL, &g_def_raw, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    /* and the machine as authored without foot IK */
    memcpy(at, "stride_match: 1.5", 17);
    char *ik = strstr(text, "foot_ik: true");
    PP_CHECK_MSG(ik != NULL, "%s: no 'foot_ik: true'", sm);
    if (!ik) return pp_test_finish();
    memmove(ik + 14, ik + 13, n - (size_t)(ik + 13 - text) + 1);   /* "true" -> "false" */
    memcpy(ik, "foot_ik: false", 14);
    if (pp_sm_def_load_memory(text, n + 1, sm, NULL, &g_sm_noik, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    if (pp_character_def_create(g_pack, g_sm_noik, NULL, &g_def_noik, &d) != PP_OK) { printf("%s\n", d.message); return 1; }
    PP_RUN(test_speed_sweep);
    PP_RUN(test_foot_ik);
    PP_RUN(test_beyond_the_border);
    pp_character_def_destroy(g_def);
    pp_character_def_destroy(g_def_raw);
    pp_character_def_destroy(g_def_noik);
    pp_sm_def_destroy(g_sm);
    pp_sm_def_destroy(g_sm_raw);
    pp_sm_def_destroy(g_sm_noik);
    pp_pack_destroy(g_pack);
    return pp_test_finish();
}
