/* pp_sm.c: YAML -> checked tables + bytecode (load), and the per-frame update.
 *
 * Load runs in three passes over a libyaml document: collect (keys checked, names
 * resolved, conditions compiled into a scratch build), analyse (candidate lists per
 * state, reachability and never-firing warnings), finalise (one allocation holding
 * every table, strings rebased into it). libyaml's own parse buffers come from libc. */
#include "pp_sm.h"
#include "pp_yaml.h"

#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define CODE_CAP (PP_SM_MAX_TRANSITIONS * 64)
#define POOL_CAP (256 * 1024)
#define TABLE_CAP (PP_SM_MAX_VARS + PP_SM_MAX_CONSTANTS)

/* ---- static tables --------------------------------------------------------------- */

static const char *const var_names[PP_SM_VAR_COUNT_] = {
    "stick_speed", "stick_height", "vertical_velocity", "held", "touch", "ground_distance",
    "time_in_state", "clip_finished", "jump_valid", "jump_landed", "ragdoll_settled",
    "facing_up", "facing_down", "object_distance", "object_bearing", "object_height", "object_size",
    "object_kind", "holding", "box_contact",
};
static const pp_expr_type var_types[PP_SM_VAR_COUNT_] = {
    PP_EXPR_NUMBER, PP_EXPR_NUMBER, PP_EXPR_NUMBER, PP_EXPR_BOOL, PP_EXPR_BOOL, PP_EXPR_NUMBER,
    PP_EXPR_NUMBER, PP_EXPR_BOOL, PP_EXPR_BOOL, PP_EXPR_BOOL, PP_EXPR_BOOL, PP_EXPR_BOOL,
    PP_EXPR_BOOL, PP_EXPR_NUMBER, PP_EXPR_NUMBER, PP_EXPR_NUMBER, PP_EXPR_NUMBER, PP_EXPR_NUMBER,
    PP_EXPR_BOOL, PP_EXPR_BOOL,
};
static const char *const logic_names[PP_SM_LOGIC_COUNT_] = {"locomotion", "clip", "jump", "ragdoll", "get_up",
                                                                  "pick_up", "carry", "roll"};

const char *pp_sm_var_name(pp_sm_var var) {
    return (unsigned)var < (unsigned)PP_SM_VAR_COUNT_ ? var_names[var] : NULL;
}
pp_expr_type pp_sm_var_type(pp_sm_var var) {
    return (unsigned)var < (unsigned)PP_SM_VAR_COUNT_ ? var_types[var] : PP_EXPR_ANY;
}
const char *pp_sm_logic_name(pp_sm_logic logic) {
    return (unsigned)logic < (unsigned)PP_SM_LOGIC_COUNT_ ? logic_names[logic] : NULL;
}

/* P_NUM_OR_OFF: 0 (off) or a number in [min, max] */
enum { P_NUM, P_BOOL, P_STR, P_NUM_OR_OFF };
typedef struct param_spec {
    pp_sm_logic logic;
    const char *name;
    int type;
    size_t offset;              /* in pp_sm_state_info */
    float def_num;              /* numbers and bools */
    const char *def_str;        /* strings; NULL = required */
    float min, max;
} param_spec;

#define OFF(m) offsetof(pp_sm_state_info, params.m)
static const param_spec param_specs[] = {
    {PP_SM_LOGIC_LOCOMOTION, "blendspace", P_STR, OFF(locomotion.blendspace), 0, "locomotion", 0, 0},
    {PP_SM_LOGIC_LOCOMOTION, "turn_rate", P_NUM, OFF(locomotion.turn_rate), 10.0f, NULL, 0.0f, 1000.0f},
    {PP_SM_LOGIC_LOCOMOTION, "facing_min_speed", P_NUM, OFF(locomotion.facing_min_speed), 0.1f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_LOCOMOTION, "stride_match", P_NUM_OR_OFF, OFF(locomotion.stride_match), 0.0f, NULL, 1.0f, 8.0f},
    {PP_SM_LOGIC_LOCOMOTION, "foot_ik", P_BOOL, OFF(locomotion.foot_ik), 0.0f, NULL, 0, 1},
    {PP_SM_LOGIC_CLIP, "clip", P_STR, OFF(clip.clip), 0, NULL, 0, 0},
    {PP_SM_LOGIC_CLIP, "loop", P_BOOL, OFF(clip.loop), 0.0f, NULL, 0, 1},
    {PP_SM_LOGIC_CLIP, "speed", P_NUM, OFF(clip.speed), 1.0f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_JUMP, "clip", P_STR, OFF(jump.clip), 0, "mid_jump", 0, 0},
    {PP_SM_LOGIC_JUMP, "landing_clip", P_STR, OFF(jump.landing_clip), 0, "idle_crouched", 0, 0},
    {PP_SM_LOGIC_JUMP, "anticipation", P_NUM, OFF(jump.anticipation), 0.1f, NULL, 0.0f, 2.0f},
    {PP_SM_LOGIC_JUMP, "landing_time", P_NUM, OFF(jump.landing_time), 0.15f, NULL, 0.0f, 2.0f},
    {PP_SM_LOGIC_JUMP, "return_time", P_NUM, OFF(jump.return_time), 0.2f, NULL, 0.0f, 5.0f},
    {PP_SM_LOGIC_JUMP, "stage_blend", P_NUM, OFF(jump.stage_blend), 0.08f, NULL, 0.0f, 1.0f},
    {PP_SM_LOGIC_JUMP, "max_turn_deg", P_NUM, OFF(jump.max_turn_deg), 45.0f, NULL, 1.0f, 180.0f},
    {PP_SM_LOGIC_JUMP, "turn_min_speed", P_NUM, OFF(jump.turn_min_speed), 0.3f, NULL, 0.001f, 100.0f},
    {PP_SM_LOGIC_JUMP, "stop_speed", P_NUM, OFF(jump.stop_speed), 0.15f, NULL, 0.001f, 100.0f},
    {PP_SM_LOGIC_JUMP, "stop_time", P_NUM, OFF(jump.stop_time), 0.25f, NULL, 0.001f, 10.0f},
    {PP_SM_LOGIC_JUMP, "hysteresis", P_NUM, OFF(jump.hysteresis), 0.03f, NULL, 0.001f, 10.0f},
    {PP_SM_LOGIC_RAGDOLL, "settle_speed", P_NUM, OFF(ragdoll.settle_speed), 0.1f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_RAGDOLL, "settle_time", P_NUM, OFF(ragdoll.settle_time), 0.5f, NULL, 0.0f, 60.0f},
    {PP_SM_LOGIC_RAGDOLL, "hang_from_grab", P_BOOL, OFF(ragdoll.hang_from_grab), 1.0f, NULL, 0, 1},
    {PP_SM_LOGIC_GET_UP, "face_up_clip", P_STR, OFF(get_up.face_up_clip), 0, "get_up", 0, 0},
    {PP_SM_LOGIC_GET_UP, "face_down_clip", P_STR, OFF(get_up.face_down_clip), 0, "get_up", 0, 0},
    {PP_SM_LOGIC_GET_UP, "blend_in", P_NUM, OFF(get_up.blend_in), 0.3f, NULL, 0.0f, 10.0f},
    {PP_SM_LOGIC_PICK_UP, "clip", P_STR, OFF(pick_up.pose.clip), 0, "idle_crouched", 0, 0},
    {PP_SM_LOGIC_PICK_UP, "loop", P_BOOL, OFF(pick_up.pose.loop), 1.0f, NULL, 0, 1},
    {PP_SM_LOGIC_PICK_UP, "speed", P_NUM, OFF(pick_up.pose.speed), 1.0f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_PICK_UP, "reach_time", P_NUM, OFF(pick_up.reach_time), 0.6f, NULL, 0.05f, 5.0f},
    {PP_SM_LOGIC_PICK_UP, "turn_time", P_NUM, OFF(pick_up.turn_time), 0.4f, NULL, 0.0f, 5.0f},
    {PP_SM_LOGIC_PICK_UP, "reach_forward", P_NUM, OFF(pick_up.reach_forward), 0.3f, NULL, 0.0f, 2.0f},
    {PP_SM_LOGIC_PICK_UP, "max_bend_deg", P_NUM, OFF(pick_up.max_bend_deg), 85.0f, NULL, 0.0f, 120.0f},
    {PP_SM_LOGIC_PICK_UP, "max_drop", P_NUM, OFF(pick_up.max_drop), 0.3f, NULL, 0.0f, 1.0f},
    {PP_SM_LOGIC_PICK_UP, "grasp_tolerance", P_NUM, OFF(pick_up.grasp_tolerance), 0.01f, NULL, 0.0001f, 0.2f},
    {PP_SM_LOGIC_CARRY, "blendspace", P_STR, OFF(carry.locomotion.blendspace), 0, "locomotion", 0, 0},
    {PP_SM_LOGIC_CARRY, "turn_rate", P_NUM, OFF(carry.locomotion.turn_rate), 10.0f, NULL, 0.0f, 1000.0f},
    {PP_SM_LOGIC_CARRY, "facing_min_speed", P_NUM, OFF(carry.locomotion.facing_min_speed), 0.1f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_CARRY, "stride_match", P_NUM_OR_OFF, OFF(carry.locomotion.stride_match), 0.0f, NULL, 1.0f, 8.0f},
    {PP_SM_LOGIC_CARRY, "foot_ik", P_BOOL, OFF(carry.locomotion.foot_ik), 0.0f, NULL, 0, 1},
    {PP_SM_LOGIC_CARRY, "throw_speed", P_NUM, OFF(carry.throw_speed), 1.5f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_ROLL, "blendspace", P_STR, OFF(roll.locomotion.blendspace), 0, "locomotion", 0, 0},
    {PP_SM_LOGIC_ROLL, "turn_rate", P_NUM, OFF(roll.locomotion.turn_rate), 10.0f, NULL, 0.0f, 1000.0f},
    {PP_SM_LOGIC_ROLL, "facing_min_speed", P_NUM, OFF(roll.locomotion.facing_min_speed), 0.1f, NULL, 0.0f, 100.0f},
    {PP_SM_LOGIC_ROLL, "stride_match", P_NUM_OR_OFF, OFF(roll.locomotion.stride_match), 0.0f, NULL, 1.0f, 8.0f},
    {PP_SM_LOGIC_ROLL, "foot_ik", P_BOOL, OFF(roll.locomotion.foot_ik), 0.0f, NULL, 0, 1},
    {PP_SM_LOGIC_ROLL, "hand_time", P_NUM, OFF(roll.hand_time), 0.3f, NULL, 0.0f, 5.0f},
};
#undef OFF
#define PARAM_SPEC_COUNT (sizeof param_specs / sizeof param_specs[0])

/* ---- the definition ---------------------------------------------------------------- */

typedef struct entry_code { uint32_t offset, count; } entry_code;

struct pp_sm_def {
    pp_allocator allocator;
    uint32_t state_count, entry_count, var_count, initial, dflt, warning_count;
    pp_sm_state_info *states;
    pp_sm_transition_info *entries;
    entry_code *entry_code;
    uint32_t *cand_start;          /* [state_count + 1] */
    uint16_t *cand;                /* entry indices, best first */
    pp_expr_op *code;
    const char **var_names;        /* [var_count] slot -> name */
    const char *name;
    pp_sm_blend blend;
    int32_t *param_pos;            /* [state_count * PARAM_SPEC_COUNT * 2] line, col; 0 = defaulted */
    char file[256];                /* as given to the loader (messages of the pack binding) */
};

/* ---- load: scratch build ------------------------------------------------------------- */

typedef struct build {
    const char *file, *text;
    size_t size;
    const pp_sm_desc *desc;
    pp_diag *diag;
    pp_result err;
    yaml_document_t doc;
    uint32_t warning_count;

    pp_sm_state_info states[PP_SM_MAX_STATES];
    yaml_node_t *state_key[PP_SM_MAX_STATES];
    uint32_t state_count;
    pp_sm_transition_info entries[PP_SM_MAX_TRANSITIONS];
    entry_code codes[PP_SM_MAX_TRANSITIONS];
    uint32_t entry_count, transition_count;
    pp_expr_op code[CODE_CAP];
    uint32_t code_count;
    pp_expr_var table[TABLE_CAP];  /* slots first, then constants */
    uint32_t slot_count, table_count;
    char pool[POOL_CAP];
    size_t pool_used;
    pp_sm_blend blend;
    const char *name;
    uint32_t initial, dflt;
    uint16_t cand[PP_SM_MAX_STATES * PP_SM_MAX_TRANSITIONS];
    uint32_t cand_start[PP_SM_MAX_STATES + 1];
    bool never[PP_SM_MAX_TRANSITIONS];
    int32_t param_pos[PP_SM_MAX_STATES][PARAM_SPEC_COUNT][2];   /* of each given param's value */
} build;

static int node_line(const yaml_node_t *n) { return n ? (int)n->start_mark.line + 1 : 1; }
static int node_col(const yaml_node_t *n) { return n ? (int)n->start_mark.column + 1 : 1; }

static int errf(build *b, pp_result code, const yaml_node_t *at, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static int errf(build *b, pp_result code, const yaml_node_t *at, const char *fmt, ...) {
    if (b->err != PP_OK) return -1;
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    pp_diag_set(b->diag, code, b->file, node_line(at), node_col(at), "%s", msg);
    b->err = code;
    return -1;
}

static void warnf(build *b, pp_sm_warning id, int line, int col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static void warnf(build *b, pp_sm_warning id, int line, int col, const char *fmt, ...) {
    ++b->warning_count;
    if (!b->desc || !b->desc->on_warning) return;
    pp_diag w;
    memset(&w, 0, sizeof w);
    char body[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    w.code = PP_OK;
    w.line = line;
    w.col = col;
    snprintf(w.file, sizeof w.file, "%s", b->file);
    snprintf(w.message, sizeof w.message, "%.200s:%d:%d: warning: %s", w.file, line, col, body);
    b->desc->on_warning(b->desc->user, id, &w);
}

static yaml_node_t *node_at(build *b, int index) { return yaml_document_get_node(&b->doc, index); }

static const char *sval(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static size_t slen(const yaml_node_t *n) { return n->data.scalar.length; }
static bool is_scalar(const yaml_node_t *n) { return n && n->type == YAML_SCALAR_NODE; }
static bool seq(const yaml_node_t *n, const char *s) {
    return is_scalar(n) && slen(n) == strlen(s) && memcmp(sval(n), s, slen(n)) == 0;
}

/* Rejects explicit non-core tags: the usual cause is an unquoted "!held && ..." */
static int check_tag(build *b, const yaml_node_t *n, const char *path) {
    const char *tag = (const char *)n->tag;
    if (tag && strncmp(tag, "tag:yaml.org,2002:", 18) != 0)
        return errf(b, PP_ERR_PARSE, n,
                    "%s: YAML tag '%.40s' is not supported; a condition starting with '!' must be quoted (\"!held\")",
                    path, tag);
    return 0;
}

static int expect_kind(build *b, const yaml_node_t *n, yaml_node_type_t kind, const char *path) {
    static const char *const kinds[] = {"nothing", "a scalar", "a list", "a map"};
    if (n->type != kind)
        return errf(b, PP_ERR_SCHEMA, n, "%s must be %s, found %s", path, kinds[kind], kinds[n->type < 4 ? n->type : 0]);
    return check_tag(b, n, path);
}

static const char *suggest(const char *name, size_t len, const char *const *cands, size_t count) {
    const char *best = NULL;
    uint32_t best_d = len <= 3 ? 2u : 3u;
    for (size_t i = 0; i < count; ++i) {
        if (!cands[i]) continue;
        uint32_t d = pp_expr_edit_distance(name, len, cands[i]);
        if (d < best_d) best_d = d, best = cands[i];
    }
    return best;
}

static void join(char *out, size_t out_size, const char *const *names, size_t count) {
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; i < count && used + 1 < out_size; ++i) {
        if (!names[i]) continue;
        int n = snprintf(out + used, out_size - used, "%s%s", used ? ", " : "", names[i]);
        if (n < 0) break;
        used += (size_t)n;
    }
}

/* Every key a plain scalar, no duplicates, each one in allowed. */
static int check_keys(build *b, const yaml_node_t *map, const char *path, const char *const *allowed, size_t count) {
    int first = -1;
    const int dup = pp_yaml_find_duplicate(&b->doc, map, &first); /* linear */
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(b, p->key);
        if (!is_scalar(k)) return errf(b, PP_ERR_SCHEMA, k, "%s: keys must be plain names", path);
        if (p - map->data.mapping.pairs.start == dup)
            return errf(b, PP_ERR_SCHEMA, k, "duplicate key '%.64s' in %s (first at line %d)", sval(k), path,
                        node_line(node_at(b, map->data.mapping.pairs.start[first].key)));
        if (!allowed) continue;
        bool ok = false;
        for (size_t i = 0; i < count && !ok; ++i) ok = seq(k, allowed[i]);
        if (!ok) {
            const char *s = suggest(sval(k), slen(k), allowed, count);
            char list[256];
            join(list, sizeof list, allowed, count);
            if (s)
                return errf(b, PP_ERR_SCHEMA, k, "unknown key '%s.%.64s' (did you mean '%s'?)", path, sval(k), s);
            return errf(b, PP_ERR_SCHEMA, k, "unknown key '%s.%.64s' (allowed: %s)", path, sval(k), list);
        }
    }
    return 0;
}

static yaml_node_t *map_get(build *b, const yaml_node_t *map, const char *key) {
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p)
        if (seq(node_at(b, p->key), key)) return node_at(b, p->value);
    return NULL;
}

static const char *pool_add(build *b, const char *s, size_t len) {
    if (len + 1 > POOL_CAP - b->pool_used) return NULL;
    char *dst = b->pool + b->pool_used;
    memcpy(dst, s, len);
    dst[len] = '\0';
    b->pool_used += len + 1;
    return dst;
}

static bool is_identifier(const char *s, size_t len) {
    if (len == 0 || len > 63) return false;
    if (!((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z') || s[0] == '_')) return false;
    for (size_t i = 1; i < len; ++i)
        if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= '0' && s[i] <= '9') || s[i] == '_'))
            return false;
    return true;
}

static int get_number(build *b, const yaml_node_t *n, const char *path, double lo, double hi, double *out) {
    if (expect_kind(b, n, YAML_SCALAR_NODE, path) < 0) return -1;
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return errf(b, PP_ERR_SCHEMA, n, "%s must be a number; remove the quotes around '%.32s'", path, sval(n));
    double v;
    const pp_expr_number st = pp_expr_scan_number(sval(n), slen(n), &v);
    if (st == PP_EXPR_NUMBER_RANGE)
        return errf(b, PP_ERR_SCHEMA, n, "%s = %.32s is out of range for a 32-bit float", path, sval(n));
    if (st != PP_EXPR_NUMBER_OK)
        return errf(b, PP_ERR_SCHEMA, n, "%s must be a number, got '%.32s'", path, sval(n));
    if (v < lo || v > hi) return errf(b, PP_ERR_SCHEMA, n, "%s = %g is out of range [%g, %g]", path, v, lo, hi);
    *out = v;
    return 0;
}

static int get_bool(build *b, const yaml_node_t *n, const char *path, bool *out) {
    if (expect_kind(b, n, YAML_SCALAR_NODE, path) < 0) return -1;
    if (n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && seq(n, "true")) return *out = true, 0;
    if (n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && seq(n, "false")) return *out = false, 0;
    return errf(b, PP_ERR_SCHEMA, n, "%s must be true or false, got '%.32s'", path, sval(n));
}

static int get_name(build *b, const yaml_node_t *n, const char *path) {
    if (expect_kind(b, n, YAML_SCALAR_NODE, path) < 0) return -1;
    if (!is_identifier(sval(n), slen(n)))
        return errf(b, PP_ERR_SCHEMA, n, "%s: '%.64s' is not a valid name (letters, digits, '_', at most 63)", path, sval(n));
    return 0;
}

static int32_t find_state(const build *b, const char *s, size_t len) {
    for (uint32_t i = 0; i < b->state_count; ++i)
        if (strlen(b->states[i].name) == len && memcmp(b->states[i].name, s, len) == 0) return (int32_t)i;
    return -1;
}

static int resolve_state(build *b, const yaml_node_t *n, const char *path, uint32_t *out) {
    if (get_name(b, n, path) < 0) return -1;
    int32_t s = find_state(b, sval(n), slen(n));
    if (s < 0) {
        const char *names[PP_SM_MAX_STATES];
        for (uint32_t i = 0; i < b->state_count; ++i) names[i] = b->states[i].name;
        const char *best = suggest(sval(n), slen(n), names, b->state_count);
        if (best) return errf(b, PP_ERR_NOT_FOUND, n, "unknown state '%.64s' in %s (did you mean '%s'?)", sval(n), path, best);
        return errf(b, PP_ERR_NOT_FOUND, n, "unknown state '%.64s' in %s", sval(n), path);
    }
    *out = (uint32_t)s;
    return 0;
}

/* ---- load: sections ------------------------------------------------------------------ */

static int load_vars(build *b) {
    for (uint32_t i = 0; i < PP_SM_VAR_COUNT_; ++i) {
        pp_expr_var v = {var_names[i], var_types[i], (int32_t)i, 0.0f};
        b->table[b->table_count++] = v;
    }
    uint32_t extra = b->desc ? b->desc->extra_var_count : 0;
    if (extra > PP_SM_MAX_VARS - PP_SM_VAR_COUNT_)
        return errf(b, PP_ERR_LIMIT, NULL, "%u extra variables, at most %u", extra, PP_SM_MAX_VARS - PP_SM_VAR_COUNT_);
    for (uint32_t i = 0; i < extra; ++i) {
        const pp_expr_var *e = &b->desc->extra_vars[i];
        if (!e->name || !is_identifier(e->name, strlen(e->name)) ||
            (e->type != PP_EXPR_NUMBER && e->type != PP_EXPR_BOOL))
            return errf(b, PP_ERR_INVALID_ARGUMENT, NULL, "extra variable %u: needs an identifier name and a type", i);
        for (uint32_t j = 0; j < b->table_count; ++j)
            if (strcmp(b->table[j].name, e->name) == 0)
                return errf(b, PP_ERR_INVALID_ARGUMENT, NULL, "extra variable '%s' is defined twice", e->name);
        const char *nm = pool_add(b, e->name, strlen(e->name));
        if (!nm) return errf(b, PP_ERR_LIMIT, NULL, "names exceed %d bytes", POOL_CAP);
        pp_expr_var v = {nm, e->type, (int32_t)b->table_count, 0.0f};
        b->table[b->table_count++] = v;
    }
    b->slot_count = b->table_count;
    return 0;
}

static int load_constants(build *b, const yaml_node_t *map) {
    if (expect_kind(b, map, YAML_MAPPING_NODE, "constants") < 0) return -1;
    if (check_keys(b, map, "constants", NULL, 0) < 0) return -1;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(b, p->key), *v = node_at(b, p->value);
        if (get_name(b, k, "constants") < 0) return -1;
        if (b->table_count >= TABLE_CAP || b->table_count - b->slot_count >= PP_SM_MAX_CONSTANTS)
            return errf(b, PP_ERR_LIMIT, k, "more than %d constants", PP_SM_MAX_CONSTANTS);
        for (uint32_t j = 0; j < b->slot_count; ++j)
            if (seq(k, b->table[j].name))
                return errf(b, PP_ERR_SCHEMA, k, "constant '%s' has the name of a context variable", b->table[j].name);
        if (seq(k, "true") || seq(k, "false") || seq(k, "any"))
            return errf(b, PP_ERR_SCHEMA, k, "'%s' is reserved and cannot name a constant", sval(k));
        char path[128];
        snprintf(path, sizeof path, "constants.%.64s", sval(k));
        pp_expr_var c = {NULL, PP_EXPR_NUMBER, -1, 0.0f};
        if (is_scalar(v) && v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && (seq(v, "true") || seq(v, "false"))) {
            c.type = PP_EXPR_BOOL;
            c.constant = seq(v, "true") ? 1.0f : 0.0f;
            if (check_tag(b, v, path) < 0) return -1;
        } else {
            double d;
            if (get_number(b, v, path, -3.4e38, 3.4e38, &d) < 0) return -1;
            c.constant = (float)d;
        }
        c.name = pool_add(b, sval(k), slen(k));
        if (!c.name) return errf(b, PP_ERR_LIMIT, k, "names exceed %d bytes", POOL_CAP);
        b->table[b->table_count++] = c;
    }
    return 0;
}

static int load_params(build *b, pp_sm_state_info *st, const yaml_node_t *params, const char *path,
                       const yaml_node_t *state_key) {
    const char *allowed[16];
    size_t count = 0;
    for (size_t i = 0; i < PARAM_SPEC_COUNT; ++i) {
        const param_spec *ps = &param_specs[i];
        if (ps->logic != st->logic) continue;
        allowed[count++] = ps->name;
        char *field = (char *)st + ps->offset;
        if (ps->type == P_NUM || ps->type == P_NUM_OR_OFF) {
            float f = ps->def_num;
            memcpy(field, &f, sizeof f);
        } else if (ps->type == P_BOOL) {
            bool v = ps->def_num != 0.0f;
            memcpy(field, &v, sizeof v);
        } else {
            const char *s = ps->def_str;
            memcpy(field, &s, sizeof s);
        }
    }
    if (params) {
        if (expect_kind(b, params, YAML_MAPPING_NODE, path) < 0) return -1;
        if (check_keys(b, params, path, allowed, count) < 0) return -1;
    }
    for (size_t i = 0; i < PARAM_SPEC_COUNT; ++i) {
        const param_spec *ps = &param_specs[i];
        if (ps->logic != st->logic) continue;
        yaml_node_t *v = params ? map_get(b, params, ps->name) : NULL;
        char *field = (char *)st + ps->offset;
        char kpath[192];
        snprintf(kpath, sizeof kpath, "%s.%s", path, ps->name);
        if (!v) {
            if (ps->type == P_STR && !ps->def_str)
                return errf(b, PP_ERR_SCHEMA, params ? params : state_key, "missing required key '%s' (logic '%s' needs it)", kpath,
                            logic_names[st->logic]);
            continue;
        }
        const size_t si = (size_t)(st - b->states);
        if (si < PP_SM_MAX_STATES) {
            b->param_pos[si][i][0] = node_line(v);
            b->param_pos[si][i][1] = node_col(v);
        }
        if (ps->type == P_NUM || ps->type == P_NUM_OR_OFF) {
            double d;
            const bool off = ps->type == P_NUM_OR_OFF;
            if (get_number(b, v, kpath, off ? 0.0 : ps->min, ps->max, &d) < 0) return -1;
            if (off && d != 0.0 && d < ps->min)
                return errf(b, PP_ERR_SCHEMA, v, "%s = %g: 0 (off) or a value in [%g, %g]", kpath, d, (double)ps->min,
                            (double)ps->max);
            float f = (float)d;
            memcpy(field, &f, sizeof f);
        } else if (ps->type == P_BOOL) {
            bool bv = false;
            if (get_bool(b, v, kpath, &bv) < 0) return -1;
            memcpy(field, &bv, sizeof bv);
        } else {
            if (expect_kind(b, v, YAML_SCALAR_NODE, kpath) < 0) return -1;
            if (slen(v) == 0 || slen(v) > 255) return errf(b, PP_ERR_SCHEMA, v, "%s must be a name of 1..255 bytes", kpath);
            const char *s = pool_add(b, sval(v), slen(v));
            if (!s) return errf(b, PP_ERR_LIMIT, v, "names exceed %d bytes", POOL_CAP);
            memcpy(field, &s, sizeof s);
        }
    }
    return 0;
}

static int load_states(build *b, const yaml_node_t *map) {
    static const char *const state_keys[] = {"logic", "params", "description"};
    if (expect_kind(b, map, YAML_MAPPING_NODE, "states") < 0) return -1;
    if (check_keys(b, map, "states", NULL, 0) < 0) return -1;
    if (map->data.mapping.pairs.top == map->data.mapping.pairs.start)
        return errf(b, PP_ERR_SCHEMA, map, "states is empty: define at least the default state");
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(b, p->key), *v = node_at(b, p->value);
        if (get_name(b, k, "states") < 0) return -1;
        if (seq(k, "any")) return errf(b, PP_ERR_SCHEMA, k, "'any' is reserved (it means every state in 'from')");
        if (b->state_count >= PP_SM_MAX_STATES) return errf(b, PP_ERR_LIMIT, k, "more than %d states", PP_SM_MAX_STATES);
        char path[128];
        snprintf(path, sizeof path, "states.%.64s", sval(k));
        if (expect_kind(b, v, YAML_MAPPING_NODE, path) < 0) return -1;
        if (check_keys(b, v, path, state_keys, 3) < 0) return -1;
        pp_sm_state_info *st = &b->states[b->state_count];
        memset(st, 0, sizeof *st);
        st->name = pool_add(b, sval(k), slen(k));
        if (!st->name) return errf(b, PP_ERR_LIMIT, k, "names exceed %d bytes", POOL_CAP);
        st->line = node_line(k);
        st->col = node_col(k);
        yaml_node_t *logic = map_get(b, v, "logic");
        char lpath[160];
        snprintf(lpath, sizeof lpath, "%s.logic", path);
        if (!logic) return errf(b, PP_ERR_SCHEMA, v, "missing required key '%s' (one of: locomotion, clip, jump, ragdoll, get_up, pick_up, carry, roll)", lpath);
        if (expect_kind(b, logic, YAML_SCALAR_NODE, lpath) < 0) return -1;
        int found = -1;
        for (int i = 0; i < PP_SM_LOGIC_COUNT_; ++i)
            if (seq(logic, logic_names[i])) found = i;
        if (found < 0) {
            const char *best = suggest(sval(logic), slen(logic), logic_names, PP_SM_LOGIC_COUNT_);
            if (best) return errf(b, PP_ERR_SCHEMA, logic, "unknown logic '%.64s' in %s (did you mean '%s'?)", sval(logic), lpath, best);
            return errf(b, PP_ERR_SCHEMA, logic, "unknown logic '%.64s' in %s (one of: locomotion, clip, jump, ragdoll, get_up, pick_up, carry, roll)",
                        sval(logic), lpath);
        }
        st->logic = (pp_sm_logic)found;
        yaml_node_t *desc = map_get(b, v, "description");
        if (desc && expect_kind(b, desc, YAML_SCALAR_NODE, path) < 0) return -1;
        char ppath[160];
        snprintf(ppath, sizeof ppath, "%s.params", path);
        if (load_params(b, st, map_get(b, v, "params"), ppath, k) < 0) return -1;
        b->state_key[b->state_count++] = k;
    }
    return 0;
}

/* Host-file position of the first character of a condition scalar. */
static void scalar_text_position(const build *b, const yaml_node_t *n, int *line, int *col, int *newline_col) {
    *line = node_line(n);
    *col = node_col(n);
    *newline_col = 1;
    switch (n->data.scalar.style) {
    case YAML_SINGLE_QUOTED_SCALAR_STYLE:
    case YAML_DOUBLE_QUOTED_SCALAR_STYLE: *col += 1; break;
    case YAML_LITERAL_SCALAR_STYLE:
    case YAML_FOLDED_SCALAR_STYLE: {
        /* Content starts on the line after the indicator, at its indentation. */
        size_t i = 0;
        int l = 1;
        while (i < b->size && l < *line + 1) {
            if (b->text[i] == '\n') ++l;
            ++i;
        }
        int c = 1;
        while (i < b->size && b->text[i] == ' ') ++i, ++c;
        *line += 1;
        *col = c;
        *newline_col = c;
        break;
    }
    default: break;
    }
}

static int load_transitions(build *b, const yaml_node_t *list) {
    static const char *const keys[] = {"from", "to", "when", "priority", "crossfade", "description"};
    if (expect_kind(b, list, YAML_SEQUENCE_NODE, "transitions") < 0) return -1;
    uint32_t index = 0;
    for (yaml_node_item_t *it = list->data.sequence.items.start; it < list->data.sequence.items.top; ++it, ++index) {
        yaml_node_t *t = node_at(b, *it);
        char path[64];
        snprintf(path, sizeof path, "transitions[%u]", index);
        if (expect_kind(b, t, YAML_MAPPING_NODE, path) < 0) return -1;
        if (check_keys(b, t, path, keys, 6) < 0) return -1;
        yaml_node_t *from = map_get(b, t, "from"), *to = map_get(b, t, "to"), *when = map_get(b, t, "when");
        char kp[96];
        if (!from) return errf(b, PP_ERR_SCHEMA, t, "missing required key '%s.from' (a state, a list of states, or any)", path);
        if (!to) return errf(b, PP_ERR_SCHEMA, t, "missing required key '%s.to'", path);
        if (!when) return errf(b, PP_ERR_SCHEMA, t, "missing required key '%s.when' (a condition; write true for always)", path);
        snprintf(kp, sizeof kp, "%s.to", path);
        if (seq(to, "any")) return errf(b, PP_ERR_SCHEMA, to, "%s: 'any' is only allowed in 'from'", kp);
        uint32_t target;
        if (resolve_state(b, to, kp, &target) < 0) return -1;

        double priority = 0.0, crossfade = 0.2;
        yaml_node_t *pn = map_get(b, t, "priority"), *cn = map_get(b, t, "crossfade"), *dn = map_get(b, t, "description");
        snprintf(kp, sizeof kp, "%s.priority", path);
        if (pn && get_number(b, pn, kp, -1e6, 1e6, &priority) < 0) return -1;
        if (pn && priority != floor(priority)) return errf(b, PP_ERR_SCHEMA, pn, "%s must be an integer", kp);
        snprintf(kp, sizeof kp, "%s.crossfade", path);
        if (cn && get_number(b, cn, kp, 0.0, 60.0, &crossfade) < 0) return -1;
        if (dn && expect_kind(b, dn, YAML_SCALAR_NODE, path) < 0) return -1;

        /* The condition. */
        snprintf(kp, sizeof kp, "%s.when", path);
        if (expect_kind(b, when, YAML_SCALAR_NODE, kp) < 0) return -1;
        int line, col, newline_col;
        scalar_text_position(b, when, &line, &col, &newline_col);
        pp_expr_compile_desc cd;
        memset(&cd, 0, sizeof cd);
        cd.text = sval(when);
        cd.length = slen(when);
        cd.vars = b->table;
        cd.var_count = b->table_count;
        cd.slot_count = b->slot_count;
        cd.expect = PP_EXPR_BOOL;
        cd.file = b->file;
        cd.line = line;
        cd.col = col;
        cd.newline_col = newline_col;
        if (slen(when) == 0) return errf(b, PP_ERR_PARSE, when, "%s is empty (write true for always)", kp);
        uint32_t n = 0;
        pp_result r = pp_expr_compile(&cd, b->code + b->code_count, CODE_CAP - b->code_count, &n, NULL, b->diag);
        if (r != PP_OK) return b->err = r, -1;
        entry_code code = {b->code_count, n};
        b->code_count += n;
        const char *when_text = pool_add(b, sval(when), slen(when));
        if (!when_text) return errf(b, PP_ERR_LIMIT, when, "names and conditions exceed %d bytes", POOL_CAP);

        /* Sources. */
        yaml_node_t *single[1] = {from};
        yaml_node_t *const *srcs = single;
        size_t src_count = 1;
        yaml_node_t *many[PP_SM_MAX_STATES];
        snprintf(kp, sizeof kp, "%s.from", path);
        if (from->type == YAML_SEQUENCE_NODE) {
            if (check_tag(b, from, kp) < 0) return -1;
            src_count = 0;
            for (yaml_node_item_t *s = from->data.sequence.items.start; s < from->data.sequence.items.top; ++s) {
                if (src_count >= PP_SM_MAX_STATES) return errf(b, PP_ERR_LIMIT, from, "%s lists more than %d states", kp, PP_SM_MAX_STATES);
                many[src_count++] = node_at(b, *s);
            }
            if (src_count == 0) return errf(b, PP_ERR_SCHEMA, from, "%s is an empty list", kp);
            srcs = many;
        }
        for (size_t s = 0; s < src_count; ++s) {
            int32_t src = PP_SM_ANY;
            if (seq(srcs[s], "any") && from->type == YAML_SCALAR_NODE) {
                src = PP_SM_ANY;
            } else {
                uint32_t u;
                if (resolve_state(b, srcs[s], kp, &u) < 0) return -1;
                src = (int32_t)u;
                for (size_t q = 0; q < s; ++q)
                    if (seq(srcs[q], b->states[u].name))
                        return errf(b, PP_ERR_SCHEMA, srcs[s], "state '%s' is listed twice in %s", b->states[u].name, kp);
            }
            if (b->entry_count >= PP_SM_MAX_TRANSITIONS)
                return errf(b, PP_ERR_LIMIT, t, "more than %d transitions (counting each listed source)", PP_SM_MAX_TRANSITIONS);
            pp_sm_transition_info *e = &b->entries[b->entry_count];
            e->from = src;
            e->to = target;
            e->priority = (int32_t)priority;
            e->crossfade = (float)crossfade;
            e->order = index;
            e->line = line;
            e->col = col;
            e->when = when_text;
            b->codes[b->entry_count] = code;
            ++b->entry_count;
        }
    }
    b->transition_count = index;
    return 0;
}

static int load_document(build *b) {
    static const char *const top_keys[] = {"version", "name", "description", "initial", "default",
                                           "constants", "states", "transitions", "blend"};
    yaml_node_t *root = yaml_document_get_root_node(&b->doc);
    if (!root) return errf(b, PP_ERR_SCHEMA, NULL, "the file is empty: expected a state machine (version, default, states)");
    if (expect_kind(b, root, YAML_MAPPING_NODE, "the top level") < 0) return -1;
    if (check_keys(b, root, "top level", top_keys, 9) < 0) return -1;

    yaml_node_t *version = map_get(b, root, "version");
    if (!version) return errf(b, PP_ERR_SCHEMA, root, "missing required key 'version' (write version: 1)");
    double v;
    if (get_number(b, version, "version", -1e9, 1e9, &v) < 0) return -1;
    if (v != PP_SM_FORMAT_VERSION)
        return errf(b, PP_ERR_VERSION, version, "state machine version %g, this runtime reads version %d", v, PP_SM_FORMAT_VERSION);
    yaml_node_t *name = map_get(b, root, "name");
    b->name = "";
    if (name) {
        if (get_name(b, name, "name") < 0) return -1;
        b->name = pool_add(b, sval(name), slen(name));
        if (!b->name) return errf(b, PP_ERR_LIMIT, name, "names exceed %d bytes", POOL_CAP);
    }
    yaml_node_t *desc = map_get(b, root, "description");
    if (desc && expect_kind(b, desc, YAML_SCALAR_NODE, "description") < 0) return -1;
    yaml_node_t *blend = map_get(b, root, "blend");
    b->blend = PP_SM_BLEND_INERTIALIZE;
    if (blend) {
        if (expect_kind(b, blend, YAML_SCALAR_NODE, "blend") < 0) return -1;
        if (seq(blend, "inertialize")) b->blend = PP_SM_BLEND_INERTIALIZE;
        else if (seq(blend, "crossfade")) b->blend = PP_SM_BLEND_CROSSFADE;
        else return errf(b, PP_ERR_SCHEMA, blend, "blend must be inertialize or crossfade, got '%.32s'", sval(blend));
    }

    if (load_vars(b) < 0) return -1;
    yaml_node_t *constants = map_get(b, root, "constants");
    if (constants && load_constants(b, constants) < 0) return -1;
    yaml_node_t *states = map_get(b, root, "states");
    if (!states) return errf(b, PP_ERR_SCHEMA, root, "missing required key 'states'");
    if (load_states(b, states) < 0) return -1;

    yaml_node_t *dflt = map_get(b, root, "default");
    if (!dflt)
        return errf(b, PP_ERR_SCHEMA, root,
                    "missing required key 'default': name the state for unexpected input (the paper uses the ragdoll)");
    if (resolve_state(b, dflt, "default", &b->dflt) < 0) return -1;
    yaml_node_t *initial = map_get(b, root, "initial");
    b->initial = 0;
    if (initial && resolve_state(b, initial, "initial", &b->initial) < 0) return -1;

    yaml_node_t *transitions = map_get(b, root, "transitions");
    if (transitions && load_transitions(b, transitions) < 0) return -1;
    return 0;
}

/* ---- load: analysis -------------------------------------------------------------- */

static int entry_cmp_key(const build *b, uint16_t x, uint16_t y) {
    const pp_sm_transition_info *a = &b->entries[x], *c = &b->entries[y];
    if (a->priority != c->priority) return a->priority < c->priority ? -1 : 1;
    if (a->order != c->order) return a->order < c->order ? -1 : 1;
    return 0;
}

static void analyse(build *b) {
    /* Candidate lists: own + any-state transitions, by (priority, file order). */
    uint32_t used = 0;
    for (uint32_t s = 0; s < b->state_count; ++s) {
        b->cand_start[s] = used;
        for (uint32_t e = 0; e < b->entry_count; ++e) {
            const pp_sm_transition_info *t = &b->entries[e];
            if (t->from == (int32_t)s || (t->from == PP_SM_ANY && t->to != s)) {
                /* insertion sort (lists are short) */
                uint32_t i = used++;
                while (i > b->cand_start[s] && entry_cmp_key(b, (uint16_t)e, b->cand[i - 1]) < 0) {
                    b->cand[i] = b->cand[i - 1];
                    --i;
                }
                b->cand[i] = (uint16_t)e;
            }
        }
    }
    b->cand_start[b->state_count] = used;

    /* Never fires: literally false, or behind an always-true candidate in every list. */
    bool fires_somewhere[PP_SM_MAX_TRANSITIONS];
    memset(fires_somewhere, 0, sizeof fires_somewhere);
    for (uint32_t s = 0; s < b->state_count; ++s) {
        bool blocked = false;
        for (uint32_t i = b->cand_start[s]; i < b->cand_start[s + 1]; ++i) {
            uint16_t e = b->cand[i];
            float value = 1.0f;
            bool constant = pp_expr_is_constant(b->code + b->codes[e].offset, b->codes[e].count, &value);
            if (!blocked && !(constant && value == 0.0f)) fires_somewhere[e] = true;
            if (constant && value != 0.0f) blocked = true;
        }
    }
    bool warned[PP_SM_MAX_TRANSITIONS];
    memset(warned, 0, sizeof warned);
    for (uint32_t e = 0; e < b->entry_count; ++e) {
        b->never[e] = !fires_somewhere[e];
        const pp_sm_transition_info *t = &b->entries[e];
        bool has_sources = t->from != PP_SM_ANY || b->state_count > 1;
        if (b->never[e] && has_sources && !warned[t->order]) {
            warned[t->order] = true;
            warnf(b, PP_SM_WARN_NEVER_FIRES, t->line, t->col,
                  "transitions[%u] to '%s' can never fire (its condition is false, or an always-true transition with a "
                  "lower priority value wins first)", t->order, b->states[t->to].name);
        }
    }

    /* Reachability from the initial and the default state. */
    bool reached[PP_SM_MAX_STATES];
    memset(reached, 0, sizeof reached);
    uint32_t stack[PP_SM_MAX_STATES], top = 0;
    reached[b->initial] = true;
    stack[top++] = b->initial;
    if (!reached[b->dflt]) reached[b->dflt] = true, stack[top++] = b->dflt;
    while (top) {
        uint32_t s = stack[--top];
        for (uint32_t i = b->cand_start[s]; i < b->cand_start[s + 1]; ++i) {
            uint16_t e = b->cand[i];
            uint32_t to = b->entries[e].to;
            if (!b->never[e] && !reached[to]) reached[to] = true, stack[top++] = to;
        }
    }
    for (uint32_t s = 0; s < b->state_count; ++s)
        if (!reached[s])
            warnf(b, PP_SM_WARN_UNREACHABLE, b->states[s].line, b->states[s].col,
                  "state '%s' is unreachable: no transition leads to it from the initial state '%s' or the default '%s'",
                  b->states[s].name, b->states[b->initial].name, b->states[b->dflt].name);
}

/* ---- load: finalise -------------------------------------------------------------- */

static size_t align16(size_t x) { return pp_align_up(x, 16u); }

static const char *rebase(const build *b, const char *p, char *pool) {
    if (p >= b->pool && p < b->pool + POOL_CAP) return pool + (p - b->pool);
    return p; /* a static default string */
}

static pp_result finalise(build *b, pp_sm_def **out) {
    const pp_allocator a = pp_allocator_resolve(b->desc ? &b->desc->allocator : NULL);
    const uint32_t cand_count = b->cand_start[b->state_count];
    size_t off = align16(sizeof(pp_sm_def));
    const size_t o_states = off; off = align16(off + sizeof(pp_sm_state_info) * b->state_count);
    const size_t o_entries = off; off = align16(off + sizeof(pp_sm_transition_info) * b->entry_count);
    const size_t o_codes = off; off = align16(off + sizeof(entry_code) * b->entry_count);
    const size_t o_start = off; off = align16(off + sizeof(uint32_t) * (b->state_count + 1));
    const size_t o_cand = off; off = align16(off + sizeof(uint16_t) * cand_count);
    const size_t o_code = off; off = align16(off + sizeof(pp_expr_op) * b->code_count);
    const size_t o_vars = off; off = align16(off + sizeof(const char *) * b->slot_count);
    const size_t o_ppos = off; off = align16(off + sizeof(int32_t) * 2u * PARAM_SPEC_COUNT * b->state_count);
    const size_t o_pool = off; off += b->pool_used + 1;
    char *mem = (char *)a.alloc(off, 16, a.user);
    if (!mem) return pp_diag_set(b->diag, PP_ERR_OUT_OF_MEMORY, b->file, 0, 0, "out of memory (%zu bytes)", off);
    memset(mem, 0, off);
    pp_sm_def *d = (pp_sm_def *)(void *)mem;
    d->allocator = a;
    d->state_count = b->state_count;
    d->entry_count = b->entry_count;
    d->var_count = b->slot_count;
    d->initial = b->initial;
    d->dflt = b->dflt;
    d->warning_count = b->warning_count;
    d->states = (pp_sm_state_info *)(void *)(mem + o_states);
    d->entries = (pp_sm_transition_info *)(void *)(mem + o_entries);
    d->entry_code = (entry_code *)(void *)(mem + o_codes);
    d->cand_start = (uint32_t *)(void *)(mem + o_start);
    d->cand = (uint16_t *)(void *)(mem + o_cand);
    d->code = (pp_expr_op *)(void *)(mem + o_code);
    d->var_names = (const char **)(void *)(mem + o_vars);
    d->param_pos = (int32_t *)(void *)(mem + o_ppos);
    for (uint32_t s = 0; s < b->state_count; ++s)
        memcpy(d->param_pos + (size_t)s * PARAM_SPEC_COUNT * 2u, b->param_pos[s], sizeof(int32_t) * 2u * PARAM_SPEC_COUNT);
    snprintf(d->file, sizeof d->file, "%s", b->file ? b->file : "<memory>");
    char *pool = mem + o_pool;
    memcpy(pool, b->pool, b->pool_used);
    if (b->state_count) memcpy(d->states, b->states, sizeof(pp_sm_state_info) * b->state_count);
    if (b->entry_count) {
        memcpy(d->entries, b->entries, sizeof(pp_sm_transition_info) * b->entry_count);
        memcpy(d->entry_code, b->codes, sizeof(entry_code) * b->entry_count);
    }
    memcpy(d->cand_start, b->cand_start, sizeof(uint32_t) * (b->state_count + 1));
    if (cand_count) memcpy(d->cand, b->cand, sizeof(uint16_t) * cand_count);
    if (b->code_count) memcpy(d->code, b->code, sizeof(pp_expr_op) * b->code_count);
    for (uint32_t i = 0; i < b->slot_count; ++i) d->var_names[i] = rebase(b, b->table[i].name, pool);
    for (uint32_t e = 0; e < b->entry_count; ++e) d->entries[e].when = rebase(b, d->entries[e].when, pool);
    d->name = rebase(b, b->name, pool);
    d->blend = b->blend;
    for (uint32_t s = 0; s < b->state_count; ++s) {
        pp_sm_state_info *st = &d->states[s];
        st->name = rebase(b, st->name, pool);
        for (size_t i = 0; i < PARAM_SPEC_COUNT; ++i) {
            const param_spec *ps = &param_specs[i];
            if (ps->logic != st->logic || ps->type != P_STR) continue;
            char *field = (char *)st + ps->offset;
            const char *p;
            memcpy(&p, field, sizeof p);
            p = rebase(b, p, pool);
            memcpy(field, &p, sizeof p);
        }
    }
    *out = d;
    return PP_OK;
}

pp_result pp_sm_def_load_memory(const char *text, size_t size, const char *file,
                                const pp_sm_desc *desc_or_null, pp_sm_def **out_def, pp_diag *diag) {
    assert(out_def && (text || size == 0));
    *out_def = NULL;
    if (!file) file = "<memory>";
    if (size > PP_SM_MAX_TEXT)
        return pp_diag_set(diag, PP_ERR_LIMIT, file, 0, 0, "state machine text is %zu bytes, at most %u", size, PP_SM_MAX_TEXT);
    const pp_allocator a = pp_allocator_resolve(desc_or_null ? &desc_or_null->allocator : NULL);
    build *b = (build *)a.alloc(sizeof(build), 16, a.user);
    if (!b) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, file, 0, 0, "out of memory (load scratch)");
    memset(b, 0, sizeof *b);
    b->file = file;
    b->text = text ? text : "";
    b->size = size;
    b->desc = desc_or_null;
    b->diag = diag;
    b->err = PP_OK;

    /* nesting and counts bounded on events, before libyaml builds the document */
    const pp_yaml_limits lim = {PP_SM_MAX_TEXT, 0, 0, 0, "state machine"};
    pp_result r = pp_yaml_check(b->text, size, file, &lim, diag);
    if (r != PP_OK) {
        a.free(b, a.user);
        return r;
    }
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        a.free(b, a.user);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, file, 0, 0, "out of memory (YAML parser)");
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)b->text, size);
    if (!yaml_parser_load(&parser, &b->doc)) {
        r = pp_diag_set(diag, parser.error == YAML_MEMORY_ERROR ? PP_ERR_OUT_OF_MEMORY : PP_ERR_PARSE, file,
                        (int)parser.problem_mark.line + 1, (int)parser.problem_mark.column + 1, "YAML: %s%s%s",
                        parser.problem ? parser.problem : "syntax error", parser.context ? " " : "",
                        parser.context ? parser.context : "");
        yaml_parser_delete(&parser);
        a.free(b, a.user);
        return r;
    }
    /* A second document in the stream is almost certainly a mistake ("---"). */
    yaml_document_t extra;
    if (yaml_parser_load(&parser, &extra)) {
        yaml_node_t *root2 = yaml_document_get_root_node(&extra);
        if (root2) errf(b, PP_ERR_PARSE, root2, "a second YAML document ('---'): one state machine per file");
        yaml_document_delete(&extra);
    } else {
        b->err = pp_diag_set(diag, PP_ERR_PARSE, file, (int)parser.problem_mark.line + 1,
                             (int)parser.problem_mark.column + 1, "YAML: %s",
                             parser.problem ? parser.problem : "syntax error after the document");
    }
    yaml_parser_delete(&parser);

    if (b->err == PP_OK && load_document(b) == 0) {
        analyse(b);
        r = finalise(b, out_def);
    } else {
        r = b->err;
    }
    yaml_document_delete(&b->doc);
    a.free(b, a.user);
    return r;
}

pp_result pp_sm_def_load_file(const char *path, const pp_sm_desc *desc_or_null, pp_sm_def **out_def, pp_diag *diag) {
    assert(path && out_def);
    *out_def = NULL;
    const pp_allocator a = pp_allocator_resolve(desc_or_null ? &desc_or_null->allocator : NULL);
    char *buf = NULL;
    size_t n = 0;
    pp_result r = pp_file_read_text(path, PP_SM_MAX_TEXT, &a, "state machine", &buf, &n, diag);
    if (r != PP_OK) return r;
    r = pp_sm_def_load_memory(buf, n, path, desc_or_null, out_def, diag);
    a.free(buf, a.user);
    return r;
}

void pp_sm_def_destroy(pp_sm_def *def) {
    if (!def) return;
    pp_allocator a = def->allocator;
    a.free(def, a.user);
}

uint32_t pp_sm_def_state_count(const pp_sm_def *def) { return def->state_count; }
const pp_sm_state_info *pp_sm_def_state(const pp_sm_def *def, uint32_t index) {
    return index < def->state_count ? &def->states[index] : NULL;
}
int32_t pp_sm_def_find_state(const pp_sm_def *def, const char *name) {
    for (uint32_t i = 0; i < def->state_count; ++i)
        if (strcmp(def->states[i].name, name) == 0) return (int32_t)i;
    return -1;
}
uint32_t pp_sm_def_initial(const pp_sm_def *def) { return def->initial; }
uint32_t pp_sm_def_default(const pp_sm_def *def) { return def->dflt; }
uint32_t pp_sm_def_transition_count(const pp_sm_def *def) { return def->entry_count; }
const pp_sm_transition_info *pp_sm_def_transition(const pp_sm_def *def, uint32_t index) {
    return index < def->entry_count ? &def->entries[index] : NULL;
}
uint32_t pp_sm_def_var_count(const pp_sm_def *def) { return def->var_count; }
int32_t pp_sm_def_find_var(const pp_sm_def *def, const char *name) {
    for (uint32_t i = 0; i < def->var_count; ++i)
        if (strcmp(def->var_names[i], name) == 0) return (int32_t)i;
    return -1;
}
uint32_t pp_sm_def_warning_count(const pp_sm_def *def) { return def->warning_count; }
const char *pp_sm_def_name(const pp_sm_def *def) { return def->name ? def->name : ""; }
pp_sm_blend pp_sm_def_blend(const pp_sm_def *def) { return def->blend; }
const char *pp_sm_def_file(const pp_sm_def *def) { return def->file; }

bool pp_sm_def_param_position(const pp_sm_def *def, uint32_t state, const char *param, int *out_line, int *out_col) {
    if (state >= def->state_count) return false;
    const pp_sm_state_info *st = &def->states[state];
    *out_line = st->line;
    *out_col = st->col;
    for (size_t i = 0; param && i < PARAM_SPEC_COUNT; ++i) {
        if (param_specs[i].logic != st->logic || strcmp(param_specs[i].name, param) != 0) continue;
        const int32_t *pos = def->param_pos + ((size_t)state * PARAM_SPEC_COUNT + i) * 2u;
        if (pos[0] <= 0) return false;
        *out_line = pos[0];
        *out_col = pos[1];
        return true;
    }
    return false;
}

/* ---- graph --------------------------------------------------------------------------- */

typedef struct out_buf { char *buf; size_t cap, len; } out_buf;

static void put(out_buf *o, const char *s, size_t n) {
    if (o->len < o->cap) {
        size_t room = o->cap - o->len;
        memcpy(o->buf + o->len, s, n < room ? n : room);
    }
    o->len += n;
}
static void puts_(out_buf *o, const char *s) { put(o, s, strlen(s)); }
/* A DOT string body: quotes and backslashes escaped, newlines as spaces. */
static void put_escaped(out_buf *o, const char *s) {
    for (; *s; ++s) {
        if (*s == '"' || *s == '\\') put(o, "\\", 1);
        if (*s == '\n' || *s == '\r' || *s == '\t') put(o, " ", 1);
        else put(o, s, 1);
    }
}

pp_result pp_sm_def_write_dot(const pp_sm_def *def, char *buf, size_t cap, size_t *out_len_or_null) {
    assert(def && (buf || cap == 0));
    out_buf o = {buf, cap, 0};
    char tmp[96];
    puts_(&o, "digraph \"");
    put_escaped(&o, def->name && def->name[0] ? def->name : "state_machine");
    puts_(&o, "\" {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n");
    bool any = false;
    for (uint32_t s = 0; s < def->state_count; ++s) {
        const pp_sm_state_info *st = &def->states[s];
        snprintf(tmp, sizeof tmp, "  s%u [label=\"", s);
        puts_(&o, tmp);
        put_escaped(&o, st->name);
        puts_(&o, "\\n(");
        puts_(&o, logic_names[st->logic]);
        puts_(&o, ")\"");
        if (s == def->dflt) puts_(&o, ", peripheries=2");
        if (s == def->initial) puts_(&o, ", penwidth=2");
        puts_(&o, "];\n");
    }
    for (uint32_t e = 0; e < def->entry_count; ++e) any = any || def->entries[e].from == PP_SM_ANY;
    if (any) puts_(&o, "  any [shape=point, xlabel=\"any\"];\n");
    for (uint32_t e = 0; e < def->entry_count; ++e) {
        const pp_sm_transition_info *t = &def->entries[e];
        if (t->from == PP_SM_ANY) snprintf(tmp, sizeof tmp, "  any -> s%u [style=dashed, label=\"[%d] ", t->to, t->priority);
        else snprintf(tmp, sizeof tmp, "  s%d -> s%u [label=\"[%d] ", t->from, t->to, t->priority);
        puts_(&o, tmp);
        put_escaped(&o, t->when);
        snprintf(tmp, sizeof tmp, " (%ld ms)\"];\n", lroundf(t->crossfade * 1000.0f));
        puts_(&o, tmp);
    }
    puts_(&o, "}\n");
    if (out_len_or_null) *out_len_or_null = o.len;
    if (cap) buf[o.len < cap ? o.len : cap - 1] = '\0';
    return o.len < cap ? PP_OK : PP_ERR_LIMIT;
}

/* ---- instances --------------------------------------------------------------------- */

void pp_sm_instance_init(pp_sm_instance *inst, const pp_sm_def *def) {
    assert(inst && def);
    memset(inst, 0, sizeof *inst);
    inst->def = def;
    inst->state = def->initial;
    inst->previous = def->initial;
}

pp_result pp_sm_request(pp_sm_instance *inst, uint32_t state, float crossfade) {
    assert(inst && inst->def);
    if (state >= inst->def->state_count || !isfinite(crossfade)) return PP_ERR_INVALID_ARGUMENT;
    if (inst->request_count >= PP_SM_MAX_REQUESTS) return PP_ERR_LIMIT;
    pp_sm_request_entry e = {(int32_t)state, crossfade};
    inst->requests[inst->request_count++] = e;
    return PP_OK;
}

pp_result pp_sm_request_default(pp_sm_instance *inst) {
    assert(inst && inst->def);
    if (inst->request_count >= PP_SM_MAX_REQUESTS) return PP_ERR_LIMIT;
    pp_sm_request_entry e = {-1, 0.0f};
    inst->requests[inst->request_count++] = e;
    return PP_OK;
}

static void enter(pp_sm_instance *inst, uint32_t to, float crossfade) {
    inst->previous = crossfade > 0.0f ? inst->state : to;
    inst->state = to;
    inst->time_in_state = 0.0f;
    inst->fade_elapsed = 0.0f;
    inst->fade_duration = crossfade > 0.0f ? crossfade : 0.0f;
    inst->vars[PP_SM_VAR_TIME_IN_STATE] = 0.0f;
}

pp_result pp_sm_update(pp_sm_instance *inst, float dt, pp_sm_step *out_step_or_null) {
    assert(inst && inst->def);
    if (!isfinite(dt) || dt < 0.0f) return PP_ERR_INVALID_ARGUMENT;
    const pp_sm_def *d = inst->def;
    pp_sm_step step = {false, inst->state, inst->state, -1, 0.0f, PP_SM_CAUSE_NONE, -1};

    inst->time_in_state += dt;
    if (inst->previous != inst->state) {
        inst->fade_elapsed += dt;
        if (inst->fade_elapsed >= inst->fade_duration) inst->previous = inst->state;
    }
    inst->vars[PP_SM_VAR_TIME_IN_STATE] = inst->time_in_state;

    if (inst->request_count) {
        for (uint32_t i = 0; i < inst->request_count; ++i) {
            const pp_sm_request_entry *r = &inst->requests[i];
            uint32_t to = r->state < 0 ? d->dflt : (uint32_t)r->state;
            float fade = r->state < 0 ? 0.0f : r->crossfade;
            if (fade < 0.0f) {
                fade = 0.0f;
                for (uint32_t c = d->cand_start[inst->state]; c < d->cand_start[inst->state + 1]; ++c)
                    if (d->entries[d->cand[c]].to == to) {
                        fade = d->entries[d->cand[c]].crossfade;
                        break;
                    }
            }
            enter(inst, to, fade);
            step.crossfade = fade;
            step.cause = r->state < 0 ? PP_SM_CAUSE_UNEXPECTED : PP_SM_CAUSE_REQUEST;
        }
        inst->request_count = 0;
        step.changed = true;
    } else {
        int32_t bad = -1;
        for (uint32_t i = 0; i < d->var_count; ++i)
            if (!isfinite(inst->vars[i])) {
                bad = (int32_t)i;
                break;
            }
        if (bad >= 0) {
            step.cause = PP_SM_CAUSE_UNEXPECTED;
            step.bad_var = bad;
            if (inst->state != d->dflt) {
                enter(inst, d->dflt, 0.0f);
                step.changed = true;
            }
        } else {
            const uint32_t end = d->cand_start[inst->state + 1];
            for (uint32_t c = d->cand_start[inst->state]; c < end; ++c) {
                const uint32_t e = d->cand[c];
                const entry_code *ec = &d->entry_code[e];
                if (pp_expr_eval(d->code + ec->offset, ec->count, inst->vars) != 0.0f) {
                    enter(inst, d->entries[e].to, d->entries[e].crossfade);
                    step.changed = true;
                    step.transition = (int32_t)e;
                    step.crossfade = d->entries[e].crossfade;
                    step.cause = PP_SM_CAUSE_TRANSITION;
                    break;
                }
            }
        }
    }
    step.to = inst->state;
    if (out_step_or_null) *out_step_or_null = step;
    return PP_OK;
}

float pp_sm_instance_fade(const pp_sm_instance *inst) {
    if (inst->previous == inst->state || inst->fade_duration <= 0.0f) return 1.0f;
    float f = inst->fade_elapsed / inst->fade_duration;
    return f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
}

void pp_sm_instance_rebind(pp_sm_instance *inst, const pp_sm_def *new_def, pp_sm_step *out_step_or_null) {
    assert(inst && inst->def && new_def);
    const pp_sm_def *old = inst->def;
    pp_sm_step step = {false, inst->state, inst->state, -1, 0.0f, PP_SM_CAUSE_NONE, -1};
    if (old == new_def) {
        if (out_step_or_null) *out_step_or_null = step;
        return;
    }
    float vars[PP_SM_MAX_VARS];
    for (uint32_t i = 0; i < PP_SM_MAX_VARS; ++i) vars[i] = i < PP_SM_VAR_COUNT_ ? inst->vars[i] : 0.0f;
    for (uint32_t i = PP_SM_VAR_COUNT_; i < new_def->var_count; ++i) {
        int32_t o = pp_sm_def_find_var(old, new_def->var_names[i]);
        if (o >= 0) vars[i] = inst->vars[o];
    }
    int32_t cur = pp_sm_def_find_state(new_def, old->states[inst->state].name);
    int32_t prev = pp_sm_def_find_state(new_def, old->states[inst->previous].name);
    memcpy(inst->vars, vars, sizeof vars);
    inst->def = new_def;
    inst->request_count = 0;
    if (cur >= 0) {
        inst->state = (uint32_t)cur;
        inst->previous = prev >= 0 ? (uint32_t)prev : (uint32_t)cur;
        step.to = inst->state;
    } else {
        inst->state = new_def->dflt;
        inst->previous = new_def->dflt;
        inst->time_in_state = 0.0f;
        inst->fade_elapsed = inst->fade_duration = 0.0f;
        inst->vars[PP_SM_VAR_TIME_IN_STATE] = 0.0f;
        step.changed = true;
        step.to = inst->state;
        step.cause = PP_SM_CAUSE_RELOAD;
    }
    step.from = (uint32_t)-1; /* indices of two different defs: compare by name if needed */
    if (cur >= 0) step.from = step.to;
    if (out_step_or_null) *out_step_or_null = step;
}
