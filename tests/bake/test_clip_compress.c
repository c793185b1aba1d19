/* test_clip_compress.c: compact clips (issue 15; bake/pp_clip_compress.h, runtime
 * pp_clip_compact.h). Every clip of the committed puppet and of the shared Knight,
 * RobotExpressive and Quaternius characters is encoded at the default 0.5 mm tolerance and
 * decoded with the runtime's decoder: the model-space error on joints and virtual points
 * (measured again here) stays within the tolerance, the encoder reports what it measured,
 * the blob is smaller than the float frames, and the decoded clip stays within 1 mm of the
 * source curves (pp_source_fit: tinygltf's own evaluation; 0.5 mm faithful import + 0.5 mm
 * compact). The Knight's idle, walk and run fit in ozz's 24.5 KB (issue 15's target). A
 * tolerance nothing can meet is refused, never exceeded. */
#include "pp_test.h"
#include "pp_bake.h"
#include "pp_clip_compact.h"
#include "pp_clip_compress.h"
#include "pp_import.h"
#include "pp_manifest.h"
#include "pp_source_fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL 0.0005f
#define SOURCE_BOUND 0.001
#define KNIGHT_TARGET 24500u  /* bytes: ozz-animation's three clips (issue 15) */

typedef struct character { const char *manifest; int shared; } character;

static const character k_characters[] = {
    {"content/puppet/puppet.bake.yaml", 0},
    {"tests/bake/data/knight.bake.yaml", 1},
    {"tests/bake/data/robot.bake.yaml", 1},
    {"tests/bake/data/quaternius.bake.yaml", 1},
};

static int g_characters = 0;

static void check_character(const character *ch, const char *base) {
    size_t size = 0;
    char *text = pp_test_manifest_text(ch->manifest, base, &size);
    PP_CHECK_MSG(text != NULL, "%s: cannot read", ch->manifest);
    if (!text) return;
    pp_manifest *m = NULL;
    pp_diag d = {0};
    pp_result r = pp_manifest_load_memory(text, size, ch->manifest, NULL, &m, &d);
    free(text);
    if (r != PP_OK) {
        PP_CHECK_MSG(ch->shared, "%s: %s", ch->manifest, d.message);
        printf("  %s: skipped (%s)\n", ch->manifest, d.message);
        return;
    }
    pp_imported *imp = NULL;
    r = pp_bake_import_manifest(m, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s: %s", ch->manifest, d.message);
    if (r != PP_OK) {
        pp_manifest_destroy(m);
        return;
    }
    pp_source *src = NULL;
    if (pp_source_open(m->character_source, &src, &d) != PP_OK) src = NULL;
    size_t total = 0, floats = 0, overhead = 0;
    pp_clip_compress_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.skeleton = &imp->skeleton;
    cd.tolerance = TOL;
    for (uint32_t i = 0; i < imp->clip_count; ++i) {
        const pp_clip *c = &imp->clips[i];
        uint8_t *blob = NULL;
        size_t bytes = 0;
        pp_clip_compress_stats st;
        r = pp_clip_compress(&cd, c, &blob, &bytes, &st, &d);
        PP_CHECK_MSG(r == PP_OK, "%s clip %s: %s", ch->manifest, c->name, d.message);
        if (r != PP_OK) continue;
        const size_t n = (size_t)c->frame_count * c->joint_count;
        pp_transform *f = (pp_transform *)malloc(n * sizeof *f);
        PP_CHECK(f != NULL);
        if (f) {
            r = pp_clip_compact_decode(blob, bytes, c->frame_count, c->joint_count, NULL, f, &d);
            PP_CHECK_MSG(r == PP_OK, "%s clip %s: decode: %s", ch->manifest, c->name, d.message);
            double err = pp_clip_compress_error(&imp->skeleton, c->frames, f, c->frame_count,
                                                PP_CLIP_COMPRESS_DEFAULT_VIRTUAL, (pp_allocator){0});
            PP_CHECK_MSG(err >= 0.0 && err <= (double)TOL * (1.0 + 1e-6), "%s clip %s: %.4f mm", ch->manifest, c->name,
                         err * 1e3);
            PP_CHECK_NEAR(err, st.max_error, 1e-7);
            PP_CHECK_MSG(bytes < n * sizeof(pp_transform), "%s clip %s: %zu bytes, floats %zu", ch->manifest, c->name,
                         bytes, n * sizeof(pp_transform));
            double serr = -1.0;
            const pp_manifest_clip *mc = &m->clips[i];
            if (src && mc->animation && !mc->has_range && !mc->has_frames && !mc->animation_index_count &&
                !mc->all_animations && !mc->source) {
                pp_clip dc = *c;
                dc.frames = f;
                pp_source_fit fit;
                if (pp_source_fit_clip(src, &imp->skeleton, &dc, mc->animation, &fit, &d) == PP_OK) {
                    serr = fit.max_error;
                    PP_CHECK_MSG(serr <= SOURCE_BOUND, "%s clip %s: %.4f mm from the source", ch->manifest, c->name,
                                 serr * 1e3);
                }
            }
            printf("  %-38s %-14s %4u frames: %6zu B (floats %7zu, %5.1f%%), stride %u, %2u constant / %2u animated "
                   "tracks, %4.1f bits; %.3f mm (measured %.3f), from the source %.3f mm\n",
                   ch->manifest, c->name, c->frame_count, bytes, n * sizeof(pp_transform),
                   100.0 * (double)bytes / (double)(n * sizeof(pp_transform)), st.stride, st.constant_tracks,
                   st.animated_tracks, (double)st.mean_bits, err * 1e3, (double)st.max_error * 1e3, serr * 1e3);
            free(f);
        }
        total += bytes;
        floats += n * sizeof(pp_transform);
        /* what else the clip keeps in CLIP: its 64-byte entry, contacts, root motion */
        overhead += 64u + 12u * c->contact_count + (c->root_motion ? 16u * c->frame_count : 0u);
        pp_clip_compress_free(&cd, blob);
    }
    printf("  %-38s all clips: %zu B compact + %zu B entries (floats %zu B)\n", ch->manifest, total, overhead, floats);
    if (strstr(ch->manifest, "knight.bake")) {
        PP_CHECK_MSG(total + overhead <= KNIGHT_TARGET, "the Knight's clips: %zu bytes, target %u", total + overhead,
                     KNIGHT_TARGET);
    }
    if (src) pp_source_close(src);
    ++g_characters;
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
}

static void test_characters(void) {
    const char *base = getenv("PP_SHARED_DIR") ? getenv("PP_SHARED_DIR") : PP_SHARED_DIR;
    for (size_t i = 0; i < sizeof k_characters / sizeof k_characters[0]; ++i) check_character(&k_characters[i], base);
    PP_CHECK(g_characters >= 1);
}

/* 1e-8 m: refused (PP_ERR_LIMIT), or met; never exceeded */
static void test_unreachable_tolerance(void) {
    size_t size = 0;
    char *text = pp_test_manifest_text("content/puppet/puppet.bake.yaml", "", &size);
    PP_CHECK(text != NULL);
    if (!text) return;
    pp_manifest *m = NULL;
    pp_imported *imp = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_manifest_load_memory(text, size, "content/puppet/puppet.bake.yaml", NULL, &m, &d), PP_OK);
    free(text);
    if (m && pp_bake_import_manifest(m, &imp, &d) == PP_OK) {
        pp_clip_compress_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.skeleton = &imp->skeleton;
        cd.tolerance = 1e-8f;
        uint8_t *blob = NULL;
        size_t bytes = 0;
        pp_clip_compress_stats st;
        pp_result r = pp_clip_compress(&cd, &imp->clips[2], &blob, &bytes, &st, &d);
        PP_CHECK_MSG(r == PP_ERR_LIMIT || (r == PP_OK && st.max_error <= 1e-8f), "%s %.3g", pp_result_name(r),
                     (double)st.max_error);
        if (r != PP_OK) printf("  refused: %s\n", d.message);
        pp_clip_compress_free(&cd, blob);
    }
    pp_import_destroy(imp);
    pp_manifest_destroy(m);
}

int main(void) {
    PP_RUN(test_characters);
    PP_RUN(test_unreachable_tolerance);
    return pp_test_finish();
}
