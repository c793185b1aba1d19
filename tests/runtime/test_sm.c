/* test_sm.c: the state machine: the paper's machine (content/puppet/puppet.sm.yaml)
 * driven through Fig. 5, priorities and ties, any-state, requests, the default state,
 * crossfades, hot reload, compiler-grade errors (codes + line:col), warnings, no
 * allocation per update (counting allocator), failing allocations, mutated text. */
#include "pp_jump.h"
#include "pp_sm.h"
#include "pp_stick.h"
#include "pp_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- counting / failing allocator ---------------------------------------------------- */

typedef struct counter { long allocs, frees, fail_at; } counter;
static void *count_alloc(size_t size, size_t align, void *user) {
    counter *c = (counter *)user;
    if (c->fail_at > 0 && c->allocs + 1 == c->fail_at) return NULL;
    ++c->allocs;
    if (align < sizeof(void *)) align = sizeof(void *);
    return aligned_alloc(align, (size + align - 1) / align * align);
}
static void count_free(void *p, void *user) {
    if (p) ++((counter *)user)->frees;
    free(p);
}

static const char *puppet_path(void) { return PP_SOURCE_DIR "/content/puppet/puppet.sm.yaml"; }

static uint32_t state_of(const pp_sm_def *def, const char *name) {
    int32_t s = pp_sm_def_find_state(def, name);
    PP_CHECK_MSG(s >= 0, "state '%s' missing", name);
    return s < 0 ? 0u : (uint32_t)s;
}

static void clear_inputs(pp_sm_instance *sm) {
    for (int i = 0; i < PP_SM_VAR_COUNT_; ++i)
        if (i != PP_SM_VAR_TIME_IN_STATE) sm->vars[i] = 0.0f;
    sm->vars[PP_SM_VAR_JUMP_VALID] = 1.0f;
}

/* ---- the paper's machine ------------------------------------------------------------- */

static int warnings_seen;
static void count_warning(void *user, pp_sm_warning id, const pp_diag *w) {
    (void)user;
    (void)id;
    fprintf(stderr, "%s\n", w->message);
    ++warnings_seen;
}

static void test_puppet_machine(void) {
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    pp_sm_desc desc = {0};
    desc.on_warning = count_warning;
    warnings_seen = 0;
    PP_CHECK_MSG(pp_sm_def_load_file(puppet_path(), &desc, &def, &diag) == PP_OK, "%s", diag.message);
    if (!def) return;
    PP_CHECK_EQ_INT(warnings_seen, 0);
    PP_CHECK_EQ_INT(pp_sm_def_warning_count(def), 0);
    PP_CHECK(strcmp(pp_sm_def_name(def), "puppet") == 0);
    const uint32_t loco = state_of(def, "locomotion"), jump = state_of(def, "jump");
    const uint32_t rag = state_of(def, "ragdoll"), getup = state_of(def, "get_up");
    PP_CHECK_EQ_INT(pp_sm_def_initial(def), loco);
    PP_CHECK_EQ_INT(pp_sm_def_default(def), rag);
    const pp_sm_state_info *js = pp_sm_def_state(def, jump);
    PP_CHECK(js->logic == PP_SM_LOGIC_JUMP);
    PP_CHECK_NEAR(js->params.jump.anticipation, 0.1, 1e-7);
    PP_CHECK(strcmp(js->params.jump.clip, "mid_jump") == 0);
    PP_CHECK(pp_sm_def_state(def, loco)->logic == PP_SM_LOGIC_LOCOMOTION);
    PP_CHECK(strcmp(pp_sm_def_state(def, loco)->params.locomotion.blendspace, "locomotion") == 0);
    PP_CHECK(pp_sm_def_state(def, rag)->params.ragdoll.hang_from_grab);
    PP_CHECK(strcmp(pp_sm_def_state(def, getup)->params.get_up.face_up_clip, "get_up") == 0);

    pp_sm_instance sm;
    pp_sm_instance_init(&sm, def);
    clear_inputs(&sm);
    pp_sm_step st;
    const float dt = 1.0f / 60.0f;
    PP_CHECK(pp_sm_update(&sm, dt, &st) == PP_OK && !st.changed && sm.state == loco);

    /* Walking while held: stays in locomotion. */
    sm.vars[PP_SM_VAR_HELD] = 1.0f;
    sm.vars[PP_SM_VAR_STICK_SPEED] = 1.4f;
    sm.vars[PP_SM_VAR_STICK_HEIGHT] = 0.9f;
    for (int i = 0; i < 30; ++i) pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == loco);
    PP_CHECK_NEAR(sm.time_in_state, 31 * dt, 1e-4);
    PP_CHECK_NEAR(sm.vars[PP_SM_VAR_TIME_IN_STATE], sm.time_in_state, 0);

    /* Flick up: jump, with the transition's crossfade. */
    sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = 2.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.from == loco && st.to == jump && st.cause == PP_SM_CAUSE_TRANSITION);
    PP_CHECK_NEAR(st.crossfade, 0.1, 1e-7);
    PP_CHECK(pp_sm_def_transition(def, (uint32_t)st.transition)->to == jump);
    PP_CHECK_NEAR(pp_sm_instance_fade(&sm), 0.0, 0);
    PP_CHECK(sm.previous == loco);
    /* Airborne: the feet leave the ground, but the jump is valid: no ragdoll. */
    sm.vars[PP_SM_VAR_GROUND_DISTANCE] = 0.4f;
    for (int i = 0; i < 3; ++i) pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == jump);
    PP_CHECK_NEAR(pp_sm_instance_fade(&sm), 3 * dt / 0.1, 1e-4);
    for (int i = 0; i < 6; ++i) pp_sm_update(&sm, dt, &st);
    PP_CHECK_NEAR(pp_sm_instance_fade(&sm), 1.0, 0);
    PP_CHECK(sm.previous == jump);
    /* Lands. */
    sm.vars[PP_SM_VAR_GROUND_DISTANCE] = 0.0f;
    sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = 0.0f;
    sm.vars[PP_SM_VAR_JUMP_LANDED] = 1.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.to == loco);
    sm.vars[PP_SM_VAR_JUMP_LANDED] = 0.0f;

    /* An invalid jump goes ragdoll (priority 0 beats landing). */
    sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = 2.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == jump);
    sm.vars[PP_SM_VAR_JUMP_VALID] = 0.0f;
    sm.vars[PP_SM_VAR_JUMP_LANDED] = 1.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.to == rag && st.crossfade == 0.0f);
    PP_CHECK_NEAR(pp_sm_instance_fade(&sm), 1.0, 0);  /* a cut */
    clear_inputs(&sm);

    /* Released, settled face down: get up, then back to locomotion when the clip ends. */
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == rag);
    sm.vars[PP_SM_VAR_RAGDOLL_SETTLED] = 1.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == rag);                 /* neither face up nor down yet */
    sm.vars[PP_SM_VAR_FACING_DOWN] = 1.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.to == getup);
    clear_inputs(&sm);
    sm.vars[PP_SM_VAR_CLIP_FINISHED] = 1.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.to == loco);
    clear_inputs(&sm);

    /* Held up in the air with no jump momentum: ragdoll (paper 3.2). */
    sm.vars[PP_SM_VAR_HELD] = 1.0f;
    sm.vars[PP_SM_VAR_GROUND_DISTANCE] = 0.5f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.to == rag);
    /* While held the ragdoll stays (it hangs from the stick), even if settled. */
    sm.vars[PP_SM_VAR_RAGDOLL_SETTLED] = 1.0f;
    sm.vars[PP_SM_VAR_FACING_UP] = 1.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == rag);
    /* Yanked during get-up: the any-state transition. */
    sm.vars[PP_SM_VAR_HELD] = 0.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(sm.state == getup);
    sm.vars[PP_SM_VAR_HELD] = 1.0f;
    sm.vars[PP_SM_VAR_GROUND_DISTANCE] = 0.0f;
    sm.vars[PP_SM_VAR_STICK_SPEED] = 9.0f;
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(st.changed && st.to == rag && st.cause == PP_SM_CAUSE_TRANSITION);
    PP_CHECK(pp_sm_def_transition(def, (uint32_t)st.transition)->from == PP_SM_ANY);
    /* ...but the any-state transition does not re-enter the state it targets. */
    pp_sm_update(&sm, dt, &st);
    PP_CHECK(!st.changed && sm.state == rag);
    pp_sm_def_destroy(def);
}

static void test_dot(void) {
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    if (pp_sm_def_load_file(puppet_path(), NULL, &def, &diag) != PP_OK) {
        PP_CHECK_MSG(0, "%s", diag.message);
        return;
    }
    static char dot[16384], again[16384];
    size_t len = 0, len2 = 0;
    PP_CHECK(pp_sm_def_write_dot(def, dot, sizeof dot, &len) == PP_OK);
    PP_CHECK(len == strlen(dot));
    PP_CHECK(strncmp(dot, "digraph \"puppet\" {\n", 19) == 0);
    const uint32_t loco = state_of(def, "locomotion"), jump = state_of(def, "jump"), rag = state_of(def, "ragdoll");
    char edge[128];
    snprintf(edge, sizeof edge, "s%u -> s%u [label=\"[10] held && vertical_velocity > flick_speed", loco, jump);
    PP_CHECK_MSG(strstr(dot, edge) != NULL, "no '%s' in\n%s", edge, dot);
    snprintf(edge, sizeof edge, "any -> s%u [style=dashed, label=\"[0] held && stick_speed > yank_speed (0 ms)\"]", rag);
    PP_CHECK_MSG(strstr(dot, edge) != NULL, "no '%s' in\n%s", edge, dot);
    snprintf(edge, sizeof edge, "label=\"[0] \\\"!jump_valid\\\"");  /* never: the quotes are YAML's */
    PP_CHECK(strstr(dot, edge) == NULL);
    PP_CHECK(strstr(dot, "[0] !jump_valid (0 ms)") != NULL);
    PP_CHECK(strstr(dot, "peripheries=2") != NULL);
    /* Same def, same bytes; too small a buffer: LIMIT, the full length, a terminated prefix. */
    PP_CHECK(pp_sm_def_write_dot(def, again, sizeof again, &len2) == PP_OK && len2 == len && strcmp(dot, again) == 0);
    char small[32];
    PP_CHECK(pp_sm_def_write_dot(def, small, sizeof small, &len2) == PP_ERR_LIMIT);
    PP_CHECK(len2 == len && strlen(small) == sizeof small - 1 && strncmp(small, dot, sizeof small - 1) == 0);
    PP_CHECK(strcmp(pp_sm_def_transition(def, 0)->when, "held && stick_speed > yank_speed") == 0);
    pp_sm_def_destroy(def);
}

/* ---- MotionStick -> context -> machine -> jump tracker, on synthetic phone paths ---- */

typedef enum flight { FLIGHT_VALID, FLIGHT_TURN } flight;

/* Grab the puppet, walk it, flick it up along an arc (turning sideways mid-air for
 * FLIGHT_TURN), land. Returns the sequence of states entered, as letters. */
static void run_scenario(const pp_sm_def *def, flight kind, char *seq, size_t cap) {
    pp_stick stick;
    PP_CHECK(pp_stick_init(&stick, NULL) == PP_OK);
    pp_sm_instance sm;
    pp_sm_instance_init(&sm, def);
    clear_inputs(&sm);
    pp_jump jump;
    memset(&jump, 0, sizeof jump);
    const uint32_t jump_state = state_of(def, "jump");
    pp_stick_character ch = {{{-0.3f, 0.0f, -0.3f}, {0.3f, 1.8f, 0.3f}}, {0, 0, 0}, {0, 0, 0, 1}};
    const double dt = 1.0 / 60.0;
    size_t n = 0;
    seq[n++] = pp_sm_def_state(def, sm.state)->name[0];
    for (int i = 0; i < 300; ++i) {
        const double t = i * dt;
        pp_vec3 phone = pp_v3(0.0f, 1.5f, 2.0f);
        if (t > 0.5) phone.x = (float)(0.8 * (t - 0.5));                       /* walk along +x */
        const double t_up = 2.0;                                               /* the flick */
        if (t > t_up) {
            const double u = t - t_up;
            double y = 3.0 * u - 4.905 * u * u;                                /* a 0.61 s arc */
            if (y < 0.0) y = 0.0;
            phone.y = (float)(1.5 + y);
            if (kind == FLIGHT_TURN && u > 0.2) phone.z = (float)(2.0 - 2.0 * (u - 0.2));  /* swerves */
        }
        pp_phone_sample smp = {t, phone, {0, 0, 0, 1}, true};
        pp_stick_output o;
        PP_CHECK(pp_stick_update(&stick, &smp, &ch, &o, NULL) == PP_OK);
        if (o.held) ch.anchor = o.target;
        sm.vars[PP_SM_VAR_HELD] = o.held ? 1.0f : 0.0f;
        sm.vars[PP_SM_VAR_TOUCH] = 1.0f;
        sm.vars[PP_SM_VAR_STICK_SPEED] = o.ground_speed;
        sm.vars[PP_SM_VAR_STICK_HEIGHT] = o.height;
        sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = o.velocity.y;
        sm.vars[PP_SM_VAR_GROUND_DISTANCE] = o.height;   /* the anchor is the feet */
        if (sm.state == jump_state) {
            pp_jump_frame f;
            PP_CHECK(pp_jump_update(&jump, o.target, o.velocity, 0.0f, (float)dt, &f) == PP_OK);
            sm.vars[PP_SM_VAR_JUMP_VALID] = f.fault == PP_JUMP_OK ? 1.0f : 0.0f;
            sm.vars[PP_SM_VAR_JUMP_LANDED] = f.landed ? 1.0f : 0.0f;
        }
        pp_sm_step st;
        PP_CHECK(pp_sm_update(&sm, (float)dt, &st) == PP_OK);
        if (st.changed && n + 1 < cap) {
            seq[n++] = pp_sm_def_state(def, st.to)->name[0];
            if (st.to == jump_state) {
                PP_CHECK(pp_jump_begin(&jump, NULL, o.target, o.velocity) == PP_OK);
                sm.vars[PP_SM_VAR_JUMP_VALID] = 1.0f;
                sm.vars[PP_SM_VAR_JUMP_LANDED] = 0.0f;
            }
        }
    }
    seq[n] = '\0';
}

static void test_scenarios(void) {
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    if (pp_sm_def_load_file(puppet_path(), NULL, &def, &diag) != PP_OK) {
        PP_CHECK_MSG(0, "%s", diag.message);
        return;
    }
    char seq[32];
    run_scenario(def, FLIGHT_VALID, seq, sizeof seq);
    PP_CHECK_MSG(strcmp(seq, "ljl") == 0, "valid jump: states %s, expected ljl", seq);
    run_scenario(def, FLIGHT_TURN, seq, sizeof seq);
    PP_CHECK_MSG(strcmp(seq, "ljr") == 0, "turning jump: states %s, expected ljr", seq);
    pp_sm_def_destroy(def);
}

/* ---- priorities, ties, any-state ------------------------------------------------------ */

static pp_sm_def *load_text(const char *text, pp_diag *diag) {
    pp_sm_def *def = NULL;
    pp_result r = pp_sm_def_load_memory(text, strlen(text), "t.yaml", NULL, &def, diag);
    PP_CHECK_MSG(r == PP_OK, "%s", diag->message);
    return def;
}

static void test_priorities(void) {
    static const char text[] =
        "version: 1\n"
        "default: c\n"
        "constants: {go: true}\n"
        "states:\n"
        "  a: {logic: clip, params: {clip: idle}}\n"
        "  b: {logic: clip, params: {clip: idle}}\n"
        "  c: {logic: ragdoll}\n"
        "  d: {logic: clip, params: {clip: idle}}\n"
        "transitions:\n"
        "  - {from: a, to: b, when: touch, priority: 5}\n"
        "  - {from: a, to: c, when: touch, priority: 5}\n"   /* tie: the first written wins */
        "  - {from: any, to: d, when: touch, priority: 7}\n"
        "  - {from: any, to: c, when: held && go, priority: -1}\n"
        "  - {from: [b, d], to: a, when: touch && time_in_state > 0.5}\n";
    pp_diag diag = {0};
    pp_sm_def *def = load_text(text, &diag);
    if (!def) return;
    PP_CHECK_EQ_INT(pp_sm_def_transition_count(def), 6);   /* [b, d] counts twice */
    pp_sm_instance sm;
    pp_sm_instance_init(&sm, def);
    pp_sm_step st;
    sm.vars[PP_SM_VAR_TOUCH] = 1.0f;
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(st.changed && sm.state == 1);  /* a -> b (priority 5 beats 7, first of the tie) */
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(st.changed && sm.state == 3);  /* b -> d: the any-state transition (7) */
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(!st.changed);                  /* d -> a needs time_in_state > 0.5 */
    for (int i = 0; i < 5; ++i) pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(sm.state == 0);                /* d -> a after 0.6 s */
    sm.vars[PP_SM_VAR_HELD] = 1.0f;
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(st.changed && sm.state == 2);  /* any -> c with priority -1 beats everything */
    PP_CHECK_NEAR(st.crossfade, 0.2, 1e-7); /* the documented default crossfade */
    pp_sm_def_destroy(def);
}

/* ---- requests, unexpected input ----------------------------------------------------- */

static void test_requests_and_default(void) {
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK(pp_sm_def_load_file(puppet_path(), NULL, &def, &diag) == PP_OK);
    if (!def) return;
    const uint32_t loco = state_of(def, "locomotion"), jump = state_of(def, "jump");
    const uint32_t rag = state_of(def, "ragdoll"), getup = state_of(def, "get_up");
    pp_sm_instance sm;
    pp_sm_instance_init(&sm, def);
    clear_inputs(&sm);
    pp_sm_step st;
    /* A request does nothing until the next update. */
    PP_CHECK(pp_sm_request(&sm, jump, -1.0f) == PP_OK);
    PP_CHECK(sm.state == loco);
    /* That update consumes requests instead of evaluating conditions. */
    sm.vars[PP_SM_VAR_HELD] = 1.0f;
    sm.vars[PP_SM_VAR_STICK_SPEED] = 9.0f;   /* would fire any -> ragdoll */
    pp_sm_update(&sm, 0.01f, &st);
    PP_CHECK(st.changed && st.to == jump && st.cause == PP_SM_CAUSE_REQUEST && st.transition == -1);
    PP_CHECK_NEAR(st.crossfade, 0.1, 1e-7);  /* crossfade < 0: the locomotion -> jump transition's */
    pp_sm_update(&sm, 0.01f, &st);
    PP_CHECK(st.to == rag);                  /* conditions again */
    clear_inputs(&sm);
    /* Queue order, explicit crossfade, capacity. */
    PP_CHECK(pp_sm_request(&sm, getup, 0.5f) == PP_OK);
    PP_CHECK(pp_sm_request(&sm, loco, 0.25f) == PP_OK);
    PP_CHECK(pp_sm_request(&sm, jump, 0.0f) == PP_OK);
    PP_CHECK(pp_sm_request(&sm, loco, 0.25f) == PP_OK);
    PP_CHECK(pp_sm_request(&sm, loco, 0.25f) == PP_ERR_LIMIT);
    PP_CHECK(pp_sm_request(&sm, 99, 0.25f) == PP_ERR_INVALID_ARGUMENT);
    pp_sm_update(&sm, 0.01f, &st);
    PP_CHECK(st.from == rag && st.to == loco && st.crossfade == 0.25f);
    PP_CHECK(sm.request_count == 0);
    /* The host's logic met input it cannot handle. */
    PP_CHECK(pp_sm_request_default(&sm) == PP_OK);
    pp_sm_update(&sm, 0.01f, &st);
    PP_CHECK(st.to == rag && st.cause == PP_SM_CAUSE_UNEXPECTED);
    /* A non-finite context value is unexpected input too. */
    pp_sm_request(&sm, loco, 0.0f);
    pp_sm_update(&sm, 0.01f, &st);
    sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = NAN;
    pp_sm_update(&sm, 0.01f, &st);
    PP_CHECK(st.changed && st.to == rag && st.cause == PP_SM_CAUSE_UNEXPECTED);
    PP_CHECK_EQ_INT(st.bad_var, PP_SM_VAR_VERTICAL_VELOCITY);
    pp_sm_update(&sm, 0.01f, &st);
    PP_CHECK(!st.changed && st.cause == PP_SM_CAUSE_UNEXPECTED);
    /* Bad dt changes nothing. */
    pp_sm_instance before = sm;
    PP_CHECK(pp_sm_update(&sm, -1.0f, &st) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(pp_sm_update(&sm, INFINITY, &st) == PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(memcmp(&before, &sm, sizeof sm) == 0);
    pp_sm_def_destroy(def);
}

/* ---- extra host variables --------------------------------------------------------- */

static void test_extra_vars(void) {
    static const char text[] =
        "version: 1\n"
        "default: r\n"
        "states:\n"
        "  a: {logic: locomotion}\n"
        "  r: {logic: ragdoll}\n"
        "transitions:\n"
        "  - {from: a, to: r, when: snowball_near && dist < 0.5}\n"
        "  - {from: r, to: a, when: '!snowball_near'}\n";
    const pp_expr_var extra[] = {{"snowball_near", PP_EXPR_BOOL, 0, 0}, {"dist", PP_EXPR_NUMBER, 0, 0}};
    pp_sm_desc desc = {0};
    desc.extra_vars = extra;
    desc.extra_var_count = 2;
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK_MSG(pp_sm_def_load_memory(text, sizeof text - 1, "x.yaml", &desc, &def, &diag) == PP_OK, "%s", diag.message);
    if (!def) return;
    int32_t near = pp_sm_def_find_var(def, "snowball_near"), dist = pp_sm_def_find_var(def, "dist");
    PP_CHECK_EQ_INT(near, PP_SM_VAR_COUNT_);
    PP_CHECK_EQ_INT(dist, PP_SM_VAR_COUNT_ + 1);
    PP_CHECK_EQ_INT(pp_sm_def_find_var(def, "held"), PP_SM_VAR_HELD);
    PP_CHECK_EQ_INT(pp_sm_def_find_var(def, "nope"), -1);
    pp_sm_instance sm;
    pp_sm_instance_init(&sm, def);
    pp_sm_step st;
    sm.vars[near] = 1.0f;
    sm.vars[dist] = 0.7f;
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(!st.changed);
    sm.vars[dist] = 0.3f;
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(st.changed && sm.state == 1);
    pp_sm_def_destroy(def);
    /* Without the host variable the same text fails, naming it. */
    PP_CHECK(pp_sm_def_load_memory(text, sizeof text - 1, "x.yaml", NULL, &def, &diag) == PP_ERR_NOT_FOUND);
    PP_CHECK(strstr(diag.message, "snowball_near") != NULL);
    PP_CHECK_EQ_INT(diag.line, 7);
    PP_CHECK_EQ_INT(diag.col, 28);
}

/* ---- hot reload ------------------------------------------------------------------- */

static void test_hot_reload(void) {
    static const char v1[] =
        "version: 1\ndefault: rag\nstates:\n"
        "  walk: {logic: locomotion}\n  jump: {logic: jump}\n  rag: {logic: ragdoll}\n"
        "transitions:\n  - {from: walk, to: jump, when: touch, crossfade: 0.5}\n";
    static const char v2[] = /* states reordered, one added: indices change, names stay */
        "version: 1\ndefault: rag\nstates:\n"
        "  rag: {logic: ragdoll}\n  idle: {logic: clip, params: {clip: idle}}\n  jump: {logic: jump}\n"
        "  walk: {logic: locomotion}\n"
        "transitions:\n  - {from: walk, to: jump, when: touch}\n  - {from: any, to: idle, when: held}\n";
    static const char v3[] = /* jump removed */
        "version: 1\ndefault: rag\nstates:\n  walk: {logic: locomotion}\n  rag: {logic: ragdoll}\n";
    pp_diag diag = {0};
    pp_sm_def *d1 = load_text(v1, &diag), *d2 = load_text(v2, &diag), *d3 = load_text(v3, &diag);
    if (!d1 || !d2 || !d3) return;
    pp_sm_instance sm;
    pp_sm_instance_init(&sm, d1);
    pp_sm_step st;
    sm.vars[PP_SM_VAR_TOUCH] = 1.0f;
    pp_sm_update(&sm, 0.1f, &st);
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(sm.state == 1 && sm.previous == 0);  /* jump, fading from walk */
    const float t = sm.time_in_state;
    pp_sm_instance_rebind(&sm, d2, &st);
    pp_sm_def_destroy(d1);                       /* the old def may go now */
    PP_CHECK(!st.changed);
    PP_CHECK(sm.def == d2 && sm.state == 2 && sm.previous == 3); /* still jump, still fading from walk */
    PP_CHECK(strcmp(pp_sm_def_state(d2, sm.state)->name, "jump") == 0);
    PP_CHECK_NEAR(sm.time_in_state, t, 0);
    PP_CHECK(sm.vars[PP_SM_VAR_TOUCH] == 1.0f);
    sm.vars[PP_SM_VAR_HELD] = 1.0f;
    pp_sm_update(&sm, 0.1f, &st);                /* the new machine's rules apply */
    PP_CHECK(st.changed && strcmp(pp_sm_def_state(d2, sm.state)->name, "idle") == 0);
    pp_sm_request(&sm, 2, 0.0f);
    pp_sm_update(&sm, 0.1f, &st);                /* back to jump */
    pp_sm_request(&sm, 0, 0.0f);                 /* dropped by the rebind */
    pp_sm_instance_rebind(&sm, d3, &st);
    PP_CHECK(st.changed && st.cause == PP_SM_CAUSE_RELOAD && st.from == UINT32_MAX);
    PP_CHECK(sm.state == pp_sm_def_default(d3) && sm.time_in_state == 0.0f && sm.request_count == 0);
    pp_sm_def_destroy(d2);
    pp_sm_update(&sm, 0.1f, &st);
    PP_CHECK(sm.state == pp_sm_def_default(d3));
    pp_sm_def_destroy(d3);
}

/* ---- errors ------------------------------------------------------------------------ */

#define BASE_HEAD "version: 1\ndefault: ragdoll\n"
#define BASE_STATES "states:\n  walk:\n    logic: locomotion\n  jump:\n    logic: jump\n  ragdoll:\n    logic: ragdoll\n"
/* line numbers:   3        4          5                    6          7              8             9 */

typedef struct bad_text { const char *text; pp_result code; int line, col; const char *needle; } bad_text;

static void test_errors(void) {
    static const bad_text cases[] = {
        {"version: 1\ndefualt: ragdoll\n" BASE_STATES, PP_ERR_SCHEMA, 2, 1, "did you mean 'default'"},
        {BASE_HEAD BASE_STATES "transitions:\n  - from: walk\n    to: jump\n    when: touch\n    crossfad: 0.1\n",
         PP_ERR_SCHEMA, 14, 5, "unknown key 'transitions[0].crossfad' (did you mean 'crossfade'?)"},
        {BASE_HEAD "states:\n  jump:\n    logic: jump\n    params:\n      anticipaton: 0.2\n  ragdoll: {logic: ragdoll}\n",
         PP_ERR_SCHEMA, 7, 7, "'states.jump.params.anticipaton' (did you mean 'anticipation'?)"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: walk, to: jmp, when: touch}\n", PP_ERR_NOT_FOUND, 11, 22,
         "unknown state 'jmp' in transitions[0].to (did you mean 'jump'?)"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: [walk, runn], to: jump, when: touch}\n", PP_ERR_NOT_FOUND, 11,
         19, "unknown state 'runn'"},
        {BASE_HEAD BASE_STATES "transitions:\n  - from: walk\n    to: jump\n    when: held && vertical_velocty > 1\n",
         PP_ERR_NOT_FOUND, 13, 19, "did you mean 'vertical_velocity'"},
        {BASE_HEAD BASE_STATES "transitions:\n  - from: walk\n    to: jump\n    when: \"held && stick_speed + 1\"\n",
         PP_ERR_TYPE, 13, 17, "needs bool operands"},
        {BASE_HEAD BASE_STATES "transitions:\n  - from: walk\n    to: jump\n    when: stick_speed\n", PP_ERR_TYPE, 13, 11,
         "a bool is expected"},
        {BASE_HEAD BASE_STATES "transitions:\n  - from: walk\n    to: jump\n    when: |\n      held &&\n      toch\n",
         PP_ERR_NOT_FOUND, 15, 7, "did you mean 'touch'"},
        {"version: 1\n" BASE_STATES, PP_ERR_SCHEMA, 1, 1, "missing required key 'default'"},
        {"version: 1\nblend: fade\ndefault: ragdoll\n" BASE_STATES, PP_ERR_SCHEMA, 2, 8,
         "blend must be inertialize or crossfade, got 'fade'"},
        {BASE_HEAD BASE_STATES "transitions:\n  - from: walk\n    to: jump\n    when: !held\n", PP_ERR_PARSE, 13, 11,
         "must be quoted"},
        {BASE_HEAD "states:\n  walk: {logic: locomotion\n  ragdoll: {logic: ragdoll}\n", PP_ERR_PARSE, 5, 10, "YAML"},
        {"version: 2\ndefault: ragdoll\n" BASE_STATES, PP_ERR_VERSION, 1, 10, "version 2"},
        {BASE_HEAD BASE_STATES "  walk:\n    logic: clip\n", PP_ERR_SCHEMA, 10, 3, "duplicate key 'walk'"},
        {BASE_HEAD "states:\n  ragdoll:\n    logic: ragdol\n", PP_ERR_SCHEMA, 5, 12, "did you mean 'ragdoll'"},
        {BASE_HEAD "states:\n  ragdoll: {logic: ragdoll}\n  wave: {logic: clip}\n", PP_ERR_SCHEMA, 5, 3,
         "missing required key 'states.wave.params.clip'"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: walk, to: jump, when: touch, crossfade: \"0.1\"}\n",
         PP_ERR_SCHEMA, 11, 52, "remove the quotes"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: walk, to: jump, when: touch, crossfade: -1}\n", PP_ERR_SCHEMA,
         11, 52, "out of range"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: walk, to: jump, when: touch, priority: 1.5}\n", PP_ERR_SCHEMA,
         11, 51, "must be an integer"},
        {BASE_HEAD "constants: {held: 1}\n" BASE_STATES, PP_ERR_SCHEMA, 3, 13, "name of a context variable"},
        {BASE_HEAD BASE_STATES "---\nversion: 1\n", PP_ERR_PARSE, 11, 1, "second YAML document"},
        {"", PP_ERR_SCHEMA, 1, 1, "empty"},
        {"- 1\n- 2\n", PP_ERR_SCHEMA, 1, 1, "must be a map"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: [], to: jump, when: touch}\n", PP_ERR_SCHEMA, 11, 12,
         "empty list"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: walk, to: any, when: touch}\n", PP_ERR_SCHEMA, 11, 22,
         "only allowed in 'from'"},
        {BASE_HEAD BASE_STATES "transitions:\n  - {from: walk, to: jump}\n", PP_ERR_SCHEMA, 11, 5,
         "missing required key 'transitions[0].when'"},
        {BASE_HEAD "states:\n  any: {logic: ragdoll}\n", PP_ERR_SCHEMA, 4, 3, "reserved"},
        {BASE_HEAD "states:\n  ragdoll: {logic: ragdoll, params: {settle_time: fast}}\n", PP_ERR_SCHEMA, 4, 51,
         "must be a number"},
        {BASE_HEAD "states:\n  ragdoll: {logic: ragdoll, params: {hang_from_grab: yes}}\n", PP_ERR_SCHEMA, 4, 54,
         "true or false"},
        {"version: 1\ndefault: ragdol\n" BASE_STATES, PP_ERR_NOT_FOUND, 2, 10, "did you mean 'ragdoll'"},
        {BASE_HEAD "initial: wlk\n" BASE_STATES, PP_ERR_NOT_FOUND, 3, 10, "did you mean 'walk'"},
        {BASE_HEAD "states: {}\n", PP_ERR_SCHEMA, 3, 9, "states is empty"},
        {"version: 1\ndefault: ragdoll\nstates:\n  \"bad name\": {logic: ragdoll}\n", PP_ERR_SCHEMA, 4, 3,
         "not a valid name"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const bad_text *c = &cases[i];
        pp_sm_def *def = (pp_sm_def *)&def;
        pp_diag diag = {0};
        pp_result r = pp_sm_def_load_memory(c->text, strlen(c->text), "bad.yaml", NULL, &def, &diag);
        PP_CHECK_MSG(r == c->code, "case %zu: %s, expected %s: %s", i, pp_result_name(r), pp_result_name(c->code),
                     diag.message);
        PP_CHECK(def == NULL);
        PP_CHECK_MSG(diag.line == c->line && diag.col == c->col, "case %zu: at %d:%d, expected %d:%d: %s", i, diag.line,
                     diag.col, c->line, c->col, diag.message);
        PP_CHECK_MSG(strstr(diag.message, c->needle) != NULL, "case %zu: '%s' lacks '%s'", i, diag.message, c->needle);
        char prefix[64];
        snprintf(prefix, sizeof prefix, "bad.yaml:%d:%d: error: ", c->line, c->col);
        PP_CHECK_MSG(strncmp(diag.message, prefix, strlen(prefix)) == 0, "case %zu: '%s' lacks prefix '%s'", i,
                     diag.message, prefix);
        if (def) pp_sm_def_destroy(def);
    }
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK(pp_sm_def_load_file("/nonexistent/x.sm.yaml", NULL, &def, &diag) == PP_ERR_IO);
    PP_CHECK(strstr(diag.message, "/nonexistent/x.sm.yaml") != NULL);
}

/* issue 17: the findings (tests/fuzz/corpus/sm/) and generated texts up to the size limit
 * are refused at the offending place, in linear time (they took 5 s to past 15 minutes). */
static pp_result load_big(const char *text, size_t n, pp_diag *diag) {
    pp_sm_def *def = NULL;
    memset(diag, 0, sizeof *diag);
    pp_result r = pp_sm_def_load_memory(text, n, "big.yaml", NULL, &def, diag);
    if (def) pp_sm_def_destroy(def);
    return r;
}

static void test_fuzz_findings(void) {
    static const struct { const char *file; pp_result code; int line, col; const char *says; } cases[] = {
        {"sm_stride_match_0.5.sm.yaml", PP_ERR_SCHEMA, 39, 21, "stride_match = 0.5: 0 (off) or a value in [1, 8]"},
        {"sm_deep_flow_40000.sm.yaml", PP_ERR_LIMIT, 4, 77, "nesting deeper than 64 levels"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char path[512];
        snprintf(path, sizeof path, "%s/tests/fuzz/corpus/sm/%s", PP_SOURCE_DIR, cases[i].file);
        pp_sm_def *def = NULL;
        pp_diag d = {0};
        pp_result r = pp_sm_def_load_file(path, NULL, &def, &d);
        PP_CHECK_MSG(r == cases[i].code, "%s: %s (%s)", cases[i].file, pp_result_name(r), d.message);
        PP_CHECK_MSG(d.line == cases[i].line && d.col == cases[i].col, "%s: at %d:%d (%s)", cases[i].file, d.line,
                     d.col, d.message);
        PP_CHECK_MSG(strstr(d.message, cases[i].says) != NULL, "%s", d.message);
        if (def) pp_sm_def_destroy(def);
    }
    const size_t cap = PP_SM_MAX_TEXT;
    char *t = (char *)malloc(cap + 1);
    PP_CHECK(t != NULL);
    if (!t) return;
    pp_diag d;
    /* 1 MiB of nested flow sequences (500k levels ran past 15 minutes) */
    size_t n = (size_t)snprintf(t, cap, BASE_HEAD BASE_STATES "description: ");
    memset(t + n, '[', cap - n);
    PP_CHECK_EQ_INT(load_big(t, cap, &d), PP_ERR_LIMIT);
    PP_CHECK_MSG(strstr(d.message, "nesting deeper than 64") != NULL && d.line == 10, "%s", d.message);
    /* 85,000 constants (the quadratic duplicate check took 103 s before the count limit) */
    n = (size_t)snprintf(t, cap, BASE_HEAD BASE_STATES "constants:\n");
    for (int i = 0; i < 85000 && n + 32 < cap; ++i) n += (size_t)snprintf(t + n, cap - n, "  c%d: 1\n", i);
    PP_CHECK_EQ_INT(load_big(t, n, &d), PP_ERR_LIMIT);
    PP_CHECK_MSG(strstr(d.message, "a mapping with more than 4096 keys") != NULL && d.line == 4107, "%s", d.message);
    /* within the entry limit: the machine's own count limit, and a duplicate found at the end */
    n = (size_t)snprintf(t, cap, BASE_HEAD BASE_STATES "constants:\n");
    for (int i = 0; i < 4000; ++i) n += (size_t)snprintf(t + n, cap - n, "  c%d: 1\n", i);
    n += (size_t)snprintf(t + n, cap - n, "  c17: 2\n");
    PP_CHECK_EQ_INT(load_big(t, n, &d), PP_ERR_SCHEMA);
    PP_CHECK_MSG(strstr(d.message, "duplicate key 'c17' in constants (first at line 28)") != NULL && d.line == 4011,
                 "%s", d.message);
    /* numbers beyond float range, at their own line:col */
    n = (size_t)snprintf(t, cap, BASE_HEAD BASE_STATES
                         "transitions:\n  - {from: walk, to: jump, when: touch, crossfade: 1e39}\n");
    PP_CHECK_EQ_INT(load_big(t, n, &d), PP_ERR_SCHEMA);
    PP_CHECK_MSG(d.line == 11 && d.col == 52 && strstr(d.message, "out of range for a 32-bit float"), "%s", d.message);
    n = (size_t)snprintf(t, cap, BASE_HEAD BASE_STATES
                         "transitions:\n  - {from: walk, to: jump, when: \"touch && stick_speed < 1e39\"}\n");
    PP_CHECK_EQ_INT(load_big(t, n, &d), PP_ERR_PARSE);
    PP_CHECK_MSG(d.line == 11 && d.col == 58 && strstr(d.message, "number '1e39' is out of range for a 32-bit float"),
                 "%s", d.message);
    free(t);
}

/* The schema test's cases (tools/run.cmake writes them): the loader agrees with the
 * schema on every one. Skips when that fragment was not configured. */
static void test_schema_cases_agree(void) {
    static const char *const bad[] = {
        "unknown_top_key", "missing_default", "wrong_version", "unknown_logic", "param_of_other_logic",
        "clip_without_clip", "quoted_number", "negative_crossfade", "fractional_priority", "to_any",
        "missing_when", "numeric_when", "unknown_transition_key", "constant_named_like_var", "state_named_any",
    };
    char path[512];
    snprintf(path, sizeof path, "%s/test-tmp/sm-schema/minimal_ok.sm.yaml", PP_BINARY_DIR);
    FILE *f = fopen(path, "rb");
    if (!f) {
        printf("(schema cases absent: tools/run.cmake not configured)\n");
        return;
    }
    fclose(f);
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK_MSG(pp_sm_def_load_file(path, NULL, &def, &diag) == PP_OK, "%s", diag.message);
    pp_sm_def_destroy(def);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        snprintf(path, sizeof path, "%s/test-tmp/sm-schema/%s.sm.yaml", PP_BINARY_DIR, bad[i]);
        def = NULL;
        pp_result r = pp_sm_def_load_file(path, NULL, &def, &diag);
        PP_CHECK_MSG(r != PP_OK && r != PP_ERR_IO && def == NULL, "%s: %s", bad[i], pp_result_name(r));
        PP_CHECK_MSG(diag.line > 0, "%s: no position in '%s'", bad[i], diag.message);
    }
}

/* ---- warnings ----------------------------------------------------------------------- */

typedef struct warn_log { int count, unreachable, never; int line[8], col[8]; } warn_log;
static void log_warning(void *user, pp_sm_warning id, const pp_diag *w) {
    warn_log *l = (warn_log *)user;
    if (l->count < 8) l->line[l->count] = w->line, l->col[l->count] = w->col;
    ++l->count;
    if (id == PP_SM_WARN_UNREACHABLE) ++l->unreachable;
    if (id == PP_SM_WARN_NEVER_FIRES) ++l->never;
    PP_CHECK(strstr(w->message, ": warning: ") != NULL);
}

static void test_warnings(void) {
    static const char text[] =
        "version: 1\n"
        "default: rag\n"
        "states:\n"
        "  walk: {logic: locomotion}\n"
        "  rag: {logic: ragdoll}\n"
        "  lost: {logic: clip, params: {clip: wave}}\n"      /* line 6: nothing leads here */
        "  hidden: {logic: clip, params: {clip: wave}}\n"    /* line 7: only via a dead transition */
        "transitions:\n"
        "  - {from: walk, to: hidden, when: false}\n"         /* line 9: never fires */
        "  - {from: rag, to: walk, when: true, priority: 1}\n"
        "  - {from: rag, to: hidden, when: touch, priority: 2}\n"  /* line 11: shadowed by 'true' */
        "  - {from: lost, to: walk, when: touch}\n";
    warn_log log = {0};
    pp_sm_desc desc = {0};
    desc.on_warning = log_warning;
    desc.user = &log;
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK_MSG(pp_sm_def_load_memory(text, sizeof text - 1, "w.yaml", &desc, &def, &diag) == PP_OK, "%s", diag.message);
    if (!def) return;
    PP_CHECK_EQ_INT(log.never, 2);
    PP_CHECK_EQ_INT(log.unreachable, 2);
    PP_CHECK_EQ_INT(pp_sm_def_warning_count(def), 4);
    PP_CHECK(log.line[0] == 9 && log.col[0] == 36);
    PP_CHECK(log.line[1] == 11 && log.col[1] == 35);
    PP_CHECK(log.line[2] == 6 && log.col[2] == 3);
    PP_CHECK(log.line[3] == 7 && log.col[3] == 3);
    pp_sm_def_destroy(def);
}

/* ---- memory ----------------------------------------------------------------------- */

static void test_allocations(void) {
    counter c = {0, 0, 0};
    pp_sm_desc desc = {0};
    desc.allocator.alloc = count_alloc;
    desc.allocator.free = count_free;
    desc.allocator.user = &c;
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    PP_CHECK(pp_sm_def_load_file(puppet_path(), &desc, &def, &diag) == PP_OK);
    if (!def) return;
    PP_CHECK_EQ_INT(c.allocs - c.frees, 1);  /* the def is one block; scratch was returned */
    const long after_load = c.allocs;
    pp_sm_instance sm;
    pp_sm_instance_init(&sm, def);
    pp_sm_step st;
    uint32_t changes = 0;
    for (int i = 0; i < 20000; ++i) {
        clear_inputs(&sm);
        sm.vars[PP_SM_VAR_HELD] = (float)((i / 50) % 2);
        sm.vars[PP_SM_VAR_VERTICAL_VELOCITY] = (i % 97) < 3 ? 2.0f : 0.0f;
        sm.vars[PP_SM_VAR_GROUND_DISTANCE] = (i % 211) < 20 ? 0.5f : 0.0f;
        sm.vars[PP_SM_VAR_JUMP_LANDED] = (i % 13) == 0 ? 1.0f : 0.0f;
        sm.vars[PP_SM_VAR_RAGDOLL_SETTLED] = sm.vars[PP_SM_VAR_FACING_UP] = (i % 7) == 0 ? 1.0f : 0.0f;
        sm.vars[PP_SM_VAR_CLIP_FINISHED] = (i % 11) == 0 ? 1.0f : 0.0f;
        pp_sm_update(&sm, 1.0f / 60.0f, &st);
        changes += st.changed;
    }
    PP_CHECK(changes > 100);  /* the loop really moved through the machine */
    PP_CHECK_EQ_INT(c.allocs, after_load);
    pp_sm_def_destroy(def);
    PP_CHECK_EQ_INT(c.allocs, c.frees);
    /* Every allocation failing in turn: a clean PP_ERR_OUT_OF_MEMORY, nothing leaked. */
    for (long n = 1; n <= after_load; ++n) {
        counter f = {0, 0, n};
        desc.allocator.user = &f;
        def = NULL;
        pp_result r = pp_sm_def_load_file(puppet_path(), &desc, &def, &diag);
        PP_CHECK_MSG(r == PP_ERR_OUT_OF_MEMORY, "failing allocation %ld: %s", n, pp_result_name(r));
        PP_CHECK(def == NULL);
        PP_CHECK_EQ_INT(f.allocs, f.frees);
    }
}

/* Mutated copies of the real file: every load ends in PP_OK or a positioned error. */
static void test_mutations(void) {
    FILE *f = fopen(puppet_path(), "rb");
    PP_CHECK(f != NULL);
    if (!f) return;
    static char orig[65536], buf[65536];
    size_t n = fread(orig, 1, sizeof orig, f);
    fclose(f);
    uint32_t s = 7u;
    int ok = 0, failed = 0;
    for (int i = 0; i < 600; ++i) {
        memcpy(buf, orig, n);
        size_t len = n;
        int edits = 1 + i % 4;
        for (int e = 0; e < edits; ++e) {
            s = s * 1664525u + 1013904223u;
            size_t at = (s >> 8) % len;
            s = s * 1664525u + 1013904223u;
            switch ((s >> 8) % 4) {
            case 0: buf[at] = (char)(s >> 16); break;                       /* any byte */
            case 1: buf[at] = " :-[]{}!&*|>\"'#\n\t0"[(s >> 16) % 19]; break;  /* YAML-significant */
            case 2: len = at + 1; break;                                      /* truncate */
            default: memmove(buf + at, buf + at + 1, len - at - 1), --len; break;
            }
        }
        pp_sm_def *def = NULL;
        pp_diag diag = {0};
        pp_result r = pp_sm_def_load_memory(buf, len, "m.yaml", NULL, &def, &diag);
        if (r == PP_OK) {
            ++ok;
            PP_CHECK(def != NULL);
            pp_sm_instance sm;
            pp_sm_instance_init(&sm, def);
            for (int k = 0; k < 10; ++k) pp_sm_update(&sm, 0.016f, NULL);
            pp_sm_def_destroy(def);
        } else {
            ++failed;
            PP_CHECK(def == NULL);
            PP_CHECK_MSG(diag.code == r && diag.message[0] != '\0', "mutation %d: %s without message", i, pp_result_name(r));
        }
    }
    PP_CHECK(failed > 100);
    printf("mutations: %d loaded, %d rejected\n", ok, failed);
}

/* Informational only (tests do not judge wall-clock time): ns per update. */
static void test_update_cost(void) {
    pp_sm_def *def = NULL;
    pp_diag diag = {0};
    if (pp_sm_def_load_file(puppet_path(), NULL, &def, &diag) != PP_OK) return;
    enum { N = 64, STEPS = 4000 };
    static pp_sm_instance sms[N];
    for (int i = 0; i < N; ++i) {
        pp_sm_instance_init(&sms[i], def);
        clear_inputs(&sms[i]);
        sms[i].vars[PP_SM_VAR_HELD] = 1.0f;
        sms[i].vars[PP_SM_VAR_STICK_SPEED] = 1.0f + 0.01f * (float)i;
    }
    struct timespec t0, t1;
    timespec_get(&t0, TIME_UTC);
    uint32_t changed = 0;
    pp_sm_step st;
    for (int k = 0; k < STEPS; ++k)
        for (int i = 0; i < N; ++i) {
            pp_sm_update(&sms[i], 1.0f / 60.0f, &st);
            changed += st.changed;
        }
    timespec_get(&t1, TIME_UTC);
    double ns = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / (N * STEPS);
    printf("pp_sm_update (puppet machine, locomotion, 3 candidate conditions all false): %.1f ns per update (%u changes)\n", ns,
           changed);
    PP_CHECK(changed == 0);
    pp_sm_def_destroy(def);
}


/* Where each param is written (hosts position their binding errors there) and the file
 * name the loader was given; a defaulted param answers the state's position. */
static void test_param_positions(void) {
    pp_diag d = {0};
    const char *text = "version: 1\ndefault: rag\nstates:\n  loco:\n    logic: locomotion\n    params:\n"
                       "      turn_rate: 4\n      stride_match: 2\n  rag: {logic: ragdoll}\n";
    pp_sm_def *def = NULL;
    PP_CHECK_EQ_INT(pp_sm_def_load_memory(text, strlen(text), "pos.sm.yaml", NULL, &def, &d), PP_OK);
    if (!def) return;
    PP_CHECK(strcmp(pp_sm_def_file(def), "pos.sm.yaml") == 0);
    int line = -1, col = -1;
    PP_CHECK(pp_sm_def_param_position(def, 0, "stride_match", &line, &col));
    PP_CHECK_EQ_INT(line, 8);
    PP_CHECK_EQ_INT(col, 21);
    PP_CHECK(pp_sm_def_param_position(def, 0, "turn_rate", &line, &col));
    PP_CHECK_EQ_INT(line, 7);
    PP_CHECK_EQ_INT(col, 18);
    PP_CHECK(!pp_sm_def_param_position(def, 0, "blendspace", &line, &col));   /* defaulted: the state */
    PP_CHECK_EQ_INT(line, 4);
    PP_CHECK_EQ_INT(col, 3);
    PP_CHECK(!pp_sm_def_param_position(def, 0, "settle_time", &line, &col));  /* not a locomotion param */
    line = -7;
    PP_CHECK(!pp_sm_def_param_position(def, 9, "turn_rate", &line, &col));    /* bad index: untouched */
    PP_CHECK_EQ_INT(line, -7);
    pp_sm_def_destroy(def);
    /* stride_match: 0 (off) or [1, 8]: the loader's check, positioned at the value */
    const char *bad = "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion, params: {stride_match: 0.5}}\n"
                      "  rag: {logic: ragdoll}\n";
    PP_CHECK_EQ_INT(pp_sm_def_load_memory(bad, strlen(bad), "s.sm.yaml", NULL, &def, &d), PP_ERR_SCHEMA);
    PP_CHECK_EQ_INT(d.line, 4);
    PP_CHECK_EQ_INT(d.col, 52);
    const char *off = "version: 1\ndefault: rag\nstates:\n  loco: {logic: locomotion, params: {stride_match: 0}}\n"
                      "  rag: {logic: ragdoll}\n";
    PP_CHECK_EQ_INT(pp_sm_def_load_memory(off, strlen(off), "s.sm.yaml", NULL, &def, &d), PP_OK);
    pp_sm_def_destroy(def);
}

/* The world's logics (issue 14): pick_up and carry load with their defaults, their params
 * are checked like the others' (range, unknown key, another logic's key) at file:line:col. */
static void test_world_logics(void) {
    const char *ok = "version: 1\ndefault: rag\nstates:\n  pick: {logic: pick_up}\n"
                     "  carry: {logic: carry, params: {stride_match: 1.5, throw_speed: 2}}\n  rag: {logic: ragdoll}\n";
    pp_sm_def *def = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_sm_def_load_memory(ok, strlen(ok), "w.sm.yaml", NULL, &def, &d) == PP_OK, "%s", d.message);
    if (!def) return;
    const pp_sm_state_info *pick = pp_sm_def_state(def, 0), *carry = pp_sm_def_state(def, 1);
    PP_CHECK(pick->logic == PP_SM_LOGIC_PICK_UP && carry->logic == PP_SM_LOGIC_CARRY);
    PP_CHECK(strcmp(pick->params.pick_up.pose.clip, "idle_crouched") == 0 && pick->params.pick_up.pose.loop);
    PP_CHECK(pick->params.pick_up.reach_time == 0.6f && pick->params.pick_up.grasp_tolerance == 0.01f);
    PP_CHECK(strcmp(carry->params.carry.locomotion.blendspace, "locomotion") == 0);
    PP_CHECK(carry->params.carry.locomotion.stride_match == 1.5f && carry->params.carry.throw_speed == 2.0f);
    PP_CHECK(strcmp(pp_sm_logic_name(PP_SM_LOGIC_PICK_UP), "pick_up") == 0);
    PP_CHECK(strcmp(pp_sm_logic_name(PP_SM_LOGIC_CARRY), "carry") == 0);
    pp_sm_def_destroy(def);
    static const struct { const char *text; int line, col; const char *msg; } bad[] = {
        {"version: 1\ndefault: rag\nstates:\n  pick: {logic: pick_up, params: {reach_time: 0}}\n  rag: {logic: ragdoll}\n",
         4, 47, "reach_time"},
        {"version: 1\ndefault: rag\nstates:\n  carry: {logic: carry, params: {throw_speed: -1}}\n  rag: {logic: ragdoll}\n",
         4, 47, "throw_speed"},
        {"version: 1\ndefault: rag\nstates:\n  pick: {logic: pick_up, params: {blend_in: 1}}\n  rag: {logic: ragdoll}\n",
         4, 35, "blend_in"},
        {"version: 1\ndefault: rag\nstates:\n  pick: {logic: pickup}\n  rag: {logic: ragdoll}\n", 4, 17,
         "did you mean 'pick_up'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        memset(&d, 0, sizeof d);
        def = NULL;
        PP_CHECK_EQ_INT(pp_sm_def_load_memory(bad[i].text, strlen(bad[i].text), "w.sm.yaml", NULL, &def, &d),
                        PP_ERR_SCHEMA);
        PP_CHECK_MSG(d.line == bad[i].line && d.col == bad[i].col && strstr(d.message, bad[i].msg),
                     "case %zu: %d:%d %s", i, d.line, d.col, d.message);
        pp_sm_def_destroy(def);
    }
}

int main(void) {
    PP_RUN(test_world_logics);
    PP_RUN(test_puppet_machine);
    PP_RUN(test_dot);
    PP_RUN(test_scenarios);
    PP_RUN(test_priorities);
    PP_RUN(test_requests_and_default);
    PP_RUN(test_extra_vars);
    PP_RUN(test_hot_reload);
    PP_RUN(test_errors);
    PP_RUN(test_fuzz_findings);
    PP_RUN(test_schema_cases_agree);
    PP_RUN(test_warnings);
    PP_RUN(test_param_positions);
    PP_RUN(test_allocations);
    PP_RUN(test_mutations);
    PP_RUN(test_update_cost);
    return pp_test_finish();
}
