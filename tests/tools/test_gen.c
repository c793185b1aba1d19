/* test_gen.c: the generated default content (issue 3).
 *
 * In memory: the generator's own promises (rig names, weights, inverse binds, loops,
 * determinism, error paths). From the committed files: they equal a fresh generation,
 * and the puppet read back through the importer (pp_import) and posed by the runtime
 * core (pp_sample_run + pp_local_to_model_run + pp_skinning_run) meets the design:
 * stance-foot speed within 1% of extras.design_speed, contacts within one frame of
 * extras.contacts, swing feet above the ground, mesh above the ground within 1 cm in
 * every frame of every clip, no NaN anywhere. */
#include "pp_gen.h"
#include "pp_gen_motion.h"
#include "pp_gen_snowman.h"
#include "pp_gltf_write.h"
#include "pp_import.h"
#include "pp_pose.h"
#include "pp_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FPS 30.0f

static const char *const k_clips[7] = {"idle", "walk", "run", "idle_crouched", "walk_crouched", "get_up", "mid_jump"};

static uint8_t *read_all(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = n > 0 ? malloc((size_t)n) : NULL;
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *size = b ? (size_t)n : 0;
    return b;
}

static void content_path(const char *rel, char *out, size_t size) { snprintf(out, size, "%s/content/%s", PP_SOURCE_DIR, rel); }

/* ---- in memory ------------------------------------------------------------------- */

static void test_rig_and_mesh(void) {
    pp_gen_character *c = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_gen_puppet_create(&c, &d), PP_OK);
    if (!c) return;
    PP_CHECK(c->joint_count >= 20 && c->joint_count <= 30);
    static const char *const names[] = {"root", "pelvis", "spine", "chest", "neck", "head", "shoulder_l", "upper_arm_l",
                                        "forearm_l", "hand_l", "thigh_l", "shin_l", "foot_l", "toe_l", "shoulder_r",
                                        "upper_arm_r", "forearm_r", "hand_r", "thigh_r", "shin_r", "foot_r", "toe_r"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
        PP_CHECK_MSG(pp_gen_find_joint(c, names[i]) >= 0, "joint %s missing", names[i]);
    /* about 1 m tall: the highest vertex */
    float top = -1e9f, bottom = 1e9f;
    for (uint32_t v = 0; v < c->mesh.vertex_count; ++v) {
        top = fmaxf(top, c->mesh.positions[v * 3 + 1]);
        bottom = fminf(bottom, c->mesh.positions[v * 3 + 1]);
    }
    PP_CHECK(top > 0.9f && top < 1.1f);
    /* triangles wind counter-clockwise seen from outside: the normal made from the first
     * triangle touching the top vertex points up */
    uint32_t top_v = 0;
    for (uint32_t v = 0; v < c->mesh.vertex_count; ++v)
        if (c->mesh.positions[v * 3 + 1] > c->mesh.positions[top_v * 3 + 1]) top_v = v;
    for (uint32_t t = 0; t < c->mesh.index_count; t += 3) {
        const uint32_t *ix = c->mesh.indices + t;
        if (ix[0] != top_v && ix[1] != top_v && ix[2] != top_v) continue;
        pp_vec3 p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = pp_v3(c->mesh.positions[ix[k] * 3], c->mesh.positions[ix[k] * 3 + 1], c->mesh.positions[ix[k] * 3 + 2]);
        pp_vec3 n = pp_v3_cross(pp_v3_sub(p[1], p[0]), pp_v3_sub(p[2], p[0]));
        PP_CHECK(pp_v3_len(n) > 0.0f && n.y > 0.0f);
        PP_CHECK(c->mesh.normals[top_v * 3 + 1] > 0.9f);
        break;
    }
    PP_CHECK(bottom >= 0.0f && bottom < 0.01f);
    /* inverse binds undo the bind pose exactly */
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    pp_gen_fk(c, c->rest, model);
    for (uint32_t j = 0; j < c->joint_count; ++j) {
        pp_mat4 p;
        pp_mat4_mul(&p, &model[j], &c->inverse_bind[j]);
        pp_mat4 id = pp_mat4_identity();
        for (int k = 0; k < 16; ++k) PP_CHECK_NEAR(p.m[k], id.m[k], 1e-5);
    }
    /* <= 4 influences, weights sum to 1, several joints blended (smooth joints) */
    uint32_t blended = 0, left_blue = 0, right_red = 0;
    for (uint32_t v = 0; v < c->mesh.vertex_count; ++v) {
        float s = 0.0f;
        int nz = 0;
        for (int k = 0; k < 4; ++k) {
            s += c->mesh.weights[v * 4 + k];
            nz += c->mesh.weights[v * 4 + k] > 0.0f;
        }
        PP_CHECK_NEAR(s, 1.0, 1e-5);
        blended += nz > 1;
        const uint8_t *col = c->mesh.colors + v * 4;
        float x = c->mesh.positions[v * 3];
        if (col[2] > 150 && col[0] < 80 && x > 0.0f) ++left_blue;
        if (col[0] > 150 && col[2] < 80 && col[1] < 100 && x < 0.0f) ++right_red;
    }
    PP_CHECK(blended > c->mesh.vertex_count / 10);
    PP_CHECK(left_blue > 500 && right_red > 500); /* left/right readable */
    PP_CHECK_EQ_INT(c->clip_count, 7);
    for (int i = 0; i < 7; ++i) PP_CHECK_MSG(pp_gen_find_clip(c, k_clips[i]) >= 0, "clip %s missing", k_clips[i]);
    pp_gen_destroy(c);
}

static void test_deterministic_and_committed(void) {
    for (int which = 0; which < 3; ++which) {
        pp_gen_character *a = NULL, *b = NULL;
        pp_diag d = {0};
        static const char *const rel[3] = {"puppet/puppet.glb", "snowman/snowball_cage.glb", "snowman/snowman_rig.glb"};
        pp_result ra = which == 0 ? pp_gen_puppet_create(&a, &d) : which == 1 ? pp_gen_snowball_cage_create(&a, &d)
                                                                            : pp_gen_snowman_rig_create(NULL, &a, &d);
        pp_result rb = which == 0 ? pp_gen_puppet_create(&b, &d) : which == 1 ? pp_gen_snowball_cage_create(&b, &d)
                                                                            : pp_gen_snowman_rig_create(NULL, &b, &d);
        PP_CHECK_EQ_INT(ra, PP_OK);
        PP_CHECK_EQ_INT(rb, PP_OK);
        if (!a || !b) {
            pp_gen_destroy(a);
            pp_gen_destroy(b);
            continue;
        }
        uint8_t *ba = NULL, *bb = NULL;
        size_t na = 0, nb = 0;
        PP_CHECK_EQ_INT(pp_gen_encode_glb(a, &ba, &na, &d), PP_OK);
        PP_CHECK_EQ_INT(pp_gen_encode_glb(b, &bb, &nb, &d), PP_OK);
        PP_CHECK(na > 0 && na == nb && ba && bb && memcmp(ba, bb, na) == 0);
        char path[1024];
        content_path(rel[which], path, sizeof path);
        size_t nc = 0;
        uint8_t *bc = read_all(path, &nc);
        PP_CHECK_MSG(bc != NULL, "%s missing: run puppet-gen --all content", path);
        PP_CHECK_MSG(bc && nc == na && memcmp(bc, ba, na) == 0,
                     "%s differs from a fresh generation: regenerate with puppet-gen --all content", path);
        free(ba);
        free(bb);
        free(bc);
        pp_gen_destroy(a);
        pp_gen_destroy(b);
    }
}

static void test_snowman_parameters_and_errors(void) {
    pp_diag d = {0};
    pp_gen_character *s = NULL;
    pp_gen_snowman_desc big = {0.5f, 0.3f, 0.2f};
    PP_CHECK_EQ_INT(pp_gen_snowman_rig_create(&big, &s, &d), PP_OK);
    pp_gen_character *pup = NULL;
    PP_CHECK_EQ_INT(pp_gen_puppet_create(&pup, &d), PP_OK);
    if (s && pup) {
        /* the puppet's joints: same names, order and parents; its seven clips */
        PP_CHECK_EQ_INT(s->joint_count, pup->joint_count);
        for (uint32_t j = 0; j < s->joint_count && j < pup->joint_count; ++j) {
            PP_CHECK_MSG(!strcmp(s->joint_names[j], pup->joint_names[j]), "joint %u: %s vs %s", j, s->joint_names[j],
                         pup->joint_names[j]);
            PP_CHECK_EQ_INT(s->parents[j], pup->parents[j]);
        }
        PP_CHECK_EQ_INT(s->clip_count, pup->clip_count);
        int32_t head = pp_gen_find_joint(s, "head"), chest = pp_gen_find_joint(s, "chest"),
                pelvis = pp_gen_find_joint(s, "pelvis"), foot = pp_gen_find_joint(s, "foot_l");
        PP_CHECK(head >= 0 && chest >= 0 && pelvis >= 0 && foot >= 0);
        /* legs 4 * 0.5 = 2x the puppet's: pelvis at 2 * 0.46 = 0.92 m (the bottom ball's
         * centre); the spine extended to the body: chest at 0.92 + 0.5 + 0.3 - 2 * 0.15 * 0.3
         * = 1.63; the neck to the head: head centre 0.3 + 0.2 - 2 * 0.15 * 0.2 = 0.44 above */
        pp_vec3 pv = pp_gen_joint_bind_position(s, pelvis), ch = pp_gen_joint_bind_position(s, chest),
                hd = pp_gen_joint_bind_position(s, head);
        PP_CHECK_NEAR(pv.y, 0.92f, 1e-5);
        PP_CHECK_NEAR(ch.y, 1.63f, 1e-5);
        PP_CHECK_NEAR(hd.y - ch.y, 0.44f, 1e-5);
        /* the feet move exactly twice the puppet's in every locomotion clip (so the design
         * speeds double), and the body never goes into the floor */
        for (uint32_t i = 0; i < s->clip_count && i < pup->clip_count; ++i) {
            const pp_gen_clip *a = &pup->clips[i], *b = &s->clips[i];
            PP_CHECK(!strcmp(a->name, b->name) && a->key_count == b->key_count);
            PP_CHECK_NEAR(b->design_speed, 2.0f * a->design_speed, 1e-5);
            float worst = 0.0f, lowest = 1e9f;
            for (uint32_t k = 0; b->locomotion && k < b->key_count && k < a->key_count; ++k) {
                pp_mat4 ma[PP_GEN_MAX_JOINTS], mb[PP_GEN_MAX_JOINTS];
                pp_gen_fk(pup, a->frames + (size_t)k * pup->joint_count, ma);
                pp_gen_fk(s, b->frames + (size_t)k * s->joint_count, mb);
                pp_vec3 fa = pp_mat4_translation(&ma[foot]), fb = pp_mat4_translation(&mb[foot]);
                worst = fmaxf(worst, pp_v3_len(pp_v3_sub(fb, pp_v3_scale(fa, 2.0f))));
                lowest = fminf(lowest, pp_gen_mesh_min_y(s, mb));
            }
            PP_CHECK_MSG(worst < 1e-5f, "%s: foot off the scaled puppet's by %g m", b->name, (double)worst);
            if (b->locomotion) PP_CHECK_MSG(lowest > -0.004f, "%s: body %g m in the floor", b->name, (double)lowest);
        }
    }
    pp_gen_destroy(pup);
    pp_gen_destroy(s);
    s = NULL;
    /* the cage: 8 shared corners, 6 quads recorded in extras, quad q = triangles 2q, 2q+1 */
    pp_gen_character *cg = NULL;
    PP_CHECK_EQ_INT(pp_gen_snowball_cage_create(&cg, &d), PP_OK);
    if (cg) {
        PP_CHECK_EQ_INT(cg->mesh.vertex_count, 8);
        PP_CHECK_EQ_INT(cg->mesh.index_count, 36);
        const char *q = strstr(cg->extras_json, "\"quads\":[");
        PP_CHECK(q != NULL);
        for (uint32_t f = 0; q && f < 6; ++f) {
            unsigned v[4];
            q = strchr(q + 1, '[');
            if (f == 0 && q) q = strchr(q + 1, '[');
            PP_CHECK(q && sscanf(q, "[%u,%u,%u,%u]", &v[0], &v[1], &v[2], &v[3]) == 4);
            if (!q) break;
            const uint32_t *t = cg->mesh.indices + f * 6;
            PP_CHECK(t[0] == v[0] && t[1] == v[1] && t[2] == v[2] && t[3] == v[0] && t[4] == v[2] && t[5] == v[3]);
            /* faces point outward: the quad's normal agrees with its centre */
            pp_vec3 p[4];
            for (int k = 0; k < 4; ++k) p[k] = pp_v3(cg->mesh.positions[v[k] * 3], cg->mesh.positions[v[k] * 3 + 1], cg->mesh.positions[v[k] * 3 + 2]);
            pp_vec3 n = pp_v3_cross(pp_v3_sub(p[1], p[0]), pp_v3_sub(p[2], p[0]));
            PP_CHECK(pp_v3_dot(n, pp_v3_add(pp_v3_add(p[0], p[1]), pp_v3_add(p[2], p[3]))) > 0.0f);
        }
        pp_gen_destroy(cg);
    }
    pp_gen_snowman_desc bad = {NAN, 0.2f, 0.1f};
    PP_CHECK_EQ_INT(pp_gen_snowman_rig_create(&bad, &s, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(s == NULL && strstr(d.message, "radii") != NULL);
    pp_gen_snowman_desc topple = {0.1f, 0.5f, 0.1f};
    PP_CHECK_EQ_INT(pp_gen_snowman_rig_create(&topple, &s, &d), PP_ERR_INVALID_ARGUMENT);
    /* a failed write leaves no file behind */
    pp_gen_character *cage = NULL;
    PP_CHECK_EQ_INT(pp_gen_snowball_cage_create(&cage, &d), PP_OK);
    if (cage) {
        const char *bad_path = PP_BINARY_DIR "/no_such_dir/cage.glb";
        PP_CHECK_EQ_INT(pp_gen_write_glb(cage, bad_path, &d), PP_ERR_IO);
        FILE *f = fopen(bad_path, "rb");
        PP_CHECK(f == NULL);
        if (f) fclose(f);
        /* a corrupted character is refused before anything is written */
        const char *out = PP_BINARY_DIR "/test_gen_corrupt.glb";
        remove(out);
        cage->mesh.positions[5] = NAN;
        PP_CHECK_EQ_INT(pp_gen_write_glb(cage, out, &d), PP_ERR_CORRUPT);
        f = fopen(out, "rb");
        PP_CHECK(f == NULL);
        if (f) fclose(f);
        pp_gen_destroy(cage);
    }
}

/* The shim refuses bad documents with a code, and its reader reports what it cannot find. */
static void test_gltf_shim_errors(void) {
    pp_diag d = {0};
    uint8_t *bytes = NULL;
    size_t size = 0;
    pp_gltfw_node nodes[2] = {{"a", -1, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}, -1, -1},
                              {"b", 0, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}, -1, -1}};
    const float times[3] = {0.0f, 0.5f, 1.0f}, bad_times[3] = {0.0f, 0.5f, 0.5f};
    const float values[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0};
    pp_gltfw_channel ch = {1, PP_GLTFW_TRANSLATION, 3, times, values};
    pp_gltfw_animation an = {"move", 1, &ch, "{\"design_speed\":0.5}"};
    pp_gltfw_doc doc = {"test", NULL, 2, nodes, 0, NULL, 0, NULL, 1, &an};
    PP_CHECK_EQ_INT(pp_gltf_encode_glb(&doc, &bytes, &size, &d), PP_OK);
    PP_CHECK(bytes && size > 20 && memcmp(bytes, "glTF", 4) == 0);
    const char *path = PP_BINARY_DIR "/test_gen_shim.glb";
    PP_CHECK_EQ_INT(pp_gltf_write_glb(path, &doc, &d), PP_OK);
    char out[256];
    PP_CHECK_EQ_INT(pp_gltfw_read_animation_extras(path, "move", out, sizeof out, &d), PP_OK);
    PP_CHECK(strcmp(out, "{\"design_speed\":0.5}") == 0);
    PP_CHECK_EQ_INT(pp_gltfw_read_animation_extras(path, "nope", out, sizeof out, &d), PP_ERR_NOT_FOUND);
    PP_CHECK_EQ_INT(pp_gltfw_read_animation_extras(path, "move", out, 4, &d), PP_ERR_LIMIT);
    PP_CHECK_EQ_INT(pp_gltfw_read_animation_extras(PP_BINARY_DIR "/no_such.glb", "move", out, sizeof out, &d), PP_ERR_PARSE);
    free(bytes);
    bytes = NULL;
    ch.times = bad_times;
    PP_CHECK_EQ_INT(pp_gltf_encode_glb(&doc, &bytes, &size, &d), PP_ERR_INVALID_ARGUMENT);
    PP_CHECK(bytes == NULL && strstr(d.message, "increasing") != NULL);
    ch.times = times;
    an.extras_json = "{not json";
    PP_CHECK_EQ_INT(pp_gltf_encode_glb(&doc, &bytes, &size, &d), PP_ERR_INVALID_ARGUMENT);
    an.extras_json = NULL;
    nodes[0].parent = 1; /* a parent after its child */
    PP_CHECK_EQ_INT(pp_gltf_encode_glb(&doc, &bytes, &size, &d), PP_ERR_INVALID_ARGUMENT);
    nodes[0].parent = -1;
    nodes[1].translation[1] = NAN;
    PP_CHECK_EQ_INT(pp_gltf_write_glb(PP_BINARY_DIR "/test_gen_shim_bad.glb", &doc, &d), PP_ERR_INVALID_ARGUMENT);
    FILE *f = fopen(PP_BINARY_DIR "/test_gen_shim_bad.glb", "rb");
    PP_CHECK(f == NULL);
    if (f) fclose(f);
    remove(path);
}

/* ---- from the file ---------------------------------------------------------------- */

typedef struct recorded {
    int locomotion;
    float speed;
    uint32_t count;
    char joint[4][32];
    float start[4], end[4];
} recorded;

static float json_number(const char *json, const char *key, int *found) {
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(json, pat);
    *found = p != NULL;
    return p ? strtof(p + strlen(pat), NULL) : 0.0f;
}

/* Reads extras.design_speed and extras.contacts as written in the file. */
static int read_recorded(const char *path, const char *clip, recorded *r) {
    char json[4096];
    pp_diag d = {0};
    memset(r, 0, sizeof *r);
    if (pp_gltfw_read_animation_extras(path, clip, json, sizeof json, &d) != PP_OK) return 0;
    int found;
    r->speed = json_number(json, "design_speed", &found);
    r->locomotion = found;
    const char *p = strstr(json, "\"contacts\":[");
    while (p && r->count < 4) {
        p = strchr(p, '{');
        if (!p) break;
        const char *e = strchr(p, '}');
        char obj[256];
        size_t n = (size_t)(e - p);
        if (!e || n >= sizeof obj) break;
        memcpy(obj, p, n);
        obj[n] = '\0';
        const char *j = strstr(obj, "\"joint\":\"");
        if (j) {
            j += 9;
            size_t k = 0;
            while (j[k] && j[k] != '"' && k < 31) r->joint[r->count][k] = j[k], ++k;
            r->joint[r->count][k] = '\0';
        }
        r->start[r->count] = json_number(obj, "start", &found);
        r->end[r->count] = json_number(obj, "end", &found);
        r->count++;
        p = e;
    }
    return 1;
}

typedef struct posed {
    uint32_t frames;            /* keys */
    pp_vec3 *joint;             /* [frames * joints] model-space positions */
    float *mesh_min;            /* [frames] lowest skinned vertex */
    pp_vec3 *head_up, *head_fwd;/* [frames] the head's model-space +Y and +Z */
} posed;

static int pose_clip(const pp_imported *imp, const pp_clip *clip, int32_t head, posed *out) {
    const pp_skeleton *sk = &imp->skeleton;
    const uint32_t jc = sk->joint_count, n = clip->frame_count;
    out->frames = n;
    out->joint = calloc((size_t)n * jc, sizeof(pp_vec3));
    out->mesh_min = calloc(n, sizeof(float));
    out->head_up = calloc(n, sizeof(pp_vec3));
    out->head_fwd = calloc(n, sizeof(pp_vec3));
    pp_transform *local = calloc(jc, sizeof *local);
    pp_mat4 *model = calloc(jc, sizeof *model), *skin = calloc(jc, sizeof *skin);
    int ok = out->joint && out->mesh_min && out->head_up && out->head_fwd && local && model && skin;
    for (uint32_t f = 0; ok && f < n; ++f) {
        pp_sample_job sj = {clip, n > 1 ? (float)f / (float)(n - 1) : 0.0f, local, jc};
        if (clip->flags & PP_CLIP_LOOP) sj.ratio = (float)(f % (n - 1)) / (float)(n - 1); /* wrap: key n-1 == key 0 */
        pp_local_to_model_job lj = {sk, local, model, jc, NULL};
        pp_skinning_job kj = {sk, model, skin, jc};
        ok = pp_sample_run(&sj) == PP_OK && pp_local_to_model_run(&lj) == PP_OK && pp_skinning_run(&kj) == PP_OK;
        for (uint32_t j = 0; ok && j < jc; ++j) {
            for (int k = 0; k < 16; ++k) ok = ok && isfinite(model[j].m[k]);
            out->joint[(size_t)f * jc + j] = pp_mat4_translation(&model[j]);
        }
        if (ok) {
            out->head_up[f] = pp_v3_normalize(pp_v3(model[head].m[4], model[head].m[5], model[head].m[6]));
            out->head_fwd[f] = pp_v3_normalize(pp_v3(model[head].m[8], model[head].m[9], model[head].m[10]));
        }
        float lo = INFINITY;
        for (uint32_t mi = 0; ok && mi < imp->mesh_count; ++mi) {
            const pp_mesh *m = &imp->meshes[mi];
            for (uint32_t v = 0; v < m->vertex_count; ++v) {
                pp_vec3 p = pp_v3(m->positions[v * 3], m->positions[v * 3 + 1], m->positions[v * 3 + 2]);
                float y = 0.0f;
                for (int k = 0; k < 4; ++k) {
                    float w = m->weights[v * 4 + k];
                    if (w != 0.0f) y += w * pp_mat4_point(&skin[m->joints[v * 4 + k]], p).y;
                }
                ok = ok && isfinite(y);
                lo = fminf(lo, y);
            }
        }
        out->mesh_min[f] = lo;
    }
    free(local);
    free(model);
    free(skin);
    return ok;
}

static void test_file_motion(void) {
    char path[1024];
    content_path("puppet/puppet.glb", path, sizeof path);
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_import_desc desc = {0};
    desc.frame_rate = FPS;
    PP_CHECK_EQ_INT(pp_import_character(path, &desc, &imp, &d), PP_OK);
    if (!imp) {
        fprintf(stderr, "%s\n", d.message);
        return;
    }
    PP_CHECK_EQ_INT(imp->warning_count, 0);
    for (uint32_t w = 0; w < imp->warning_count; ++w) fprintf(stderr, "import warning: %s\n", imp->warnings[w]);
    PP_CHECK(imp->mesh_count == 1 && imp->meshes[0].joints && imp->meshes[0].weights);
    const pp_skeleton *sk = &imp->skeleton;
    const uint32_t jc = sk->joint_count;
    PP_CHECK_MSG(pp_skeleton_validate(sk, &d) == PP_OK, "%s", d.message);
    PP_CHECK(jc >= 20 && jc <= 30);
    const int32_t root = pp_skeleton_find_joint(sk, "root"), pelvis = pp_skeleton_find_joint(sk, "pelvis");
    const int32_t head = pp_skeleton_find_joint(sk, "head");
    const int32_t feet[2] = {pp_skeleton_find_joint(sk, "foot_l"), pp_skeleton_find_joint(sk, "foot_r")};
    const int32_t hands[2] = {pp_skeleton_find_joint(sk, "hand_l"), pp_skeleton_find_joint(sk, "hand_r")};
    const int32_t shoulders[2] = {pp_skeleton_find_joint(sk, "shoulder_l"), pp_skeleton_find_joint(sk, "shoulder_r")};
    PP_CHECK(root >= 0 && pelvis >= 0 && head >= 0 && feet[0] >= 0 && feet[1] >= 0 && hands[0] >= 0 && shoulders[1] >= 0);
    if (root < 0 || pelvis < 0 || head < 0 || feet[0] < 0 || feet[1] < 0 || hands[0] < 0 || hands[1] < 0 || shoulders[0] < 0 ||
        shoulders[1] < 0) {
        pp_import_destroy(imp);
        return;
    }
    float durations[7] = {0}, mean_pelvis[7] = {0};
    for (int ci = 0; ci < 7; ++ci) {
        pp_import_clip_desc cd = {0};
        cd.animation = k_clips[ci];
        cd.loop = -1;
        PP_CHECK_MSG(pp_import_clip(imp, &cd, &d) == PP_OK, "%s: %s", k_clips[ci], d.message);
        if (imp->clip_count != (uint32_t)ci + 1) break;
        const pp_clip *clip = &imp->clips[ci];
        const int loop = (clip->flags & PP_CLIP_LOOP) != 0;
        PP_CHECK_MSG(loop == (strcmp(k_clips[ci], "get_up") != 0), "%s: loop flag %d", k_clips[ci], loop);
        durations[ci] = clip->duration;
        PP_CHECK_MSG(pp_clip_validate(clip, jc, &d) == PP_OK, "%s: %s", k_clips[ci], d.message);
        PP_CHECK_NEAR(clip->duration * FPS, (float)(clip->frame_count - 1), 1e-3); /* keys at 30 Hz */
        /* between keys too: sampling anywhere (and past the ends) gives finite poses */
        for (int k = -3; k <= 40; ++k) {
            pp_transform local[PP_GEN_MAX_JOINTS];
            pp_mat4 model[PP_GEN_MAX_JOINTS];
            pp_sample_job sj = {clip, (float)k * 0.0371f, local, PP_GEN_MAX_JOINTS};
            pp_local_to_model_job lj = {sk, local, model, PP_GEN_MAX_JOINTS, NULL};
            PP_CHECK(jc <= PP_GEN_MAX_JOINTS && pp_sample_run(&sj) == PP_OK && pp_local_to_model_run(&lj) == PP_OK);
            for (uint32_t j = 0; j < jc && j < PP_GEN_MAX_JOINTS; ++j)
                for (int e = 0; e < 16; ++e) PP_CHECK(isfinite(model[j].m[e]));
        }
        posed P = {0};
        PP_CHECK_MSG(pose_clip(imp, clip, head, &P), "%s: sampling gave NaN or failed", k_clips[ci]);
        if (!P.joint) continue;
        const uint32_t n = P.frames, N = n - 1; /* cycle frames */
#define JP(f, j) P.joint[(size_t)(f) * jc + (uint32_t)(j)]
        /* the mesh stays above the ground in every frame of every clip */
        for (uint32_t f = 0; f < n; ++f)
            PP_CHECK_MSG(P.mesh_min[f] >= -0.01f, "%s frame %u: mesh %.4f m below the ground", k_clips[ci], f,
                         (double)-P.mesh_min[f]);
        /* the root stays put (in place) */
        for (uint32_t f = 0; f < n; ++f) PP_CHECK(pp_v3_len(JP(f, root)) < 1e-6f);
        for (uint32_t f = 0; f < n; ++f) mean_pelvis[ci] += JP(f, pelvis).y / (float)n;
        recorded rec;
        PP_CHECK(read_recorded(path, k_clips[ci], &rec));
        if (rec.locomotion) {
            PP_CHECK_EQ_INT(rec.count, 2);
            for (uint32_t c = 0; c < rec.count && c < 2; ++c) {
                const int32_t foot = pp_skeleton_find_joint(sk, rec.joint[c]);
                PP_CHECK_MSG(foot == feet[c], "%s: contact %u names '%s'", k_clips[ci], c, rec.joint[c]);
                if (foot < 0) continue;
                float ymin = INFINITY;
                for (uint32_t f = 0; f < N; ++f) ymin = fminf(ymin, JP(f, foot).y);
                /* detected contact: on the ground and sliding at the design speed */
                int in[256] = {0};
                uint32_t count = 0;
                for (uint32_t f = 0; f < N && N <= 256; ++f) {
                    int low = JP(f, foot).y <= ymin + 0.001f;
                    float vb = (JP(f, foot).z - JP((f + N - 1) % N, foot).z) * FPS;
                    float va = (JP((f + 1) % N, foot).z - JP(f, foot).z) * FPS;
                    float tol = 0.02f * rec.speed + 0.005f;
                    in[f] = low && (fabsf(vb + rec.speed) <= tol || fabsf(va + rec.speed) <= tol);
                    count += (uint32_t)in[f];
                }
                float ds = 0.0f, de = 1.0f;
                if (count < N) {
                    uint32_t s = 0;
                    while (s < N && !(in[s] && !in[(s + N - 1) % N])) ++s;
                    uint32_t e = s, len = 0;
                    while (in[e % N] && len < N) ++e, ++len;
                    ds = (float)s / (float)N;
                    de = (float)((e - 1) % N) / (float)N;
                    /* one contact per cycle per foot */
                    PP_CHECK_MSG(len == count, "%s %s: contact split in pieces", k_clips[ci], rec.joint[c]);
                }
                const float frame = 1.0f / (float)N + 1e-4f;
                float dstart = fabsf(ds - rec.start[c]), dend = fabsf(de - rec.end[c]);
                dstart = fminf(dstart, 1.0f - dstart);
                dend = fminf(dend, 1.0f - dend);
                if (count == N) dend = fabsf(de - rec.end[c]);
                PP_CHECK_MSG(dstart <= frame && dend <= frame, "%s %s: contact [%.3f, %.3f] measured, [%.3f, %.3f] recorded",
                             k_clips[ci], rec.joint[c], (double)ds, (double)de, (double)rec.start[c], (double)rec.end[c]);
                if (c == 0) PP_CHECK_NEAR(rec.start[c], 0.0, 1e-6); /* the left foot plants at phase 0 */
                /* stance speed relative to the root: every frame of the recorded stance */
                pp_contact rc = {0, rec.start[c], rec.end[c]};
                const int whole = rec.start[c] == 0.0f && rec.end[c] >= 1.0f;
                float vmin = INFINITY, vmax = -INFINITY;
                for (uint32_t f = 0; f < N; ++f) {
                    float r0 = (float)f / (float)N, r1 = (float)(f + 1) / (float)N;
                    if (r1 >= 1.0f) r1 -= 1.0f;
                    if (!whole && !(pp_contact_active(&rc, r0 + 1e-5f) && pp_contact_active(&rc, r1 - 1e-5f))) continue;
                    pp_vec3 a = pp_v3_sub(JP(f, foot), JP(f, root)), b = pp_v3_sub(JP((f + 1) % N, foot), JP((f + 1) % N, root));
                    float v = -(b.z - a.z) * FPS;
                    vmin = fminf(vmin, v);
                    vmax = fmaxf(vmax, v);
                    PP_CHECK(fabsf(b.x - a.x) < 1e-4f && fabsf(b.y - a.y) < 1e-4f);
                }
                PP_CHECK_MSG(vmin <= vmax, "%s: no stance frames", k_clips[ci]);
                if (rec.speed > 0.0f)
                    PP_CHECK_MSG(vmin >= 0.99f * rec.speed && vmax <= 1.01f * rec.speed,
                                 "%s %s: stance speed %.4f..%.4f m/s, design %.4f", k_clips[ci], rec.joint[c],
                                 (double)vmin, (double)vmax, (double)rec.speed);
                else
                    PP_CHECK(vmin > -1e-4f && vmax < 1e-4f);
                /* swing feet never below the ground and clearly lifted mid-swing */
                float peak = 0.0f;
                for (uint32_t f = 0; f < N; ++f) {
                    PP_CHECK(JP(f, foot).y >= ymin - 1e-4f);
                    if (!in[f]) peak = fmaxf(peak, JP(f, foot).y - ymin);
                }
                if (count < N) PP_CHECK_MSG(peak > 0.03f, "%s %s: swing lifts %.3f m only", k_clips[ci], rec.joint[c], (double)peak);
            }
            if (!strcmp(k_clips[ci], "run")) {
                /* a flight phase: frames where neither foot is planted */
                pp_contact l = {0, rec.start[0], rec.end[0]}, r = {0, rec.start[1], rec.end[1]};
                int flight = 0;
                for (uint32_t f = 0; f < N; ++f) flight += !pp_contact_active(&l, (float)f / (float)N) && !pp_contact_active(&r, (float)f / (float)N);
                PP_CHECK(flight >= 2);
            }
            if (rec.speed > 0.0f) {
                /* pelvis bobs; arms swing opposite to the legs */
                float lo = INFINITY, hi = -INFINITY;
                for (uint32_t f = 0; f < N; ++f) lo = fminf(lo, JP(f, pelvis).y), hi = fmaxf(hi, JP(f, pelvis).y);
                PP_CHECK(hi - lo > 0.005f);
                /* at phase 0 the left foot is forward: the right hand is ahead of the left */
                PP_CHECK(JP(0, feet[0]).z > JP(0, feet[1]).z && JP(0, hands[1]).z > JP(0, hands[0]).z);
                uint32_t h = N / 2;
                PP_CHECK(JP(h, feet[1]).z > JP(h, feet[0]).z && JP(h, hands[0]).z > JP(h, hands[1]).z);
                /* the head is stabilised: it keeps its orientation within 2 degrees while the
                 * pelvis bobs, sways and turns under it */
                for (uint32_t f = 0; f < N; ++f)
                    PP_CHECK_MSG(pp_v3_dot(P.head_up[f], P.head_up[0]) > cosf(2.0f * PP_PI / 180.0f) &&
                                     pp_v3_dot(P.head_fwd[f], P.head_fwd[0]) > cosf(2.0f * PP_PI / 180.0f),
                                 "%s frame %u: the head turns with the body", k_clips[ci], f);
            }
        } else if (!strcmp(k_clips[ci], "mid_jump")) {
            for (uint32_t f = 0; f < n; ++f) {
                PP_CHECK(P.mesh_min[f] > 0.10f); /* airborne, legs tucked */
                for (int s = 0; s < 2; ++s) PP_CHECK(JP(f, hands[s]).y > JP(f, shoulders[s]).y); /* arms up */
            }
        } else if (!strcmp(k_clips[ci], "get_up")) {
            PP_CHECK(clip->duration >= 1.5f && clip->duration <= 2.5f);
            PP_CHECK(JP(0, head).y < 0.25f && JP(0, pelvis).y < 0.2f);        /* lying */
            PP_CHECK(JP(N, head).y > 0.75f && JP(N, pelvis).y > 0.4f);        /* standing */
            PP_CHECK(JP(0, head).z < JP(0, pelvis).z - 0.3f);                /* on the back, head behind */
        }
        free(P.joint);
        free(P.mesh_min);
        free(P.head_up);
        free(P.head_fwd);
#undef JP
    }
    /* different cycle durations; crouched clips keep the pelvis low */
    for (int a = 0; a < 5; ++a)
        for (int b = a + 1; b < 5; ++b) PP_CHECK_MSG(fabsf(durations[a] - durations[b]) > 0.05f, "%s and %s last as long", k_clips[a], k_clips[b]);
    PP_CHECK(mean_pelvis[3] < mean_pelvis[0] - 0.1f && mean_pelvis[4] < mean_pelvis[1] - 0.05f);
    pp_import_destroy(imp);
}

int main(void) {
    PP_RUN(test_rig_and_mesh);
    PP_RUN(test_deterministic_and_committed);
    PP_RUN(test_snowman_parameters_and_errors);
    PP_RUN(test_gltf_shim_errors);
    PP_RUN(test_file_motion);
    return pp_test_finish();
}
