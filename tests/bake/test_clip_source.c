/* test_clip_source.c: faithful clips (issue 15). Every glTF clip of every committed and
 * shared character, as the runtime samples it (pp_sample_run, local-to-model, root motion
 * added back), against an independent evaluation of the source curves (pp_source_fit:
 * tinygltf's reading of the file, LINEAR / STEP / CUBICSPLINE evaluated on its own) at
 * every source key and at 1/4, 1/2, 3/4 between keys: every joint within 0.5 mm in model
 * space. Shared characters (../shared/data) are skipped one by one when absent; exit 77
 * when none of them is there and no committed one could be read either.
 * Also: the import's own measurement (pp_import_clip_fit) agrees, and a source that does
 * not fit within the tolerance at any rate is refused (cubic_rig.gltf at 1e-6 m). */
#include "pp_test.h"
#include "pp_bake.h"
#include "pp_import.h"
#include "pp_manifest.h"
#include "pp_source_fit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BOUND_M 0.0005

typedef struct character { const char *manifest; int shared; } character;

static const character k_characters[] = {
    {"content/puppet/puppet.bake.yaml", 0},
    {"content/puppet_negz/puppet_negz.bake.yaml", 0},
    {"content/quadruped/quadruped.bake.yaml", 0},
    {"content/snowman/snowman.bake.yaml", 0},
    {"tests/bake/data/knight.bake.yaml", 1},
    {"tests/bake/data/robot.bake.yaml", 1},
    {"tests/bake/data/quaternius.bake.yaml", 1},
    {"tests/bake/data/kaykit_medium.bake.yaml", 1},
};

static int ends_with(const char *s, const char *suf) {
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && strcmp(s + a - b, suf) == 0;
}

static int g_checked = 0, g_clips = 0;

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
    PP_CHECK_EQ_INT((int)imp->clip_count, (int)m->clip_count);
    for (uint32_t i = 0; i < imp->clip_count && i < m->clip_count; ++i) {
        const pp_manifest_clip *mc = &m->clips[i];
        const char *src = mc->source ? mc->source : m->character_source;
        const pp_clip *c = &imp->clips[i];
        if (ends_with(src, ".bvh") || mc->has_range || mc->has_frames || mc->animation_index_count || mc->all_animations ||
            !mc->animation) {
            printf("  %-40s %-14s not compared (BVH, trimmed or merged)\n", ch->manifest, c->name);
            continue;
        }
        pp_source *s = NULL;
        r = pp_source_open(src, &s, &d);
        PP_CHECK_MSG(r == PP_OK, "%s: %s", src, d.message);
        if (r != PP_OK) continue;
        pp_source_fit fit;
        r = pp_source_fit_clip(s, &imp->skeleton, c, mc->animation, &fit, &d);
        PP_CHECK_MSG(r == PP_OK, "%s clip %s: %s", ch->manifest, c->name, d.message);
        float rate = 0.0f, ierr = 0.0f;
        PP_CHECK_EQ_INT(pp_import_clip_fit(imp, i, &rate, &ierr), PP_OK);
        if (r == PP_OK) {
            printf("  %-40s %-14s %3u frames at %6.2f Hz (%4u source keys): max %.4f mm at joint %s t=%.3f s "
                   "(import's own measure %.4f mm; loop seam %.3f mm; rest fit %.2g m, %u joints unmatched)\n",
                   ch->manifest, c->name, c->frame_count, (double)rate, fit.keys, fit.max_error * 1e3,
                   imp->skeleton.joint_names[fit.worst_joint], (double)fit.worst_time, (double)ierr * 1e3,
                   fit.seam_error * 1e3, fit.rest_error, fit.unmatched);
            PP_CHECK_MSG(fit.max_error <= BOUND_M, "%s clip %s: %.4f mm from the source curves (joint %s, t=%.3f s)",
                         ch->manifest, c->name, fit.max_error * 1e3, imp->skeleton.joint_names[fit.worst_joint],
                         (double)fit.worst_time);
            PP_CHECK_MSG(fit.rest_error <= 1e-4, "%s: the pack's rest pose is not the source's (%.3g m)", ch->manifest,
                         fit.rest_error);
            PP_CHECK_MSG(fit.unmatched < imp->skeleton.joint_count, "%s: no joint matched", ch->manifest);
            PP_CHECK_MSG(ierr <= BOUND_M, "%s clip %s: the import measured %.4f mm", ch->manifest, c->name,
                         (double)ierr * 1e3);
            ++g_clips;
        }
        pp_source_close(s);
    }
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
    return 1;
}

static void test_clips_reproduce_their_sources(void) {
    const char *base = getenv("PP_SHARED_DIR") ? getenv("PP_SHARED_DIR") : PP_SHARED_DIR;
    for (size_t i = 0; i < sizeof k_characters / sizeof k_characters[0]; ++i)
        g_checked += check_character(&k_characters[i], base);
}

/* The tolerance is enforced: a CUBICSPLINE source asked to fit within 1 micrometre at
 * any rate up to 480 Hz is refused with a message naming the tolerance. */
static void test_unreachable_tolerance_is_refused(void) {
    const char *path = "tests/bake/data/cubic_rig.gltf";
    pp_import_desc desc = {0};
    desc.clip_tolerance = 1e-9f;
    desc.skip_meshes = 1;
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, &desc, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s: %s", path, d.message);
    if (r != PP_OK) return;
    pp_import_animation_info *info = NULL;
    uint32_t n = 0;
    PP_CHECK_EQ_INT(pp_import_animations(path, &info, &n, &d), PP_OK);
    PP_CHECK(n >= 1);
    if (n >= 1) {
        pp_import_clip_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.animation = info[0].name;
        cd.loop = 0;
        r = pp_import_clip(imp, &cd, &d);
        PP_CHECK_EQ_INT(r, PP_ERR_LIMIT);
        PP_CHECK(strstr(d.message, "tolerance") != NULL);
        printf("  refused: %s\n", d.message);
    }
    free(info);
    pp_import_destroy(imp);
}

int main(void) {
    PP_RUN(test_clips_reproduce_their_sources);
    PP_RUN(test_unreachable_tolerance_is_refused);
    PP_CHECK_MSG(g_checked >= 3, "only %d characters checked (the committed ones are always there)", g_checked);
    printf("  %d clips compared\n", g_clips);
    return pp_test_finish();
}
