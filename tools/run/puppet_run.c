/* puppet-run: replays a phone trace through a runtime character, headless.
 *
 *   puppet-run PACK --sm SM.yaml --trace TRACE [--out FRAMES.jsonl] [--metrics]
 *              [--metrics-json PATH] [--dt SECONDS] [--bench N] [--quiet] [--motion]
 *              [--scene SCENE.yaml [--character NAME] [--snowman-pack P] [--snowman-sm SM]] [--scale S]
 *   puppet-run --check PACK --sm SM.yaml [--dot GRAPH.dot]
 *
 * --check validates a machine against a pack without a trace: every loader warning
 * (unreachable state, a transition that never fires) and every binding error (an unknown
 * clip or blend space, positioned file:line:col at the param), then the graph (--dot).
 *
 * Fixed timestep (default 1/60 s): step k is at trace start + k * dt, the trace is
 * interpolated there (pp_trace_sample_at), so the output depends only on the inputs:
 * bitwise identical on rerun. Frames (JSON lines, one per step): time, state, blend
 * parameters p, u and u', speed factor, root transform, world joint positions.
 * --metrics replays the same trace three times (lookup, baseline, thresholds) and prints
 * foot skate and speed tracking error side by side; --metrics-json writes them.
 * --scene puts the character in a world (runtime/world/pp_scene.h): it starts where the
 * scene places it (its first character, or --character NAME), the stick stops at the
 * scene's floor and boxes, and each frame carries the machine's world variables
 * ("world": object_distance, object_bearing, object_height, object_size, object_kind,
 * holding, box_contact). Each replay starts from a fresh world.
 * --bench N updates N characters on the trace and prints microseconds per character
 * update by stage. --motion prints the output's continuity (pp_motion.h: joint and root
 * speed and acceleration, the body's turn rate, against the clips' own, per state change
 * and over all frames); --motion-limit bounds them. Output files are written atomically:
 * a failed run leaves none.
 * Exit codes: 0 ok, 1 bad input (message on stderr), 2 bad usage, 3 metrics asked for and
 * nothing measured (the character never held, never on the ground: the table says n/a and why),
 * 4 a --motion-limit exceeded (a pop or a spin).
 */
#define _POSIX_C_SOURCE 200809L
#include "pp_character.h"
#include "pp_motion.h"
#include "pp_pack_write.h"
#include "pp_snowmen.h"
#include "pp_trace.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct strbuf { char *p; size_t len, cap; bool oom; } strbuf;

static void sb_printf(strbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sb_printf(strbuf *b, const char *fmt, ...) {
    if (b->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = b->cap - b->len;
        int k = vsnprintf(b->p ? b->p + b->len : NULL, room, fmt, ap);
        va_end(ap);
        if (k < 0) { b->oom = true; return; }
        if ((size_t)k < room) { b->len += (size_t)k; return; }
        size_t ncap = b->cap ? b->cap * 2 : 1u << 16;
        while (ncap - b->len <= (size_t)k) ncap *= 2;
        char *n = (char *)realloc(b->p, ncap);
        if (!n) { b->oom = true; return; }
        b->p = n;
        b->cap = ncap;
    }
}

/* Shortest round-trip-safe float text, deterministic. */
static void sb_float(strbuf *b, float v) {
    if (!isfinite(v)) { sb_printf(b, "null"); return; }
    sb_printf(b, "%.6g", (double)v);
}

static double clock_now(void *user) {
    (void)user;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void usage(FILE *f) {
    fprintf(f,
            "usage: puppet-run PACK --sm SM.yaml --trace TRACE [--out FRAMES.jsonl] [--metrics]\n"
            "                  [--metrics-json PATH] [--mapping NAME] [--dt SECONDS] [--bench N] [--quiet]\n"
            "                  [--motion] [--motion-limit accel=R,turn=R,speed=R] [--p-smoothing SECONDS]\n"
            "                  [--scene SCENE.yaml [--character NAME] [--snowman-pack PACK] [--snowman-sm SM]]\n"
            "                  [--scale S]\n"
            "       puppet-run --check PACK --sm SM.yaml [--dot GRAPH.dot]\n"
            "       puppet-run --help | --version\n"
            "Replays a phone trace (schemas/trace.md) through a character of PACK driven by the\n"
            "state machine SM.yaml, at a fixed timestep. The loader's warnings go to stderr.\n"
            "  --check              no trace: check SM.yaml against PACK, print every warning and\n"
            "                       every binding error (file:line:col), exit 1 on errors\n"
            "  --dot PATH           with --check: the machine as a Graphviz graph; written atomically\n"
            "  --out PATH           frames as JSON lines (time, state, p, u, u', speed factor,\n"
            "                       root transform, joint positions); written atomically\n"
            "  --metrics            foot skate and speed error for lookup, baseline, thresholds\n"
            "  --metrics-json PATH  the same as JSON {lookup, baseline, thresholds}\n"
            "  --mapping NAME       the u -> p map whose frames --out writes: lookup (default),\n"
            "                       baseline or thresholds\n"
            "  --dt SECONDS         fixed timestep (default 1/60)\n"
            "  --bench N            time N characters on the trace, per stage\n"
            "  --quiet              no summary on stdout\n"
            "  --motion             continuity of the output against the clips' own: joint speed\n"
            "                       (character frame), joint and root acceleration, body turn rate,\n"
            "                       per state change and over all frames\n"
            "  --motion-limit L     exit 4 when a figure exceeds its ratio to the clips' own, e.g.\n"
            "                       accel=3,turn=4,speed=6 (ragdoll frames are not bounded)\n"
            "  --p-smoothing S      low-pass the blend parameters over S seconds (0..10)\n"
            "  --scene PATH         a scene (floor, boxes, objects): placement, stick contacts, world\n"
            "                       variables in the frames\n"
            "  --character NAME     which of the scene's characters (default: its first)\n"
            "  --snowman-pack PATH  with a scene that has a snowman key: its pack instead of the scene's\n"
            "  --snowman-sm PATH    ... and its state machine. A stack of balls the scene's snowman key\n"
            "                       accepts comes alive (runtime/character/pp_snowmen.h); the touch drives\n"
            "                       the character the phone points at first at the touch down; frames\n"
            "                       gain \"snowmen\" (state, root, fitted joints, balls), the summary the\n"
            "                       time from the first ball moved to the living snowman, its skate and\n"
            "                       (--motion) its continuity against its clips' own at its size\n"
            "  --scale S            the character scaled by S against its pack (pp_character_desc.scale,\n"
            "                       0.05..20; e.g. a snowman of bottom radius r on the 0.35 m pack: r / 0.35)\n"
            "  --help, --version    this text; the version\n"
            "Delivered speed is signed along the requested direction (a backwards walk is a\n"
            "negative speed). A figure with no samples reads n/a with the reason.\n"
            "exit codes: 0 ok, 1 bad input (--check: errors found), 2 usage error, 3 --metrics asked and\n"
            "nothing was measured, 4 a --motion-limit exceeded\n"
            "examples: puppet-run puppet.pack --sm puppet.sm.yaml --trace jump_valid.trace --motion\n"
            "          puppet-run --check puppet.pack --sm puppet.sm.yaml --dot puppet.dot\n");
}

/* The scene (--scene) and the character's placement in it. */
static pp_scene *g_scene;
static int32_t g_scene_character = -1;
static const pp_world *g_world_out;   /* the replay's world: its objects go in each frame */
/* The scene's snowman (its snowman key, or --snowman-pack / --snowman-sm): stacks of balls
 * come alive (runtime/character/pp_snowmen.h); their frames go in each frame. */
static pp_pack *g_snow_pack;
static pp_sm_def *g_snow_sm;
static pp_character_def *g_snow_def;
static pp_snowmen g_snow;
static pp_character_frame g_snow_frames[PP_SNOWMEN_MAX];
static bool g_snow_updated[PP_SNOWMEN_MAX];
static pp_motion_check *g_snow_motion;   /* the first snowman's continuity (--motion) */

static void write_vec3(strbuf *b, pp_vec3 v) {
    sb_printf(b, "[");
    sb_float(b, v.x); sb_printf(b, ","); sb_float(b, v.y); sb_printf(b, ","); sb_float(b, v.z);
    sb_printf(b, "]");
}

/* "snowmen": each living snowman's state, root, scale, fitted joints and balls. */
static void write_snowmen(strbuf *b) {
    sb_printf(b, ",\"snowmen\":[");
    for (uint32_t k = 0; k < g_snow.count; ++k) {
        const pp_snowman_alive *a = &g_snow.alive[k];
        const pp_character_frame *f = &g_snow_frames[k];
        sb_printf(b, "%s{\"slot\":%u,\"born\":%.6f,\"scale\":", k ? "," : "", a->slot, a->born);
        sb_float(b, a->placement.scale);
        if (!g_snow_updated[k]) {   /* born this frame: not updated yet */
            sb_printf(b, ",\"state\":null}");
            continue;
        }
        sb_printf(b, ",\"state\":\"%s\",\"held\":%s,\"p\":[", f->state_name, f->held ? "true" : "false");
        for (uint32_t i = 0; i < f->p_dim; ++i) { if (i) sb_printf(b, ","); sb_float(b, f->p[i]); }
        sb_printf(b, "],\"requested_speed\":");
        sb_float(b, f->requested_speed);
        sb_printf(b, ",\"delivered_speed\":");
        if (f->has_delivered_speed) sb_float(b, f->delivered_speed); else sb_printf(b, "null");
        sb_printf(b, ",\"root\":{\"position\":");
        write_vec3(b, f->root_position);
        sb_printf(b, ",\"rotation\":[");
        sb_float(b, f->root_rotation.x); sb_printf(b, ","); sb_float(b, f->root_rotation.y); sb_printf(b, ",");
        sb_float(b, f->root_rotation.z); sb_printf(b, ","); sb_float(b, f->root_rotation.w);
        sb_printf(b, "]},\"contacts\":[");
        for (uint32_t q = 0; q < f->foot_count; ++q) sb_printf(b, "%s%d", q ? "," : "", f->foot_contact[q] ? 1 : 0);
        sb_printf(b, "],\"feet\":[");
        for (uint32_t q = 0; q < f->foot_count; ++q) { if (q) sb_printf(b, ","); write_vec3(b, f->foot_world_final[q]); }
        sb_printf(b, "],\"joints\":[");
        for (uint32_t j = 0; j < a->joint_count; ++j) { if (j) sb_printf(b, ","); write_vec3(b, pp_mat4_translation(&a->world[j])); }
        sb_printf(b, "],\"balls\":[");
        for (uint32_t i = 0; i < a->object_count; ++i) {
            if (i) sb_printf(b, ",");
            write_vec3(b, a->centres[i]);
        }
        sb_printf(b, "]}");
    }
    sb_printf(b, "]");
}

static void write_frame(strbuf *b, const pp_character_frame *f, const float *world_vars_or_null) {
    sb_printf(b, "{\"t\":%.6f,\"state\":\"%s\",\"held\":%s,\"fade\":", f->time, f->state_name, f->held ? "true" : "false");
    sb_float(b, f->fade);
    sb_printf(b, ",\"p\":[");
    for (uint32_t i = 0; i < f->p_dim; ++i) { if (i) sb_printf(b, ","); sb_float(b, f->p[i]); }
    sb_printf(b, "],\"u\":[");
    sb_float(b, f->u[0]); sb_printf(b, ","); sb_float(b, f->u[1]);
    sb_printf(b, "],\"u_proj\":[");
    sb_float(b, f->u_projected[0]); sb_printf(b, ","); sb_float(b, f->u_projected[1]);
    sb_printf(b, "],\"inside\":%s,\"speed_factor\":", f->inside || f->p_dim == 0 ? "true" : "false");
    sb_float(b, f->speed_factor);
    sb_printf(b, ",\"requested_speed\":");
    sb_float(b, f->requested_speed);
    sb_printf(b, ",\"delivered_speed\":");
    if (f->has_delivered_speed) sb_float(b, f->delivered_speed); else sb_printf(b, "null");
    sb_printf(b, ",\"delivered_velocity\":");
    if (f->has_delivered_speed) {
        sb_printf(b, "[");
        sb_float(b, f->delivered_velocity.x); sb_printf(b, ","); sb_float(b, f->delivered_velocity.z);
        sb_printf(b, "]");
    } else {
        sb_printf(b, "null");
    }
    sb_printf(b, ",\"jump_fault\":\"%s\",\"root\":{\"position\":[", pp_jump_fault_name(f->jump_fault));
    sb_float(b, f->root_position.x); sb_printf(b, ","); sb_float(b, f->root_position.y); sb_printf(b, ",");
    sb_float(b, f->root_position.z);
    sb_printf(b, "],\"rotation\":[");
    sb_float(b, f->root_rotation.x); sb_printf(b, ","); sb_float(b, f->root_rotation.y); sb_printf(b, ",");
    sb_float(b, f->root_rotation.z); sb_printf(b, ","); sb_float(b, f->root_rotation.w);
    sb_printf(b, "]},\"contacts\":[");
    for (uint32_t k = 0; k < f->foot_count; ++k) sb_printf(b, "%s%d", k ? "," : "", f->foot_contact[k] ? 1 : 0);
    sb_printf(b, "],\"joints\":[");
    for (uint32_t j = 0; j < f->joint_count; ++j) {
        pp_vec3 p = pp_mat4_translation(&f->world[j]);
        sb_printf(b, "%s[", j ? "," : "");
        sb_float(b, p.x); sb_printf(b, ","); sb_float(b, p.y); sb_printf(b, ","); sb_float(b, p.z);
        sb_printf(b, "]");
    }
    sb_printf(b, "]");
    if (world_vars_or_null) {
        const float *v = world_vars_or_null;
        sb_printf(b, ",\"world\":{\"object_distance\":");
        sb_float(b, v[PP_SM_VAR_OBJECT_DISTANCE]);
        sb_printf(b, ",\"object_bearing\":");
        sb_float(b, v[PP_SM_VAR_OBJECT_BEARING]);
        sb_printf(b, ",\"object_height\":");
        sb_float(b, v[PP_SM_VAR_OBJECT_HEIGHT]);
        sb_printf(b, ",\"object_size\":");
        sb_float(b, v[PP_SM_VAR_OBJECT_SIZE]);
        const char *kind = pp_object_kind_name((pp_object_kind)(int)v[PP_SM_VAR_OBJECT_KIND]);
        sb_printf(b, ",\"object_kind\":\"%s\",\"holding\":%s,\"box_contact\":%s}", kind ? kind : "none",
                  v[PP_SM_VAR_HOLDING] != 0.0f ? "true" : "false", v[PP_SM_VAR_BOX_CONTACT] != 0.0f ? "true" : "false");
    }
    if (world_vars_or_null && g_world_out) {
        /* the objects: [x, y, z, radius, held_by (-1 free), rests_on (-1 floor or box)] */
        sb_printf(b, ",\"objects\":[");
        for (uint32_t i = 0; i < g_world_out->object_count; ++i) {
            const pp_world_object *o = &g_world_out->objects[i];
            sb_printf(b, "%s[", i ? "," : "");
            sb_float(b, o->position.x); sb_printf(b, ","); sb_float(b, o->position.y); sb_printf(b, ",");
            sb_float(b, o->position.z); sb_printf(b, ","); sb_float(b, o->radius);
            sb_printf(b, ",%d,%d]", (int)o->held_by, (int)o->rests_on);
        }
        sb_printf(b, "]");
    }
    if (g_snow_def && world_vars_or_null) write_snowmen(b);
    sb_printf(b, "}\n");
}

typedef struct run_result {
    pp_metrics_summary metrics;
    uint32_t state_changes;
    char states[512];        /* the state sequence, "locomotion>jump>..." */
    char world[1024];        /* with --scene: the objects at the end, the stacks */
    uint64_t frames, held_frames, loco_frames, contact_frames, moving_frames;
    /* the scene's snowman: the first living one */
    char snow_states[256];
    double first_ball_time;  /* the first snowball held, rolled or thrown; -1 never */
    double alive_time;       /* the first snowman came alive; -1 never */
    float snow_scale;
    uint32_t snow_count;
    /* every snowman: its birth, scale and state sequence */
    double born[PP_SNOWMEN_MAX];
    float scales[PP_SNOWMEN_MAX];
    char states_of[PP_SNOWMEN_MAX][128];
    pp_metrics_summary snow_metrics;
    uint64_t snow_held_frames;
} run_result;

/* Why a figure has no samples (NULL when it has some): what a reader needs to trust an
 * empty table, instead of a 0.00 that looks like a perfect score. */
static const char *skate_na(const run_result *r) {
    /* a character nobody holds stands still: its planted feet measure nothing */
    if (!r->held_frames) return "never held: the trace never grabs the character (is the phone pointing at it?)";
    if (r->metrics.skate_samples) return NULL;
    if (!r->loco_frames) return "never in locomotion";
    if (!r->contact_frames) return "no foot on the ground in locomotion";
    return "no foot stayed on the ground two frames in a row";
}
static const char *speed_na(const run_result *r) {
    if (r->metrics.speed_samples) return NULL;
    if (!r->held_frames) return "never held: the trace never grabs the character (is the phone pointing at it?)";
    if (!r->moving_frames) return "never moved faster than 0.1 m/s in locomotion";
    return "no stance foot while moving";
}

static float g_p_smoothing = 0.0f;
static float g_scale = 0.0f;   /* --scale (0 = 1) */

static pp_result replay(const pp_character_def *def, const pp_trace *trace, double dt, pp_mapping mapping,
                        strbuf *frames_or_null, pp_motion_check *motion_or_null, run_result *out, pp_diag *diag) {
    memset(out, 0, sizeof *out);
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.mapping = mapping;
    cd.p_smoothing = g_p_smoothing;
    cd.scale = g_scale;
    static pp_world world;
    const uint32_t slot = g_scene_character >= 0 ? (uint32_t)g_scene_character : 0;
    if (g_scene) {
        pp_world_init(&world, g_scene);
        pp_world_fill_stick_desc(&world, &cd.stick);
        cd.world = &world;
        cd.world_slot = slot;
        if (g_scene_character >= 0) {
            cd.position = g_scene->characters[g_scene_character].position;
            cd.yaw = g_scene->characters[g_scene_character].yaw;
        }
    }
    g_world_out = g_scene ? &world : NULL;
    pp_character *ch = NULL;
    pp_result r = pp_character_create(def, &cd, &ch, diag);
    if (r != PP_OK) return r;
    pp_metrics m;
    pp_metrics_init(&m, NULL);
    const double t0 = pp_trace_start(trace);
    uint32_t step_count = 0;
    r = pp_trace_step_count(trace, dt, &step_count, diag);
    const uint64_t steps = step_count;
    size_t slen = 0;
    pp_world_grab grab = {-1, {0, 0, 0}, {0, 0, 0, 1}, false};
    bool touch_prev = false;
    out->first_ball_time = -1.0;
    out->alive_time = -1.0;
    pp_metrics snow_m;
    pp_metrics_init(&snow_m, NULL);
    size_t snow_slen = 0;
    const bool snow = g_snow_def != NULL && g_scene != NULL;
    if (snow && r == PP_OK) {
        pp_snowmen_desc sd;
        memset(&sd, 0, sizeof sd);
        sd.def = g_snow_def;
        sd.character = cd;   /* the stick's floor and boxes, the mapping */
        sd.character.scale = 0.0f;
        sd.first_slot = g_scene->character_count > slot + 1 ? g_scene->character_count : slot + 1;
        sd.objects = g_scene->snowman.objects;
        sd.wake = g_scene->snowman.wake;
        r = pp_snowmen_init(&g_snow, &sd, &world, diag);
    }
    int32_t driven = -1;   /* the world slot the touch drives (-1: every character's stick decides) */
    for (uint64_t k = 0; k < steps && r == PP_OK; ++k) {
        pp_phone_sample s;
        pp_trace_sample_at(trace, t0 + (double)k * dt, &s);
        /* focus at the touch down: the character the phone points at first takes the touch */
        if (snow && s.touch && !touch_prev) driven = pp_snowmen_focus(&world, &s, pp_v3(0, 0, -1), 20.0f);
        if (!s.touch) driven = -1;
        pp_phone_sample sp = s;
        if (driven >= 0 && driven != (int32_t)slot) sp.touch = false;
        pp_character_frame f;
        r = pp_character_update(ch, &sp, (float)dt, &f, NULL, diag);
        if (r != PP_OK) break;
        bool stick_held = pp_character_stick(ch)->held;
        for (uint32_t q = 0; snow && q < g_snow.count && r == PP_OK; ++q) {
            pp_snowman_alive *a = &g_snow.alive[q];
            pp_phone_sample sq = s;
            if (driven >= 0 && driven != (int32_t)a->slot) sq.touch = false;
            r = pp_character_update(a->character, &sq, (float)dt, &g_snow_frames[q], NULL, diag);
            if (r != PP_OK) break;
            if (pp_snowmen_follow(&g_snow, q, &g_snow_frames[q]) != PP_OK) {
                r = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "snowman %u: its pose does not fit", q);
                break;
            }
            const pp_character_frame *g = &g_snow_frames[q];
            stick_held = stick_held || pp_character_stick(a->character)->held;
            if (!g_snow_updated[q] || g->state_changed) {
                char *st = out->states_of[q];
                const size_t used = strlen(st);
                snprintf(st + used, sizeof out->states_of[q] - used, "%s%s", used ? ">" : "", g->state_name);
            }
            if (q == 0) {
                if (!g_snow_updated[0] || g->state_changed) {
                    int n = snprintf(out->snow_states + snow_slen, sizeof out->snow_states - snow_slen, "%s%s",
                                     snow_slen ? ">" : "", g->state_name);
                    if (n > 0 && (size_t)n < sizeof out->snow_states - snow_slen) snow_slen += (size_t)n;
                } else {
                    pp_metrics_add(&snow_m, g, (float)dt);
                }
                if (g_snow_motion) pp_motion_check_add(g_snow_motion, g, (float)dt);
                out->snow_held_frames += g->held;
            }
            g_snow_updated[q] = true;
        }
        if (r != PP_OK) break;
        if (g_scene) {
            /* the phone's own grab: a touch down no character's stick took grabs the
             * object the phone points at; it follows the phone until the touch up */
            if (s.touch && !touch_prev && !stick_held)
                (void)pp_world_grab_begin(&world, s.position, s.orientation, pp_v3(0, 0, -1), 20.0f, &grab);
            if (s.touch && grab.object >= 0) pp_world_grab_move(&world, &grab, s.position, s.orientation);
            if (!s.touch && grab.object >= 0) pp_world_grab_end(&world, &grab);
            touch_prev = s.touch;
        }
        if (k == 0 || f.state_changed) {
            int n = snprintf(out->states + slen, sizeof out->states - slen, "%s%s", k ? ">" : "", f.state_name);
            if (n > 0 && (size_t)n < sizeof out->states - slen) slen += (size_t)n;
            if (k) out->state_changes++;
        }
        if (k > 0) pp_metrics_add(&m, &f, (float)dt);
        if (motion_or_null) pp_motion_check_add(motion_or_null, &f, (float)dt);
        out->frames++;
        out->held_frames += f.held;
        out->loco_frames += f.p_dim > 0;
        for (uint32_t q = 0; q < f.foot_count && q < PP_CHARACTER_MAX_FEET; ++q)
            if (f.foot_contact[q]) { out->contact_frames++; break; }
        out->moving_frames += f.p_dim > 0 && f.requested_speed >= 0.1f;
        if (g_scene) {
            const pp_aabb bounds = pp_character_bounds(ch);
            pp_world_set_character_bounds(&world, slot, &bounds);
            pp_world_step(&world, (float)dt);   /* thrown objects fly, unsupported ones fall */
            if (out->first_ball_time < 0.0)
                for (uint32_t i = 0; i < world.object_count; ++i) {
                    const pp_world_object *o = &world.objects[i];
                    if (o->kind == PP_OBJECT_SNOWBALL && (o->held_by >= 0 || o->flying || o->rolled > 0.0f))
                        out->first_ball_time = s.time - t0;
                }
            if (snow) {
                int32_t born = -1;
                pp_diag sd = {0};
                r = pp_snowmen_watch(&g_snow, (float)dt, s.time - t0, s.position, &born, &sd);
                if (r != PP_OK) { if (diag) *diag = sd; break; }
                if (born >= 0) {
                    g_snow_updated[born] = false;
                    out->born[born] = s.time - t0;
                    out->scales[born] = g_snow.alive[born].placement.scale;
                    if (born == 0) {
                        out->alive_time = s.time - t0;
                        out->snow_scale = g_snow.alive[0].placement.scale;
                    }
                }
                out->snow_count = g_snow.count;
            }
        }
        if (frames_or_null) write_frame(frames_or_null, &f, g_scene ? pp_character_sm(ch)->vars : NULL);
    }
    if (r == PP_OK) r = pp_metrics_finish(&m, &out->metrics);
    if (r == PP_OK && snow) r = pp_metrics_finish(&snow_m, &out->snow_metrics);
    pp_metrics_free(&snow_m);
    if (snow) {
        pp_snowmen_free(&g_snow);
        memset(g_snow_updated, 0, sizeof g_snow_updated);
    }
    if (g_scene) {
        /* where the objects ended, and the stacks (a snowman: 2 or 3 balls and a head) */
        size_t wl = 0;
        int n = snprintf(out->world, sizeof out->world, "world:");
        wl = n > 0 ? (size_t)n : 0;
        for (uint32_t i = 0; i < world.object_count && wl < sizeof out->world; ++i) {
            const pp_world_object *o = &world.objects[i];
            n = snprintf(out->world + wl, sizeof out->world - wl, " %s (%.3f, %.3f, %.3f) r %.3f%s%s;",
                         i < g_scene->object_count ? g_scene->objects[i].name : "object",
                         (double)o->position.x, (double)o->position.y, (double)o->position.z, (double)o->radius,
                         o->held_by == PP_WORLD_BODY ? " a snowman's body" : o->held_by >= 0 ? " held" : "",
                         o->rests_on >= 0 ? " stacked" : "");
            if (n > 0) wl += (size_t)n;
        }
        pp_world_stack stacks[4];
        uint32_t sc = 0;
        pp_world_find_stacks(&world, stacks, 4, &sc);
        for (uint32_t k = 0; k < sc && k < 4 && wl < sizeof out->world; ++k) {
            n = snprintf(out->world + wl, sizeof out->world - wl, " stack of %u (%u balls%s)%s at (%.3f, %.3f), %.3f m high;",
                         stacks[k].count, stacks[k].ball_count, stacks[k].has_head ? " + head" : "",
                         stacks[k].snowman ? ": a snowman" : "", (double)stacks[k].base.x, (double)stacks[k].base.z,
                         (double)stacks[k].height);
            if (n > 0) wl += (size_t)n;
        }
    }
    g_world_out = NULL;
    pp_metrics_free(&m);
    pp_character_destroy(ch);
    return r;
}

static void json_metrics(strbuf *b, const char *name, const run_result *r, bool last) {
    const pp_metrics_summary *s = &r->metrics;
    const char *sk = skate_na(r), *sp = speed_na(r);
    if (sk || sp) {
        /* figures without samples are null, with the reason */
        sb_printf(b, "  \"%s\": {", name);
        if (sk) sb_printf(b, "\"foot_skate_mean_cm_s\": null, \"foot_skate_p95_cm_s\": null, \"skating_ratio\": null, "
                          "\"stance_skate_mean_cm_s\": null, \"stance_skate_p95_cm_s\": null, \"stance_skating_ratio\": null, "
                          "\"final_skate_mean_cm_s\": null, \"final_skate_p95_cm_s\": null, \"skate_na\": \"%s\", ", sk);
        else sb_printf(b, "\"foot_skate_mean_cm_s\": %.4f, \"foot_skate_p95_cm_s\": %.4f, \"skating_ratio\": %.4f, "
                       "\"stance_skate_mean_cm_s\": %.4f, \"stance_skate_p95_cm_s\": %.4f, \"stance_skating_ratio\": %.4f, "
                       "\"final_skate_mean_cm_s\": %.4f, \"final_skate_p95_cm_s\": %.4f, ",
                       s->foot_skate_mean_cm_s, s->foot_skate_p95_cm_s, s->skating_ratio, s->stance_skate_mean_cm_s,
                       s->stance_skate_p95_cm_s, s->stance_skating_ratio, s->final_skate_mean_cm_s, s->final_skate_p95_cm_s);
        if (sp) sb_printf(b, "\"speed_error_mean_pct\": null, \"speed_error_p95_pct\": null, \"speed_error_inside_pct\": null, "
                          "\"speed_error_outside_pct\": null, \"speed_na\": \"%s\", ", sp);
        else sb_printf(b, "\"speed_error_mean_pct\": %.4f, \"speed_error_p95_pct\": %.4f, \"speed_error_inside_pct\": %.4f, "
                       "\"speed_error_outside_pct\": %.4f, ", s->speed_error_mean_pct, s->speed_error_p95_pct,
                       s->speed_error_inside_pct, s->speed_error_outside_pct);
        sb_printf(b, "\"skate_samples\": %llu, \"speed_samples\": %llu}%s\n", (unsigned long long)s->skate_samples,
                  (unsigned long long)s->speed_samples, last ? "" : ",");
        return;
    }
    sb_printf(b,
              "  \"%s\": {\"foot_skate_mean_cm_s\": %.4f, \"foot_skate_p95_cm_s\": %.4f, \"skating_ratio\": %.4f, "
              "\"speed_error_mean_pct\": %.4f, \"speed_error_p95_pct\": %.4f, \"speed_error_inside_pct\": %.4f, "
              "\"speed_error_outside_pct\": %.4f, \"stance_skate_mean_cm_s\": %.4f, \"stance_skate_p95_cm_s\": %.4f, "
              "\"stance_skating_ratio\": %.4f, \"final_skate_mean_cm_s\": %.4f, \"final_skate_p95_cm_s\": %.4f, "
              "\"skate_samples\": %llu, \"speed_samples\": %llu}%s\n",
              name, s->foot_skate_mean_cm_s, s->foot_skate_p95_cm_s, s->skating_ratio, s->speed_error_mean_pct,
              s->speed_error_p95_pct, s->speed_error_inside_pct, s->speed_error_outside_pct, s->stance_skate_mean_cm_s,
              s->stance_skate_p95_cm_s, s->stance_skating_ratio, s->final_skate_mean_cm_s, s->final_skate_p95_cm_s,
              (unsigned long long)s->skate_samples, (unsigned long long)s->speed_samples, last ? "" : ",");
}

static int bench(const pp_character_def *def, const pp_trace *trace, double dt, uint32_t count) {
    pp_character **chs = (pp_character **)calloc(count, sizeof *chs);
    if (!chs) return 1;
    pp_diag d = {0};
    for (uint32_t i = 0; i < count; ++i) {
        pp_character_desc cd;
        memset(&cd, 0, sizeof cd);
        if (pp_character_create(def, &cd, &chs[i], &d) != PP_OK) {
            fprintf(stderr, "puppet-run: %s\n", d.message);
            for (uint32_t k = 0; k < i; ++k) pp_character_destroy(chs[k]);
            free(chs);
            return 1;
        }
    }
    pp_character_profile prof;
    memset(&prof, 0, sizeof prof);
    prof.now = clock_now;
    const double t0 = pp_trace_start(trace);
    uint32_t step_count = 0;
    if (pp_trace_step_count(trace, dt, &step_count, &d) != PP_OK) {
        fprintf(stderr, "puppet-run: %s\n", d.message);
        for (uint32_t i = 0; i < count; ++i) pp_character_destroy(chs[i]);
        free(chs);
        return 1;
    }
    const uint64_t steps = step_count;
    /* small counts replay the trace several times (fresh characters each time, not
     * timed) so that every figure averages at least ~200k updates */
    uint64_t per_rep = steps * count, reps = per_rep >= 200000 ? 1 : (200000 + per_rep - 1) / per_rep;
    double wall = 0.0, plain = 0.0;
    uint64_t loco = 0;
    for (int profiled = 1; profiled >= 0; --profiled)
        for (uint64_t rep = 0; rep < reps; ++rep) {
            for (uint32_t i = 0; i < count; ++i) {
                pp_character_destroy(chs[i]);
                chs[i] = NULL;
                pp_character_create(def, NULL, &chs[i], NULL);
            }
            double w0 = clock_now(NULL);
            for (uint64_t k = 0; k < steps; ++k) {
                pp_phone_sample s;
                pp_trace_sample_at(trace, t0 + (double)k * dt, &s);
                for (uint32_t i = 0; i < count; ++i) {
                    if (!chs[i]) continue;
                    if (profiled) {
                        pp_character_frame f;
                        pp_character_update(chs[i], &s, (float)dt, &f, &prof, NULL);
                        loco += f.p_dim > 0;
                    } else {
                        pp_character_update(chs[i], &s, (float)dt, NULL, NULL, NULL);
                    }
                }
            }
            if (profiled) wall += clock_now(NULL) - w0;
            else plain += clock_now(NULL) - w0;
        }
    const double n = (double)prof.updates;
    const uint32_t joints = pp_character_def_skeleton(def)->joint_count;
    printf("bench: %u character(s), %llu steps x %llu replays, %u joints, %.0f%% of updates in locomotion\n", count,
           (unsigned long long)steps, (unsigned long long)reps, joints, n > 0 ? 100.0 * (double)loco / n : 0.0);
    printf("  %-16s %12s %12s\n", "stage", "us/update", "ns/joint");
    double sum = 0.0;
    for (int s = 0; s < PP_STAGE_COUNT_; ++s) {
        double us = prof.seconds[s] / n * 1e6;
        sum += us;
        printf("  %-16s %12.3f %12.1f\n", pp_character_stage_name((pp_character_stage)s), us, us * 1e3 / joints);
    }
    printf("  %-16s %12.3f %12.1f   (sum of stages, profiled)\n", "total", sum, sum * 1e3 / joints);
    printf("  %-16s %12.3f %12.1f   (wall, profiled)\n", "wall", wall / n * 1e6, wall / n * 1e9 / joints);
    printf("  %-16s %12.3f %12.1f   (wall, no profiling clock reads)\n", "unprofiled", plain / n * 1e6,
           plain / n * 1e9 / joints);
    for (uint32_t i = 0; i < count; ++i) pp_character_destroy(chs[i]);
    free(chs);
    return 0;
}

static const char *joint_name(const pp_pack *pack, uint32_t j) {
    if (j == PP_MOTION_ROOT) return "root";
    const pp_skeleton *sk = pp_pack_skeleton(pack);
    return j < sk->joint_count && sk->joint_names && sk->joint_names[j] ? sk->joint_names[j] : "?";
}

static const char *state_name(const pp_character_def *def, uint32_t s) {
    const pp_sm_state_info *st = pp_sm_def_state(pp_character_def_sm(def), s);
    return st ? st->name : "?";
}

/* Bounds on the motion figures as multiples of the clips' own: joint and root
 * acceleration, the body joint's turn rate, joint speed in the character's frame. 0 =
 * unbounded. */
typedef struct motion_limits { double accel, turn, speed; } motion_limits;

static bool parse_motion_limits(const char *text, motion_limits *out) {
    motion_limits l = *out;
    const char *p = text;
    while (*p) {
        const char *eq = strchr(p, '=');
        if (!eq) return false;
        char *e;
        double v = strtod(eq + 1, &e);
        if (e == eq + 1 || (*e && *e != ',') || !(v > 0.0 && v <= 1000.0)) return false;
        const size_t n = (size_t)(eq - p);
        if (n == 5 && !strncmp(p, "accel", 5)) l.accel = v;
        else if (n == 4 && !strncmp(p, "turn", 4)) l.turn = v;
        else if (n == 5 && !strncmp(p, "speed", 5)) l.speed = v;
        else return false;
        p = *e ? e + 1 : e;
    }
    if (!(l.accel > 0.0 || l.turn > 0.0 || l.speed > 0.0)) return false;
    *out = l;
    return true;
}

/* Prints the motion table (out NULL: nothing) and returns how many rows exceed a limit
 * (animated frames and changes into animated states; ragdoll frames are physics and
 * only reported). */
static int motion_print(FILE *out, const pp_pack *pack, const pp_character_def *def, const pp_motion_reference *ref,
                        const pp_motion_summary *s, const motion_limits *limit) {
    const double ra = ref->joint_accel > 0.0f ? (double)ref->joint_accel : 1.0;
    const double rv = ref->joint_speed > 0.0f ? (double)ref->joint_speed : 1.0;
    const double rt = ref->body_turn > 0.0f ? (double)ref->body_turn : 1.0;
    int over = 0;
    if (out) {
        const pp_clip *sc = ref->speed_clip >= 0 ? pp_pack_clip(pack, (uint32_t)ref->speed_clip) : NULL;
        const pp_clip *ac = ref->accel_clip >= 0 ? pp_pack_clip(pack, (uint32_t)ref->accel_clip) : NULL;
        const pp_clip *tc = ref->turn_clip >= 0 ? pp_pack_clip(pack, (uint32_t)ref->turn_clip) : NULL;
        fprintf(out, "  motion: the clips' own joint speed %.2f m/s (%s, %s), acceleration %.1f m/s^2 (%s, %s), %s turn "
                     "%.2f rad/s (%s)\n",
               (double)ref->joint_speed, sc ? sc->name : "-", joint_name(pack, ref->speed_joint),
               (double)ref->joint_accel, ac ? ac->name : "-", joint_name(pack, ref->accel_joint),
               joint_name(pack, ref->body_joint), (double)ref->body_turn, tc ? tc->name : "-");
        fprintf(out, "  %-28s %9s %7s %11s %7s %9s %11s %9s %7s  %s\n", "", "joint spd", "", "joint acc", "", "root spd",
                "root acc", "body turn", "", "worst accel at");
        fprintf(out, "  %-28s %9s %7s %11s %7s %9s %11s %9s %7s\n", "", "m/s", "x clips", "m/s^2", "x clips", "m/s", "m/s^2",
                "rad/s", "x clips");
    }
    for (uint32_t i = 0; i < 2u + (s->change_count < PP_MOTION_MAX_CHANGES ? s->change_count : PP_MOTION_MAX_CHANGES); ++i) {
        const pp_motion_peaks *p;
        char label[64];
        bool bounded;
        if (i == 0) { p = &s->animated; snprintf(label, sizeof label, "animated frames"); bounded = true; }
        else if (i == 1) { p = &s->ragdoll; snprintf(label, sizeof label, "ragdoll frames"); bounded = false; }
        else {
            const pp_motion_change *c = &s->changes[i - 2];
            p = &c->peaks;
            snprintf(label, sizeof label, "%.20s>%.20s %.2fs", state_name(def, c->from), state_name(def, c->to), c->time);
            const pp_sm_state_info *st = pp_sm_def_state(pp_character_def_sm(def), c->to);
            bounded = !(st && st->logic == PP_SM_LOGIC_RAGDOLL);
        }
        if (!p->frames) continue;
        const bool bad_accel = limit->accel > 0.0 && ((double)p->accel.value > limit->accel * ra ||
                                                      (double)p->root_accel.value > limit->accel * ra);
        const bool bad_turn = limit->turn > 0.0 && (double)p->body_turn.value > limit->turn * rt;
        const bool bad_speed = limit->speed > 0.0 && (double)p->speed.value > limit->speed * rv;
        const bool bad = bounded && (bad_accel || bad_turn || bad_speed);
        over += bad;
        if (out)
            fprintf(out, "  %-28s %9.2f %7.2f %11.1f %7.2f %9.2f %11.1f %9.2f %7.2f  %.3fs %s %s; turn %.3fs %s%s\n", label,
                    (double)p->speed.value, (double)p->speed.value / rv, (double)p->accel.value,
                    (double)p->accel.value / ra, (double)p->root_speed.value, (double)p->root_accel.value,
                    (double)p->body_turn.value, (double)p->body_turn.value / rt, p->accel.time,
                    state_name(def, p->accel.state), joint_name(pack, p->accel.joint), p->body_turn.time,
                    state_name(def, p->body_turn.state), bad ? "  OVER" : "");
    }
    return over;
}

/* Loader warnings and binding errors, printed as they come ("file:l:c: warning: ..."). */
typedef struct report { uint32_t warnings, errors; bool quiet; } report;

static void on_sm_warning(void *user, pp_sm_warning id, const pp_diag *w) {
    (void)id;
    report *r = (report *)user;
    r->warnings++;
    if (!r->quiet) fprintf(stderr, "%s\n", w->message);
}

static void on_bind_error(void *user, const pp_diag *e) {
    report *r = (report *)user;
    r->errors++;
    fprintf(stderr, "%s\n", e->message);
}

/* --check: the machine against the pack, no trace. Every loader warning and every
 * binding error; the graph with --dot when there are no errors. */
static int check(const char *pack_path, const char *sm_path, const char *dot_path) {
    pp_diag d = {0};
    pp_pack *pack = NULL;
    pp_sm_def *sm = NULL;
    pp_character_def *def = NULL;
    char *dot = NULL;
    int rc = 1;
    report rep = {0, 0, false};
    pp_sm_desc smd;
    memset(&smd, 0, sizeof smd);
    smd.on_warning = on_sm_warning;
    smd.user = &rep;
    if (pp_pack_load_file(pack_path, NULL, &pack, &d) != PP_OK) { fprintf(stderr, "%s\n", d.message); goto done; }
    if (pp_sm_def_load_file(sm_path, &smd, &sm, &d) != PP_OK) {
        /* the loader stops at its first error: nothing after it can be trusted */
        fprintf(stderr, "%s\n", d.message);
        rep.errors++;
        goto summary;
    }
    pp_character_def_desc dd;
    memset(&dd, 0, sizeof dd);
    dd.pack_name = pack_path;
    dd.on_bind_error = on_bind_error;
    dd.user = &rep;
    if (pp_character_def_create(pack, sm, &dd, &def, &d) != PP_OK) {
        if (rep.errors == 0) { fprintf(stderr, "%s\n", d.message); rep.errors++; }
        goto summary;
    }
    if (pp_character_def_warning(def)[0]) {
        fprintf(stderr, "%s: warning: %s\n", pack_path, pp_character_def_warning(def));
        rep.warnings++;
    }
    if (dot_path) {
        size_t len = 0;
        char probe[1];
        pp_sm_def_write_dot(sm, probe, sizeof probe, &len);
        dot = (char *)malloc(len + 1);
        if (!dot || pp_sm_def_write_dot(sm, dot, len + 1, NULL) != PP_OK) {
            fprintf(stderr, "puppet-run: out of memory writing the graph\n");
            goto done;
        }
        if (pp_file_write_atomic(dot_path, dot, len, &d) != PP_OK) { fprintf(stderr, "puppet-run: %s\n", d.message); goto done; }
    }
summary:
    printf("%s against %s: %u error(s), %u warning(s)", sm_path, pack_path, rep.errors, rep.warnings);
    if (sm) printf("; %u states, %u transitions", pp_sm_def_state_count(sm), pp_sm_def_transition_count(sm));
    if (dot_path && rep.errors == 0 && dot) printf("; graph written to %s", dot_path);
    printf("\n");
    rc = rep.errors ? 1 : 0;
done:
    free(dot);
    pp_character_def_destroy(def);
    pp_sm_def_destroy(sm);
    pp_pack_destroy(pack);
    return rc;
}

int main(int argc, char **argv) {
    const char *pack_path = NULL, *sm_path = NULL, *trace_path = NULL, *out_path = NULL, *mjson = NULL;
    bool metrics = false, quiet = false, motion_report = false, check_only = false;
    const char *dot_path = NULL;
    motion_limits limits = {0.0, 0.0, 0.0};
    const char *scene_path = NULL, *character_name = NULL, *snow_pack_path = NULL, *snow_sm_path = NULL;
    pp_mapping out_mapping = PP_MAPPING_LOOKUP;
    double dt = 1.0 / 60.0;
    long bench_n = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        bool has_next = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); return 0; }
        if (!strcmp(a, "--version")) { printf("puppet-run %s\n", PP_VERSION_STRING); return 0; }
        if (!strcmp(a, "--metrics")) metrics = true;
        else if (!strcmp(a, "--motion")) motion_report = true;
        else if (!strcmp(a, "--check")) check_only = true;
        else if (!strcmp(a, "--dot") && has_next) dot_path = argv[++i];
        else if (!strcmp(a, "--motion-limit") && has_next) {
            if (!parse_motion_limits(argv[++i], &limits)) {
                fprintf(stderr, "puppet-run: --motion-limit takes NAME=RATIO[,NAME=RATIO...] with NAME accel, turn or "
                                "speed and RATIO in (0, 1000], not '%s'\n", argv[i]);
                return 2;
            }
        }
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) quiet = true;
        else if (!strcmp(a, "--sm") && has_next) sm_path = argv[++i];
        else if (!strcmp(a, "--trace") && has_next) trace_path = argv[++i];
        else if (!strcmp(a, "--out") && has_next) out_path = argv[++i];
        else if (!strcmp(a, "--scene") && has_next) scene_path = argv[++i];
        else if (!strcmp(a, "--character") && has_next) character_name = argv[++i];
        else if (!strcmp(a, "--snowman-pack") && has_next) snow_pack_path = argv[++i];
        else if (!strcmp(a, "--snowman-sm") && has_next) snow_sm_path = argv[++i];
        else if (!strcmp(a, "--metrics-json") && has_next) mjson = argv[++i];
        else if (!strcmp(a, "--mapping") && has_next) {
            const char *name = argv[++i];
            int found = -1;
            for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
                if (!strcmp(name, pp_mapping_name((pp_mapping)m))) found = m;
            if (found < 0) {
                fprintf(stderr, "puppet-run: --mapping takes lookup, baseline or thresholds, not '%s'\n", name);
                return 2;
            }
            out_mapping = (pp_mapping)found;
        }
        else if (!strcmp(a, "--dt") && has_next) {
            char *e;
            dt = strtod(argv[++i], &e);
            if (*e || !(dt > 1e-5 && dt <= 0.5)) { fprintf(stderr, "puppet-run: --dt must be in (1e-5, 0.5]\n"); return 2; }
        } else if (!strcmp(a, "--p-smoothing") && has_next) {
            char *e;
            double v = strtod(argv[++i], &e);
            if (*e || !(v >= 0.0 && v <= 10.0)) { fprintf(stderr, "puppet-run: --p-smoothing takes 0..10 s\n"); return 2; }
            g_p_smoothing = (float)v;
        } else if (!strcmp(a, "--scale") && has_next) {
            char *e;
            double v = strtod(argv[++i], &e);
            if (*e || !(v >= PP_CHARACTER_MIN_SCALE && v <= PP_CHARACTER_MAX_SCALE)) {
                fprintf(stderr, "puppet-run: --scale takes %g..%g\n", (double)PP_CHARACTER_MIN_SCALE, (double)PP_CHARACTER_MAX_SCALE);
                return 2;
            }
            g_scale = (float)v;
        } else if (!strcmp(a, "--bench") && has_next) {
            char *e;
            bench_n = strtol(argv[++i], &e, 10);
            if (*e || bench_n < 1 || bench_n > 1000000) { fprintf(stderr, "puppet-run: --bench takes 1..1000000\n"); return 2; }
        } else if (a[0] == '-') {
            static const char *const valued[] = {"--sm", "--trace", "--out", "--metrics-json", "--mapping", "--dt",
                                                 "--p-smoothing", "--bench", "--motion-limit", "--dot", "--scale",
                                                 "--snowman-pack", "--snowman-sm"};
            bool needs = false;
            for (size_t k = 0; k < sizeof valued / sizeof valued[0]; ++k) needs = needs || !strcmp(a, valued[k]);
            if (needs) fprintf(stderr, "puppet-run: option '%s' needs a value (see puppet-run --help)\n", a);
            else fprintf(stderr, "puppet-run: unknown option '%s' (see puppet-run --help)\n", a);
            return 2;
        } else if (!pack_path) pack_path = a;
        else { fprintf(stderr, "puppet-run: unexpected argument '%s' (see puppet-run --help)\n", a); return 2; }
    }
    if (dot_path && !check_only) {
        fprintf(stderr, "puppet-run: --dot goes with --check (see puppet-run --help)\n");
        return 2;
    }
    if (check_only) {
        if (!pack_path || !sm_path || trace_path) {
            fprintf(stderr, "puppet-run: --check takes PACK and --sm, and no --trace (see puppet-run --help)\n");
            return 2;
        }
        return check(pack_path, sm_path, dot_path);
    }
    if (!pack_path || !sm_path || !trace_path) {
        fprintf(stderr, "puppet-run: PACK, --sm and --trace are required (see puppet-run --help)\n");
        usage(stderr);
        return 2;
    }
    pp_diag d = {0};
    pp_pack *pack = NULL;
    pp_sm_def *sm = NULL;
    pp_character_def *def = NULL;
    pp_trace trace = {0};
    int rc = 1;
    strbuf frames = {0}, js = {0};
    pp_motion_check motion, snow_motion;
    memset(&motion, 0, sizeof motion);
    memset(&snow_motion, 0, sizeof snow_motion);
    {
        /* outputs checked first: regular files or new ones, never one of the inputs */
        const char *ins[3] = {pack_path, sm_path, trace_path};
        if (out_path && pp_file_check_output(out_path, ins, 3, &d) != PP_OK) goto done;
        if (mjson && pp_file_check_output(mjson, ins, 3, &d) != PP_OK) goto done;
    }
    if (pp_pack_load_file(pack_path, NULL, &pack, &d) != PP_OK) goto done;
    report warn = {0, 0, quiet};
    pp_sm_desc smd;
    memset(&smd, 0, sizeof smd);
    smd.on_warning = on_sm_warning;   /* the loader's warnings: unreachable states, dead transitions */
    smd.user = &warn;
    if (pp_sm_def_load_file(sm_path, &smd, &sm, &d) != PP_OK) goto done;
    if (pp_trace_load_file(trace_path, NULL, &trace, &d) != PP_OK) goto done;
    if (character_name && !scene_path) {
        pp_diag_set(&d, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "--character needs --scene");
        goto done;
    }
    if (scene_path) {
        if (pp_scene_load_file(scene_path, NULL, &g_scene, &d) != PP_OK) goto done;
        if (character_name) {
            g_scene_character = pp_scene_find_character(g_scene, character_name);
            if (g_scene_character < 0) {
                pp_diag_set(&d, PP_ERR_NOT_FOUND, scene_path, 0, 0, "no character '%s' in the scene", character_name);
                goto done;
            }
        } else if (g_scene->character_count > 0) {
            g_scene_character = 0;
        }
    }
    if ((snow_pack_path || snow_sm_path) && !(g_scene && g_scene->snowman.present)) {
        pp_diag_set(&d, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "--snowman-pack and --snowman-sm need a --scene with a snowman key");
        goto done;
    }
    if (g_scene && g_scene->snowman.present) {
        /* the snowman the scene's stacks become: the scene's pack and machine unless overridden */
        char sp[PP_SCENE_PATH_MAX], ss[PP_SCENE_PATH_MAX];
        if (!snow_pack_path) {
            if (pp_scene_resolve_path(g_scene, g_scene->snowman.pack, sp, sizeof sp) != PP_OK) {
                pp_diag_set(&d, PP_ERR_LIMIT, scene_path, 0, 0, "snowman.pack: the path is too long");
                goto done;
            }
            snow_pack_path = sp;
        }
        if (!snow_sm_path) {
            if (pp_scene_resolve_path(g_scene, g_scene->snowman.state_machine, ss, sizeof ss) != PP_OK) {
                pp_diag_set(&d, PP_ERR_LIMIT, scene_path, 0, 0, "snowman.state_machine: the path is too long");
                goto done;
            }
            snow_sm_path = ss;
        }
        pp_sm_desc ssd;
        memset(&ssd, 0, sizeof ssd);
        ssd.on_warning = on_sm_warning;
        ssd.user = &warn;
        pp_character_def_desc sdd = {0};
        sdd.pack_name = snow_pack_path;
        if (pp_pack_load_file(snow_pack_path, NULL, &g_snow_pack, &d) != PP_OK ||
            pp_sm_def_load_file(snow_sm_path, &ssd, &g_snow_sm, &d) != PP_OK ||
            pp_character_def_create(g_snow_pack, g_snow_sm, &sdd, &g_snow_def, &d) != PP_OK)
            goto done;
    }
    pp_character_def_desc dd = {0};
    dd.pack_name = pack_path;
    if (pp_character_def_create(pack, sm, &dd, &def, &d) != PP_OK) goto done;
    if (pp_character_def_warning(def)[0] && !quiet) fprintf(stderr, "puppet-run: warning: %s\n", pp_character_def_warning(def));
    if (bench_n > 0) {
        rc = bench(def, &trace, dt, (uint32_t)bench_n);
        goto done;
    }
    run_result res[PP_MAPPING_COUNT_];
    const bool want_metrics = metrics || mjson;
    const bool want_motion = motion_report || limits.accel > 0.0 || limits.turn > 0.0 || limits.speed > 0.0;
    pp_motion_reference mref, snow_mref;
    if (want_motion && g_snow_def) {
        if (pp_motion_reference_of_pack(g_snow_pack, (float)dt, NULL, &snow_mref, &d) != PP_OK) goto done;
        if (pp_motion_check_init(&snow_motion, g_snow_def, NULL) != PP_OK) {
            pp_diag_set(&d, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
            goto done;
        }
    }
    if (want_motion) {
        if (pp_motion_reference_of_pack(pack, (float)dt, NULL, &mref, &d) != PP_OK) goto done;
        if (g_scale > 0.0f) {   /* the clips' own at the character's size (--scale): lengths scale, turns do not */
            mref.joint_speed *= g_scale;
            mref.joint_accel *= g_scale;
        }
        if (pp_motion_check_init(&motion, def, NULL) != PP_OK) {
            pp_diag_set(&d, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory");
            goto done;
        }
    }
    for (int m = 0; m < PP_MAPPING_COUNT_; ++m) {
        g_snow_motion = want_motion && m == 0 && g_snow_def ? &snow_motion : NULL;
        if ((m == 0 || want_metrics || m == (int)out_mapping) &&
            replay(def, &trace, dt, (pp_mapping)m, out_path && m == (int)out_mapping ? &frames : NULL,
                   want_motion && m == 0 ? &motion : NULL, &res[m], &d) != PP_OK)
            goto done;
    }
    g_snow_motion = NULL;
    if (frames.oom || js.oom) { pp_diag_set(&d, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory"); goto done; }
    if (mjson) {
        sb_printf(&js, "{\n");
        for (int m = 0; m < PP_MAPPING_COUNT_; ++m)
            json_metrics(&js, pp_mapping_name((pp_mapping)m), &res[m], m == PP_MAPPING_COUNT_ - 1);
        sb_printf(&js, "}\n");
        if (js.oom) { pp_diag_set(&d, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory"); goto done; }
    }
    /* every output is complete before any is written */
    if (out_path && pp_file_write_atomic(out_path, frames.p ? frames.p : "", frames.len, &d) != PP_OK) goto done;
    if (mjson && pp_file_write_atomic(mjson, js.p, js.len, &d) != PP_OK) goto done;
    if (!quiet) {
        printf("%s: %u samples, %.2f s, dt %.4f s; states: %s\n", trace_path, trace.sample_count,
               pp_trace_end(&trace) - pp_trace_start(&trace), dt, res[0].states);
        if (g_scene) printf("  %s\n", res[0].world);
        if (g_snow_def) {
            const run_result *q = &res[0];
            if (q->alive_time >= 0.0) {
                printf("  snowman: alive at %.3f s, %.3f s after the first ball was rolled or moved (at %.3f s); scale %.4f; "
                       "%u alive at the end; states: %s\n", q->alive_time,
                       q->first_ball_time >= 0.0 ? q->alive_time - q->first_ball_time : 0.0,
                       q->first_ball_time >= 0.0 ? q->first_ball_time : 0.0, (double)q->snow_scale, q->snow_count,
                       q->snow_states[0] ? q->snow_states : "-");
                for (uint32_t k = 1; k < q->snow_count && k < PP_SNOWMEN_MAX; ++k)
                    printf("  snowman %u: alive at %.3f s, scale %.4f; states: %s\n", k + 1, q->born[k],
                           (double)q->scales[k], q->states_of[k][0] ? q->states_of[k] : "-");
                const pp_metrics_summary *sm_ = &q->snow_metrics;
                if (q->snow_held_frames && sm_->skate_samples)
                    printf("  snowman: foot skate %.2f cm/s mean (p95 %.2f), after IK %.2f; speed error %s%.2f%% mean\n",
                           sm_->foot_skate_mean_cm_s, sm_->foot_skate_p95_cm_s, sm_->final_skate_mean_cm_s,
                           sm_->speed_samples ? "" : "n/a ", sm_->speed_samples ? sm_->speed_error_mean_pct : 0.0);
                else
                    printf("  snowman: foot skate n/a (%s)\n", q->snow_held_frames ? "no foot stayed on the ground" : "never held");
            } else {
                printf("  snowman: never came alive%s%s\n", g_snow.last_error.message[0] ? ": " : "",
                       g_snow.last_error.message);
            }
        }
        if (want_metrics) {
            printf("  %-11s %11s %10s %8s %12s %11s %10s %10s %10s\n", "mapping", "skate mean", "skate p95", "skating",
                   "stance mean", "stance p95", "speed err", "speed err", "after IK");
            printf("  %-11s %11s %10s %8s %12s %11s %10s %10s %10s\n", "", "cm/s", "cm/s", "ratio", "cm/s", "cm/s",
                   "mean %", "p95 %", "cm/s");
            for (int m = 0; m < PP_MAPPING_COUNT_; ++m) {
                const pp_metrics_summary *s = &res[m].metrics;
                char c[9][16];
                const bool nsk = skate_na(&res[m]) != NULL, nsp = speed_na(&res[m]) != NULL;
                const double v[9] = {s->foot_skate_mean_cm_s, s->foot_skate_p95_cm_s, s->skating_ratio,
                                     s->stance_skate_mean_cm_s, s->stance_skate_p95_cm_s, s->speed_error_mean_pct,
                                     s->speed_error_p95_pct, s->final_skate_mean_cm_s, 0.0};
                for (int q = 0; q < 8; ++q) {
                    const bool na = (q == 5 || q == 6) ? nsp : nsk;
                    if (na) snprintf(c[q], sizeof c[q], "n/a");
                    else snprintf(c[q], sizeof c[q], q == 2 ? "%.3f" : "%.2f", v[q]);
                }
                printf("  %-11s %11s %10s %8s %12s %11s %10s %10s %10s\n", pp_mapping_name((pp_mapping)m), c[0], c[1],
                       c[2], c[3], c[4], c[5], c[6], c[7]);
            }
            if (skate_na(&res[0])) printf("  foot skate n/a: %s\n", skate_na(&res[0]));
            if (speed_na(&res[0])) printf("  speed error n/a: %s\n", speed_na(&res[0]));
            double l = res[0].metrics.foot_skate_mean_cm_s;
            double ls = res[0].metrics.stance_skate_mean_cm_s;
            if (l > 0 && ls > 0 && !skate_na(&res[0]))
                printf("  mean skate relative to lookup: baseline %.1fx (stance %.1fx), thresholds %.1fx (stance %.1fx)\n",
                       res[1].metrics.foot_skate_mean_cm_s / l, res[1].metrics.stance_skate_mean_cm_s / ls,
                       res[2].metrics.foot_skate_mean_cm_s / l, res[2].metrics.stance_skate_mean_cm_s / ls);
        }
    }
    rc = 0;
    if (want_motion) {
        pp_motion_summary ms;
        pp_motion_check_finish(&motion, &ms);
        int over = motion_print(quiet ? NULL : stdout, pack, def, &mref, &ms, &limits);
        if (over) {
            fprintf(stderr, "puppet-run: motion: %d figure(s) over the limits (accel %gx, turn %gx, speed %gx the "
                            "clips' own; 0 = unbounded): a pop or a spin (the rows marked OVER in --motion)\n",
                    over, limits.accel, limits.turn, limits.speed);
            rc = 4;
        }
        if (g_snow_def && res[0].alive_time >= 0.0) {
            pp_motion_summary sms;
            pp_motion_check_finish(&snow_motion, &sms);
            /* the clips' own at the first snowman's size: lengths scale, turns do not */
            snow_mref.joint_speed *= res[0].snow_scale;
            snow_mref.joint_accel *= res[0].snow_scale;
            if (!quiet) printf("  snowman (scale %.4f):\n", (double)res[0].snow_scale);
            const int sover = motion_print(quiet ? NULL : stdout, g_snow_pack, g_snow_def, &snow_mref, &sms, &limits);
            if (sover) {
                fprintf(stderr, "puppet-run: motion: the snowman has %d figure(s) over the limits (accel %gx, turn %gx, "
                                "speed %gx its clips' own at its size)\n", sover, limits.accel, limits.turn, limits.speed);
                rc = 4;
            }
        }
    }
    if (rc == 0 && want_metrics && skate_na(&res[0]) && speed_na(&res[0])) {
        /* metrics asked for and nothing measured: a table of n/a is not a result */
        fprintf(stderr, "puppet-run: metrics: nothing was measured (foot skate: %s; speed error: %s)\n",
                skate_na(&res[0]), speed_na(&res[0]));
        rc = 3;
    }
done:
    pp_motion_check_free(&motion);
    pp_motion_check_free(&snow_motion);
    if (rc != 0 && rc != 4 && d.message[0]) fprintf(stderr, "puppet-run: %s\n", d.message);
    free(frames.p);
    free(js.p);
    pp_trace_free(&trace);
    pp_scene_destroy(g_scene);
    pp_character_def_destroy(g_snow_def);
    pp_sm_def_destroy(g_snow_sm);
    pp_pack_destroy(g_snow_pack);
    pp_character_def_destroy(def);
    pp_sm_def_destroy(sm);
    pp_pack_destroy(pack);
    return rc;
}
