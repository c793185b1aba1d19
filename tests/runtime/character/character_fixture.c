/* character_fixture.c: see character_fixture.h. */
#include "character_fixture.h"
#include "pp_trace.h"
#ifdef PP_HAVE_PROBE
#include "pp_probe.h"
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char cf_sm_text[] =
    "version: 1\n"
    "default: ragdoll\n"
    "initial: locomotion\n"
    "constants: {flick_speed: 1.2, lift_tolerance: 0.08, yank_speed: 6.0}\n"
    "states:\n"
    "  locomotion: {logic: locomotion, params: {blendspace: locomotion}}\n"
    "  jump: {logic: jump, params: {clip: run, landing_clip: crouch_idle}}\n"
    "  ragdoll: {logic: ragdoll}\n"
    "  get_up: {logic: get_up, params: {face_up_clip: idle, face_down_clip: idle}}\n"
    "transitions:\n"
    "  - {from: any, to: ragdoll, when: held && stick_speed > yank_speed, priority: 0, crossfade: 0}\n"
    "  - {from: locomotion, to: jump, when: held && vertical_velocity > flick_speed && ground_distance <= lift_tolerance, priority: 10, crossfade: 0.1}\n"
    "  - {from: [locomotion, get_up], to: ragdoll, when: held && ground_distance > lift_tolerance, priority: 20, crossfade: 0}\n"
    "  - {from: jump, to: ragdoll, when: \"!jump_valid\", priority: 0, crossfade: 0}\n"
    "  - {from: jump, to: locomotion, when: jump_landed, priority: 10, crossfade: 0.15}\n"
    "  - {from: ragdoll, to: get_up, when: \"!held && ragdoll_settled && (facing_up || facing_down)\", priority: 10, crossfade: 0.3}\n"
    "  - {from: get_up, to: locomotion, when: clip_finished, priority: 10, crossfade: 0.2}\n";

static const char *const clip_names[5] = {"idle", "walk", "run", "crouch_idle", "crouch_walk"};

pp_result cf_pack_create(cf_pack *out, int with_lookup, pp_diag *diag) {
    memset(out, 0, sizeof *out);
    pp_fixture_desc fd = {0};
    fd.joint_count = 24;
    out->fixture = pp_fixture_create(&fd);
    if (!out->fixture) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "fixture");
    pp_fixture *fx = out->fixture;
    pp_clip clips[5];
    for (int i = 0; i < 5; ++i) {
        clips[i] = fx->clips[i];
        clips[i].name = clip_names[i];
    }
    static const float points[10] = {0, 1, 0.5f, 1, 1, 1, 0, 0, 1, 0};
    static const uint32_t bs_clips[5] = {0, 1, 2, 3, 4};
    static const uint32_t simplices[9] = {3, 4, 1, 3, 1, 0, 4, 2, 1};
    pp_blendspace bs = {"locomotion", 2, 5, points, bs_clips, 3, simplices};
    pp_result r = pp_pack_writer_create(NULL, &out->writer, diag);
    if (r == PP_OK) r = pp_pack_writer_set_skeleton(out->writer, &fx->skeleton, diag);
    for (int i = 0; i < 5 && r == PP_OK; ++i) r = pp_pack_writer_add_clip(out->writer, &clips[i], NULL, diag);
    if (r == PP_OK) r = pp_pack_writer_add_blendspace(out->writer, &bs, NULL, diag);
    if (r == PP_OK && with_lookup) {
#ifdef PP_HAVE_PROBE
        pp_probe_desc pd;
        memset(&pd, 0, sizeof pd);
        pd.skeleton = &fx->skeleton;
        pd.clips = clips;
        pd.clip_count = 5;
        pd.blendspace = &bs;
        pd.axes[0].kind = PP_LOOKUP_AXIS_SPEED;
        pd.axes[1].kind = PP_LOOKUP_AXIS_LINEAR;
        pd.axes[1].a = 0.4f;
        pd.axes[1].b = 1.2f;
        pd.foot_count = 2;
        pd.feet[0] = fx->left_foot;
        pd.feet[1] = fx->right_foot;
        pd.threads = 2;
        pp_probe_result pr;
        r = pp_probe_bake(&pd, &pr, diag);
        if (r == PP_OK) {
            size_t n1 = 0, n2 = 0;
            r = pp_lookup_encode(&pr.table, 1, NULL, 0, &n1, diag);
            if (r == PP_OK) r = pp_lookup_border_encode(&pr.border, 1, NULL, 0, &n2, diag);
            void *b1 = r == PP_OK ? malloc(n1) : NULL, *b2 = r == PP_OK ? malloc(n2) : NULL;
            if (r == PP_OK && (!b1 || !b2)) r = PP_ERR_OUT_OF_MEMORY;
            if (r == PP_OK) r = pp_lookup_encode(&pr.table, 1, b1, n1, &n1, diag);
            if (r == PP_OK) r = pp_lookup_border_encode(&pr.border, 1, b2, n2, &n2, diag);
            if (r == PP_OK) r = pp_pack_writer_add_section(out->writer, PP_SECTION_LOOKUP, b1, n1, 0, diag);
            if (r == PP_OK) r = pp_pack_writer_add_section(out->writer, PP_SECTION_BORDER, b2, n2, 0, diag);
            free(b1);
            free(b2);
            pp_probe_result_free(&pr);
        }
#else
        r = pp_diag_set(diag, PP_ERR_UNSUPPORTED, NULL, 0, 0, "built without pp_probe");
#endif
    }
    const void *bytes = NULL;
    size_t size = 0;
    if (r == PP_OK) r = pp_pack_writer_finish(out->writer, &bytes, &size, diag);
    if (r == PP_OK) r = pp_pack_load_memory(bytes, size, NULL, &out->pack, diag);
    if (r != PP_OK) cf_pack_destroy(out);
    return r;
}

void cf_pack_destroy(cf_pack *p) {
    pp_pack_destroy(p->pack);
    pp_pack_writer_destroy(p->writer);
    pp_fixture_destroy(p->fixture);
    memset(p, 0, sizeof *p);
}

pp_result cf_replay(const pp_character_def *def, const char *trace_path, pp_mapping m, pp_metrics_summary *out,
                    char *states_or_null, size_t states_cap, pp_jump_fault *fault_or_null, pp_diag *diag) {
    pp_trace tr;
    pp_result r = pp_trace_load_file(trace_path, NULL, &tr, diag);
    if (r != PP_OK) return r;
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.mapping = m;
    pp_character *ch = NULL;
    r = pp_character_create(def, &cd, &ch, diag);
    pp_metrics met;
    pp_metrics_init(&met, NULL);
    const double dt = 1.0 / 60.0, t0 = pp_trace_start(&tr);
    const uint64_t steps = (uint64_t)floor((pp_trace_end(&tr) - t0) / dt) + 1;
    size_t used = 0;
    if (states_or_null && states_cap) states_or_null[0] = '\0';
    if (fault_or_null) *fault_or_null = PP_JUMP_OK;
    for (uint64_t k = 0; k < steps && r == PP_OK; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(&tr, t0 + (double)k * dt, &s);
        pp_character_frame f;
        r = pp_character_update(ch, &s, (float)dt, &f, NULL, diag);
        if (r != PP_OK) break;
        if (states_or_null && (k == 0 || f.state_changed)) {
            int n = snprintf(states_or_null + used, states_cap - used, "%s%s", k ? ">" : "", f.state_name);
            if (n > 0 && (size_t)n < states_cap - used) used += (size_t)n;
        }
        if (k) pp_metrics_add(&met, &f, (float)dt);
        if (fault_or_null && *fault_or_null == PP_JUMP_OK) *fault_or_null = f.jump_fault;
    }
    if (r == PP_OK) r = pp_metrics_finish(&met, out);
    pp_metrics_free(&met);
    pp_character_destroy(ch);
    pp_trace_free(&tr);
    return r;
}

pp_result cf_pack_write(cf_pack *p, const char *path, pp_diag *diag) {
    /* writing re-finishes the writer, which moves the bytes the loaded pack views: reload */
    pp_pack_destroy(p->pack);
    p->pack = NULL;
    pp_result r = pp_pack_writer_write_file(p->writer, path, diag);
    const void *bytes = NULL;
    size_t size = 0;
    pp_diag d2 = {0};
    pp_result r2 = pp_pack_writer_finish(p->writer, &bytes, &size, &d2);
    if (r2 == PP_OK) r2 = pp_pack_load_memory(bytes, size, NULL, &p->pack, &d2);
    if (r2 != PP_OK && diag) *diag = d2;
    return r2 != PP_OK ? r2 : r;
}
