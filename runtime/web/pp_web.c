/* pp_web.c: the page's API over the runtime (see pp_web.h). */
#include "pp_web.h"

#include "pp_character.h"
#include "pp_mesh.h"
#include "pp_pack.h"
#include "pp_pose.h"
#include "pp_sm.h"
#include "pp_trace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(PP_WEB_HAVE_DRACO)
#include "pp_draco.h"
#endif

#define SHADOW_MAX 8

struct pp_web {
    pp_allocator alloc;
    void *pack_bytes;            /* owned copy the pack borrows */
    pp_pack *pack;
    pp_sm_def *sm;
    pp_character_def *def;
    pp_character *ch;
    pp_trace trace;
    bool has_trace;
    /* the last frame, flattened (allocated with the character, never per frame) */
    uint32_t joint_count;
    float *positions;            /* [joint_count * 3] */
    float *world;                /* [joint_count * 16] */
    float *skinning;             /* [joint_count * 16] */
    pp_character_frame frame;
    bool has_frame;
    float root[7];
    /* decoded meshes (pp_web_load_meshes), owned */
#if defined(PP_WEB_HAVE_DRACO)
    pp_draco_mesh *meshes;
#endif
    uint32_t mesh_count;
    float size_scale;            /* character height / 1.015 m (the viewer's framing scale) */
    /* blob shadows and the stick (the viewer's choice of joints, pp_view_scene.c) */
    int32_t shadow_joint[SHADOW_MAX];
    float shadow_base[SHADOW_MAX];
    uint32_t shadow_count;
    float shadows[4 * SHADOW_MAX];
    float stick[6];              /* phone position, grab point */
    bool pointing;
    /* metrics (pp_web_metrics_enable): puppet-run's accumulator over this character's steps */
    bool metrics_on;
    pp_metrics metrics;
    uint64_t steps;              /* since the character was created */
    double metrics_out[PP_WEB_METRICS_COUNT];
    char warning[512];
    pp_diag diag;
};

static int ok(pp_web *w) {
    memset(&w->diag, 0, sizeof w->diag);
    return PP_OK;
}

static int fail(pp_web *w, pp_result r) {
    if (w->diag.code == PP_OK || !w->diag.message[0])
        pp_diag_set(&w->diag, r, NULL, 0, 0, "%s", pp_result_name(r));
    return (int)r;
}

static void drop_character(pp_web *w) {
    if (w->metrics_on) {
        pp_metrics_free(&w->metrics);
        pp_metrics_init(&w->metrics, NULL);
    }
    w->steps = 0;
    pp_character_destroy(w->ch);
    w->ch = NULL;
    free(w->positions);
    free(w->world);
    free(w->skinning);
    w->positions = w->world = w->skinning = NULL;
    w->joint_count = 0;
    w->has_frame = false;
    memset(&w->frame, 0, sizeof w->frame);
}

static void drop_meshes(pp_web *w) {
#if defined(PP_WEB_HAVE_DRACO)
    for (uint32_t i = 0; i < w->mesh_count; ++i) pp_draco_mesh_free(&w->meshes[i]);
    free(w->meshes);
    w->meshes = NULL;
#endif
    w->mesh_count = 0;
}

static void drop_def(pp_web *w) {
    drop_character(w);
    pp_character_def_destroy(w->def);
    w->def = NULL;
}

pp_web *pp_web_create(void) {
    pp_web *w = (pp_web *)calloc(1, sizeof *w);
    if (w) w->alloc = pp_allocator_resolve(NULL);
    return w;
}

void pp_web_destroy(pp_web *w) {
    if (!w) return;
    drop_def(w);
    if (w->metrics_on) pp_metrics_free(&w->metrics);
    drop_meshes(w);
    pp_sm_def_destroy(w->sm);
    pp_pack_destroy(w->pack);
    if (w->pack_bytes) w->alloc.free(w->pack_bytes, w->alloc.user);
    if (w->has_trace) pp_trace_free(&w->trace);
    free(w);
}

const char *pp_web_error(const pp_web *w) { return w ? w->diag.message : "no context (out of memory)"; }
const char *pp_web_warning(const pp_web *w) { return w && w->def ? w->warning : ""; }

/* The def's own warning, else, when the machine has a ragdoll state, the web build's lack
 * of physics (this build never defines PP_HAVE_PHYSICS). */
static void set_warning(pp_web *w) {
    const char *own = pp_character_def_warning(w->def);
    bool ragdoll = false;
    for (uint32_t i = 0; i < pp_sm_def_state_count(w->sm); ++i)
        if (pp_sm_def_state(w->sm, i)->logic == PP_SM_LOGIC_RAGDOLL) ragdoll = true;
    if (own[0]) snprintf(w->warning, sizeof w->warning, "%s", own);
    else if (ragdoll)
        snprintf(w->warning, sizeof w->warning, "no physics ragdoll in the web build: the ragdoll state holds the "
                 "last pose, hangs from the stick while held and settles face up settle_time after release");
    else w->warning[0] = '\0';
}
const char *pp_web_version(void) { return PP_VERSION_STRING; }

int pp_web_load_pack(pp_web *w, const void *bytes, size_t size) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    drop_def(w);
    drop_meshes(w);
    pp_pack_destroy(w->pack);
    w->pack = NULL;
    if (w->pack_bytes) w->alloc.free(w->pack_bytes, w->alloc.user);
    w->pack_bytes = NULL;
    memset(&w->diag, 0, sizeof w->diag);
    if (!bytes && size) return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "pack: no bytes"));
    /* the pack loads zero-copy: keep an aligned copy for as long as it lives */
    void *copy = w->alloc.alloc(size ? size : 1, 64, w->alloc.user);
    if (!copy) return fail(w, pp_diag_set(&w->diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0,
                                          "pack: out of memory for %zu bytes", size));
    if (size) memcpy(copy, bytes, size);
    pp_result r = pp_pack_load_memory(copy, size, NULL, &w->pack, &w->diag);
    if (r != PP_OK) {
        w->alloc.free(copy, w->alloc.user);
        w->pack = NULL;
        return fail(w, r);
    }
    w->pack_bytes = copy;
    return ok(w);
}

int pp_web_load_sm(pp_web *w, const char *text, size_t size, const char *name) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    drop_def(w);
    pp_sm_def_destroy(w->sm);
    w->sm = NULL;
    memset(&w->diag, 0, sizeof w->diag);
    if (!text && size) return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "state machine: no text"));
    pp_result r = pp_sm_def_load_memory(text ? text : "", size, name, NULL, &w->sm, &w->diag);
    if (r != PP_OK) { w->sm = NULL; return fail(w, r); }
    return ok(w);
}

/* The blob shadows' joints, as puppet-view picks them (pp_view_scene.c): pelvis (0.32 m
 * for the 1 m puppet), the feet the character def found (0.12 m), the head (0.2 m), radii
 * scaled with the character's size. */
static void choose_shadow_joints(pp_web *w) {
    const pp_skeleton *sk = pp_character_def_skeleton(w->def);
    const float k = w->size_scale > 0.0f ? w->size_scale : 1.0f;
    w->shadow_count = 0;
    int32_t pelvis = pp_skeleton_find_joint(sk, "pelvis");
    if (pelvis < 0) pelvis = pp_skeleton_find_joint(sk, "hips");
    if (pelvis < 0 && sk->joint_count > 1) pelvis = 1;
    if (pelvis >= 0) {
        w->shadow_joint[w->shadow_count] = pelvis;
        w->shadow_base[w->shadow_count++] = 0.32f * k;
    }
    for (uint32_t i = 0; i < pp_character_def_foot_count(w->def) && w->shadow_count < SHADOW_MAX - 1; ++i) {
        w->shadow_joint[w->shadow_count] = (int32_t)pp_character_def_foot_joint(w->def, i);
        w->shadow_base[w->shadow_count++] = 0.12f * k;
    }
    int32_t head = pp_skeleton_find_joint(sk, "head");
    if (head < 0) head = pp_skeleton_find_joint(sk, "Head");
    if (head >= 0) {
        w->shadow_joint[w->shadow_count] = head;
        w->shadow_base[w->shadow_count++] = 0.2f * k;
    }
}

int pp_web_create_character(pp_web *w, float x, float z, float yaw) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    memset(&w->diag, 0, sizeof w->diag);
    if (!w->pack || !w->sm)
        return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0,
                                   "load a pack and a state machine before creating the character"));
    drop_character(w);
    pp_result r;
    if (!w->def) {
        r = pp_character_def_create(w->pack, w->sm, NULL, &w->def, &w->diag);
        if (r != PP_OK) { w->def = NULL; return fail(w, r); }
        set_warning(w);
    }
    pp_character_desc cd;
    memset(&cd, 0, sizeof cd);
    cd.position = pp_v3(x, 0.0f, z);
    cd.yaw = yaw;
    r = pp_character_create(w->def, &cd, &w->ch, &w->diag);
    if (r != PP_OK) { w->ch = NULL; return fail(w, r); }
    const uint32_t n = pp_character_def_skeleton(w->def)->joint_count;
    w->positions = (float *)calloc((size_t)n * 3u + 1u, sizeof(float));
    w->world = (float *)calloc((size_t)n * 16u + 1u, sizeof(float));
    w->skinning = (float *)calloc((size_t)n * 16u + 1u, sizeof(float));
    if (!w->positions || !w->world || !w->skinning) {
        drop_character(w);
        return fail(w, pp_diag_set(&w->diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "character: out of memory"));
    }
    w->joint_count = n;
    choose_shadow_joints(w);
    return ok(w);
}

static void flatten(pp_web *w) {
    const pp_character_frame *f = &w->frame;
    const pp_skeleton *sk = pp_character_def_skeleton(w->def);
    const uint32_t n = f->joint_count < w->joint_count ? f->joint_count : w->joint_count;
    for (uint32_t j = 0; j < n; ++j) {
        const pp_mat4 *m = &f->world[j];
        memcpy(w->world + 16u * j, m->m, sizeof m->m);
        w->positions[3u * j + 0] = m->m[12];
        w->positions[3u * j + 1] = m->m[13];
        w->positions[3u * j + 2] = m->m[14];
        if (sk->inverse_bind) {
            pp_mat4 s;
            pp_mat4_mul(&s, m, &sk->inverse_bind[j]);
            memcpy(w->skinning + 16u * j, s.m, sizeof s.m);
        } else {
            memcpy(w->skinning + 16u * j, m->m, sizeof m->m);
        }
    }
    w->root[0] = f->root_position.x; w->root[1] = f->root_position.y; w->root[2] = f->root_position.z;
    w->root[3] = f->root_rotation.x; w->root[4] = f->root_rotation.y; w->root[5] = f->root_rotation.z;
    w->root[6] = f->root_rotation.w;
    for (uint32_t i = 0; i < w->shadow_count; ++i) {
        const uint32_t j = (uint32_t)w->shadow_joint[i];
        const bool in = j < n;
        w->shadows[4u * i + 0] = in ? f->world[j].m[12] : 0.0f;
        w->shadows[4u * i + 1] = in ? f->world[j].m[13] : 0.0f;
        w->shadows[4u * i + 2] = in ? f->world[j].m[14] : 0.0f;
        w->shadows[4u * i + 3] = w->shadow_base[i];
    }
    const pp_stick_output *so = pp_character_stick(w->ch);
    w->pointing = so->pointing;
    w->stick[0] = so->phone_position.x; w->stick[1] = so->phone_position.y; w->stick[2] = so->phone_position.z;
    w->stick[3] = so->grab_point.x; w->stick[4] = so->grab_point.y; w->stick[5] = so->grab_point.z;
}

static int step_sample(pp_web *w, const pp_phone_sample *s, float dt) {
    memset(&w->diag, 0, sizeof w->diag);
    if (!w->ch)
        return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "no character: create one first"));
    if (!(dt > 0.0f) || !isfinite(dt))
        return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "dt must be > 0 and finite"));
    pp_character_frame f;
    pp_result r = pp_character_update(w->ch, s, dt, &f, NULL, &w->diag);
    if (r != PP_OK) return fail(w, r);
    w->frame = f;
    w->has_frame = true;
    flatten(w);
    /* as puppet-run: every frame but a character's first */
    if (w->metrics_on && w->steps++ > 0) {
        r = pp_metrics_add(&w->metrics, &f, dt);
        if (r != PP_OK) return fail(w, pp_diag_set(&w->diag, r, NULL, 0, 0, "metrics: out of memory"));
    }
    return ok(w);
}

int pp_web_step(pp_web *w, double time, float px, float py, float pz, float qx, float qy, float qz, float qw,
                int touch, float dt) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    pp_phone_sample s;
    memset(&s, 0, sizeof s);
    s.time = time;
    s.position = pp_v3(px, py, pz);
    s.orientation.x = qx; s.orientation.y = qy; s.orientation.z = qz; s.orientation.w = qw;
    s.touch = touch != 0;
    return step_sample(w, &s, dt);
}

int pp_web_load_trace(pp_web *w, const char *text, size_t size, const char *name) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    if (w->has_trace) pp_trace_free(&w->trace);
    w->has_trace = false;
    memset(&w->diag, 0, sizeof w->diag);
    pp_result r = pp_trace_parse(text ? text : "", text ? size : 0, name, NULL, &w->trace, &w->diag);
    if (r != PP_OK) return fail(w, r);
    w->has_trace = true;
    return ok(w);
}

double pp_web_trace_start(const pp_web *w) { return w && w->has_trace ? pp_trace_start(&w->trace) : 0.0; }
double pp_web_trace_end(const pp_web *w) { return w && w->has_trace ? pp_trace_end(&w->trace) : 0.0; }

int pp_web_step_trace(pp_web *w, double t, float dt) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    if (!w->has_trace) {
        memset(&w->diag, 0, sizeof w->diag);
        return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "no trace loaded"));
    }
    pp_phone_sample s;
    pp_trace_sample_at(&w->trace, t, &s);
    return step_sample(w, &s, dt);
}

uint32_t pp_web_joint_count(const pp_web *w) { return w ? w->joint_count : 0; }
const char *pp_web_joint_name(const pp_web *w, uint32_t joint) {
    if (!w || !w->pack) return NULL;
    const pp_skeleton *sk = pp_pack_skeleton(w->pack);
    return joint < sk->joint_count ? sk->joint_names[joint] : NULL;
}
int32_t pp_web_joint_parent(const pp_web *w, uint32_t joint) {
    if (!w || !w->pack) return -1;
    const pp_skeleton *sk = pp_pack_skeleton(w->pack);
    return joint < sk->joint_count ? sk->parents[joint] : -1;
}
const float *pp_web_joint_positions(const pp_web *w) { return w ? w->positions : NULL; }
const float *pp_web_world_matrices(const pp_web *w) { return w ? w->world : NULL; }
const float *pp_web_skinning_matrices(const pp_web *w) { return w ? w->skinning : NULL; }
double pp_web_time(const pp_web *w) { return w && w->has_frame ? w->frame.time : 0.0; }
const char *pp_web_state_name(const pp_web *w) {
    return w && w->has_frame && w->frame.state_name ? w->frame.state_name : "";
}
const char *pp_web_state_logic(const pp_web *w) {
    if (!w || !w->has_frame || !w->sm) return "";
    const pp_sm_state_info *st = pp_sm_def_state(w->sm, w->frame.state);
    const char *name = st ? pp_sm_logic_name(st->logic) : NULL;
    return name ? name : "";
}
int pp_web_state_changed(const pp_web *w) { return w && w->has_frame && w->frame.state_changed; }
int pp_web_held(const pp_web *w) { return w && w->has_frame && w->frame.held; }
uint32_t pp_web_p_dim(const pp_web *w) { return w && w->has_frame ? w->frame.p_dim : 0; }
const float *pp_web_p(const pp_web *w) { return w ? w->frame.p : NULL; }
float pp_web_requested_speed(const pp_web *w) { return w && w->has_frame ? w->frame.requested_speed : 0.0f; }
float pp_web_delivered_speed(const pp_web *w) {
    return w && w->has_frame && w->frame.has_delivered_speed ? w->frame.delivered_speed : NAN;
}
float pp_web_speed_factor(const pp_web *w) { return w && w->has_frame ? w->frame.speed_factor : 0.0f; }
const float *pp_web_root(const pp_web *w) { return w ? w->root : NULL; }

uint32_t pp_web_shadow_count(const pp_web *w) { return w && w->has_frame ? w->shadow_count : 0; }
const float *pp_web_shadows(const pp_web *w) { return w ? w->shadows : NULL; }
int pp_web_pointing(const pp_web *w) { return w && w->has_frame && w->pointing; }
const float *pp_web_stick(const pp_web *w) { return w ? w->stick : NULL; }
float pp_web_size_scale(const pp_web *w) { return w && w->size_scale > 0.0f ? w->size_scale : 1.0f; }

int pp_web_set_size_scale(pp_web *w, float scale) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    memset(&w->diag, 0, sizeof w->diag);
    if (!w->pack) return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "load a pack first"));
    if (!isfinite(scale) || scale < 0.05f || scale > 50.0f)
        return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "size scale %g: not in [0.05, 50]",
                                   (double)scale));
    w->size_scale = scale;
    if (w->def && w->ch) choose_shadow_joints(w);
    return ok(w);
}

/* ---- meshes ------------------------------------------------------------------------ */

#if defined(PP_WEB_HAVE_DRACO)
/* The viewer's framing height: the meshes skinned to the rest pose (linear blend, as the
 * shader does), max y - min(min y, 0), over the 1.015 m of the puppet's bind pose. */
static float rest_size_scale(const pp_web *w) {
    const pp_skeleton *sk = pp_pack_skeleton(w->pack);
    const uint32_t n = sk->joint_count;
    pp_mat4 *world = (pp_mat4 *)malloc(sizeof(pp_mat4) * (n ? n : 1u) * 2u);
    if (!world) return 1.0f;
    pp_mat4 *skin = world + n;
    pp_local_to_model_job job = {sk, sk->rest, world, n, NULL};
    pp_local_to_model_run(&job);
    for (uint32_t j = 0; j < n; ++j) {
        if (sk->inverse_bind) pp_mat4_mul(&skin[j], &world[j], &sk->inverse_bind[j]);
        else skin[j] = world[j];
    }
    float lo = 0.0f, hi = -INFINITY;
    for (uint32_t i = 0; i < w->mesh_count; ++i) {
        const pp_mesh *m = &w->meshes[i].mesh;
        for (uint32_t v = 0; v < m->vertex_count; ++v) {
            const float *p = m->positions + 3u * v;
            float y = 0.0f;
            if (m->joints && m->weights) {
                for (int k = 0; k < 4; ++k) {
                    const uint32_t j = m->joints[4u * v + (uint32_t)k];
                    const float *s = skin[j < n ? j : 0].m;
                    y += m->weights[4u * v + (uint32_t)k] * (s[1] * p[0] + s[5] * p[1] + s[9] * p[2] + s[13]);
                }
            } else {
                const uint32_t j = m->rigid_joint >= 0 && (uint32_t)m->rigid_joint < n ? (uint32_t)m->rigid_joint : 0u;
                const float *s = skin[j].m;
                y = s[1] * p[0] + s[5] * p[1] + s[9] * p[2] + s[13];
            }
            if (y < lo) lo = y;
            if (y > hi) hi = y;
        }
    }
    free(world);
    float h = hi - lo;
    if (!isfinite(h)) h = 1.015f;
    h = h < 0.1f ? 0.1f : h > 50.0f ? 50.0f : h;
    return h / 1.015f;
}
#endif

int pp_web_load_meshes(pp_web *w) {
    if (!w) return PP_ERR_INVALID_ARGUMENT;
    drop_meshes(w);
    memset(&w->diag, 0, sizeof w->diag);
    if (!w->pack) return fail(w, pp_diag_set(&w->diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "load a pack first"));
#if defined(PP_WEB_HAVE_DRACO)
    uint64_t size = 0;
    const void *bytes = pp_pack_section(w->pack, PP_SECTION_MESH, &size);
    if (!bytes) return ok(w); /* a pack without meshes: the page draws bones */
    pp_mesh_section sec;
    pp_result r = pp_mesh_section_parse(bytes, size, &sec, &w->diag);
    if (r != PP_OK) return fail(w, r);
    w->meshes = (pp_draco_mesh *)calloc(sec.mesh_count ? sec.mesh_count : 1u, sizeof *w->meshes);
    if (!w->meshes) return fail(w, pp_diag_set(&w->diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "meshes: out of memory"));
    const pp_skeleton *sk = pp_pack_skeleton(w->pack);
    for (uint32_t i = 0; i < sec.mesh_count; ++i) {
        pp_mesh_record rec;
        pp_mesh_section_record(&sec, i, &rec);
        /* the viewer's selection: LOD 0 of the character (props are unskinned and free) */
        if (rec.lod_level != 0) continue;
        if (rec.joint_count == 0 && rec.rigid_joint < 0) continue;
        if (rec.joint_count != 0 && rec.joint_count != sk->joint_count) {
            pp_diag_set(&w->diag, PP_ERR_CORRUPT, NULL, 0, 0, "mesh '%s' refers to %u joints, the skeleton has %u: re-bake",
                        rec.name, rec.joint_count, sk->joint_count);
            drop_meshes(w);
            return fail(w, PP_ERR_CORRUPT);
        }
        pp_draco_decode_desc dd;
        memset(&dd, 0, sizeof dd);
        dd.joint_count = sk->joint_count;
        r = pp_draco_decode_record(&rec, &dd, &w->meshes[w->mesh_count], &w->diag);
        if (r != PP_OK) {
            drop_meshes(w);
            return fail(w, r);
        }
        w->mesh_count++;
    }
    w->size_scale = rest_size_scale(w);
    if (w->def && w->ch) choose_shadow_joints(w);
    return ok(w);
#else
    return fail(w, pp_diag_set(&w->diag, PP_ERR_UNSUPPORTED, NULL, 0, 0,
                               "this build of pp_web has no Draco decoder: the meshes cannot be read"));
#endif
}

uint32_t pp_web_mesh_count(const pp_web *w) { return w ? w->mesh_count : 0; }

#if defined(PP_WEB_HAVE_DRACO)
static const pp_mesh *mesh_at(const pp_web *w, uint32_t i) {
    return w && i < w->mesh_count ? &w->meshes[i].mesh : NULL;
}
#define MESH_FIELD(name, type, expr, none) \
    type pp_web_mesh_##name(const pp_web *w, uint32_t i) { const pp_mesh *m = mesh_at(w, i); return m ? (expr) : (none); }
#else
#define MESH_FIELD(name, type, expr, none) \
    type pp_web_mesh_##name(const pp_web *w, uint32_t i) { (void)w; (void)i; return none; }
#endif
MESH_FIELD(vertex_count, uint32_t, m->vertex_count, 0u)
MESH_FIELD(index_count, uint32_t, m->index_count, 0u)
MESH_FIELD(positions, const float *, m->positions, NULL)
MESH_FIELD(normals, const float *, m->normals, NULL)
MESH_FIELD(uvs, const float *, m->uvs, NULL)
MESH_FIELD(joints, const uint16_t *, m->joints, NULL)
MESH_FIELD(weights, const float *, m->weights, NULL)
MESH_FIELD(colors, const uint8_t *, m->colors, NULL)
MESH_FIELD(indices, const uint32_t *, m->indices, NULL)
MESH_FIELD(rigid_joint, int32_t, m->rigid_joint, -1)
MESH_FIELD(texture, int32_t, m->texture, -1)
#undef MESH_FIELD

/* ---- textures (TEXR) ------------------------------------------------------------------ */

/* The section's bytes and its record count (0 when absent or not version 1). */
static uint32_t texr(const pp_web *w, const uint8_t **bytes, uint64_t *size) {
    *bytes = NULL;
    *size = 0;
    if (!w || !w->pack) return 0;
    const uint8_t *b = (const uint8_t *)pp_pack_section(w->pack, PP_SECTION_TEXTURE, size);
    if (!b || *size < 8 || pp_rd_u32le(b) != 1u) return 0;
    *bytes = b;
    const uint32_t n = pp_rd_u32le(b + 4);
    return n > 4096u ? 4096u : n;
}
/* Record i: its header at *hdr and PNG bytes at *png (size *n); false when it does not fit. */
static bool texr_record(const pp_web *w, uint32_t i, const uint8_t **hdr, const uint8_t **png, uint32_t *n) {
    const uint8_t *b;
    uint64_t size;
    const uint32_t count = texr(w, &b, &size);
    if (i >= count) return false;
    uint64_t off = 8;
    for (uint32_t k = 0;; ++k) {
        if (size - off < 16) return false;
        const uint32_t len = pp_rd_u32le(b + off + 12);
        if ((uint64_t)len > size - off - 16) return false;
        if (k == i) {
            *hdr = b + off;
            *png = b + off + 16;
            *n = len;
            return true;
        }
        off += 16 + (((uint64_t)len + 3u) & ~(uint64_t)3u);
        if (off > size) return false;
    }
}
uint32_t pp_web_texture_count(const pp_web *w) {
    const uint8_t *b;
    uint64_t size;
    return texr(w, &b, &size);
}
const uint8_t *pp_web_texture_png(const pp_web *w, uint32_t i) {
    const uint8_t *h, *p;
    uint32_t n;
    return texr_record(w, i, &h, &p, &n) ? p : NULL;
}
uint32_t pp_web_texture_png_size(const pp_web *w, uint32_t i) {
    const uint8_t *h, *p;
    uint32_t n;
    return texr_record(w, i, &h, &p, &n) ? n : 0u;
}
uint32_t pp_web_texture_width(const pp_web *w, uint32_t i) {
    const uint8_t *h, *p;
    uint32_t n;
    return texr_record(w, i, &h, &p, &n) ? pp_rd_u32le(h) : 0u;
}
uint32_t pp_web_texture_height(const pp_web *w, uint32_t i) {
    const uint8_t *h, *p;
    uint32_t n;
    return texr_record(w, i, &h, &p, &n) ? pp_rd_u32le(h + 4) : 0u;
}

/* ---- metrics ------------------------------------------------------------------------- */

void pp_web_metrics_enable(pp_web *w, int on) {
    if (!w || (on != 0) == w->metrics_on) return;
    if (on) pp_metrics_init(&w->metrics, NULL);
    else pp_metrics_free(&w->metrics);
    w->metrics_on = on != 0;
}

const double *pp_web_metrics(pp_web *w) {
    if (!w) return NULL;
    memset(w->metrics_out, 0, sizeof w->metrics_out);
    pp_metrics_summary m;
    if (!w->metrics_on || pp_metrics_finish(&w->metrics, &m) != PP_OK) return w->metrics_out;
    const double v[PP_WEB_METRICS_COUNT] = {
        m.foot_skate_mean_cm_s, m.foot_skate_p95_cm_s, m.skating_ratio,
        m.stance_skate_mean_cm_s, m.stance_skate_p95_cm_s, m.stance_skating_ratio,
        m.speed_error_mean_pct, m.speed_error_p95_pct, m.speed_error_inside_pct, m.speed_error_outside_pct,
        m.final_skate_mean_cm_s, m.final_skate_p95_cm_s, (double)m.skate_samples, (double)m.speed_samples};
    memcpy(w->metrics_out, v, sizeof v);
    return w->metrics_out;
}
