/* test_import.c: glTF import (pp_import + the tinygltf shim pp_gltf_read).
 *
 * The hand-made fixture tests/bake/data/cubic_rig.gltf checks interpolation (CUBICSPLINE
 * against the Hermite formula, STEP, LINEAR slerp), baking of transformed ancestors and
 * mesh nodes, weight repair and NaN keys. Real assets from ../shared/data (skipped when
 * absent) are checked against an independent node-tree evaluation written here. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "pp_gltf_read.h"
#include "pp_import.h"
#include "pp_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Tests that need ../shared/data return early when it is absent; main then reports a
 * skip (exit 77) unless a check that did run failed. */
static int g_shared_missing = 0;
static int shared(const char *rel, char *out, size_t size) {
    if (pp_test_shared_path(rel, out, size)) return 1;
    printf("  (../shared/data/%s absent: part skipped)\n", rel);
    g_shared_missing = 1;
    return 0;
}

static const char *fixture(const char *name) {
    static char buf[1024];
    snprintf(buf, sizeof buf, "%s/tests/bake/data/%s", PP_SOURCE_DIR, name);
    return buf;
}

/* ---- an independent reference: glTF node-tree evaluation (LINEAR/STEP only) --------- */

static void ref_sample(const pp_gltf_sampler *s, float t, int rot, float *out) {
    uint32_t c = s->components, n = s->key_count;
    uint32_t k = 0;
    while (k + 1 < n && s->times[k + 1] <= t) ++k;
    const float *a = s->values + (size_t)k * c;
    if (k + 1 >= n || t <= s->times[0] || s->interpolation == PP_GLTF_STEP) {
        memcpy(out, t <= s->times[0] ? s->values : a, c * sizeof(float));
        return;
    }
    const float *b = s->values + (size_t)(k + 1) * c;
    double u = (t - s->times[k]) / (double)(s->times[k + 1] - s->times[k]);
    if (!rot) {
        for (uint32_t i = 0; i < c; ++i) out[i] = (float)(a[i] + (b[i] - a[i]) * u);
        return;
    }
    double d = 0, bb[4];
    for (int i = 0; i < 4; ++i) d += (double)a[i] * b[i];
    for (int i = 0; i < 4; ++i) bb[i] = d < 0 ? -b[i] : b[i];
    d = fabs(d);
    double wa = 1 - u, wb = u;
    if (d < 0.9999) {
        double th = acos(d);
        wa = sin((1 - u) * th) / sin(th);
        wb = sin(u * th) / sin(th);
    }
    double l = 0, r[4];
    for (int i = 0; i < 4; ++i) {
        r[i] = wa * a[i] + wb * bb[i];
        l += r[i] * r[i];
    }
    for (int i = 0; i < 4; ++i) out[i] = (float)(r[i] / sqrt(l));
}

/* world matrix of node at time t (animation a may be NULL for the rest pose) */
static pp_mat4 ref_world(const pp_gltf *g, const pp_gltf_animation *a, int32_t node, float t) {
    pp_mat4 w = pp_mat4_identity();
    for (int32_t n = node; n >= 0; n = g->nodes[n].parent) {
        const pp_gltf_node *nd = &g->nodes[n];
        pp_transform x = {{nd->rotation[0], nd->rotation[1], nd->rotation[2], nd->rotation[3]},
                          {nd->translation[0], nd->translation[1], nd->translation[2]},
                          {nd->scale[0], nd->scale[1], nd->scale[2]}};
        for (uint32_t c = 0; a && c < a->channel_count; ++c) {
            if (a->channels[c].node != n) continue;
            float v[4];
            const pp_gltf_sampler *s = &a->samplers[a->channels[c].sampler];
            ref_sample(s, t, a->channels[c].path == PP_GLTF_ROTATION, v);
            if (a->channels[c].path == PP_GLTF_TRANSLATION) x.translation = pp_v3(v[0], v[1], v[2]);
            if (a->channels[c].path == PP_GLTF_ROTATION) x.rotation = (pp_quat){v[0], v[1], v[2], v[3]};
            if (a->channels[c].path == PP_GLTF_SCALE) x.scale = pp_v3(v[0], v[1], v[2]);
        }
        pp_mat4 l = pp_mat4_from_transform(&x), r;
        pp_mat4_mul(&r, &l, &w);
        w = r;
    }
    return w;
}

static void test_fk(const pp_skeleton *sk, const pp_transform *local, pp_mat4 *out) {
    for (uint32_t i = 0; i < sk->joint_count; ++i) {
        pp_mat4 l = pp_mat4_from_transform(&local[i]);
        if (sk->parents[i] >= 0) pp_mat4_mul(&out[i], &out[sk->parents[i]], &l);
        else out[i] = l;
    }
}

static int32_t ref_node(const pp_gltf *g, const char *name) {
    for (uint32_t i = 0; i < g->node_count; ++i)
        if (g->nodes[i].mesh < 0 && strcmp(g->nodes[i].name, name) == 0) return (int32_t)i;
    return -1;
}

static int32_t ref_anim(const pp_gltf *g, const char *name) {
    int32_t a = pp_gltf_find_animation(g, name);
    if (a >= 0) return a;
    for (uint32_t i = 0; i < g->animation_count; ++i) {
        const char *bar = strrchr(g->animations[i].name, '|');
        if (bar && strcmp(bar + 1, name) == 0) return (int32_t)i;
    }
    return -1;
}

/* Max distance between the imported clip's FK joint positions and the source file's
 * node-tree positions over frames 0 .. n-2 (the last frame of a loop is set to the first). */
static double fk_error(const pp_imported *imp, const pp_clip *clip, const char *src, const char *anim, int *ok) {
    *ok = 0;
    pp_gltf *g = NULL;
    pp_diag d = {0};
    pp_gltf_load_desc ld = {.skip_meshes = 1};
    if (pp_gltf_load(src, &ld, &g, &d) != PP_OK) return INFINITY;
    int32_t ai = ref_anim(g, anim);
    if (ai < 0) {
        pp_gltf_free(g);
        return INFINITY;
    }
    const pp_gltf_animation *a = &g->animations[ai];
    for (uint32_t s = 0; s < a->sampler_count; ++s)
        if (a->samplers[s].interpolation == PP_GLTF_CUBICSPLINE) {
            pp_gltf_free(g);
            return INFINITY;
        }
    uint32_t jc = imp->skeleton.joint_count;
    pp_mat4 *model = malloc(jc * sizeof *model);
    double worst = 0;
    uint32_t compared = 0;
    for (uint32_t f = 0; f + 1 < clip->frame_count || (f == 0 && clip->frame_count == 1); ++f) {
        float t = a->start + (clip->frame_count > 1 ? clip->duration * (float)f / (float)(clip->frame_count - 1) : 0.0f);
        test_fk(&imp->skeleton, clip->frames + (size_t)f * jc, model);
        for (uint32_t j = 0; j < jc; ++j) {
            int32_t n = ref_node(g, imp->skeleton.joint_names[j]);
            if (n < 0) continue;
            pp_mat4 w = ref_world(g, a, n, t);
            double e = pp_v3_len(pp_v3_sub(pp_mat4_translation(&w), pp_mat4_translation(&model[j])));
            if (e > worst) worst = e;
            ++compared;
        }
    }
    free(model);
    pp_gltf_free(g);
    *ok = compared > 0;
    return worst;
}

static int has_warning(const pp_imported *imp, const char *a, const char *b) {
    for (uint32_t i = 0; i < imp->warning_count; ++i)
        if (strstr(imp->warnings[i], a) && (!b || strstr(imp->warnings[i], b))) return 1;
    return 0;
}

static const pp_clip *find_clip(const pp_imported *imp, const char *name) {
    for (uint32_t i = 0; i < imp->clip_count; ++i)
        if (strcmp(imp->clips[i].name, name) == 0) return &imp->clips[i];
    return NULL;
}

/* ---- the fixture ------------------------------------------------------------------ */

static double hermite(double p0, double m0, double p1, double m1, double u, double dt) {
    double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * dt * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * dt * m1;
}

static void test_fixture_interpolation(void) {
    const char *path = fixture("cubic_rig.gltf");
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, &(pp_import_desc){.frame_rate = 10}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(imp->skeleton.joint_count, 2);
    PP_CHECK(pp_skeleton_validate(&imp->skeleton, NULL) == PP_OK);
    PP_CHECK(strcmp(imp->skeleton.joint_names[0], "root") == 0);
    /* the Armature node's translation (1,0,0) is baked into the root joint */
    PP_CHECK_NEAR(imp->skeleton.rest[0].translation.x, 1.0, 1e-6);
    PP_CHECK_NEAR(imp->skeleton.rest[0].translation.y, 1.0, 1e-6);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubic", .loop = -1}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) {
        pp_import_destroy(imp);
        return;
    }
    const pp_clip *c = &imp->clips[0];
    PP_CHECK_EQ_INT(c->frame_count, 21); /* 2 s at 10 Hz, both ends */
    PP_CHECK_NEAR(c->duration, 2.0, 1e-6);
    PP_CHECK((c->flags & PP_CLIP_LOOP) == 0); /* scale and rotation end elsewhere */
    /* cubic spline on bone.translation; keys (in, value, out) from the fixture */
    const double p0[3] = {0, 1, 0}, out0[3] = {1, 0, 0}, in1[3] = {0, 0, 2}, p1[3] = {1, 1, 0};
    const double out1[3] = {0, 0, 2}, p2[3] = {0, 1, 0}, in2[3] = {0, 0, 0};
    for (uint32_t f = 0; f < 21; ++f) {
        double t = f * 0.1, e[3];
        for (int k = 0; k < 3; ++k)
            e[k] = t <= 1.0 ? hermite(p0[k], out0[k], p1[k], in1[k], t, 1.0)
                            : hermite(p1[k], out1[k], p2[k], in2[k], t - 1.0, 1.0);
        const pp_transform *b = &c->frames[f * 2 + 1];
        PP_CHECK_NEAR(b->translation.x, e[0], 1e-5);
        PP_CHECK_NEAR(b->translation.y, e[1], 1e-5);
        PP_CHECK_NEAR(b->translation.z, e[2], 1e-5);
        /* STEP scale on root: 1 before t = 1, 2 from t = 1 */
        PP_CHECK_NEAR(c->frames[f * 2].scale.x, t < 0.999 ? 1.0 : 2.0, 1e-6);
        /* LINEAR rotation: 0 -> 90 deg about Y over 2 s, slerp = constant angular rate */
        double ang = 0.5 * PP_PI * t / 2.0;
        PP_CHECK_NEAR(fabs(c->frames[f * 2].rotation.y), sin(ang / 2), 1e-5);
        PP_CHECK_NEAR(fabs(c->frames[f * 2].rotation.w), cos(ang / 2), 1e-5);
    }
    /* a time range: 0.5 .. 1.5 s is frames 5 .. 15 of the whole clip */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubic", .name = "part", .start_time = 0.5f,
                                                   .end_time = 1.5f}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    const pp_clip *part = find_clip(imp, "part");
    c = &imp->clips[0]; /* the clip array may have moved */
    if (part) {
        PP_CHECK_EQ_INT(part->frame_count, 11);
        for (uint32_t f = 0; f < part->frame_count; ++f) {
            PP_CHECK_NEAR(part->frames[f * 2 + 1].translation.x, c->frames[(f + 5) * 2 + 1].translation.x, 1e-5);
            PP_CHECK_NEAR(part->frames[f * 2].rotation.y, c->frames[(f + 5) * 2].rotation.y, 1e-5);
        }
    }
    /* forced loop: last frame == first frame exactly */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubic", .name = "cubic_loop", .loop = 1}, &d);
    PP_CHECK(r == PP_OK);
    const pp_clip *cl = find_clip(imp, "cubic_loop");
    PP_CHECK(cl && (cl->flags & PP_CLIP_LOOP));
    if (cl) PP_CHECK(memcmp(cl->frames, cl->frames + (size_t)(cl->frame_count - 1) * 2, 2 * sizeof(pp_transform)) == 0);
    /* the same clip name twice is refused */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubic", .name = "cubic_loop"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    pp_import_destroy(imp);
}

static void test_fixture_mesh_repair(void) {
    const char *path = fixture("cubic_rig.gltf");
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, NULL, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(imp->mesh_count, 1);
    if (imp->mesh_count == 1) {
        const pp_mesh *m = &imp->meshes[0];
        PP_CHECK_EQ_INT(m->vertex_count, 3);
        PP_CHECK_EQ_INT(m->index_count, 3);
        /* normalized ubyte weights 128/255, 64/255 renormalised to 2/3, 1/3 */
        PP_CHECK_NEAR(m->weights[0], 2.0 / 3.0, 1e-5);
        PP_CHECK_NEAR(m->weights[1], 1.0 / 3.0, 1e-5);
        PP_CHECK_EQ_INT(m->joints[0], 0);
        PP_CHECK_EQ_INT(m->joints[1], 1);
        for (uint32_t v = 0; v < 3; ++v) {
            float s = m->weights[v * 4] + m->weights[v * 4 + 1] + m->weights[v * 4 + 2] + m->weights[v * 4 + 3];
            PP_CHECK_NEAR(s, 1.0, 1e-6);
        }
        /* the mesh node's transform (Armature (1,0,0) then Body (0,1,0)) puts the vertices at
         * their joints (bind positions (1,1,0), (1,2,0)): baked */
        PP_CHECK_NEAR(m->positions[3], 2.0, 1e-6);
        PP_CHECK_NEAR(m->positions[4], 1.0, 1e-6);
        PP_CHECK_NEAR(m->positions[5], 0.0, 1e-6);
    }
    PP_CHECK(has_warning(imp, path, "renormalised"));
    PP_CHECK(has_warning(imp, path, "no usable skin weight"));
    PP_CHECK(has_warning(imp, path, "baked"));
    pp_import_destroy(imp);
}

/* An explicit unit scale (a centimetre asset): lengths scale, skinning stays consistent. */
static void test_fixture_unit_scale(void) {
    const char *path = fixture("cubic_rig.gltf");
    pp_imported *a = NULL, *b = NULL;
    pp_diag d = {0};
    /* a fixed rate: the faithful rate depends on the size of the motion (the tolerance is in metres) */
    PP_CHECK(pp_import_character(path, &(pp_import_desc){.frame_rate = 30}, &a, &d) == PP_OK);
    PP_CHECK(pp_import_character(path, &(pp_import_desc){.frame_rate = 30, .unit_scale = 0.01f}, &b, &d) == PP_OK);
    if (!a || !b) {
        pp_import_destroy(a);
        pp_import_destroy(b);
        return;
    }
    PP_CHECK(pp_import_clip(a, &(pp_import_clip_desc){.animation = "Cubic"}, &d) == PP_OK);
    PP_CHECK(pp_import_clip(b, &(pp_import_clip_desc){.animation = "Cubic"}, &d) == PP_OK);
    for (uint32_t j = 0; j < 2; ++j) {
        PP_CHECK_NEAR(b->skeleton.rest[j].translation.y, 0.01 * a->skeleton.rest[j].translation.y, 1e-7);
        /* skinning a bind-pose vertex: M_rest * IBM * p is scaled like p */
        pp_mat4 ma[2], mb[2];
        test_fk(&a->skeleton, a->skeleton.rest, ma);
        test_fk(&b->skeleton, b->skeleton.rest, mb);
        pp_mat4 sa, sb;
        pp_mat4_mul(&sa, &ma[j], &a->skeleton.inverse_bind[j]);
        pp_mat4_mul(&sb, &mb[j], &b->skeleton.inverse_bind[j]);
        pp_vec3 p = pp_v3(0.3f, 0.7f, -0.2f);
        pp_vec3 qa = pp_mat4_point(&sa, p), qb = pp_mat4_point(&sb, pp_v3_scale(p, 0.01f));
        PP_CHECK_NEAR(qb.x, 0.01 * qa.x, 1e-6);
        PP_CHECK_NEAR(qb.y, 0.01 * qa.y, 1e-6);
        PP_CHECK_NEAR(qb.z, 0.01 * qa.z, 1e-6);
    }
    PP_CHECK_NEAR(b->meshes[0].positions[3], 0.01 * a->meshes[0].positions[3], 1e-7);
    for (uint32_t f = 0; f < a->clips[0].frame_count; ++f)
        PP_CHECK_NEAR(b->clips[0].frames[f * 2 + 1].translation.x, 0.01 * a->clips[0].frames[f * 2 + 1].translation.x, 1e-7);
    pp_import_destroy(a);
    pp_import_destroy(b);
}

static void test_fixture_errors(void) {
    const char *path = fixture("cubic_rig.gltf");
    pp_imported *imp = NULL;
    pp_diag d = {0};
    if (pp_import_character(path, &(pp_import_desc){.skip_meshes = 1}, &imp, &d) != PP_OK) {
        PP_CHECK_MSG(0, "%s", d.message);
        return;
    }
    PP_CHECK_EQ_INT(imp->mesh_count, 0);
    /* NaN keys: an error naming the animation and the channel; the file stays usable */
    pp_result r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Broken"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_CORRUPT);
    PP_CHECK_MSG(strstr(d.message, "Broken") && strstr(d.message, "bone.translation"), "%s", d.message);
    PP_CHECK_MSG(strstr(d.message, "cubic_rig.gltf") != NULL, "%s", d.message);
    /* unknown animation: PP_ERR_NOT_FOUND and the list of animations */
    memset(&d, 0, sizeof d);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubik"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "'Cubik'") && strstr(d.message, "Cubic, Broken"), "%s", d.message);
    PP_CHECK_EQ_INT(imp->clip_count, 0);
    /* the listing helper */
    char list[256];
    PP_CHECK(pp_import_list_animations(path, list, sizeof list, &d) == PP_OK);
    PP_CHECK(strcmp(list, "Cubic, Broken") == 0);
    /* missing clip source */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = "/nonexistent/lib.glb", .animation = "Walk"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK(strstr(d.message, "/nonexistent/lib.glb") != NULL);
    /* a clip source sharing no joint name */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubic", .name = "mapped",
                                                   .source_path = path, .joint_map = NULL}, &d);
    PP_CHECK(r == PP_OK);
    pp_import_destroy(imp);
    /* missing character files */
    imp = NULL;
    r = pp_import_character("/nonexistent/Knight.glb", NULL, &imp, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK(imp == NULL);
    PP_CHECK(strstr(d.message, "/nonexistent/Knight.glb") != NULL);
    r = pp_import_character("/nonexistent/walk.bvh", NULL, &imp, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    r = pp_import_character(path, &(pp_import_desc){.frame_rate = NAN}, &imp, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    /* a .gltf whose .bin is missing */
    char dir[] = "/tmp/pp_test_bin_XXXXXX";
    PP_CHECK(mkdtemp(dir) != NULL);
    char gl[1100];
    snprintf(gl, sizeof gl, "%s/nobin.gltf", dir);
    FILE *f = fopen(gl, "wb");
    fputs("{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"name\":\"a\"}],"
          "\"buffers\":[{\"uri\":\"nobin.bin\",\"byteLength\":4}]}\n", f);
    fclose(f);
    r = pp_import_character(gl, NULL, &imp, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "nobin.bin") && strstr(d.message, gl), "%s", d.message);
    unlink(gl);
    rmdir(dir);
}

/* Truncated and corrupted copies of a real glb (or of the fixture turned into text
 * garbage when ../shared is absent) fail cleanly: a result code, the path in the message. */
static void truncate_glb(const char *src);
static void test_truncated_glb(void) {
    truncate_glb(fixture("draco_quad.glb"));
    char src[1024];
    if (shared("robot-expressive/RobotExpressive.glb", src, sizeof src)) truncate_glb(src);
}

static void truncate_glb(const char *src) {
    FILE *f = fopen(src, "rb");
    PP_CHECK(f != NULL);
    if (!f) return;
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *bytes = malloc((size_t)size);
    PP_CHECK(fread(bytes, 1, (size_t)size, f) == (size_t)size);
    fclose(f);
    char dir[] = "/tmp/pp_test_import_XXXXXX";
    PP_CHECK(mkdtemp(dir) != NULL);
    char path[1100];
    snprintf(path, sizeof path, "%s/cut.glb", dir);
    const long cuts[] = {0, 4, 11, 12, 19, 20, 100, 1000, size / 3, size / 2, size - 100, size - 1};
    for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; ++k) {
        FILE *o = fopen(path, "wb");
        fwrite(bytes, 1, (size_t)cuts[k], o);
        fclose(o);
        pp_imported *imp = NULL;
        pp_diag d = {0};
        pp_result r = pp_import_character(path, NULL, &imp, &d);
        PP_CHECK_MSG(r != PP_OK && imp == NULL, "cut at %ld: %s", cuts[k], pp_result_name(r));
        PP_CHECK_MSG(strstr(d.message, path) != NULL, "cut at %ld: message '%s'", cuts[k], d.message);
        if (cuts[k] >= 4) /* the glb magic is there: the header's length shows the cut */
            PP_CHECK_MSG(r == PP_ERR_TRUNCATED, "cut at %ld: %s", cuts[k], pp_result_name(r));
        if (r == PP_OK) pp_import_destroy(imp);
    }
    /* flipped bytes in the JSON chunk and in the binary chunk: never a crash; an error or a
     * usable import */
    for (long off = 20; off < size; off += size / 17) {
        unsigned char keep = bytes[off];
        bytes[off] ^= 0x5a;
        FILE *o = fopen(path, "wb");
        fwrite(bytes, 1, (size_t)size, o);
        fclose(o);
        bytes[off] = keep;
        pp_imported *imp = NULL;
        pp_diag d = {0};
        pp_result r = pp_import_character(path, NULL, &imp, &d);
        if (r == PP_OK) {
            PP_CHECK(pp_skeleton_validate(&imp->skeleton, NULL) == PP_OK);
            pp_import_destroy(imp);
        } else {
            PP_CHECK(d.message[0] != '\0');
        }
    }
    unlink(path);
    rmdir(dir);
    free(bytes);
}

/* KHR_draco_mesh_compression input (a lossless sequential Draco quad made for this test),
 * and broken variants of it written to a temp dir. */
static void test_draco_input(void) {
    const char *path = fixture("draco_quad.glb");
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, NULL, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(imp->mesh_count, 1);
    if (imp->mesh_count == 1) {
        const pp_mesh *m = &imp->meshes[0];
        static const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
        static const uint16_t jnt[4][2] = {{0, 1}, {0, 1}, {1, 0}, {1, 0}};
        static const float wgt[4][2] = {{2.0f / 3.0f, 1.0f / 3.0f}, {1, 0}, {0.75f, 0.25f}, {1, 0}};
        PP_CHECK_EQ_INT(m->vertex_count, 4);
        PP_CHECK_EQ_INT(m->index_count, 6);
        PP_CHECK(m->normals && m->uvs);
        for (uint32_t v = 0; v < 4 && m->vertex_count == 4; ++v) {
            for (int k = 0; k < 3; ++k) PP_CHECK_NEAR(m->positions[v * 3 + k], pos[v][k], 1e-6);
            if (m->uvs) PP_CHECK_NEAR(m->uvs[v * 2], pos[v][0], 1e-6);
            if (m->normals) PP_CHECK_NEAR(m->normals[v * 3 + 2], 1.0, 1e-6);
            PP_CHECK_EQ_INT(m->joints[v * 4], jnt[v][0]);
            if (wgt[v][1] > 0) PP_CHECK_EQ_INT(m->joints[v * 4 + 1], jnt[v][1]);
            PP_CHECK_NEAR(m->weights[v * 4], wgt[v][0], 1e-6);
            PP_CHECK_NEAR(m->weights[v * 4 + 1], wgt[v][1], 1e-6);
        }
        uint32_t tri = 0;
        for (uint32_t i = 0; i < m->index_count; ++i) tri += m->indices[i] < 4;
        PP_CHECK_EQ_INT(tri, 6);
    }
    PP_CHECK(has_warning(imp, path, "renormalised on 1 vertices"));
    pp_import_destroy(imp);

    /* broken copies */
    FILE *f = fopen(path, "rb");
    PP_CHECK(f != NULL);
    if (!f) return;
    unsigned char bytes[4096];
    size_t size = fread(bytes, 1, sizeof bytes, f);
    fclose(f);
    char dir[] = "/tmp/pp_test_draco_XXXXXX";
    PP_CHECK(mkdtemp(dir) != NULL);
    char out[1100];
    snprintf(out, sizeof out, "%s/quad.glb", dir);
    /* a Draco attribute id the compressed mesh does not have (same length, "4" -> "9") */
    unsigned char *hit = NULL;
    for (size_t i = 0; i + 12 < size && !hit; ++i)
        if (memcmp(bytes + i, "\"WEIGHTS_0\":4}", 13) == 0) hit = bytes + i + 12;
    PP_CHECK(hit != NULL);
    if (hit) {
        *hit = '9';
        FILE *o = fopen(out, "wb");
        fwrite(bytes, 1, size, o);
        fclose(o);
        r = pp_import_character(out, NULL, &imp, &d);
        PP_CHECK_EQ_INT(r, PP_ERR_CORRUPT);
        PP_CHECK_MSG(strstr(d.message, "WEIGHTS_0") && strstr(d.message, out), "%s", d.message);
        *hit = '4';
    }
    /* garbage in the compressed bytes: an error or a valid mesh, never a crash */
    size_t bin = 0;
    for (size_t i = 12; i + 8 < size; ++i)
        if (memcmp(bytes + i, "BIN", 4) == 0) bin = i + 4;
    PP_CHECK(bin > 0);
    int errors = 0;
    for (size_t k = 0; bin && k < 40; ++k) {
        unsigned char keep = bytes[bin + k * 6];
        bytes[bin + k * 6] ^= 0xa5;
        FILE *o = fopen(out, "wb");
        fwrite(bytes, 1, size, o);
        fclose(o);
        bytes[bin + k * 6] = keep;
        imp = NULL;
        r = pp_import_character(out, NULL, &imp, &d);
        if (r == PP_OK) {
            for (uint32_t m = 0; m < imp->mesh_count; ++m)
                for (uint32_t i = 0; i < imp->meshes[m].index_count; ++i)
                    PP_CHECK(imp->meshes[m].indices[i] < imp->meshes[m].vertex_count);
            pp_import_destroy(imp);
        } else {
            ++errors;
        }
    }
    PP_CHECK(errors > 0);
    unlink(out);
    rmdir(dir);
}

/* Mutated copies of the text fixture (digits changed: indices, counts, offsets; bytes
 * dropped): every outcome is a result code or a usable import, never a crash. */
static void test_gltf_mutations(void) {
    FILE *f = fopen(fixture("cubic_rig.gltf"), "rb");
    PP_CHECK(f != NULL);
    if (!f) return;
    static char text[16384], buf[16384];
    size_t n = fread(text, 1, sizeof text, f);
    fclose(f);
    char dir[] = "/tmp/pp_test_gltf_XXXXXX";
    PP_CHECK(mkdtemp(dir) != NULL);
    char out[1100];
    snprintf(out, sizeof out, "%s/m.gltf", dir);
    uint32_t seed = 777u;
    int ok = 0, failed = 0;
    for (int it = 0; it < 300; ++it) {
        memcpy(buf, text, n);
        size_t len = n;
        for (int m = 0; m < 2; ++m) {
            seed = seed * 1664525u + 1013904223u;
            size_t at = (seed >> 8) % len;
            seed = seed * 1664525u + 1013904223u;
            if ((seed >> 28) < 12) { /* change a digit */
                while (at < len && (buf[at] < '0' || buf[at] > '9')) ++at;
                if (at < len) buf[at] = (char)('0' + (seed >> 8) % 10);
            } else {
                memmove(buf + at, buf + at + 1, len - at - 1);
                --len;
            }
        }
        FILE *o = fopen(out, "wb");
        fwrite(buf, 1, len, o);
        fclose(o);
        pp_imported *imp = NULL;
        pp_diag d = {0};
        pp_result r = pp_import_character(out, NULL, &imp, &d);
        if (r == PP_OK) {
            ++ok;
            PP_CHECK(pp_skeleton_validate(&imp->skeleton, NULL) == PP_OK);
            pp_result rc = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Cubic", .loop = -1}, &d);
            if (rc == PP_OK) PP_CHECK(pp_clip_validate(&imp->clips[0], imp->skeleton.joint_count, NULL) == PP_OK);
            pp_import_destroy(imp);
        } else {
            ++failed;
            PP_CHECK(imp == NULL && strstr(d.message, out) != NULL);
        }
    }
    printf("  300 mutations: %d imported, %d refused\n", ok, failed);
    PP_CHECK(ok > 0 && failed > 0);
    unlink(out);
    rmdir(dir);
}

/* ---- real assets ------------------------------------------------------------------- */

static void check_weights(const pp_imported *imp) {
    /* skeleton height, for "vertices sit near their joints" */
    uint32_t jc = imp->skeleton.joint_count;
    pp_mat4 *rest = malloc(jc * sizeof *rest);
    test_fk(&imp->skeleton, imp->skeleton.rest, rest);
    double lo = 1e9, hi = -1e9;
    for (uint32_t j = 0; j < jc; ++j) {
        lo = fmin(lo, rest[j].m[13]);
        hi = fmax(hi, rest[j].m[13]);
    }
    for (uint32_t m = 0; m < imp->mesh_count; ++m) {
        const pp_mesh *mesh = &imp->meshes[m];
        /* mean distance from a vertex, skinned in the rest pose, to its heaviest joint */
        double dist = 0;
        for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
            int best = 0;
            for (int k = 1; k < 4; ++k)
                if (mesh->weights[v * 4 + k] > mesh->weights[v * 4 + best]) best = k;
            pp_vec3 p = pp_v3(mesh->positions[v * 3], mesh->positions[v * 3 + 1], mesh->positions[v * 3 + 2]);
            uint16_t j = mesh->joints[v * 4 + best];
            if (j >= jc) continue;
            pp_mat4 skin;
            pp_mat4_mul(&skin, &rest[j], &imp->skeleton.inverse_bind[j]);
            dist += pp_v3_len(pp_v3_sub(pp_mat4_point(&skin, p), pp_mat4_translation(&rest[j])));
        }
        if (mesh->vertex_count) dist /= mesh->vertex_count;
        PP_CHECK_MSG(dist < hi - lo, "mesh %s: vertices %g m from their joints (figure %g m tall)", mesh->name, dist,
                     hi - lo);
        double worst = 0;
        uint32_t bad_joint = 0;
        for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
            double s = 0;
            for (int k = 0; k < 4; ++k) {
                s += mesh->weights[v * 4 + k];
                if (mesh->joints[v * 4 + k] >= imp->skeleton.joint_count) ++bad_joint;
            }
            if (fabs(s - 1) > worst) worst = fabs(s - 1);
        }
        PP_CHECK_MSG(worst < 1e-5, "mesh %s: weights off by %g", mesh->name, worst);
        PP_CHECK_EQ_INT(bad_joint, 0);
        for (uint32_t i = 0; i < mesh->index_count; ++i)
            if (mesh->indices[i] >= mesh->vertex_count) {
                PP_CHECK_MSG(0, "mesh %s: index out of range", mesh->name);
                break;
            }
    }
    free(rest);
}

/* Imports clips from path onto imp and checks loop flag, frame count and FK. */
static void check_clips(pp_imported *imp, const char *path, const char *const *anims, int n, double fk_tol) {
    pp_gltf *g = NULL;
    pp_diag d = {0};
    pp_gltf_load_desc ld = {.skip_meshes = 1};
    PP_CHECK(pp_gltf_load(path, &ld, &g, &d) == PP_OK);
    if (!g) return;
    for (int i = 0; i < n; ++i) {
        pp_import_clip_desc cd = {.source_path = path, .animation = anims[i], .loop = -1};
        pp_result r = pp_import_clip(imp, &cd, &d);
        PP_CHECK_MSG(r == PP_OK, "%s: %s", anims[i], d.message);
        if (r) continue;
        const pp_clip *c = &imp->clips[imp->clip_count - 1];
        int32_t ai = ref_anim(g, anims[i]);
        PP_CHECK(ai >= 0);
        if (ai < 0) continue;
        float dur = g->animations[ai].end - g->animations[ai].start;
        PP_CHECK_MSG(pp_clip_validate(c, imp->skeleton.joint_count, &d) == PP_OK, "%s", d.message);
        /* uniform sources: the source's keys are frames (the faithful rate is a multiple of the key rate) */
        uint32_t keys = 0;
        for (uint32_t sm = 0; sm < g->animations[ai].sampler_count; ++sm)
            if (g->animations[ai].samplers[sm].key_count > keys + 1) keys = g->animations[ai].samplers[sm].key_count - 1;
        PP_CHECK_MSG(keys > 0 && c->frame_count > 1 && (c->frame_count - 1) % keys == 0,
                     "%s: %u frames for %u source intervals", anims[i], c->frame_count, keys);
        PP_CHECK_NEAR(c->duration, dur, 1e-6);
        PP_CHECK_MSG(c->flags & PP_CLIP_LOOP, "%s: loop not detected", anims[i]);
        PP_CHECK(memcmp(c->frames, c->frames + (size_t)(c->frame_count - 1) * c->joint_count,
                        c->joint_count * sizeof(pp_transform)) == 0);
        if (fk_tol > 0) {
            int ok = 0;
            double e = fk_error(imp, c, path, anims[i], &ok);
            PP_CHECK_MSG(ok && e <= fk_tol, "%s: FK differs from the node tree by %g m", anims[i], e);
            printf("  %s: %u frames, FK vs node tree max %.2g m\n", anims[i], c->frame_count, e);
        }
    }
    pp_gltf_free(g);
}

static void test_knight(void) {
    char path[1024];
    if (!shared("kaykit-knight/Knight.glb", path, sizeof path)) {
        return;
    }
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, &(pp_import_desc){.frame_rate = 30}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(imp->skeleton.joint_count, 41);
    PP_CHECK(pp_skeleton_validate(&imp->skeleton, &d) == PP_OK);
    PP_CHECK(imp->left_foot >= 0 && strcmp(imp->skeleton.joint_names[imp->left_foot], "foot.l") == 0);
    PP_CHECK(imp->right_foot >= 0 && strcmp(imp->skeleton.joint_names[imp->right_foot], "foot.r") == 0);
    PP_CHECK(imp->left_hand >= 0 && strcmp(imp->skeleton.joint_names[imp->left_hand], "hand.l") == 0);
    PP_CHECK(imp->root_joint >= 0 && strcmp(imp->skeleton.joint_names[imp->root_joint], "hips") == 0);
    PP_CHECK(imp->mesh_count > 0);
    PP_CHECK(imp->texture_count >= 1);
    for (uint32_t t = 0; t < imp->texture_count; ++t) {
        uint32_t w = imp->textures[t].width, h = imp->textures[t].height;
        PP_CHECK(w > 0 && w <= 1024 && (w & (w - 1)) == 0 && h > 0 && h <= 1024 && (h & (h - 1)) == 0);
    }
    check_weights(imp);
    /* the bind pose: FK of the rest pose times the inverse bind matrix is ~ identity for skin joints */
    pp_mat4 *model = malloc(imp->skeleton.joint_count * sizeof *model);
    test_fk(&imp->skeleton, imp->skeleton.rest, model);
    double worst = 0;
    for (uint32_t j = 0; j < imp->skeleton.joint_count; ++j) {
        pp_mat4 s;
        pp_mat4_mul(&s, &model[j], &imp->skeleton.inverse_bind[j]);
        pp_mat4 id = pp_mat4_identity();
        for (int k = 0; k < 16; ++k) worst = fmax(worst, fabs(s.m[k] - id.m[k]));
    }
    free(model);
    PP_CHECK_MSG(worst < 1e-3, "rest * inverse bind off identity by %g", worst);
    static const char *anims[] = {"Idle", "Walking_A", "Running_A"};
    check_clips(imp, path, anims, 3, 1e-4);
    pp_import_destroy(imp);
}

static void test_kaykit_libraries(void) {
    char knight[1024], lib[1024], manny[1024];
    if (!shared("kaykit-knight/Knight.glb", knight, sizeof knight) ||
        !shared("kaykit-rig-medium/Med_MovementBasic.glb", lib, sizeof lib) ||
        !shared("kaykit-rig-medium/mannequin/manny_med_mod.gltf", manny, sizeof manny)) {
        return;
    }
    static const char *anims[] = {"Walking_A", "Running_A", "Jump_Idle"};
    /* the mannequin: every joint exists in the library, the rig is the same: FK matches the library's node tree */
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(manny, &(pp_import_desc){.skip_meshes = 0}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        PP_CHECK_EQ_INT(imp->skeleton.joint_count, 21);
        PP_CHECK(imp->texture_count == 1); /* external PNG next to the .gltf */
        check_weights(imp);
        check_clips(imp, lib, anims, 3, 1e-3);
        PP_CHECK(!has_warning(imp, "keep the rest pose", NULL));
        pp_import_destroy(imp);
    }
    /* the Knight: 41 joints, the library animates 23 of them by name; the rest keep the rest pose */
    r = pp_import_character(knight, &(pp_import_desc){.skip_meshes = 1}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    check_clips(imp, lib, anims, 2, 0.0);
    PP_CHECK(has_warning(imp, lib, "keep the rest pose"));
    /* the library's Walking_A on the Knight ~ the Knight's own Walking_A (same animation set) */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Walking_A", .name = "own_walk", .loop = -1}, &d);
    PP_CHECK(r == PP_OK);
    const pp_clip *a = &imp->clips[0], *b = find_clip(imp, "own_walk");
    if (b && a->frame_count == b->frame_count) {
        uint32_t jc = imp->skeleton.joint_count;
        pp_mat4 *ma = malloc(2 * jc * sizeof *ma), *mb = ma + jc;
        int32_t foot = imp->left_foot;
        double worst = 0;
        for (uint32_t f = 0; f < a->frame_count; ++f) {
            test_fk(&imp->skeleton, a->frames + (size_t)f * jc, ma);
            test_fk(&imp->skeleton, b->frames + (size_t)f * jc, mb);
            worst = fmax(worst, pp_v3_len(pp_v3_sub(pp_mat4_translation(&ma[foot]), pp_mat4_translation(&mb[foot]))));
        }
        free(ma);
        PP_CHECK_MSG(worst < 0.05, "library walk vs own walk: left foot differs by %g m", worst);
    }
    pp_import_destroy(imp);
}

/* CMU mocap onto the Knight through a joint map (BVH source, glTF target). */
static void test_bvh_onto_gltf(void) {
    char knight[1024], bvh[1024];
    if (!shared("kaykit-knight/Knight.glb", knight, sizeof knight) || !shared("cmu-bvh/131_01.bvh", bvh, sizeof bvh))
        return;
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(knight, &(pp_import_desc){.skip_meshes = 1}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    static const char *const map[] = {"Hips", "hips", "LowerBack", "spine", "Spine1", "chest", "Head", "head",
                                      "LeftUpLeg", "upperleg.l", "LeftLeg", "lowerleg.l", "LeftFoot", "foot.l",
                                      "RightUpLeg", "upperleg.r", "RightLeg", "lowerleg.r", "RightFoot", "foot.r",
                                      NULL, NULL};
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = bvh, .name = "mocap", .loop = -1,
                                                   .extract_root_motion = 1, .joint_map = map}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        const pp_clip *c = &imp->clips[0];
        PP_CHECK(pp_clip_validate(c, imp->skeleton.joint_count, &d) == PP_OK);
        PP_CHECK(c->flags & PP_CLIP_ROOT_MOTION);
        PP_CHECK(has_warning(imp, bvh, "CMU units"));
        PP_CHECK(has_warning(imp, bvh, "keep the rest pose"));
        /* the hips travel is scaled by the hips-height ratio (Knight ~0.4 m, CMU ~0.95 m) */
        pp_vec3 e = c->root_motion[c->frame_count - 1].position;
        double travel = hypot(e.x, e.z);
        PP_CHECK_MSG(travel > 0.5 && travel < 2.0, "travel %g m", travel);
        /* a plausible walk on the Knight: hips near their rest height, feet below the hips,
         * the head above them (a retarget that ignored the rest frames would fold the legs) */
        PP_CHECK(pp_import_clip(imp, &(pp_import_clip_desc){.source_path = bvh, .name = "mocap_walk", .joint_map = map,
                                                            .start_time = 4.0f, .end_time = 5.5f}, &d) == PP_OK);
        c = find_clip(imp, "mocap_walk");
        if (!c) {
            pp_import_destroy(imp);
            return;
        }
        uint32_t jc = imp->skeleton.joint_count;
        pp_mat4 *m = malloc(jc * sizeof *m);
        int32_t hips = imp->root_joint, head = pp_skeleton_find_joint(&imp->skeleton, "head");
        test_fk(&imp->skeleton, imp->skeleton.rest, m);
        float hips_rest = m[hips].m[13];
        double worst_hips = 0, max_foot = -1, min_head = 10;
        for (uint32_t f = 0; f < c->frame_count; ++f) {
            test_fk(&imp->skeleton, c->frames + (size_t)f * jc, m);
            worst_hips = fmax(worst_hips, fabs(m[hips].m[13] - hips_rest));
            max_foot = fmax(max_foot, fmax(m[imp->left_foot].m[13], m[imp->right_foot].m[13]) - m[hips].m[13]);
            if (head >= 0) min_head = fmin(min_head, m[head].m[13] - m[hips].m[13]);
        }
        free(m);
        PP_CHECK_MSG(worst_hips < 0.1, "hips %g m off their rest height", worst_hips);
        PP_CHECK_MSG(max_foot < -0.1, "a foot came within %g m of the hips' height", max_foot);
        PP_CHECK_MSG(min_head > 0.4, "head only %g m above the hips", min_head);
        /* joints the map does not name keep the rest pose */
        int32_t hand = imp->left_hand;
        PP_CHECK(hand >= 0 && memcmp(&c->frames[(size_t)10 * c->joint_count + (uint32_t)hand],
                                     &imp->skeleton.rest[hand], sizeof(pp_transform)) == 0);
    }
    /* without the map no name matches (CMU "Hips" vs KayKit "hips"): refused, nothing added */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = bvh, .name = "unmapped"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_MSG(strstr(d.message, "joint map") != NULL, "%s", d.message);
    PP_CHECK_EQ_INT(imp->clip_count, 2);
    pp_import_destroy(imp);
}

static void test_robot_expressive(void) {
    char path[1024];
    if (!shared("robot-expressive/RobotExpressive.glb", path, sizeof path)) {
        return;
    }
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, NULL, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK(pp_skeleton_validate(&imp->skeleton, &d) == PP_OK);
    PP_CHECK(imp->warning_count > 0);
    PP_CHECK(has_warning(imp, path, "renormalised"));
    PP_CHECK(has_warning(imp, path, "ignored as glTF requires"));
    PP_CHECK(imp->mesh_count > 0);
    check_weights(imp);
    PP_CHECK(imp->left_foot >= 0 && strcmp(imp->skeleton.joint_names[imp->left_foot], "Foot.L") == 0);
    PP_CHECK(imp->right_foot >= 0 && strcmp(imp->skeleton.joint_names[imp->right_foot], "Foot.R") == 0);
    static const char *anims[] = {"Idle", "Walking", "Running"};
    check_clips(imp, path, anims, 3, 1e-4);
    pp_import_destroy(imp);
}

static void test_quaternius(void) {
    char path[1024];
    if (!shared("quaternius-character/Character.glb", path, sizeof path)) {
        return;
    }
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, NULL, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(imp->skeleton.joint_count, 29);
    PP_CHECK(pp_skeleton_validate(&imp->skeleton, &d) == PP_OK);
    check_weights(imp);
    /* "Idle" finds "CharacterArmature|Idle" */
    static const char *anims[] = {"Idle", "Walk", "Run"};
    check_clips(imp, path, anims, 3, 1e-4);
    pp_import_destroy(imp);
}

/* The project's own puppet carries COLOR_0 (left limbs blue, right red): the importer must
 * bring the colours along so that the bake and the viewer show them. */
static void test_puppet_vertex_colors(void) {
    pp_imported *imp = NULL;
    pp_diag diag = {0};
    pp_import_desc desc = {0};
    pp_result r = pp_import_character(PP_SOURCE_DIR "/content/puppet/puppet.glb", &desc, &imp, &diag);
    PP_CHECK_MSG(r == PP_OK, "%s", diag.message);
    if (r != PP_OK) return;
    uint32_t colored = 0, blue = 0, red = 0;
    for (uint32_t m = 0; m < imp->mesh_count; ++m) {
        const pp_mesh *mesh = &imp->meshes[m];
        if (!mesh->colors) continue;
        ++colored;
        for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
            const uint8_t *c = mesh->colors + (size_t)v * 4;
            if (c[2] > c[0] + 60 && c[2] > c[1]) ++blue;
            if (c[0] > c[2] + 60 && c[0] > c[1] + 60) ++red;
        }
    }
    PP_CHECK(colored > 0);
    PP_CHECK(blue > 100);
    PP_CHECK(red > 100);
    pp_import_destroy(imp);
}

/* split_rig.gltf is cubic_rig.gltf with 'Cubic' split into one unnamed animation per
 * channel (0: bone.translation, 1: root.scale, 2: root.rotation) plus 3 'Armature|Clash'
 * driving bone.translation again: selection by index, merging, frames and ranges. */
static void test_clip_selection(void) {
    pp_imported *ref = NULL, *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(fixture("cubic_rig.gltf"), &(pp_import_desc){.frame_rate = 10, .skip_meshes = 1},
                                      &ref, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) r = pp_import_clip(ref, &(pp_import_clip_desc){.animation = "Cubic", .loop = 0}, &d);
    if (r == PP_OK)
        r = pp_import_character(fixture("split_rig.gltf"), &(pp_import_desc){.frame_rate = 10, .skip_meshes = 1}, &imp,
                                &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) {
        pp_import_destroy(ref);
        return;
    }
    /* the animations as --inspect lists them */
    pp_import_animation_info *info = NULL;
    uint32_t count = 0;
    PP_CHECK(pp_import_animations(fixture("split_rig.gltf"), &info, &count, &d) == PP_OK);
    PP_CHECK_EQ_INT(count, 4);
    if (count == 4) {
        PP_CHECK(info[0].name[0] == '\0' && strcmp(info[3].name, "Armature|Clash") == 0);
        PP_CHECK_NEAR(info[0].duration, 2.0, 1e-6);
        PP_CHECK_EQ_INT(info[0].frame_count, 3); /* keys at 0, 1, 2 s */
        PP_CHECK_EQ_INT(info[1].frame_count, 2);
        PP_CHECK_EQ_INT(info[2].channel_count, 1);
    }
    free(info);
    char list[256];
    PP_CHECK(pp_import_list_animations(fixture("split_rig.gltf"), list, sizeof list, &d) == PP_OK);
    PP_CHECK_MSG(strcmp(list, "#0 (unnamed), #1 (unnamed), #2 (unnamed), Armature|Clash") == 0, "%s", list);
    /* a list too short for every name ends with "and N more", never half a name */
    PP_CHECK(pp_import_list_animations(fixture("split_rig.gltf"), list, 40, &d) == PP_OK);
    PP_CHECK_MSG(strcmp(list, "#0 (unnamed), #1 (unnamed) and 2 more") == 0, "%s", list);
    /* merging 0, 1, 2 gives back 'Cubic' exactly */
    const uint32_t three[] = {0, 1, 2};
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "merged", .animation_indices = three,
                                                   .animation_index_count = 3, .loop = 0}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    const pp_clip *m = find_clip(imp, "merged"), *c = &ref->clips[0];
    PP_CHECK(m != NULL);
    if (m) {
        PP_CHECK_EQ_INT(m->frame_count, c->frame_count);
        PP_CHECK_NEAR(m->duration, c->duration, 1e-6);
        size_t n = (size_t)c->frame_count * c->joint_count;
        double worst = 0;
        for (size_t i = 0; i < n && m->frame_count == c->frame_count; ++i) {
            const pp_transform *a = &m->frames[i], *b = &c->frames[i];
            double e = fabs(a->translation.x - b->translation.x) + fabs(a->translation.y - b->translation.y) +
                       fabs(a->rotation.y - b->rotation.y) + fabs(a->rotation.w - b->rotation.w) +
                       fabs(a->scale.x - b->scale.x);
            if (e > worst) worst = e;
        }
        PP_CHECK_MSG(worst < 1e-6, "merged clip differs from 'Cubic' by %g", worst);
    }
    /* one index: an unnamed animation alone (root.rotation: 0 -> 90 deg about Y) */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "rot", .animation_indices = (const uint32_t[]){2},
                                                   .animation_index_count = 1, .loop = 0}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    const pp_clip *rot = find_clip(imp, "rot");
    if (rot) {
        PP_CHECK_NEAR(rot->duration, 2.0, 1e-6);
        PP_CHECK_NEAR(rot->frames[1].translation.y, 1.0, 1e-6); /* bone keeps its rest */
        PP_CHECK_NEAR(fabs(rot->frames[(size_t)(rot->frame_count - 1) * 2].rotation.y), sin(PP_PI / 4), 1e-5);
    }
    /* root motion and loops see only the trimmed part: 0.5 .. 1.5 s turns 45 deg, not 90 */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "rot_part", .animation_indices = (const uint32_t[]){2},
                                                   .animation_index_count = 1, .extract_root_motion = 1,
                                                   .start_time = 0.5f, .end_time = 1.5f}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "rot_all", .animation_indices = (const uint32_t[]){2},
                                                   .animation_index_count = 1, .extract_root_motion = 1}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    const pp_clip *rp = find_clip(imp, "rot_part"), *ra = find_clip(imp, "rot_all");
    if (rp && ra) {
        PP_CHECK_EQ_INT(rp->frame_count, 11);
        PP_CHECK_NEAR(rp->root_motion[rp->frame_count - 1].yaw, PP_PI / 4, 1e-4);
        PP_CHECK_NEAR(ra->root_motion[ra->frame_count - 1].yaw, PP_PI / 2, 1e-4);
    }
    /* frames of a glTF take are its distinct key times: frames 1..2 of the merge = 1 .. 2 s */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "frames", .animation_indices = three,
                                                   .animation_index_count = 3, .use_frames = 1, .first_frame = 1,
                                                   .last_frame = 2, .loop = 0}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    const pp_clip *fr = find_clip(imp, "frames");
    c = &ref->clips[0];
    if (fr) {
        PP_CHECK_EQ_INT(fr->frame_count, 11);
        for (uint32_t f = 0; f < fr->frame_count; ++f)
            PP_CHECK_NEAR(fr->frames[f * 2 + 1].translation.x, c->frames[(f + 10) * 2 + 1].translation.x, 1e-5);
    }
    /* errors: about the animation, or about the range, with the figures */
    uint32_t before = imp->clip_count;
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "e1", .all_animations = 1}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_ANIMATION);
    PP_CHECK_MSG(strstr(d.message, "animations 0 (unnamed) and 3 'Armature|Clash' both drive node 'bone' translation"),
                 "%s", d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "e2", .animation_indices = (const uint32_t[]){9},
                                                   .animation_index_count = 1}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_ANIMATION);
    PP_CHECK_MSG(strstr(d.message, "animation index 9 is out of range: the file has 4 animations (0..3"), "%s",
                 d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "e3", .animation_indices = three,
                                                   .animation_index_count = 3, .use_frames = 1, .first_frame = 0,
                                                   .last_frame = 5}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_RANGE);
    PP_CHECK_MSG(strstr(d.message, "frames 0..5 are outside the take: it has 3 frames (0..2), 2 s"), "%s", d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "e4", .animation_indices = three,
                                                   .animation_index_count = 3, .start_time = 0.5f, .end_time = 2.5f},
                       &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_RANGE);
    PP_CHECK_MSG(strstr(d.message, "time range 0.5..2.5 s is outside the take: it lasts 2 s"), "%s", d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "e5", .animation = "(unnamed)"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_ANIMATION);
    /* 'Clash' finds 'Armature|Clash' (the unique part after '|') */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "clash", .animation = "Clash"}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    PP_CHECK_EQ_INT(imp->clip_count, before + 1);
    pp_import_destroy(imp);
    pp_import_destroy(ref);
}

/* Regression inputs of issue 17 (tests/fuzz/corpus/gltf/, from fuzzing): each is refused
 * with a message naming the declared length or the limit, before any decoder reads past
 * a buffer (ASan) or allocates from the wrapped size. */
static void test_fuzz_findings(void) {
    static const struct { const char *file; pp_result code; const char *says; } cases[] = {
        /* buffers[0].byteLength 392 -> 196: Draco read past tinygltf's copy */
        {"gltf_draco_overread_min.glb", PP_ERR_TRUNCATED, "extend past the end of buffer 0 (byteLength 196)"},
        /* one componentType 5126 -> 5127: a size wrapped, 4.3 GB allocated */
        {"gltf_draco_bad_componenttype_4GB.glb", PP_ERR_CORRUPT, "componentType 5127 is not a glTF component type"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char path[1024];
        snprintf(path, sizeof path, "%s/tests/fuzz/corpus/gltf/%s", PP_SOURCE_DIR, cases[i].file);
        pp_imported *imp = NULL;
        pp_diag d = {0};
        pp_result r = pp_import_character(path, NULL, &imp, &d);
        PP_CHECK_MSG(r == cases[i].code, "%s: %s (%s)", cases[i].file, pp_result_name(r), d.message);
        PP_CHECK_MSG(strstr(d.message, cases[i].says) != NULL, "%s: %s", cases[i].file, d.message);
        if (r == PP_OK) pp_import_destroy(imp);
    }
    /* the Draco quad with its buffer as a data: URI (a .gltf): pre-decoded and checked too */
    {
        char path[1024];
        snprintf(path, sizeof path, "%s/tests/fuzz/corpus/gltf/draco_quad_datauri.gltf", PP_SOURCE_DIR);
        pp_imported *q = NULL;
        pp_diag qd = {0};
        pp_result qr = pp_import_character(path, NULL, &q, &qd);
        PP_CHECK_MSG(qr == PP_OK, "%s", qd.message);
        if (qr == PP_OK) {
            PP_CHECK(q->mesh_count == 1 && q->meshes[0].vertex_count == 4);
            pp_import_destroy(q);
        }
    }
    /* one key at t = 1e6 s: a 160 MB pack before; now the clip's length is refused, named */
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(fixture("long4.gltf"), NULL, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Long"}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_LIMIT);
    PP_CHECK_MSG(strstr(d.message, "lasts 1e+06 s, more than the limit of 600 s") != NULL, "%s", d.message);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_RANGE);
    /* a part of it within the limit imports */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.animation = "Long", .name = "part", .end_time = 2.0f}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    pp_import_destroy(imp);
}

int main(void) {
    PP_RUN(test_puppet_vertex_colors);
    PP_RUN(test_fixture_interpolation);
    PP_RUN(test_fixture_mesh_repair);
    PP_RUN(test_fixture_unit_scale);
    PP_RUN(test_fixture_errors);
    PP_RUN(test_clip_selection);
    PP_RUN(test_draco_input);
    PP_RUN(test_gltf_mutations);
    PP_RUN(test_knight);
    PP_RUN(test_kaykit_libraries);
    PP_RUN(test_bvh_onto_gltf);
    PP_RUN(test_robot_expressive);
    PP_RUN(test_quaternius);
    PP_RUN(test_truncated_glb);
    PP_RUN(test_fuzz_findings);
    int rc = pp_test_finish();
    if (rc == 0 && g_shared_missing) pp_test_skip("../shared/data absent: the real-asset checks did not run");
    return rc;
}
