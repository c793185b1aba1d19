/* test_analysis_rate.c: the measured speeds do not depend on the rate the clips are stored at
 * (issue 15). Faithful clips keep each source's own rate (24, 30, 48, 60 Hz) and raise it by
 * integer multiples until within clip_tolerance, so one blend space mixes rates. The same
 * character is baked twice: as its manifest says (faithful rates, or the puppet's 30 Hz), and
 * resampled at 240 Hz, a multiple of every source rate here (24, 30, 48, 60), so that both
 * packs hold the same motion (LINEAR keys: a finer uniform grid reproduces the same curves).
 * Every clip's measured speed, its sync marker and every probe of every blend space must
 * agree. Before the analysis sampled clips on a fixed time grid (pp_analysis.h), the
 * Quaternius run measured 2.49 m/s stored at 24 Hz, 3.03 at 48 and 3.43 at 96.
 * Shared characters (../shared/data) are skipped one by one when absent; the committed puppet
 * always runs. */
#include "pp_test.h"
#include "pp_bake.h"
#include "pp_import.h"
#include "pp_manifest.h"
#include "pp_rig.h"
#include "pp_check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FINE_RATE 240.0f
#define CLIP_SPEED_REL 0.01   /* clip speeds: 1% ... */
#define CLIP_SPEED_ABS 0.01   /* ... or 1 cm/s for standing clips */
#define PROBE_SPEED_REL 0.02  /* probes: 2% of the table's fastest probe */
#define SYNC_TOL 0.02         /* sync marker: 2% of the cycle */

typedef struct character { const char *manifest; int shared; } character;

static const character k_characters[] = {
    {"content/puppet/puppet.bake.yaml", 0},
    {"tests/bake/data/quaternius.bake.yaml", 1},
    {"tests/bake/data/robot.bake.yaml", 1},
    {"tests/bake/data/knight.bake.yaml", 1},
};

typedef struct baked {
    pp_manifest *m;
    pp_imported *imp;
    pp_rig_info rig;
    pp_check_list checks;
    pp_bake_desc desc;
    pp_bake_result r;
    int ok;
} baked;

/* Bakes the manifest; rate > 0 resamples every clip at rate (the manifest's frame_rate). */
static int bake(const char *path, const char *shared_base, float rate, baked *b) {
    memset(b, 0, sizeof *b);
    size_t size = 0;
    char *text = pp_test_manifest_text(path, shared_base, &size);
    if (!text) return 0;
    pp_diag d = {0};
    pp_result res = pp_manifest_load_memory(text, size, path, NULL, &b->m, &d);
    free(text);
    if (res != PP_OK) {
        printf("  %s: %s\n", path, d.message);
        return 0;
    }
    if (rate > 0.0f) {
        b->m->frame_rate = rate;
        b->m->frame_rate_given = 1;
    }
    res = pp_bake_import_manifest(b->m, &b->imp, &d);
    if (res == PP_OK) res = pp_rig_prepare(b->m, b->imp, &b->rig, &b->checks, &d);
    PP_CHECK_MSG(res == PP_OK, "%s: %s", path, d.message);
    if (res != PP_OK) return 0;
    pp_bake_desc_from_manifest(b->m, b->imp, &b->rig, &b->desc);
    b->desc.threads = 2;
    res = pp_bake_run(&b->desc, &b->r, &d);
    PP_CHECK_MSG(res == PP_OK, "%s at %.0f Hz: %s", path, (double)rate, d.message);
    b->ok = res == PP_OK;
    return b->ok;
}

static void baked_free(baked *b) {
    if (b->ok) pp_bake_result_free(&b->r);
    pp_rig_info_free(&b->rig);
    pp_import_destroy(b->imp);
    pp_manifest_destroy(b->m);
}

static double clip_rate(const pp_clip *c) {
    return c->frame_count > 1 && c->duration > 0.0f ? (double)(c->frame_count - 1) / (double)c->duration : 0.0;
}

static double circ(double a, double b) {
    double d = fabs(a - b);
    d -= floor(d);
    return d > 0.5 ? 1.0 - d : d;
}

static int g_compared = 0;

static void check_character(const character *ch, const char *shared_base) {
    baked a, b;
    if (!bake(ch->manifest, shared_base, 0.0f, &a)) {
        PP_CHECK_MSG(ch->shared, "%s: cannot bake", ch->manifest);
        printf("  %s: skipped\n", ch->manifest);
        baked_free(&a);
        return;
    }
    if (!bake(ch->manifest, shared_base, FINE_RATE, &b)) {
        baked_free(&a);
        baked_free(&b);
        return;
    }
    PP_CHECK_EQ_INT((int)a.r.clip_count, (int)b.r.clip_count);
    for (uint32_t i = 0; i < a.r.clip_count && i < b.r.clip_count; ++i) {
        const pp_clip *ca = &a.r.clips[i], *cb = &b.r.clips[i];
        const double sa = ca->speed, sb = cb->speed;
        const double tol = fmax(CLIP_SPEED_ABS, CLIP_SPEED_REL * fmax(fabs(sa), fabs(sb)));
        printf("  %-38s %-14s %6.2f Hz: %.4f m/s sync %.3f | %6.2f Hz: %.4f m/s sync %.3f (%+.2f%%)\n",
               ch->manifest, ca->name, clip_rate(ca), sa, (double)ca->sync_phase, clip_rate(cb), sb,
               (double)cb->sync_phase, sa > 1e-6 ? 100.0 * (sb - sa) / sa : 0.0);
        PP_CHECK_MSG(fabs(sa - sb) <= tol, "%s clip %s: %.4f m/s at %.2f Hz, %.4f m/s at %.2f Hz", ch->manifest,
                     ca->name, sa, clip_rate(ca), sb, clip_rate(cb));
        PP_CHECK_MSG(circ(ca->sync_phase, cb->sync_phase) <= SYNC_TOL, "%s clip %s: sync %.3f at %.2f Hz, %.3f at %.2f Hz",
                     ch->manifest, ca->name, (double)ca->sync_phase, clip_rate(ca), (double)cb->sync_phase,
                     clip_rate(cb));
    }
    PP_CHECK_EQ_INT((int)a.r.space_count, (int)b.r.space_count);
    for (uint32_t s = 0; s < a.r.space_count && s < b.r.space_count; ++s) {
        const pp_bake_space *pa = &a.r.spaces[s], *pb = &b.r.spaces[s];
        if (!pa->has_probe || !pb->has_probe) continue;
        const pp_lookup_table *ta = &pa->probe.table, *tb = &pb->probe.table;
        PP_CHECK_EQ_INT((int)ta->probe_count, (int)tb->probe_count);
        PP_CHECK_EQ_INT((int)ta->dim, (int)tb->dim);
        if (ta->probe_count != tb->probe_count || ta->dim != tb->dim) continue;
        double umax = 0.0, worst = 0.0;
        uint32_t wk = 0;
        for (uint32_t k = 0; k < ta->probe_count * ta->dim; ++k) umax = fmax(umax, fabs((double)ta->probe_u[k]));
        for (uint32_t k = 0; k < ta->probe_count * ta->dim; ++k) {
            double e = fabs((double)ta->probe_u[k] - (double)tb->probe_u[k]);
            if (e > worst) { worst = e; wk = k; }
        }
        printf("  %-38s space %-10s %u probes: max |u(as baked) - u(%.0f Hz)| %.4f (%.2f%% of %.3f)\n", ch->manifest,
               pa->name, ta->probe_count, (double)FINE_RATE, worst, umax > 0.0 ? 100.0 * worst / umax : 0.0, umax);
        PP_CHECK_MSG(worst <= PROBE_SPEED_REL * umax, "%s space %s: probe %u measures %.4f, at %.0f Hz %.4f", ch->manifest,
                     pa->name, wk / ta->dim, (double)ta->probe_u[wk], (double)FINE_RATE, (double)tb->probe_u[wk]);
    }
    ++g_compared;
    baked_free(&a);
    baked_free(&b);
}

static void test_speeds_do_not_depend_on_the_storage_rate(void) {
    const char *base = getenv("PP_SHARED_DIR") ? getenv("PP_SHARED_DIR") : PP_SHARED_DIR;
    for (size_t i = 0; i < sizeof k_characters / sizeof k_characters[0]; ++i) check_character(&k_characters[i], base);
}

int main(void) {
    PP_RUN(test_speeds_do_not_depend_on_the_storage_rate);
    PP_CHECK_MSG(g_compared >= 1, "no character compared (the committed puppet is always there)");
    return pp_test_finish();
}
