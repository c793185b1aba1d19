/* pp_character.c: binding a pack to a state machine, and the per-frame character update
 * (see pp_character.h): stick, context, state machine, the active state's logic
 * (logic_*.c behind pp_logic.h), transition blend, local-to-model, foot IK. */
#include "pp_character_internal.h"
#include "pp_ik.h"
#include "pp_input.h"
#include "pp_roles.h"
#include "pp_stance.h"

#include "logic_clip.h"
#include "logic_get_up.h"
#include "logic_jump.h"
#include "logic_locomotion.h"
#include "logic_ragdoll.h"
#include "logic_roll.h"

#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PP_CHARACTER_IK_MAX_JOINTS 1024u  /* skeleton limit (pack SKEL) */


const char *pp_mapping_name(pp_mapping m) {
    switch (m) {
    case PP_MAPPING_LOOKUP: return "lookup";
    case PP_MAPPING_LINEAR: return "baseline";
    case PP_MAPPING_THRESHOLDS: return "thresholds";
    default: return "?";
    }
}

const char *pp_character_stage_name(pp_character_stage s) {
    static const char *const n[PP_STAGE_COUNT_] = {"stick+context", "state machine", "lookup", "blend",
                                                   "local-to-model", "physics", "foot IK"};
    return (unsigned)s < PP_STAGE_COUNT_ ? n[s] : "?";
}

/* "idle, walk, run" (truncated with "..." when long). */
static void list_clips(const pp_pack *pack, char *buf, size_t cap) {
    size_t used = 0;
    buf[0] = '\0';
    uint32_t n = pp_pack_clip_count(pack);
    for (uint32_t i = 0; i < n; ++i) {
        const char *nm = pp_pack_clip(pack, i)->name;
        int k = snprintf(buf + used, cap - used, "%s%s", i ? ", " : "", nm ? nm : "?");
        if (k < 0 || (size_t)k >= cap - used) {
            if (cap > 4) memcpy(buf + cap - 4, "...", 4);
            return;
        }
        used += (size_t)k;
    }
    if (n == 0) snprintf(buf, cap, "(none)");
}

static void list_blendspaces(const pp_pack *pack, char *buf, size_t cap) {
    size_t used = 0;
    buf[0] = '\0';
    uint32_t n = pp_pack_blendspace_count(pack);
    for (uint32_t i = 0; i < n; ++i) {
        const char *nm = pp_pack_blendspace(pack, i)->name;
        int k = snprintf(buf + used, cap - used, "%s%s", i ? ", " : "", nm ? nm : "?");
        if (k < 0 || (size_t)k >= cap - used) return;
        used += (size_t)k;
    }
    if (n == 0) snprintf(buf, cap, "(none)");
}

/* The closest of count names to name (edit distance at most a third of its length,
 * at least 2), or NULL. */
static const char *closest(const char *name, const char *(*name_at)(const pp_pack *, uint32_t), const pp_pack *pack,
                           uint32_t count) {
    const char *best = NULL;
    uint32_t best_d = UINT32_MAX;
    const size_t len = strlen(name);
    const uint32_t limit = (uint32_t)(len / 3u > 2u ? len / 3u : 2u);
    for (uint32_t i = 0; i < count; ++i) {
        const char *c = name_at(pack, i);
        if (!c) continue;
        uint32_t d = pp_expr_edit_distance(name, len, c);
        if (d <= limit && d < best_d) { best = c; best_d = d; }
    }
    return best;
}
static const char *clip_name_at(const pp_pack *p, uint32_t i) { return pp_pack_clip(p, i)->name; }
static const char *bs_name_at(const pp_pack *p, uint32_t i) { return pp_pack_blendspace(p, i)->name; }

/* A binding error positioned like the loader's: file:line:col at the state's param
 * (at the state when the param took its default, which the message then says). */
static pp_result bind_error(const pp_character_def *def, uint32_t state, const char *param, pp_result code,
                            pp_diag *diag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;
static pp_result bind_error(const pp_character_def *def, uint32_t state, const char *param, pp_result code,
                            pp_diag *diag, const char *fmt, ...) {
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    int line = 0, col = 0;
    const bool given = pp_sm_def_param_position(def->sm, state, param, &line, &col);
    return pp_diag_set(diag, code, pp_sm_def_file(def->sm), line, col, "%s%s", msg,
                       given ? "" : " (the default: the state does not set it)");
}

static pp_result find_clip(const pp_character_def *def, const char *pack_name, uint32_t state, const char *what,
                           const char *name, const pp_clip **out, pp_diag *diag) {
    const pp_sm_state_info *st = pp_sm_def_state(def->sm, state);
    int32_t i = name ? pp_pack_find_clip(def->pack, name) : -1;
    if (i < 0) {
        char list[400];
        list_clips(def->pack, list, sizeof list);
        const char *best = name ? closest(name, clip_name_at, def->pack, pp_pack_clip_count(def->pack)) : NULL;
        char hint[128] = "";
        if (best) snprintf(hint, sizeof hint, " (did you mean '%.64s'?)", best);
        return bind_error(def, state, what, PP_ERR_NOT_FOUND, diag,
                          "state '%s': %s '%s' is not a clip of %s%s; its clips are %s", st->name, what,
                          name ? name : "(none)", pack_name, hint, list);
    }
    *out = pp_pack_clip(def->pack, (uint32_t)i);
    return PP_OK;
}

/* Each axis's input: the pack's META `inputs.N` (the manifest's `input:`), or for a pack
 * baked before inputs were declared today's rule with a warning. speed_axis is the
 * stick_speed axis (baseline and thresholds), height_axis the stick_height one. */
static pp_result bind_inputs(pp_character_def *def, const char *pack_name, loco_bind *lb, pp_diag *diag) {
    uint64_t msize = 0;
    const char *meta = (const char *)pp_pack_section(def->pack, PP_SECTION_META, &msize);
    const uint32_t dim = lb->table->dim < PP_INPUT_MAX_AXES ? lb->table->dim : PP_INPUT_MAX_AXES;
    pp_diag md = {0};
    pp_result r = meta ? pp_input_from_meta(meta, (size_t)msize, lb->bs_index, dim, lb->inputs, &md) : PP_ERR_NOT_FOUND;
    if (r == PP_ERR_NOT_FOUND) {
        uint32_t kinds[PP_INPUT_MAX_AXES] = {0};
        for (uint32_t j = 0; j < dim; ++j) kinds[j] = lb->table->axes[j].kind;
        pp_input_legacy(kinds, dim, lb->inputs);
        size_t used = strlen(def->warning);
        if (used + 1 < sizeof def->warning)
            snprintf(def->warning + used, sizeof def->warning - used,
                     "%sblend space '%.64s' declares no axis inputs (baked before `input:`): the first speed axis "
                     "gets stick_speed, the first linear axis stick_height, others 0; re-bake", used ? "; " : "",
                     lb->bs->name ? lb->bs->name : "?");
    } else if (r != PP_OK) {
        return pp_diag_set(diag, r, NULL, 0, 0, "%s: %s", pack_name, md.message);
    }
    lb->speed_axis = lb->height_axis = -1;
    for (uint32_t j = 0; j < dim; ++j) {
        const pp_input in = (pp_input)lb->inputs[j];
        const bool measured = lb->table->axes[j].kind != PP_LOOKUP_AXIS_LINEAR;
        if (measured && in != PP_INPUT_NONE && !pp_input_measurable(in))
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                               "%s: blend space '%s', axis %u: measured axis fed '%s', which is not measured", pack_name,
                               lb->bs->name ? lb->bs->name : "?", j, pp_input_name(in));
        if (in == PP_INPUT_STICK_SPEED && lb->speed_axis < 0) lb->speed_axis = (int32_t)j;
        if (in == PP_INPUT_STICK_HEIGHT && lb->height_axis < 0) lb->height_axis = (int32_t)j;
    }
    return PP_OK;
}

#ifdef PP_HAVE_PHYSICS
/* The joint roles the bake decided (META `roles:`); an old pack gets none (the ragdoll
 * guesses from names) and a warning. */
static pp_result pack_roles(pp_character_def *def, const char *pack_name, uint8_t *roles) {
    uint64_t msize = 0;
    const char *meta = (const char *)pp_pack_section(def->pack, PP_SECTION_META, &msize);
    pp_diag md = {0};
    pp_result r = meta ? pp_roles_from_meta(meta, (size_t)msize, def->skeleton->joint_count, roles, &md)
                       : PP_ERR_NOT_FOUND;
    if (r != PP_OK) {
        size_t used = strlen(def->warning);
        if (used + 1 < sizeof def->warning)
            snprintf(def->warning + used, sizeof def->warning - used,
                     "%s%.100s: %.300s: the ragdoll guesses joint roles from their names", used ? "; " : "", pack_name,
                     r == PP_ERR_NOT_FOUND ? "no joint roles (baked before roles:)" : md.message);
    }
    return r;
}
#endif

static pp_result bind_loco(pp_character_def *def, const char *pack_name, uint32_t state, loco_bind *lb,
                           pp_diag *diag) {
    const pp_sm_state_info *st = pp_sm_def_state(def->sm, state);
    const char *name = st->params.locomotion.blendspace ? st->params.locomotion.blendspace : "locomotion";
    int32_t bi = pp_pack_find_blendspace(def->pack, name);
    if (bi < 0) {
        char list[400];
        list_blendspaces(def->pack, list, sizeof list);
        const char *best = closest(name, bs_name_at, def->pack, pp_pack_blendspace_count(def->pack));
        char hint[128] = "";
        if (best) snprintf(hint, sizeof hint, " (did you mean '%.64s'?)", best);
        return bind_error(def, state, "blendspace", PP_ERR_NOT_FOUND, diag,
                          "state '%s': blendspace '%s' is not a blend space of %s%s; its blend spaces are %s",
                          st->name, name, pack_name, hint, list);
    }
    memset(lb, 0, sizeof *lb);
    lb->bs_index = (uint32_t)bi;
    lb->bs = pp_pack_blendspace(def->pack, (uint32_t)bi);
    lb->turn_rate = st->params.locomotion.turn_rate;
    lb->facing_min_speed = st->params.locomotion.facing_min_speed;
    lb->stride_match = st->params.locomotion.stride_match;
    lb->foot_ik = st->params.locomotion.foot_ik;
    /* the loader checked the params (stride_match: 0 or in [1, 8]) */
    assert(lb->stride_match == 0.0f || lb->stride_match >= 1.0f);
    lb->table = pp_lookup_find(def->tables, def->table_count, lb->bs_index);
    if (!lb->table)
        return bind_error(def, state, "blendspace", PP_ERR_NOT_FOUND, diag,
                          "state '%s': blend space '%s' has no lookup table in %s (section LOOK): "
                          "bake the pack with puppet-bake", st->name, name, pack_name);
    if (lb->table->dim != lb->bs->dim)
        return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                           "%s: lookup table of blend space '%s' has %u axes, the blend space %u", pack_name,
                           name, lb->table->dim, lb->bs->dim);
    lb->border = pp_lookup_border_find(def->borders, def->border_count, lb->bs_index);
    if (lb->border && lb->border->dim != lb->bs->dim) lb->border = NULL;
    pp_result ir = bind_inputs(def, pack_name, lb, diag);
    if (ir != PP_OK) return ir;
    if (lb->bs->point_count > MAX_BS_POINTS)
        return pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "blend space '%s': too many points", name);
    uint32_t cc = pp_pack_clip_count(def->pack);
    for (uint32_t i = 0; i < lb->bs->point_count; ++i) {
        if (lb->bs->clips[i] >= cc)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "blend space '%s': clip index out of range", name);
        lb->clips[i] = pp_pack_clip(def->pack, lb->bs->clips[i]);
        pp_sync_markers_of(lb->clips[i], &lb->markers[i]);
        if (lb->clips[i]->speed > lb->clip_speed_max) lb->clip_speed_max = lb->clips[i]->speed;
    }
    lb->linear_u_max = lb->speed_axis >= 0 ? lb->table->u_max[lb->speed_axis] : 0.0f;
    /* thresholds: the same triangulation with the speed coordinate replaced by each
     * clip's own measured speed (normalised by the fastest clip). */
    lb->thresholds = *lb->bs;
    const uint32_t dim = lb->bs->dim;
    for (uint32_t i = 0; i < lb->bs->point_count; ++i)
        for (uint32_t j = 0; j < dim; ++j) {
            float v = lb->bs->points[i * dim + j];
            if ((int32_t)j == lb->speed_axis)
                v = lb->clip_speed_max > 0.0f ? lb->clips[i]->speed / lb->clip_speed_max : v;
            lb->thr_points[i * dim + j] = v;
        }
    lb->thresholds.points = lb->thr_points;
    return PP_OK;
}

/* Joint roles for the legs: the pack's (META roles:), else guessed from the names. */
static void leg_roles(const pp_character_def *def, uint8_t *roles) {
    uint64_t msize = 0;
    const char *meta = (const char *)pp_pack_section(def->pack, PP_SECTION_META, &msize);
    pp_diag md = {0};
    if (!meta || pp_roles_from_meta(meta, (size_t)msize, def->skeleton->joint_count, roles, &md) != PP_OK)
        pp_roles_guess(def->skeleton, roles);
}

static bool leg_lengths_ok(float thigh, float shin) {
    const float leg = thigh + shin;
    return thigh > 1e-4f * leg + 1e-6f && shin > 1e-4f * leg + 1e-6f && fminf(thigh, shin) > 0.2f * fmaxf(thigh, shin);
}

/* Foot f's chain (root first) and its leg: the foot's parent and grandparent when they
 * make a leg; otherwise, when no shin is above the foot (an IK-target foot), the thigh >
 * shin pair (roles) whose knee stands over the foot in the rest pose (rm: model space),
 * not taken by another foot, the foot's rest position as the end of the shin. */
static void find_leg(pp_character_def *def, uint32_t f, const pp_mat4 *rm, const uint8_t *roles) {
    const pp_skeleton *sk = def->skeleton;
    uint32_t len = 0;
    for (int32_t j = (int32_t)def->feet[f]; j >= 0 && len < FOOT_CHAIN_MAX; j = sk->parents[j]) ++len;
    def->foot_chain_len[f] = len;
    int32_t j = (int32_t)def->feet[f];
    for (uint32_t i = len; i-- > 0; j = sk->parents[j]) def->foot_chain[f][i] = (uint16_t)j;
    def->leg_ok[f] = def->foot_detached[f] = false;
    if (len >= FOOT_CHAIN_MAX) return;
    const pp_vec3 foot = pp_mat4_translation(&rm[def->feet[f]]);
    if (len >= 3) {
        const uint16_t hip = def->foot_chain[f][len - 3], knee = def->foot_chain[f][len - 2];
        const float thigh = pp_v3_len(pp_v3_sub(pp_mat4_translation(&rm[knee]), pp_mat4_translation(&rm[hip])));
        const float shin = pp_v3_len(pp_v3_sub(foot, pp_mat4_translation(&rm[knee])));
        def->leg_hip[f] = hip;
        def->leg_knee[f] = knee;
        def->leg_length[f] = thigh + shin;
        def->leg_ok[f] = leg_lengths_ok(thigh, shin);
    }
    bool shin_above = false;
    for (uint32_t i = 0; i + 1 < len; ++i) shin_above = shin_above || roles[def->foot_chain[f][i]] == PP_ROLE_SHIN;
    if (def->leg_ok[f] || shin_above) return;
    float best = INFINITY;
    for (uint32_t k = 0; k < sk->joint_count; ++k) {
        const int32_t p = sk->parents[k];
        if (roles[k] != PP_ROLE_SHIN || p < 0 || roles[p] != PP_ROLE_THIGH) continue;
        bool taken = false;
        for (uint32_t g = 0; g < f; ++g) taken = taken || (def->leg_ok[g] && def->leg_knee[g] == k);
        if (taken) continue;
        const pp_vec3 kp = pp_mat4_translation(&rm[k]), hp = pp_mat4_translation(&rm[p]);
        const float thigh = pp_v3_len(pp_v3_sub(kp, hp)), shin = pp_v3_len(pp_v3_sub(foot, kp));
        const float across = hypotf(kp.x - foot.x, kp.z - foot.z);
        /* the knee over the foot: above it, less than 0.8 of the shin away across
         * (Quaternius' rest pose bends the knee 0.57 of the shin forward) */
        if (!(kp.y > foot.y) || !(across < 0.8f * shin) || !leg_lengths_ok(thigh, shin)) continue;
        if (across < best) {
            best = across;
            def->leg_hip[f] = (uint16_t)p;
            def->leg_knee[f] = (uint16_t)k;
            def->leg_length[f] = thigh + shin;
            def->leg_ok[f] = def->foot_detached[f] = true;
        }
    }
}

pp_result pp_character_def_create(const pp_pack *pack, const pp_sm_def *sm,
                                  const pp_character_def_desc *desc_or_null,
                                  pp_character_def **out_def, pp_diag *diag) {
    *out_def = NULL;
    if (!pack || !sm) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack and sm are required");
    pp_character_def_desc desc = {0};
    if (desc_or_null) desc = *desc_or_null;
    const char *pack_name = desc.pack_name ? desc.pack_name : "pack";
    pp_allocator a = pp_allocator_resolve(&desc.allocator);
    pp_character_def *def = (pp_character_def *)pp_alloc(&a, sizeof *def, 64);
    if (!def) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    memset(def, 0, sizeof *def);
    def->allocator = a;
    def->pack = pack;
    def->sm = sm;
    def->skeleton = pp_pack_skeleton(pack);
    pp_result r = PP_OK;
    const pp_skeleton *sk = def->skeleton;
    if (!sk || sk->joint_count == 0) {
        r = pp_diag_set(diag, PP_ERR_NOT_FOUND, NULL, 0, 0, "%s has no skeleton", pack_name);
        goto fail;
    }
    uint64_t size = 0;
    const void *look = pp_pack_section(pack, PP_SECTION_LOOKUP, &size);
    if (look) {
        r = pp_lookup_parse(look, (size_t)size, def->tables, PP_LOOKUP_MAX_TABLES, &def->table_count, diag);
        if (r != PP_OK) goto fail;
    }
    const void *bord = pp_pack_section(pack, PP_SECTION_BORDER, &size);
    if (bord) {
        r = pp_lookup_border_parse(bord, (size_t)size, def->borders, PP_LOOKUP_MAX_TABLES, &def->border_count, diag);
        if (r != PP_OK) goto fail;
    }
    def->state_count = pp_sm_def_state_count(sm);
    {
        /* each name the machine gives (clip, blend space) is bound; with on_bind_error
         * every failure is reported and binding goes on, the first one fails the create */
        pp_result first = PP_OK;
        pp_diag first_diag;
        memset(&first_diag, 0, sizeof first_diag);
        for (uint32_t s = 0; s < def->state_count; ++s) {
            const pp_sm_state_info *st = pp_sm_def_state(sm, s);
            state_bind *b = &def->states[s];
            b->logic = st->logic;
            b->loco = -1;
            pp_result e[2] = {PP_OK, PP_OK};
            pp_diag ed[2];
            memset(ed, 0, sizeof ed);
            switch (st->logic) {
            case PP_SM_LOGIC_LOCOMOTION:
                b->loco = (int32_t)def->loco_count;
                e[0] = bind_loco(def, pack_name, s, &def->locos[def->loco_count++], &ed[0]);
                break;
            case PP_SM_LOGIC_CLIP:
                e[0] = find_clip(def, pack_name, s, "clip", st->params.clip.clip, &b->clip, &ed[0]);
                break;
            case PP_SM_LOGIC_JUMP:
                e[0] = find_clip(def, pack_name, s, "clip", st->params.jump.clip, &b->clip, &ed[0]);
                e[1] = find_clip(def, pack_name, s, "landing_clip", st->params.jump.landing_clip, &b->clip2, &ed[1]);
                break;
            case PP_SM_LOGIC_GET_UP:
                e[0] = find_clip(def, pack_name, s, "face_up_clip", st->params.get_up.face_up_clip, &b->clip, &ed[0]);
                e[1] = find_clip(def, pack_name, s, "face_down_clip", st->params.get_up.face_down_clip, &b->clip2,
                                 &ed[1]);
                break;
            case PP_SM_LOGIC_PICK_UP:
                e[0] = find_clip(def, pack_name, s, "clip", st->params.pick_up.pose.clip, &b->clip, &ed[0]);
                break;
            case PP_SM_LOGIC_CARRY:
                /* walks like a locomotion state: its params lead the carry params */
                b->loco = (int32_t)def->loco_count;
                e[0] = bind_loco(def, pack_name, s, &def->locos[def->loco_count++], &ed[0]);
                b->carry.keep_on_exit = false;
                b->carry.throw_speed = st->params.carry.throw_speed;
                break;
            case PP_SM_LOGIC_ROLL:
                b->loco = (int32_t)def->loco_count;
                e[0] = bind_loco(def, pack_name, s, &def->locos[def->loco_count++], &ed[0]);
                if (e[0] == PP_OK && pp_roll_params_default(sk, &b->roll) != PP_OK)
                    e[0] = bind_error(def, s, "hand_time", PP_ERR_NOT_FOUND, &ed[0],
                                      "state '%s': roll needs two arms (a joint named *hand* under a forearm and an "
                                      "upper arm on each side); the skeleton of %s has none", st->name, pack_name);
                b->roll.hand_time = st->params.roll.hand_time;
                break;
            default: break;
            }
            for (int k = 0; k < 2; ++k) {
                if (e[k] == PP_OK) continue;
                if (first == PP_OK) { first = e[k]; first_diag = ed[k]; }
                if (desc.on_bind_error) desc.on_bind_error(desc.user, &ed[k]);
            }
            if (first != PP_OK && !desc.on_bind_error) break;
        }
        if (first != PP_OK) {
            r = first;
            if (diag) *diag = first_diag;
        }
    }
    if (r != PP_OK) goto fail;
    /* feet: the joints the locomotion clips' contact labels name */
    for (uint32_t l = 0; l < def->loco_count; ++l)
        for (uint32_t i = 0; i < def->locos[l].bs->point_count; ++i) {
            const pp_clip *c = def->locos[l].clips[i];
            for (uint32_t k = 0; k < c->contact_count; ++k) {
                uint32_t j = c->contacts[k].joint;
                bool seen = false;
                for (uint32_t f = 0; f < def->foot_count; ++f) seen = seen || def->feet[f] == j;
                if (!seen && def->foot_count < PP_CHARACTER_MAX_FEET && j < sk->joint_count)
                    def->feet[def->foot_count++] = j;
            }
        }
    {
        /* the rest pose in model space and the joint roles: the legs of detached feet */
        pp_mat4 *rm = (pp_mat4 *)pp_alloc(&a, sizeof(pp_mat4) * sk->joint_count, 64);
        uint8_t *roles = (uint8_t *)pp_alloc(&a, sk->joint_count ? sk->joint_count : 1u, 16);
        if (!rm || !roles) {
            if (rm) pp_free(&a, rm);
            if (roles) pp_free(&a, roles);
            r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
            goto fail;
        }
        pp_local_to_model_job rjob = {sk, sk->rest, rm, sk->joint_count, NULL};
        pp_local_to_model_run(&rjob);
        leg_roles(def, roles);
        for (uint32_t f = 0; f < def->foot_count; ++f) find_leg(def, f, rm, roles);
        pp_free(&a, roles);
        pp_free(&a, rm);
    }
    /* rest pose in model space: bounds and the pelvis height */
    {
        pp_mat4 *m = (pp_mat4 *)pp_alloc(&a, sizeof(pp_mat4) * sk->joint_count, 64);
        if (!m) { r = pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory"); goto fail; }
        pp_local_to_model_job job = {sk, sk->rest, m, sk->joint_count, NULL};
        pp_local_to_model_run(&job);
        float rad = 0.1f, top = 0.0f, pelvis = -1.0f;
        for (uint32_t i = 0; i < sk->joint_count; ++i) {
            pp_vec3 p = pp_mat4_translation(&m[i]);
            float h = sqrtf(p.x * p.x + p.z * p.z);
            if (h > rad) rad = h;
            if (p.y > top) top = p.y;
            if (pelvis < 0.0f && sk->parents[i] >= 0 && sk->parents[sk->parents[i]] < 0 && p.y > 0.2f) pelvis = p.y;
        }
        pp_free(&a, m);
        def->standing_height = pelvis > 0.0f ? pelvis : (top > 0.0f ? top * 0.55f : 1.0f);
        for (uint32_t l = 0; l < def->loco_count; ++l) {
            const loco_bind *lb = &def->locos[l];
            if (lb->height_axis >= 0) {
                const pp_lookup_axis *ax = &lb->table->axes[lb->height_axis];
                def->standing_height = ax->a > ax->b ? ax->a : ax->b;
                break;
            }
        }
        if (def->standing_height > top) top = def->standing_height;
        def->local_bounds.min = pp_v3(-rad - 0.1f, 0.0f, -rad - 0.1f);
        def->local_bounds.max = pp_v3(rad + 0.1f, top + 0.15f, rad + 0.1f);
    }
    /* pick_up: the skeleton's arms, legs (the feet found above) and spine */
    for (uint32_t s = 0; s < def->state_count; ++s) {
        if (def->states[s].logic != PP_SM_LOGIC_PICK_UP) continue;
        const pp_sm_pick_up_params *sp = &pp_sm_def_state(sm, s)->params.pick_up;
        pp_pick_up_params *pk = &def->states[s].pick;
        if (pp_pick_up_params_default(sk, def->feet, def->foot_count, pk) != PP_OK) {
            r = bind_error(def, s, "clip", PP_ERR_NOT_FOUND, diag,
                           "state '%s': pick_up needs two arms (a joint named *hand* under a forearm and an "
                           "upper arm on each side) and a spine above them; the skeleton of %s has none",
                           pp_sm_def_state(sm, s)->name, pack_name);
            goto fail;
        }
        pk->reach_time = sp->reach_time;
        pk->turn_time = sp->turn_time;
        pk->reach_forward = sp->reach_forward;
        pk->max_bend_deg = sp->max_bend_deg;
        pk->max_drop = sp->max_drop;
        pk->grasp_tolerance = sp->grasp_tolerance;
    }
    def->ragdoll_state = -1;
    for (uint32_t st = 0; st < def->state_count; ++st)
        if (def->states[st].logic == PP_SM_LOGIC_RAGDOLL) { def->ragdoll_state = (int32_t)st; break; }
#ifdef PP_HAVE_PHYSICS
    if (def->ragdoll_state >= 0) {
        pp_ragdoll_def_desc rdd;
        memset(&rdd, 0, sizeof rdd);
        rdd.skeleton = sk;
        rdd.allocator = a;
        uint8_t *roles = (uint8_t *)pp_alloc(&a, sk->joint_count ? sk->joint_count : 1u, 16);
        if (roles && pack_roles(def, pack_name, roles) == PP_OK) rdd.roles_or_null = roles;
        /* not fatal: a skeleton the ragdoll heuristics cannot use still animates; the
         * ragdoll state then holds the pose (pp_character_def_warning says why) */
        pp_diag rdiag = {0};
        const pp_result rr = pp_ragdoll_def_create(&rdd, &def->ragdoll, &rdiag);
        if (roles) pp_free(&a, roles);
        if (rr != PP_OK) {
            def->ragdoll = NULL;
            size_t used = strlen(def->warning);
            snprintf(def->warning + used, sizeof def->warning - used,
                     "%sno physics ragdoll (%.400s): the ragdoll state holds the pose", used ? "; " : "", rdiag.message);
        }
    }
#endif
    *out_def = def;
    return PP_OK;
fail:
    pp_free(&a, def);
    return r;
}

void pp_character_def_destroy(pp_character_def *def) {
    if (!def) return;
    pp_allocator a = def->allocator;
#ifdef PP_HAVE_PHYSICS
    pp_ragdoll_def_destroy(def->ragdoll);
#endif
    pp_free(&a, def);
}
const pp_skeleton *pp_character_def_skeleton(const pp_character_def *def) { return def->skeleton; }
const pp_sm_def *pp_character_def_sm(const pp_character_def *def) { return def->sm; }
float pp_character_def_standing_height(const pp_character_def *def) { return def->standing_height; }
const char *pp_character_def_warning(const pp_character_def *def) { return def->warning; }
uint32_t pp_character_def_foot_count(const pp_character_def *def) { return def->foot_count; }
uint32_t pp_character_def_foot_joint(const pp_character_def *def, uint32_t foot) {
    return foot < def->foot_count ? def->feet[foot] : UINT32_MAX;
}

/* ---- instance ------------------------------------------------------------------------ */

/* ---- instance ------------------------------------------------------------------------ */


#ifdef PP_HAVE_PHYSICS
/* The character's ODE world for def's ragdoll (none when def has none). */
static pp_result create_ragdoll(pp_character *ch, const pp_character_def *def, pp_diag *diag) {
    ch->ragdoll = NULL;
    if (!def->ragdoll || ch->scale != 1.0f) return PP_OK;   /* built for the pack's size: a scaled
                                                                character uses the fallback */
    const pp_sm_ragdoll_params *rp = &pp_sm_def_state(def->sm, (uint32_t)def->ragdoll_state)->params.ragdoll;
    pp_ragdoll_desc rd;
    memset(&rd, 0, sizeof rd);
    rd.def = def->ragdoll;
    rd.ground_y = ch->stick.desc.floor_y;
    rd.boxes = ch->stick.desc.boxes;
    rd.box_count = ch->stick.desc.box_count;
    rd.settle_speed = rp->settle_speed;
    rd.settle_time = rp->settle_time;
    rd.allocator = ch->allocator;
    return pp_ragdoll_create(&rd, &ch->ragdoll, diag);
}
#endif

pp_result pp_character_create(const pp_character_def *def, const pp_character_desc *desc_or_null,
                              pp_character **out_character, pp_diag *diag) {
    *out_character = NULL;
    pp_character_desc desc;
    memset(&desc, 0, sizeof desc);
    if (desc_or_null) desc = *desc_or_null;
    if ((unsigned)desc.mapping >= PP_MAPPING_COUNT_ || !(desc.p_smoothing >= 0.0f) || desc.p_smoothing > 10.0f || !pp_isfinitef(desc.yaw) || !pp_isfinitef(desc.position.x) ||
        !pp_isfinitef(desc.position.z))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bad character desc (mapping, position, yaw)");
    if (!(desc.scale == 0.0f || (desc.scale >= PP_CHARACTER_MIN_SCALE && desc.scale <= PP_CHARACTER_MAX_SCALE)))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bad character desc: scale %g outside [%g, %g]",
                           (double)desc.scale, (double)PP_CHARACTER_MIN_SCALE, (double)PP_CHARACTER_MAX_SCALE);
    if (desc.world && desc.world_slot >= PP_WORLD_MAX_CHARACTERS)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bad character desc: world_slot %u, at most %d",
                           desc.world_slot, PP_WORLD_MAX_CHARACTERS - 1);
    pp_allocator a = pp_allocator_resolve(&desc.allocator);
    const uint32_t n = def->skeleton->joint_count;
    size_t head = (sizeof(pp_character) + 63) & ~(size_t)63;
    size_t poses = ((sizeof(pp_transform) * n) + 63) & ~(size_t)63;
    size_t fv = ((sizeof(float) * 2 * n) + 63) & ~(size_t)63;
    size_t total = head + 6 * poses + fv + sizeof(pp_mat4) * n;
    unsigned char *mem = (unsigned char *)pp_alloc(&a, total, 64);
    if (!mem) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
    memset(mem, 0, total);
    pp_character *ch = (pp_character *)mem;
    ch->def = def;
    ch->allocator = a;
    ch->mapping = desc.mapping;
    ch->p_smoothing = desc.p_smoothing;
    ch->joint_count = n;
    ch->pose = (pp_transform *)(mem + head);
    ch->local = (pp_transform *)(mem + head + poses);
    ch->fade_from = (pp_transform *)(mem + head + 2 * poses);
    ch->aux = (pp_transform *)(mem + head + 3 * poses);
    ch->prev_local = (pp_transform *)(mem + head + 4 * poses);
    ch->fade_prev = (pp_transform *)(mem + head + 5 * poses);
    ch->fade_v = (float *)(void *)(mem + head + 6 * poses);
    ch->world = (pp_mat4 *)(mem + head + 6 * poses + fv);
    pp_result r = pp_stick_init(&ch->stick, &desc.stick);
    if (r != PP_OK) {
        pp_free(&a, mem);
        return pp_diag_set(diag, r, NULL, 0, 0, "bad stick desc");
    }
    ch->root = pp_v3(desc.position.x, ch->stick.desc.floor_y, desc.position.z);
    ch->yaw = desc.yaw;
    ch->world_ref = desc.world;
    ch->world_slot = desc.world_slot;
    ch->scale = desc.scale == 0.0f ? 1.0f : desc.scale;
    ch->standing_height = def->standing_height * ch->scale;
    memcpy(ch->pose, def->skeleton->rest, sizeof(pp_transform) * n);
    memcpy(ch->local, def->skeleton->rest, sizeof(pp_transform) * n);
    pp_sm_instance_init(&ch->sm, def->sm);
#ifdef PP_HAVE_PHYSICS
    r = create_ragdoll(ch, def, diag);
    if (r != PP_OK) {
        pp_free(&a, mem);
        return r;
    }
#endif
    *out_character = ch;
    return PP_OK;
}

void pp_character_destroy(pp_character *ch) {
    if (!ch) return;
    pp_allocator a = ch->allocator;
#ifdef PP_HAVE_PHYSICS
    pp_ragdoll_destroy(ch->ragdoll);
#endif
    pp_free(&a, ch);
}

const pp_sm_instance *pp_character_sm(const pp_character *ch) { return &ch->sm; }
const pp_stick_output *pp_character_stick(const pp_character *ch) { return &ch->so; }

pp_result pp_character_set_world(pp_character *ch, pp_world *world, uint32_t slot) {
    if (world && slot >= PP_WORLD_MAX_CHARACTERS) return PP_ERR_INVALID_ARGUMENT;
    ch->world_ref = world;
    ch->world_slot = slot;
    return PP_OK;
}

pp_aabb pp_character_bounds(const pp_character *ch) {
    pp_aabb b = {pp_v3_add(pp_v3_scale(ch->def->local_bounds.min, ch->scale), ch->root),
                 pp_v3_add(pp_v3_scale(ch->def->local_bounds.max, ch->scale), ch->root)};
    return b;
}

float pp_character_wrap_angle(float a) {
    while (a > PP_PI) a -= 2.0f * PP_PI;
    while (a < -PP_PI) a += 2.0f * PP_PI;
    return a;
}

float pp_character_smoothstep01(float x) {
    x = pp_clampf(x, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}

void pp_character_sample_clip(const pp_clip *clip, float ratio, pp_transform *out, uint32_t n) {
    pp_sample_job job = {clip, ratio, out, n};
    pp_sample_run(&job);
}

void pp_character_blend2(const pp_character *ch, const pp_transform *a, const pp_transform *b, float wb, pp_transform *out) {
    pp_blend_layer layers[2] = {{a, 1.0f - wb}, {b, wb}};
    pp_blend_job job = {layers, 2, ch->def->skeleton->rest, ch->joint_count, out};
    pp_blend_run(&job);
}

pp_transform pp_character_root_transform(const pp_character *ch) {
    pp_transform t = pp_transform_identity();
    t.rotation = pp_quat_axis_angle(pp_v3(0, 1, 0), ch->yaw);
    t.translation = ch->root;
    t.scale = pp_v3(ch->scale, ch->scale, ch->scale);
    return t;
}

/* Starts a transition blend of T seconds from the last output pose (ch->local, and the
 * frame before for its velocity): state switches with a crossfade, and the stage changes
 * inside a logic that switch clips (jump take-off and landing) so they do not pop. */
static void start_blend(pp_character *ch, float T, float dt) {
    memcpy(ch->fade_from, ch->local, sizeof(pp_transform) * ch->joint_count);
    memcpy(ch->fade_prev, ch->has_prev_pose ? ch->prev_local : ch->local, sizeof(pp_transform) * ch->joint_count);
    ch->fading = true;
    ch->inert_ready = false;
    ch->fade_dt = dt;
    ch->blend_t = 0.0f;
    ch->blend_T = T;
}

/* ---- the logics ---------------------------------------------------------------------- */

/* The logic that animates a state: pick_up plays its pose like a clip state, carry walks
 * like a locomotion state (their params lead with those of clip / locomotion). */
static const pp_logic *logic_of(pp_sm_logic logic) {
    switch (logic) {
    case PP_SM_LOGIC_LOCOMOTION:
    case PP_SM_LOGIC_CARRY:
    case PP_SM_LOGIC_ROLL: return &pp_logic_locomotion;
    case PP_SM_LOGIC_CLIP:
    case PP_SM_LOGIC_PICK_UP: return &pp_logic_clip;
    case PP_SM_LOGIC_JUMP: return &pp_logic_jump;
    case PP_SM_LOGIC_RAGDOLL: return &pp_logic_ragdoll;
    case PP_SM_LOGIC_GET_UP: return &pp_logic_get_up;
    default: return NULL;
    }
}

/* The logic's block in the character (its lifetime: the character's). */
static void *logic_state(pp_character *ch, pp_sm_logic logic) {
    switch (logic) {
    case PP_SM_LOGIC_LOCOMOTION:
    case PP_SM_LOGIC_CARRY:
    case PP_SM_LOGIC_ROLL: return &ch->logic_locomotion;
    case PP_SM_LOGIC_CLIP:
    case PP_SM_LOGIC_PICK_UP: return &ch->logic_clip;
    case PP_SM_LOGIC_JUMP: return &ch->logic_jump;
    case PP_SM_LOGIC_RAGDOLL: return &ch->logic_ragdoll;
    case PP_SM_LOGIC_GET_UP: return &ch->logic_get_up;
    default: return NULL;
    }
}

/* The world's logic a state runs over its output pose (NULL: none), its state and params. */
static const pp_logic *overlay_of(pp_character *ch, uint32_t state, void **out_state, const void **out_params) {
    const state_bind *b = &ch->def->states[state];
    switch (b->logic) {
    case PP_SM_LOGIC_PICK_UP: *out_state = &ch->logic_pick_up; *out_params = &b->pick; return &pp_logic_pick_up;
    case PP_SM_LOGIC_CARRY: *out_state = &ch->logic_carry; *out_params = &b->carry; return &pp_logic_carry;
    case PP_SM_LOGIC_ROLL: *out_state = &ch->logic_roll; *out_params = &b->roll; return &pp_logic_roll;
    default: *out_state = NULL; *out_params = NULL; return NULL;
    }
}

static bool follows_stick(pp_sm_logic logic) {
    return logic == PP_SM_LOGIC_LOCOMOTION || logic == PP_SM_LOGIC_CARRY || logic == PP_SM_LOGIC_ROLL;
}

/* The frame a logic of `state` sees: the character's placement (written back after the
 * call), its pose buffer, world and dt. */
static void logic_frame(pp_character *ch, uint32_t state, float dt, pp_logic_frame *lf) {
    memset(lf, 0, sizeof *lf);
    lf->character = ch;
    lf->state = state;
    lf->from_state = UINT32_MAX;
    lf->skeleton = ch->def->skeleton;
    lf->local = ch->pose;
    lf->model = ch->world;
    lf->root = ch->root;
    lf->yaw = ch->yaw;
    lf->scale = ch->scale;
    lf->world = NULL;
    lf->world_slot = ch->world_slot;
    lf->dt = dt;
}

static void enter_state(pp_character *ch, uint32_t state, uint32_t from, float dt) {
    ch->clip_finished = false;
    ch->has_prev_feet = false;
    const pp_sm_logic logic = ch->def->states[state].logic;
    if (!follows_stick(logic)) ch->root_return_pending = ch->root_return_active = false;
    const pp_logic *l = logic_of(logic);
    if (!l) return;
    pp_logic_frame lf;
    logic_frame(ch, state, dt, &lf);
    lf.from_state = from;
    (void)l->enter(logic_state(ch, logic), &pp_sm_def_state(ch->def->sm, state)->params, &lf);
    ch->root = lf.root;
    ch->yaw = lf.yaw;
    void *os;
    const void *op;
    const pp_logic *ov = overlay_of(ch, state, &os, &op);
    ch->overlay_ok = false;
    if (!ov || !ch->world_ref) return;
    logic_frame(ch, state, dt, &lf);
    lf.from_state = from;
    lf.local = ch->local;     /* the last output pose */
    lf.world = ch->world_ref;
    if (logic == PP_SM_LOGIC_PICK_UP) {
        /* the object: the nearest free one */
        pp_world_nearest near;
        ch->logic_pick_up.object = pp_world_nearest_object(ch->world_ref, ch->root, &near) == PP_OK && near.object >= 0
                                       ? (uint32_t)near.object
                                       : UINT32_MAX;
    }
    ch->overlay_ok = ov->enter(os, op, &lf) == PP_OK;
    ch->root = lf.root;
    ch->yaw = lf.yaw;
}

static void exit_state(pp_character *ch, uint32_t state, float dt) {
    if (state >= ch->def->state_count) return;
    const pp_sm_logic logic = ch->def->states[state].logic;
    const pp_logic *l = logic_of(logic);
    if (!l) return;
    pp_logic_frame lf;
    void *os;
    const void *op;
    const pp_logic *ov = overlay_of(ch, state, &os, &op);
    if (ov && ch->overlay_ok && ch->world_ref) {
        logic_frame(ch, state, dt, &lf);
        lf.local = ch->local;
        lf.world = ch->world_ref;
        ov->exit(os, op, &lf);
    }
    ch->overlay_ok = false;
    if (logic == PP_SM_LOGIC_PICK_UP) ch->root_return_pending = true;   /* it stepped off the stick */
    logic_frame(ch, state, dt, &lf);
    l->exit(logic_state(ch, logic), &pp_sm_def_state(ch->def->sm, state)->params, &lf);
    ch->root = lf.root;
    ch->yaw = lf.yaw;
}

double pp_character_now(const pp_character_profile *p) { return p ? p->now(p->user) : 0.0; }

float pp_character_contact_vote(const pp_sync_clip *layers, uint32_t nl, const float *ratios, uint32_t j) {
    float share = pp_sync_contact_share_ratios(layers, nl, ratios, j);
    return share > 0.0f ? share : 0.0f;
}


/* Inertialization (Bollo, "Inertialization: High-Performance Animation Transitions in
 * Gears of War", GDC 2018). x(t) is a quintic that starts at x0 with speed v0 (clamped to
 * move towards 0, and t1 shortened so it does not overshoot) and reaches 0 with zero
 * speed and acceleration at t1 <= T. */
static float inert_quintic(float x0, float v0, float T, float t) {
    if (!(x0 > 1e-7f) || !(T > 0.0f)) return 0.0f;
    if (v0 > 0.0f) v0 = 0.0f;
    float t1 = T;
    if (v0 < 0.0f && -5.0f * x0 / v0 < t1) t1 = -5.0f * x0 / v0;
    if (t >= t1) return 0.0f;
    const float t12 = t1 * t1;
    float a0 = (-8.0f * v0 * t1 - 20.0f * x0) / t12;
    if (a0 < 0.0f) a0 = 0.0f;
    const float A = -(a0 * t12 + 6.0f * v0 * t1 + 12.0f * x0) / (2.0f * t12 * t12 * t1);
    const float B = (3.0f * a0 * t12 + 16.0f * v0 * t1 + 30.0f * x0) / (2.0f * t12 * t12);
    const float C = -(3.0f * a0 * t12 + 12.0f * v0 * t1 + 20.0f * x0) / (2.0f * t12 * t1);
    float x = (((A * t + B) * t + C) * t + 0.5f * a0) * t * t + v0 * t + x0;
    return pp_clampf(x, 0.0f, x0);
}

static float quat_angle_axis(pp_quat q, pp_vec3 *axis) {
    if (q.w < 0.0f) {
        q.x = -q.x;
        q.y = -q.y;
        q.z = -q.z;
        q.w = -q.w;
    }
    float s = sqrtf(q.x * q.x + q.y * q.y + q.z * q.z);
    if (!(s > 1e-7f)) {
        *axis = pp_v3(1, 0, 0);
        return 0.0f;
    }
    *axis = pp_v3(q.x / s, q.y / s, q.z / s);
    return 2.0f * atan2f(s, q.w);
}

/* First frame of a transition: offsets from the new state's pose to the last output pose
 * and their speeds from the last two output poses (the new state's own velocity is
 * left out, as in Bollo's formulation). */
static void inert_start(pp_character *ch) {
    const float inv_dt = ch->fade_dt > 0.0f ? 1.0f / ch->fade_dt : 0.0f;
    for (uint32_t j = 0; j < ch->joint_count; ++j) {
        const pp_transform src = ch->fade_from[j], prv = ch->fade_prev[j], dst = ch->pose[j];
        pp_transform off;
        off.rotation = pp_quat_mul(src.rotation, pp_quat_conjugate(dst.rotation));
        if (off.rotation.w < 0.0f) {
            off.rotation.x = -off.rotation.x;
            off.rotation.y = -off.rotation.y;
            off.rotation.z = -off.rotation.z;
            off.rotation.w = -off.rotation.w;
        }
        off.translation = pp_v3_sub(src.translation, dst.translation);
        off.scale = pp_v3_sub(src.scale, dst.scale);
        pp_vec3 axis, vaxis;
        float angle = quat_angle_axis(off.rotation, &axis);
        float vangle = quat_angle_axis(pp_quat_mul(src.rotation, pp_quat_conjugate(prv.rotation)), &vaxis);
        /* the offset angle's rate: the source's angular velocity along the offset axis */
        ch->fade_v[2 * j] = angle > 0.0f ? pp_v3_dot(pp_v3_scale(vaxis, vangle * inv_dt), axis) : 0.0f;
        float len = pp_v3_len(off.translation);
        pp_vec3 vel = pp_v3_scale(pp_v3_sub(src.translation, prv.translation), inv_dt);
        ch->fade_v[2 * j + 1] = len > 1e-7f ? pp_v3_dot(vel, pp_v3_scale(off.translation, 1.0f / len)) : 0.0f;
        ch->fade_from[j] = off;
    }
    ch->inert_ready = true;
}

/* local = the decayed offsets applied to the new state's pose, t seconds into the blend. */
static void inert_apply(pp_character *ch, float t) {
    const float T = ch->blend_T;
    const float s = 1.0f - pp_character_smoothstep01(T > 0.0f ? t / T : 1.0f);
    for (uint32_t j = 0; j < ch->joint_count; ++j) {
        const pp_transform off = ch->fade_from[j], dst = ch->pose[j];
        pp_transform out = dst;
        pp_vec3 axis;
        float angle = quat_angle_axis(off.rotation, &axis);
        /* v0 is the rate of the angle; a rate that grows the offset is clamped in the quintic */
        float a = inert_quintic(angle, ch->fade_v[2 * j], T, t);
        if (a > 0.0f) out.rotation = pp_quat_normalize(pp_quat_mul(pp_quat_axis_angle(axis, a), dst.rotation));
        float len = pp_v3_len(off.translation);
        float l = inert_quintic(len, ch->fade_v[2 * j + 1], T, t);
        if (l > 0.0f) out.translation = pp_v3_add(dst.translation, pp_v3_scale(off.translation, l / len));
        out.scale = pp_v3_add(dst.scale, pp_v3_scale(off.scale, s));
        ch->local[j] = out;
    }
}

/* Foot locking (locomotion foot_ik): a foot that touches down (contact label carried by
 * phase) is locked where it landed, on the ground plane; its height keeps following
 * the animation. While locked, two-bone IK on hip-knee-foot keeps it there with the
 * foot's animated orientation; when the leg cannot reach (the lock is more than 0.995 of
 * the leg away), the lock slides to the reachable point. When the contact ends the
 * offset from the animated foot decays over FOOT_RELEASE seconds (smoothstep). The
 * skinned pose and frame.world are the IK'd pose; frame.foot_world stays the animation's
 * (the mapping comparisons), frame.foot_world_final is the output. */
#define FOOT_RELEASE 0.15f
/* A joint's world rotation: the root's and the local rotations down to it (uniform scale). */
static pp_quat world_rotation(const pp_character *ch, const pp_transform *rt, uint32_t joint) {
    uint32_t path[FOOT_CHAIN_MAX], n = 0;
    for (int32_t j = (int32_t)joint; j >= 0 && n < FOOT_CHAIN_MAX; j = ch->def->skeleton->parents[j]) path[n++] = (uint32_t)j;
    pp_quat g = rt->rotation;
    while (n-- > 0) g = pp_quat_mul(g, ch->local[path[n]].rotation);
    return g;
}
static void foot_ik(pp_character *ch, pp_character_frame *f, const pp_transform *rt, const pp_mat4 *root_m, float dt) {
    const pp_character_def *def = ch->def;
    const pp_skeleton *sk = def->skeleton;
    bool changed = false;
    for (uint32_t k = 0; k < def->foot_count && k < PP_CHARACTER_MAX_FEET; ++k) {
        if (!def->leg_ok[k]) continue;
        const pp_vec3 anim = f->foot_world[k];
        pp_vec3 target;
        /* a planted foot whose heel rises (toe-off: more than 3% of the leg above where it
         * was locked) is let go before the label ends */
        if (!f->foot_contact[k]) ch->foot_released_early[k] = false;   /* a new contact may lock again */
        const bool planted = f->foot_contact[k] && !ch->foot_released_early[k] &&
                             !(ch->foot_locked[k] && anim.y - ch->foot_lock[k].y > 0.03f * ch->scale * def->leg_length[k]);
        if (planted) {
            if (!ch->foot_locked[k]) {
                ch->foot_locked[k] = true;
                /* continue from where the output foot is: the last frame's offset from the
                 * animation (a release may still be decaying) carried onto this frame */
                pp_vec3 off = pp_v3_sub(ch->prev_foot_final[k], ch->prev_foot_anim[k]);
                if (!ch->foot_had_prev) off = pp_v3(0, 0, 0);
                ch->foot_lock[k] = pp_v3_add(anim, pp_v3(off.x, 0.0f, off.z));
                ch->foot_release_offset[k] = pp_v3(0, 0, 0);
            }
            target = pp_v3(ch->foot_lock[k].x, anim.y, ch->foot_lock[k].z);
        } else {
            if (ch->foot_locked[k]) {
                /* the offset from the animation decays like an inertialized transition
                 * (pp_character.c inert_quintic), starting with the speed that keeps the
                 * output foot still at the release */
                ch->foot_locked[k] = false;
                ch->foot_release_offset[k] = pp_v3_sub(ch->prev_foot_final[k], anim);
                ch->foot_release_offset[k].y = 0.0f;
                ch->foot_release_t[k] = 0.0f;
                float len = pp_v3_len(ch->foot_release_offset[k]);
                pp_vec3 vel = pp_v3_scale(pp_v3_sub(anim, ch->prev_foot_anim[k]), dt > 0.0f ? 1.0f / dt : 0.0f);
                ch->foot_release_v[k] =
                    len > 1e-7f ? -pp_v3_dot(vel, pp_v3_scale(ch->foot_release_offset[k], 1.0f / len)) : 0.0f;
                if (ch->foot_release_v[k] < 0.0f) ch->foot_release_v[k] = 0.0f; /* never drag against the swing */
                ch->foot_released_early[k] = f->foot_contact[k];
            }
            ch->foot_release_t[k] += dt;
            float len = pp_v3_len(ch->foot_release_offset[k]);
            float x = inert_quintic(len, ch->foot_release_v[k], FOOT_RELEASE, ch->foot_release_t[k]);
            if (!(x > 0.0f) || !(len > 0.0f)) {
                ch->foot_release_offset[k] = pp_v3(0, 0, 0);
                continue;
            }
            target = pp_v3_add(anim, pp_v3_scale(ch->foot_release_offset[k], x / len));
        }
        if (pp_v3_len(pp_v3_sub(target, anim)) < 1e-5f) continue;
        /* world rotations of the leg (uniform scale: rotations compose as quaternions) */
        const uint32_t hip = def->leg_hip[k], knee = def->leg_knee[k], foot = def->feet[k];
        const bool detached = def->foot_detached[k];
        const int32_t hip_parent = sk->parents[hip];
        const pp_quat g_hip_parent = hip_parent >= 0 ? world_rotation(ch, rt, (uint32_t)hip_parent) : rt->rotation;
        const pp_quat g_hip = pp_quat_mul(g_hip_parent, ch->local[hip].rotation);
        const pp_quat g_knee = pp_quat_mul(g_hip, ch->local[knee].rotation);
        const pp_quat g_foot = detached ? world_rotation(ch, rt, foot) : pp_quat_mul(g_knee, ch->local[foot].rotation);
        pp_quat foot_scratch = ch->local[foot].rotation;
        pp_vec3 fwd = pp_quat_rotate(rt->rotation, pp_v3(0, 0, 1));
        float reach_err = 0.0f;
        /* a detached foot is not the knee's child: the IK bends the leg to the foot's
         * point and the foot is moved below (keep_end_rotation off, its rotation kept) */
        pp_ik_two_bone_job ik = {pp_mat4_translation(&ch->world[hip]), pp_mat4_translation(&ch->world[knee]),
                                 anim, g_hip, g_knee, g_foot, g_hip_parent, target, fwd, 0.995f, !detached,
                                 &ch->local[hip].rotation, &ch->local[knee].rotation,
                                 detached ? &foot_scratch : &ch->local[foot].rotation};
        if (pp_ik_two_bone(&ik, &reach_err) != PP_OK) continue;
        changed = true;
        pp_vec3 reached = target;
        if (reach_err > 0.0f) {
            /* the reachable point along the line from the hip; a planted foot's lock slides there */
            pp_vec3 hp = ik.a, d = pp_v3_sub(target, hp);
            float l = pp_v3_len(d);
            if (l > 0.0f) {
                reached = pp_v3_add(hp, pp_v3_scale(d, (l - reach_err) / l));
                if (f->foot_contact[k]) {
                    ch->foot_lock[k].x = reached.x;
                    ch->foot_lock[k].z = reached.z;
                }
            }
        }
        if (detached) {
            /* the foot itself goes to the end of the bent leg: its local translation in its
             * parent's frame (the parent is not in the leg: its world matrix stands) */
            const int32_t fp = sk->parents[foot];
            pp_mat4 inv;
            if (pp_mat4_inverse(fp >= 0 ? &ch->world[fp] : root_m, &inv))
                ch->local[foot].translation = pp_mat4_point(&inv, reached);
        }
    }
    if (!changed) return;
    /* local-to-model of the legs' subtrees only (parents precede children) */
    uint8_t dirty[PP_CHARACTER_IK_MAX_JOINTS];
    const uint32_t n = ch->joint_count < PP_CHARACTER_IK_MAX_JOINTS ? ch->joint_count : PP_CHARACTER_IK_MAX_JOINTS;
    memset(dirty, 0, n);
    uint32_t first = n;
    for (uint32_t k = 0; k < def->foot_count; ++k)
        if (def->leg_ok[k]) {
            const uint32_t roots[2] = {def->leg_hip[k], def->feet[k]};
            for (uint32_t i = 0; i < (def->foot_detached[k] ? 2u : 1u); ++i)
                if (roots[i] < n) {
                    dirty[roots[i]] = 1;
                    if (roots[i] < first) first = roots[i];
                }
        }
    for (uint32_t j = first; j < n; ++j) {
        const int32_t p = sk->parents[j];
        if (!dirty[j] && !(p >= 0 && dirty[p])) continue;
        dirty[j] = 1;
        pp_mat4 l = pp_mat4_from_transform(&ch->local[j]);
        if (p >= 0) pp_mat4_mul(&ch->world[j], &ch->world[p], &l);
        else pp_mat4_mul(&ch->world[j], root_m, &l);
    }
    for (uint32_t k = 0; k < def->foot_count; ++k) f->foot_world_final[k] = pp_mat4_translation(&ch->world[def->feet[k]]);
}

/* After a pick_up stepped the root off the stick: on the first frame of the next
 * stick-following state the offset from where the stick puts the root is taken, then it
 * decays to zero over ROOT_RETURN_TIME with the transition's quintic (no speed at the
 * start, none at the end), so the root does not jump back onto the stick. */
#define ROOT_RETURN_TIME 1.0f
static void root_return(pp_character *ch, pp_sm_logic logic, pp_vec3 root_before, float dt) {
    if (!follows_stick(logic)) {
        ch->root_return_pending = ch->root_return_active = false;
        return;
    }
    if (ch->root_return_pending) {
        ch->root_return_pending = false;
        const pp_vec3 off = pp_v3(root_before.x - ch->root.x, 0.0f, root_before.z - ch->root.z);
        if (!(pp_v3_len(off) > 1e-6f)) return;
        ch->root_return_active = true;
        ch->root_return_offset = off;
        ch->root_return_t = 0.0f;
    }
    const float len = pp_v3_len(ch->root_return_offset);
    const float x = inert_quintic(len, 0.0f, ROOT_RETURN_TIME, ch->root_return_t);
    ch->root_return_t += dt;
    if (!(x > 0.0f) || !(len > 0.0f)) {
        ch->root_return_active = false;
        return;
    }
    ch->root = pp_v3_add(ch->root, pp_v3_scale(ch->root_return_offset, x / len));
}

/* The body's circle on the floor, pushing objects: BODY_RADIUS of the first leg's length
 * (a quarter of thigh + shin: about the torso's half depth), else of the standing height. */
#define BODY_RADIUS 0.25f
static float body_radius(const pp_character *ch) {
    const pp_character_def *def = ch->def;
    float leg = 0.0f;
    for (uint32_t k = 0; k < def->foot_count && k < PP_CHARACTER_MAX_FEET; ++k)
        if (def->leg_ok[k] && def->leg_length[k] > leg) leg = def->leg_length[k];
    const float base = leg > 0.0f ? leg : 0.8f * def->standing_height;
    return BODY_RADIUS * base * ch->scale;
}

pp_result pp_character_update(pp_character *ch, const pp_phone_sample *sample, float dt,
                              pp_character_frame *out_frame, pp_character_profile *prof, pp_diag *diag) {
    if (!(dt > 0.0f) || !pp_isfinitef(dt))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "dt must be > 0 and finite");
    if (prof && !prof->now) prof = NULL;
    const pp_character_def *def = ch->def;
    double t0 = pp_character_now(prof);
    /* 1. stick */
    pp_stick_character sc;
    const pp_vec3 anchor = pp_v3_add(ch->root, pp_v3(0.0f, ch->standing_height, 0.0f));
    sc.bounds = pp_character_bounds(ch);
    sc.anchor = anchor;
    sc.orientation = pp_quat_axis_angle(pp_v3(0, 1, 0), ch->yaw);
    pp_stick_output so;
    pp_result r = pp_stick_update(&ch->stick, sample, &sc, &so, diag);
    if (r != PP_OK) return r;
    ch->so = so;
    /* 2. context */
    float *v = ch->sm.vars;
    const bool held = so.held;
    v[PP_SM_VAR_STICK_SPEED] = held ? so.ground_speed : 0.0f;
    v[PP_SM_VAR_STICK_HEIGHT] = held ? so.height : ch->standing_height;
    v[PP_SM_VAR_VERTICAL_VELOCITY] = held ? so.velocity.y : 0.0f;
    v[PP_SM_VAR_HELD] = held ? 1.0f : 0.0f;
    v[PP_SM_VAR_TOUCH] = sample->touch ? 1.0f : 0.0f;
    v[PP_SM_VAR_GROUND_DISTANCE] = held ? fmaxf(0.0f, so.height - ch->standing_height) : 0.0f;
    v[PP_SM_VAR_CLIP_FINISHED] = ch->clip_finished ? 1.0f : 0.0f;
    v[PP_SM_VAR_JUMP_VALID] = ch->fault == PP_JUMP_OK ? 1.0f : 0.0f;
    v[PP_SM_VAR_JUMP_LANDED] = ch->jump_landed ? 1.0f : 0.0f;
    v[PP_SM_VAR_RAGDOLL_SETTLED] = ch->settled ? 1.0f : 0.0f;
    v[PP_SM_VAR_FACING_UP] = ch->face_up ? 1.0f : 0.0f;
    v[PP_SM_VAR_FACING_DOWN] = ch->face_down ? 1.0f : 0.0f;
    pp_world_context wc;         /* no world: nothing near (see pp_world.h) */
    pp_world_character_context(ch->world_ref, ch->world_ref ? (int32_t)ch->world_slot : -1, ch->root, ch->yaw, &sc.bounds, &wc);
    pp_world_context_write(&wc, v);
    if (ch->scale != 1.0f) {
        /* the machine's lengths and speeds are the pack's (as the lookup's): a character at
         * another size reads them divided by its scale, so the puppet's machine crouches,
         * lifts and picks up a big snowman at the same proportions */
        static const pp_sm_var lengths[] = {PP_SM_VAR_STICK_SPEED, PP_SM_VAR_STICK_HEIGHT, PP_SM_VAR_VERTICAL_VELOCITY,
                                            PP_SM_VAR_GROUND_DISTANCE, PP_SM_VAR_OBJECT_DISTANCE,
                                            PP_SM_VAR_OBJECT_HEIGHT, PP_SM_VAR_OBJECT_SIZE};
        for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; ++i)
            if (!(lengths[i] == PP_SM_VAR_OBJECT_DISTANCE && v[lengths[i]] >= PP_WORLD_FAR)) v[lengths[i]] /= ch->scale;
    }
    double t1 = pp_character_now(prof);
    if (prof) prof->seconds[PP_STAGE_STICK] += t1 - t0;
    /* 3. state machine */
    pp_sm_step step;
    r = pp_sm_update(&ch->sm, dt, &step);
    if (r != PP_OK) return pp_diag_set(diag, r, NULL, 0, 0, "state machine update failed");
    if (step.changed) {
        if (step.crossfade > 0.0f) {
            start_blend(ch, step.crossfade, dt);
        } else {
            ch->fading = false;
        }
        exit_state(ch, step.from, dt);
        enter_state(ch, step.to, step.from, dt);
    }
    double t2 = pp_character_now(prof);
    if (prof) prof->seconds[PP_STAGE_SM] += t2 - t1;
    /* 4. logic */
    pp_character_frame *f = &ch->frame;
    memset(f, 0, sizeof *f);
    f->speed_factor = 1.0f;
    f->delivered_speed = 0.0f;
    f->delivered_velocity = pp_v3(0, 0, 0);
    f->has_delivered_speed = false;
    const uint32_t state = ch->sm.state;
    const state_bind *b = &def->states[state];
    ch->layer_count = 0;
    ch->layers_sync = PP_SYNC_PHASE;
    ch->profile = prof;
    {
        const pp_logic *l = logic_of(b->logic);
        pp_logic_frame lf;
        logic_frame(ch, state, dt, &lf);
        const pp_vec3 root_before = ch->root;
        if (l) (void)l->update(logic_state(ch, b->logic), &pp_sm_def_state(def->sm, state)->params, &lf);
        ch->root = lf.root;
        ch->yaw = lf.yaw;
        if (ch->root_return_pending || ch->root_return_active) root_return(ch, b->logic, root_before, dt);
        /* a logic that switched clips: blend from the last output pose */
        if (lf.start_blend > 0.0f) start_blend(ch, lf.start_blend, dt);
    }
    ch->profile = NULL;
    double t3 = pp_character_now(prof);
    if (prof && b->logic != PP_SM_LOGIC_LOCOMOTION)
        prof->seconds[b->logic == PP_SM_LOGIC_RAGDOLL ? PP_STAGE_PHYSICS : PP_STAGE_BLEND] += t3 - t2;
    /* the transition blend (pp_sm_blend); local still holds the last output */
    memcpy(ch->prev_local, ch->local, sizeof(pp_transform) * ch->joint_count);
    float fade = pp_sm_instance_fade(&ch->sm);
    if (ch->fading) ch->blend_t += dt;
    if (ch->fading && ch->blend_t < ch->blend_T && pp_sm_def_blend(def->sm) == PP_SM_BLEND_INERTIALIZE) {
        if (!ch->inert_ready) inert_start(ch);
        inert_apply(ch, ch->blend_t);
    } else if (ch->fading && ch->blend_t < ch->blend_T) {
        pp_character_blend2(ch, ch->fade_from, ch->pose, pp_character_smoothstep01(ch->blend_t / ch->blend_T), ch->local);
    } else {
        ch->fading = false;
        memcpy(ch->local, ch->pose, sizeof(pp_transform) * ch->joint_count);
    }
    /* the world's logic over the output pose (pick_up's IK, carry's object in the hand) */
    {
        void *os;
        const void *op;
        const pp_logic *ov = overlay_of(ch, state, &os, &op);
        if (ov && ch->overlay_ok && ch->world_ref) {
            pp_logic_frame lf;
            logic_frame(ch, state, dt, &lf);
            lf.local = ch->local;
            lf.world = ch->world_ref;
            (void)ov->update(os, op, &lf);
            ch->root = lf.root;
            ch->yaw = lf.yaw;
        }
    }
    /* the body pushes the free objects it walks into (locomotion only: pick_up, carry and
     * roll handle their object themselves, a jump or a ragdoll is not walking) */
    if (ch->world_ref && b->logic == PP_SM_LOGIC_LOCOMOTION && ch->root.y <= ch->world_ref->floor_y + 0.05f * ch->scale)
        (void)pp_world_push_out(ch->world_ref, ch->root, body_radius(ch), (int32_t)ch->world_slot);
    double t4 = pp_character_now(prof);
    if (prof) prof->seconds[PP_STAGE_BLEND] += t4 - t3;
    /* 5. local to model, in the world */
    pp_transform rt = pp_character_root_transform(ch);
    pp_mat4 root_m = pp_mat4_from_transform(&rt);
    pp_local_to_model_job l2m = {def->skeleton, ch->local, ch->world, ch->joint_count, &root_m};
    pp_local_to_model_run(&l2m);
    if (prof) {
        prof->seconds[PP_STAGE_LOCAL_TO_MODEL] += pp_character_now(prof) - t4;
        prof->updates++;
    }
    /* feet: contacts carried by phase from the blended clips */
    f->foot_count = def->foot_count;
    const pp_quat inv = pp_quat_conjugate(rt.rotation);
    /* the stance foot, the probes' rule (pp_stance.h): the lowest foot in contact on this
     * frame and the last */
    pp_vec3 feet_model[PP_CHARACTER_MAX_FEET], feet_prev[PP_CHARACTER_MAX_FEET];
    uint8_t both[PP_CHARACTER_MAX_FEET];
    for (uint32_t k = 0; k < def->foot_count; ++k) {
        const uint32_t j = def->feet[k];
        f->foot_world[k] = pp_mat4_translation(&ch->world[j]);
        f->foot_contact[k] = pp_character_contact_vote(ch->layers, ch->layer_count, ch->ratios, j) >
                                 pp_sync_contact_threshold(ch->layers_sync) &&
                             !ch->fading;
        feet_model[k] = pp_quat_rotate(inv, pp_v3_sub(f->foot_world[k], ch->root));
        feet_prev[k] = ch->prev_foot_model[k];
        both[k] = ch->has_prev_feet && f->foot_contact[k] && ch->prev_foot_contact[k] ? PP_STANCE_CONTACT_YES
                                                                                      : PP_STANCE_CONTACT_NO;
        ch->prev_foot_model[k] = feet_model[k];
        ch->prev_foot_contact[k] = f->foot_contact[k];
    }
    const int32_t stance = pp_stance_foot(feet_model, both, def->foot_count);
    ch->has_prev_feet = ch->layer_count > 0;
    if (ch->layer_count == 0) f->foot_count = 0;
    f->stance_foot = -1;
    for (uint32_t k = 0; k < def->foot_count; ++k)
        if (f->foot_contact[k] && (f->stance_foot < 0 || f->foot_world[k].y < f->foot_world[f->stance_foot].y))
            f->stance_foot = (int32_t)k;
    if (stance >= 0) {
        /* the ground moves under the planted foot at -d/dt (root frame); its component
         * along the requested direction (the stick's velocity, in the root frame; the
         * character's forward +Z when the stick stands still), so a character that
         * walks backwards delivers a negative speed */
        pp_ground_velocity g = pp_stance_ground_velocity(feet_prev[stance], feet_model[stance], (double)dt);
        pp_vec3 want = pp_quat_rotate(inv, pp_v3(ch->so.velocity.x, 0.0f, ch->so.velocity.z));
        f->delivered_speed = pp_stance_speed_along(g, want);
        f->delivered_velocity = pp_quat_rotate(rt.rotation, pp_v3((float)g.x, 0.0f, (float)g.z));
        f->delivered_velocity.y = 0.0f;
        f->has_delivered_speed = true;
    }
    for (uint32_t k = 0; k < def->foot_count; ++k) f->foot_world_final[k] = f->foot_world[k];
    if (b->loco >= 0 && def->locos[b->loco].foot_ik && f->foot_count > 0) {
        double t5 = pp_character_now(prof);
        foot_ik(ch, f, &rt, &root_m, dt);
        if (prof) prof->seconds[PP_STAGE_FOOT_IK] += pp_character_now(prof) - t5;
    } else {
        for (uint32_t k = 0; k < PP_CHARACTER_MAX_FEET; ++k) ch->foot_locked[k] = false;
        memset(ch->foot_release_offset, 0, sizeof ch->foot_release_offset);
    }
    for (uint32_t k = 0; k < def->foot_count; ++k) {
        ch->prev_foot_final[k] = f->foot_world_final[k];
        ch->prev_foot_anim[k] = f->foot_world[k];
    }
    ch->foot_had_prev = f->foot_count > 0;
    f->time = sample->time;
    f->state = state;
    f->state_name = pp_sm_def_state(def->sm, state)->name;
    f->state_changed = step.changed;
    f->fade = fade;
    f->held = held;
    f->root_position = ch->root;
    f->yaw = ch->yaw;
    f->root_rotation = rt.rotation;
    f->jump_fault = ch->fault;
    f->joint_count = ch->joint_count;
    f->world = ch->world;
    f->local = ch->local;
    ch->prev_root = ch->last_root;
    ch->last_root = rt;
    ch->has_prev_pose = ch->has_last;
    ch->has_last = true;
    if (out_frame) *out_frame = *f;
    return PP_OK;
}

pp_result pp_character_rebind(pp_character *ch, const pp_character_def *new_def, pp_sm_step *out_step_or_null,
                              pp_diag *diag) {
    if (new_def->skeleton != ch->def->skeleton && (new_def->skeleton->joint_count != ch->joint_count ||
                                                   new_def->skeleton->parents != ch->def->skeleton->parents))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                           "rebind: the new character def has another skeleton (%u joints, the character %u)",
                           new_def->skeleton->joint_count, ch->joint_count);
#ifdef PP_HAVE_PHYSICS
    /* the ragdoll borrows its def's ragdoll def: make a new one for the new def (the old
     * def may be destroyed after this call) */
    pp_ragdoll *old_ragdoll = ch->ragdoll;
    pp_result r = create_ragdoll(ch, new_def, diag);
    if (r != PP_OK) {
        ch->ragdoll = old_ragdoll;
        return r;
    }
    pp_ragdoll_destroy(old_ragdoll);
#endif
    pp_sm_step step;
    const pp_sm_logic old_logic = ch->def->states[ch->sm.state].logic;
    pp_sm_instance_rebind(&ch->sm, new_def->sm, &step);
    ch->def = new_def;
    if (!step.changed && new_def->states[ch->sm.state].logic != old_logic) {
        /* the state kept its name but not its logic: start the new logic afresh */
        ch->fading = false;
        enter_state(ch, ch->sm.state, UINT32_MAX, 1.0f / 60.0f);
    } else if (!step.changed && new_def->states[ch->sm.state].logic == PP_SM_LOGIC_RAGDOLL) {
        enter_state(ch, ch->sm.state, UINT32_MAX, 1.0f / 60.0f);   /* the new ragdoll starts from the pose */
    } else if (step.changed) {
        ch->fading = false;
        enter_state(ch, step.to, UINT32_MAX, 1.0f / 60.0f);   /* as a fresh start: no get-up placement */
    }
    if (out_step_or_null) *out_step_or_null = step;
    return PP_OK;
}

/* ---- metrics ------------------------------------------------------------------------- */

void pp_metrics_init(pp_metrics *m, const pp_allocator *allocator_or_null) {
    memset(m, 0, sizeof *m);
    m->allocator_ = pp_allocator_resolve(allocator_or_null);
    m->prev_stance = -1;
}

static bool push(const pp_allocator *a, float **arr, size_t *count, size_t *cap, float v) {
    if (*count == *cap) {
        size_t ncap = *cap ? *cap * 2 : 1024, bytes;
        if (!pp_size_mul(ncap, sizeof(float), &bytes)) return false;
        float *n = (float *)pp_alloc(a, bytes, 16);
        if (!n) return false;
        if (*arr) {
            memcpy(n, *arr, *count * sizeof(float));
            pp_free(a, *arr);
        }
        *arr = n;
        *cap = ncap;
    }
    (*arr)[(*count)++] = v;
    return true;
}

pp_result pp_metrics_add(pp_metrics *m, const pp_character_frame *f, float dt) {
    if (m->oom) return PP_ERR_OUT_OF_MEMORY;
    if (!(dt > 0.0f)) return PP_ERR_INVALID_ARGUMENT;
    if (f->foot_count == 0) {
        m->has_prev = false;
        m->prev_stance = -1;
        return PP_OK;
    }
    for (uint32_t k = 0; k < f->foot_count && k < PP_CHARACTER_MAX_FEET; ++k) {
        if (m->has_prev && f->foot_contact[k] && m->prev_contact[k]) {
            pp_vec3 d = pp_v3_sub(f->foot_world[k], m->prev_foot[k]);
            float s = sqrtf(d.x * d.x + d.z * d.z) / dt;
            if (!push(&m->allocator_, &m->skate, &m->skate_count, &m->skate_cap, s)) m->oom = true;
            pp_vec3 e = pp_v3_sub(f->foot_world_final[k], m->prev_final[k]);
            float sf = sqrtf(e.x * e.x + e.z * e.z) / dt;
            if (!push(&m->allocator_, &m->final, &m->final_count, &m->final_cap, sf)) m->oom = true;
        }
        m->prev_foot[k] = f->foot_world[k];
        m->prev_final[k] = f->foot_world_final[k];
        m->prev_contact[k] = f->foot_contact[k];
    }
    if (m->has_prev && f->stance_foot >= 0 && f->stance_foot == m->prev_stance) {
        pp_vec3 d = pp_v3_sub(f->foot_world[f->stance_foot], m->prev_stance_pos);
        float s = sqrtf(d.x * d.x + d.z * d.z) / dt;
        if (!push(&m->allocator_, &m->stance, &m->stance_count, &m->stance_cap, s)) m->oom = true;
    }
    m->prev_stance = f->stance_foot;
    if (f->stance_foot >= 0) m->prev_stance_pos = f->foot_world[f->stance_foot];
    m->has_prev = true;
    if (f->has_delivered_speed && f->requested_speed >= 0.1f) {
        float e = fabsf(f->delivered_speed - f->requested_speed) / f->requested_speed * 100.0f;
        if (!push(&m->allocator_, &m->speed, &m->speed_count, &m->speed_cap, e)) m->oom = true;
        if (f->inside) { m->err_in_sum += e; m->err_in_n++; }
        else { m->err_out_sum += e; m->err_out_n++; }
    }
    return m->oom ? PP_ERR_OUT_OF_MEMORY : PP_OK;
}

static int cmp_float(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static double mean_of(const float *v, size_t n) {
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) s += v[i];
    return n ? s / (double)n : 0.0;
}

static double p95_of(float *v, size_t n) {
    if (!n) return 0.0;
    qsort(v, n, sizeof *v, cmp_float);
    size_t i = (size_t)ceil(0.95 * (double)n) - 1;
    return v[i < n ? i : n - 1];
}

pp_result pp_metrics_finish(pp_metrics *m, pp_metrics_summary *out) {
    memset(out, 0, sizeof *out);
    if (m->oom) return PP_ERR_OUT_OF_MEMORY;
    size_t fast = 0;
    for (size_t i = 0; i < m->skate_count; ++i) fast += m->skate[i] > 0.5f;
    out->foot_skate_mean_cm_s = mean_of(m->skate, m->skate_count) * 100.0;
    out->skating_ratio = m->skate_count ? (double)fast / (double)m->skate_count : 0.0;
    out->foot_skate_p95_cm_s = p95_of(m->skate, m->skate_count) * 100.0;
    size_t sfast = 0;
    for (size_t i = 0; i < m->stance_count; ++i) sfast += m->stance[i] > 0.5f;
    out->stance_skate_mean_cm_s = mean_of(m->stance, m->stance_count) * 100.0;
    out->stance_skating_ratio = m->stance_count ? (double)sfast / (double)m->stance_count : 0.0;
    out->stance_skate_p95_cm_s = p95_of(m->stance, m->stance_count) * 100.0;
    out->final_skate_mean_cm_s = mean_of(m->final, m->final_count) * 100.0;
    out->final_skate_p95_cm_s = p95_of(m->final, m->final_count) * 100.0;
    out->speed_error_mean_pct = mean_of(m->speed, m->speed_count);
    out->speed_error_p95_pct = p95_of(m->speed, m->speed_count);
    out->speed_error_inside_pct = m->err_in_n ? m->err_in_sum / (double)m->err_in_n : 0.0;
    out->speed_error_outside_pct = m->err_out_n ? m->err_out_sum / (double)m->err_out_n : 0.0;
    out->skate_samples = m->skate_count;
    out->speed_samples = m->speed_count;
    out->speed_samples_outside = m->err_out_n;
    return PP_OK;
}

void pp_metrics_free(pp_metrics *m) {
    pp_free(&m->allocator_, m->skate);
    pp_free(&m->allocator_, m->speed);
    pp_free(&m->allocator_, m->stance);
    pp_free(&m->allocator_, m->final);
    memset(m, 0, sizeof *m);
}
