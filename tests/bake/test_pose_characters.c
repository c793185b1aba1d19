/* test_pose_characters.c: the fused blend (pp_sync_blend_run) is the reference blend
 * (pp_sample_run per layer, pp_blend_run) on every real character: the committed content
 * (content/...) and the shared ones (../shared/data, skipped one by one when absent; exit 77
 * when none of them is there and no committed one could be read either).
 *
 * Measured where it matters, in model space: every joint's position after local-to-model,
 * in metres, at random phases that fall between frames, with random weights over two and
 * three clips, in both sync modes. Bound: 1e-5 m. */
#include "pp_test.h"
#include "pp_bake.h"
#include "pp_import.h"
#include "pp_manifest.h"
#include "pp_pose.h"

#include <stdlib.h>
#include <string.h>

#define MAX_J 512
#define BOUND_M 1e-5

typedef struct character { const char *manifest; int shared; } character;

static const character k_characters[] = {
    {"content/puppet/puppet.bake.yaml", 0},
    {"content/puppet_negz/puppet_negz.bake.yaml", 0},
    {"content/quadruped/quadruped.bake.yaml", 0},
    {"tests/bake/data/knight.bake.yaml", 1},
    {"tests/bake/data/robot.bake.yaml", 1},
    {"tests/bake/data/quaternius.bake.yaml", 1},
    {"tests/bake/data/kaykit_medium.bake.yaml", 1},
    {"tests/bake/data/cmu.bake.yaml", 1},
};

static uint32_t rng_state = 12345u;
static float rnd(void) {
    rng_state = rng_state * 1664525u + 1013904223u;
    return (float)(rng_state >> 8) / 16777216.0f;
}

static pp_transform g_scratch[3][MAX_J], g_ref[MAX_J], g_fused[MAX_J];
static pp_mat4 g_mref[MAX_J], g_mfused[MAX_J];

/* Max model-space joint distance (m) between fused and reference over random phases. */
static double compare(const pp_skeleton *sk, const pp_sync_clip *layers, uint32_t count, pp_sync_mode mode,
                      uint32_t phases, double *out_alpha_mid) {
    double worst = 0.0;
    for (uint32_t it = 0; it < phases; ++it) {
        float phase = rnd();
        float ratio[3];
        pp_sync_ratios(layers, count, phase, mode, ratio, NULL);
        pp_blend_layer bl[3];
        for (uint32_t i = 0; i < count; ++i) {
            const pp_clip *c = layers[i].clip;
            pp_sample_job sj = {c, ratio[i], g_scratch[i], MAX_J};
            PP_CHECK_EQ_INT(pp_sample_run(&sj), PP_OK);
            bl[i].pose = g_scratch[i];
            bl[i].weight = layers[i].weight;
            if (c->frame_count > 1) {
                double t = (double)ratio[i] * (double)(c->frame_count - 1);
                double a = t - floor(t);
                if (a > 0.2 && a < 0.8) *out_alpha_mid += 1.0;
            }
        }
        pp_blend_job bj = {bl, count, sk->rest, sk->joint_count, g_ref};
        PP_CHECK_EQ_INT(pp_blend_run(&bj), PP_OK);
        pp_sync_blend_job fj = {sk, layers, count, phase, g_fused, MAX_J, mode, ratio};
        PP_CHECK_EQ_INT(pp_sync_blend_run(&fj), PP_OK);
        pp_local_to_model_job a = {sk, g_ref, g_mref, MAX_J, NULL}, b = {sk, g_fused, g_mfused, MAX_J, NULL};
        PP_CHECK_EQ_INT(pp_local_to_model_run(&a), PP_OK);
        PP_CHECK_EQ_INT(pp_local_to_model_run(&b), PP_OK);
        for (uint32_t j = 0; j < sk->joint_count; ++j) {
            double d = (double)pp_v3_len(pp_v3_sub(pp_mat4_translation(&g_mref[j]), pp_mat4_translation(&g_mfused[j])));
            if (!(d <= worst)) worst = d; /* NaN propagates as a failure */
        }
    }
    return worst;
}

static int check_character(const character *ch, const char *shared_base) {
    size_t size = 0;
    char *text = pp_test_manifest_text(ch->manifest, shared_base, &size);
    if (!text) {
        PP_CHECK_MSG(ch->shared, "%s: cannot read the manifest", ch->manifest);
        return 0;
    }
    pp_manifest *m = NULL;
    pp_diag d = {0};
    pp_result r = pp_manifest_load_memory(text, size, ch->manifest, NULL, &m, &d);
    free(text);
    if (r != PP_OK) {
        /* a shared character whose files are absent is skipped; anything else fails */
        PP_CHECK_MSG(ch->shared, "%s: %s", ch->manifest, d.message);
        if (ch->shared) printf("  %s: skipped (%s)\n", ch->manifest, d.message);
        return 0;
    }
    pp_imported *imp = NULL;
    r = pp_bake_import_manifest(m, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s: %s", ch->manifest, d.message);
    if (r != PP_OK) {
        pp_manifest_destroy(m);
        return 0;
    }
    const pp_skeleton *sk = &imp->skeleton;
    PP_CHECK(sk->joint_count <= MAX_J);
    double worst = 0.0, mid = 0.0;
    uint32_t samples = 0;
    if (sk->joint_count <= MAX_J && imp->clip_count >= 1) {
        for (uint32_t combo = 0; combo < 12; ++combo) {
            uint32_t count = imp->clip_count < 2 ? 1u : (combo % 2 ? 2u : (imp->clip_count >= 3 ? 3u : 2u));
            pp_sync_clip layers[3];
            for (uint32_t i = 0; i < count; ++i) {
                layers[i].clip = &imp->clips[(combo + i) % imp->clip_count];
                layers[i].weight = 0.05f + rnd();
            }
            const pp_sync_mode mode = combo % 3 == 2 ? PP_SYNC_CONTACTS : PP_SYNC_PHASE;
            double w = compare(sk, layers, count, mode, 40, &mid);
            if (!(w <= worst)) worst = w;
            samples += 40 * count;
        }
    }
    printf("  %-45s %3u joints %2u clips: max |fused - reference| = %.3g m (%u layer samples, %.0f%% mid-frame)\n",
           ch->manifest, sk->joint_count, imp->clip_count, worst, samples, samples ? 100.0 * mid / samples : 0.0);
    PP_CHECK_MSG(worst <= BOUND_M, "%s: fused differs from the reference by %.3g m in model space", ch->manifest,
                 worst);
    /* the phases must really fall between frames (a phase on a frame hides the difference) */
    PP_CHECK_MSG(samples == 0 || mid > 0.4 * samples, "%s: too few phases between frames", ch->manifest);
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
    return 1;
}

static int g_checked = 0;

static void test_fused_is_reference_on_characters(void) {
    const char *base = getenv("PP_SHARED_DIR") ? getenv("PP_SHARED_DIR") : PP_SHARED_DIR;
    for (size_t i = 0; i < sizeof k_characters / sizeof k_characters[0]; ++i)
        g_checked += check_character(&k_characters[i], base);
}

int main(void) {
    PP_RUN(test_fused_is_reference_on_characters);
    PP_CHECK_MSG(g_checked >= 3, "only %d characters checked (the committed ones are always there)", g_checked);
    return pp_test_finish();
}
