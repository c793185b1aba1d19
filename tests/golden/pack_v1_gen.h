/* pack_v1_gen.h: the generator of tests/golden/pack_v1.pack, the committed golden pack of
 * format v1. It builds a small skeleton, clips and blend spaces by hand from exactly
 * representable values (no libm, no fixtures), so the bytes never change unless the
 * format does. NEVER edit the values: tests/runtime/test_pack.c checks the committed
 * file against them, and checks that regenerating gives the same bytes.
 *
 * Regenerate (only when introducing a new format version, as pack_v2.pack etc.):
 *   build/bin/pp-golden-pack tests/golden/pack_v1.pack
 *
 * Header-only (static functions) so that the test and the tool share it.
 */
#ifndef PP_PACK_V1_GEN_H
#define PP_PACK_V1_GEN_H

#include "pp_pack_write.h"

#include <string.h>

#define GOLDEN_JOINTS 4u

/* Known values the test checks after loading the committed file. */
static const char *const golden_joint_names[GOLDEN_JOINTS] = {"root", "hips", "leg_l", "leg_r"};
static const int16_t golden_parents[GOLDEN_JOINTS] = {-1, 0, 1, 1};

static pp_transform golden_tr(float qx, float qy, float qz, float qw, float tx, float ty, float tz) {
    pp_transform t = {{qx, qy, qz, qw}, {tx, ty, tz}, {1.0f, 1.0f, 1.0f}};
    return t;
}

/* Frame f of a golden clip: unit quaternions from Pythagorean triples, translations in
 * eighths, all exact in binary floating point. */
static void golden_frame(uint32_t clip, uint32_t f, pp_transform *out) {
    static const float qa[4][2] = {{0.0f, 1.0f}, {0.6f, 0.8f}, {0.28f, 0.96f}, {0.8f, 0.6f}};
    const float *a = qa[(f + clip) % 4], *b = qa[(f + 2u * clip + 1u) % 4];
    out[0] = golden_tr(0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.125f * (float)f);
    out[1] = golden_tr(0.0f, a[0], 0.0f, a[1], 0.0f, 1.0f, 0.0f);
    out[2] = golden_tr(b[0], 0.0f, 0.0f, b[1], 0.125f, -0.5f, 0.0f);
    out[3] = golden_tr(-b[0], 0.0f, 0.0f, b[1], -0.125f, -0.5f, 0.0f);
    out[2].scale = pp_v3(1.0f, 1.0f + 0.25f * (float)clip, 1.0f);
}

/* Builds the golden writer; returns PP_OK and *out (caller destroys it). */
static pp_result golden_pack_v1_writer(const pp_allocator *alloc_or_null, pp_pack_writer **out, pp_diag *diag) {
    pp_pack_writer_desc wd;
    memset(&wd, 0, sizeof wd);
    if (alloc_or_null) wd.allocator = *alloc_or_null;
    pp_pack_writer *w = NULL;
    pp_result r = pp_pack_writer_create(&wd, &w, diag);
    if (r != PP_OK) return r;

    pp_transform rest[GOLDEN_JOINTS];
    pp_mat4 ib[GOLDEN_JOINTS];
    golden_frame(0, 0, rest);
    for (uint32_t j = 0; j < GOLDEN_JOINTS; ++j) {
        ib[j] = pp_mat4_identity();
        ib[j].m[13] = -0.5f * (float)j;
    }
    pp_skeleton sk = {GOLDEN_JOINTS, golden_parents, rest, ib, golden_joint_names};
    r = pp_pack_writer_set_skeleton(w, &sk, diag);

    /* clips: idle (2 frames, loop), walk (5 frames, loop + root motion + contacts), jump (3 frames) */
    static const char *const names[3] = {"idle", "walk", "jump"};
    static const uint32_t frames[3] = {2, 5, 3};
    static const float durations[3] = {1.0f, 1.25f, 0.5f};
    static const uint32_t flags[3] = {PP_CLIP_LOOP, PP_CLIP_LOOP | PP_CLIP_ROOT_MOTION, 0};
    static const float sync[3] = {0.0f, 0.25f, 0.0f};
    static const float speed[3] = {0.0f, 1.5f, 0.0f};
    pp_transform keys[5 * GOLDEN_JOINTS];
    pp_root_sample root[5];
    pp_contact contacts[2] = {{2, 0.75f, 0.25f}, {3, 0.25f, 0.75f}};
    for (uint32_t c = 0; r == PP_OK && c < 3; ++c) {
        for (uint32_t f = 0; f < frames[c]; ++f) golden_frame(c, f, keys + f * GOLDEN_JOINTS);
        if (flags[c] & PP_CLIP_LOOP) /* last frame == first */
            memcpy(keys + (frames[c] - 1) * GOLDEN_JOINTS, keys, sizeof(pp_transform) * GOLDEN_JOINTS);
        for (uint32_t f = 0; f < 5; ++f) {
            root[f].position = pp_v3(0.0f, 0.0f, 0.46875f * (float)f);
            root[f].yaw = 0.0625f * (float)f;
        }
        pp_clip clip;
        memset(&clip, 0, sizeof clip);
        clip.name = names[c];
        clip.duration = durations[c];
        clip.frame_count = frames[c];
        clip.joint_count = GOLDEN_JOINTS;
        clip.flags = flags[c];
        clip.root_joint = 1;
        clip.sync_phase = sync[c];
        clip.speed = speed[c];
        clip.frames = keys;
        clip.root_motion = (flags[c] & PP_CLIP_ROOT_MOTION) ? root : NULL;
        clip.contact_count = c == 1 ? 2u : 0u;
        clip.contacts = c == 1 ? contacts : NULL;
        r = pp_pack_writer_add_clip(w, &clip, NULL, diag);
    }
    /* blend spaces: 1D idle-walk, 2D idle/walk/jump triangle */
    static const float p1[2] = {0.0f, 1.0f};
    static const uint32_t c1[2] = {0, 1}, s1[2] = {0, 1};
    static const float p2[6] = {0.0f, 0.0f, 1.0f, 0.0f, 0.5f, 1.0f};
    static const uint32_t c2[3] = {0, 1, 2}, s2[3] = {0, 1, 2};
    pp_blendspace b1 = {"speed", 1, 2, p1, c1, 1, s1};
    pp_blendspace b2 = {"speed_height", 2, 3, p2, c2, 1, s2};
    if (r == PP_OK) r = pp_pack_writer_add_blendspace(w, &b1, NULL, diag);
    if (r == PP_OK) r = pp_pack_writer_add_blendspace(w, &b2, NULL, diag);
    /* a raw META section and an unknown, optional section with module flag bits */
    static const char meta[] = "golden pack v1: hand-built, see tests/golden/pack_v1_gen.h";
    static const uint8_t extra[5] = {1, 2, 3, 4, 5};
    if (r == PP_OK) r = pp_pack_writer_add_section(w, PP_SECTION_META, meta, sizeof meta, 0, diag);
    if (r == PP_OK) r = pp_pack_writer_add_section(w, PP_FOURCC('Z', 'Z', 'T', 'S'), extra, sizeof extra, 0x00050000u, diag);
    if (r != PP_OK) {
        pp_pack_writer_destroy(w);
        return r;
    }
    *out = w;
    return PP_OK;
}

#endif /* PP_PACK_V1_GEN_H */
