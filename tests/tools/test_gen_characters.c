/* test_gen_characters.c: the two characters puppet-gen makes for issue 11, the quadruped
 * and the puppet exported facing -Z.
 *
 * In memory: the quadruped's rig (four leg chains hip/shoulder -> knee/elbow ->
 * hock/wrist -> paw, the paw the lowest joint and a leaf), its clips and contacts, its
 * design figures. From the committed files: both equal a fresh generation (glb and
 * design.json), import without warnings, and, posed by the runtime core (pp_sample_run +
 * pp_local_to_model_run + pp_skinning_run): the quadruped's planted paws slide at the
 * design speed within 1% with the hocks above 8 cm and the mesh on the ground; every
 * joint and vertex of the -Z puppet is the puppet's turned 180 degrees about +Y, in every
 * key of every clip, and only its root joint carries the turn. The Python check
 * (check_gen_glb.py) measures the same from the file with no project code. */
#include "pp_gen.h"
#include "pp_gen_motion.h"
#include "pp_gen_quadruped.h"
#include "pp_import.h"
#include "pp_pose.h"
#include "pp_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FPS 30.0f

static const char *const k_quad_clips[4] = {"idle", "walk", "trot", "gallop"};
static const char *const k_paws[4] = {"front_paw_l", "front_paw_r", "hind_paw_l", "hind_paw_r"};
static const char *const k_puppet_clips[7] = {"idle", "walk", "run", "idle_crouched", "walk_crouched", "get_up", "mid_jump"};

static uint8_t *read_all(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = n > 0 ? malloc((size_t)n + 1) : NULL;
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) b[n] = 0;
    *size = b ? (size_t)n : 0;
    return b;
}

static void content_path(const char *rel, char *out, size_t size) { snprintf(out, size, "%s/content/%s", PP_SOURCE_DIR, rel); }

static pp_result make(int which, pp_gen_character **out, pp_diag *d) {
    if (which == 0) return pp_gen_quadruped_create(out, d);
    pp_result r = pp_gen_puppet_create(out, d);
    if (r == PP_OK) pp_gen_face_negative_z(*out);
    return r;
}

/* ---- in memory ------------------------------------------------------------------- */

static void test_quadruped_rig(void) {
    pp_gen_character *c = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_gen_quadruped_create(&c, &d), PP_OK);
    if (!c) return;
    static const char *const body[] = {"root", "pelvis", "spine", "chest", "neck", "head", "tail_1", "tail_2", "tail_3"};
    for (size_t i = 0; i < sizeof body / sizeof body[0]; ++i) PP_CHECK_MSG(pp_gen_find_joint(c, body[i]) >= 0, "%s missing", body[i]);
    static const char *const chain[4][4] = {{"front_upper_arm_l", "front_forearm_l", "front_wrist_l", "front_paw_l"},
                                            {"front_upper_arm_r", "front_forearm_r", "front_wrist_r", "front_paw_r"},
                                            {"hind_thigh_l", "hind_shin_l", "hind_hock_l", "hind_paw_l"},
                                            {"hind_thigh_r", "hind_shin_r", "hind_hock_r", "hind_paw_r"}};
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    pp_gen_fk(c, c->rest, model);
    for (int l = 0; l < 4; ++l) {
        int32_t j[4];
        for (int k = 0; k < 4; ++k) j[k] = pp_gen_find_joint(c, chain[l][k]);
        PP_CHECK(j[0] >= 0 && j[1] >= 0 && j[2] >= 0 && j[3] >= 0);
        if (j[0] < 0 || j[1] < 0 || j[2] < 0 || j[3] < 0) continue;
        PP_CHECK(c->parents[j[1]] == j[0] && c->parents[j[2]] == j[1] && c->parents[j[3]] == j[2]);
        PP_CHECK(c->parents[j[0]] == pp_gen_find_joint(c, l < 2 ? "chest" : "pelvis"));
        for (uint32_t k = 0; k < c->joint_count; ++k) PP_CHECK(c->parents[k] != j[3]); /* the paw is a leaf */
        /* the paw is the lowest joint of its chain, at the pad's height */
        PP_CHECK(model[j[3]].m[13] < model[j[2]].m[13] && model[j[2]].m[13] < model[j[1]].m[13]);
        PP_CHECK_NEAR(model[j[3]].m[13], PP_QUAD_PAW_Y, 1e-5);
        PP_CHECK((model[j[3]].m[12] > 0.0f) == ((l & 1) == 0)); /* left = +X */
        PP_CHECK((model[j[3]].m[14] > 0.0f) == (l < 2));        /* front = +Z */
    }
    /* about 0.6 m tall standing (idle's first pose), the pads on the ground */
    PP_CHECK_EQ_INT(c->clip_count, 4);
    for (int i = 0; i < 4; ++i) PP_CHECK_MSG(pp_gen_find_clip(c, k_quad_clips[i]) == i, "clip %s", k_quad_clips[i]);
    pp_gen_fk(c, c->clips[0].frames, model);
    float top = -1e9f;
    for (uint32_t v = 0; v < c->mesh.vertex_count; ++v) {
        pp_vec3 p = pp_v3(c->mesh.positions[v * 3], c->mesh.positions[v * 3 + 1], c->mesh.positions[v * 3 + 2]);
        pp_vec3 s = pp_v3(0, 0, 0);
        for (int k = 0; k < 4; ++k) {
            float w = c->mesh.weights[v * 4 + k];
            if (w == 0.0f) continue;
            pp_mat4 m;
            pp_mat4_mul(&m, &model[c->mesh.joints[v * 4 + k]], &c->inverse_bind[c->mesh.joints[v * 4 + k]]);
            s = pp_v3_add(s, pp_v3_scale(pp_mat4_point(&m, p), w));
        }
        top = fmaxf(top, s.y);
    }
    PP_CHECK_MSG(top > 0.55f && top < 0.68f, "standing height %.3f m", (double)top);
    PP_CHECK_NEAR(pp_gen_mesh_min_y(c, model), PP_QUAD_SOLE_Y, 1e-4);
    /* contacts: four per clip, one per paw; speeds grow idle < walk < trot < gallop; duty
     * factors walk 0.75 > trot 0.5 > gallop ~0.3 */
    const float duty_want[4] = {1.0f, 0.75f, 0.5f, 0.3125f};
    float prev_speed = -1.0f;
    for (int i = 0; i < 4; ++i) {
        const pp_gen_clip *g = &c->clips[i];
        PP_CHECK(g->loop && g->locomotion && g->contact_count == 4);
        PP_CHECK(g->design_speed > prev_speed);
        prev_speed = g->design_speed;
        for (uint32_t k = 0; k < g->contact_count && k < 4; ++k) {
            PP_CHECK(strcmp(c->joint_names[g->contacts[k].joint], k_paws[k]) == 0);
            float duty = g->contacts[k].end - g->contacts[k].start;
            if (i == 0) PP_CHECK(g->contacts[k].start == 0.0f && g->contacts[k].end == 1.0f);
            if (duty < 0.0f) duty += 1.0f;
            PP_CHECK_NEAR(duty, duty_want[i], 1e-6);
        }
    }
    /* the design figures say the same, from the same numbers */
    char *json = NULL;
    PP_CHECK_EQ_INT(pp_gen_design_json(c, &json, &d), PP_OK);
    PP_CHECK(json && strstr(json, "\"forward\": \"+z\"") && strstr(json, "\"design_speed\": 2.4, \"duty_factor\": 0.3125"));
    PP_CHECK(json && strstr(json, "{\"joint\": \"hind_paw_l\", \"start\": 0, \"end\": 0.75, \"duty\": 0.75}"));
    free(json);
    pp_gen_destroy(c);
}

static void test_committed(void) {
    static const char *const glb[2] = {"quadruped/quadruped.glb", "puppet_negz/puppet_negz.glb"};
    static const char *const design[2] = {"quadruped/design.json", "puppet_negz/design.json"};
    for (int which = 0; which < 2; ++which) {
        pp_gen_character *a = NULL, *b = NULL;
        pp_diag d = {0};
        PP_CHECK_EQ_INT(make(which, &a, &d), PP_OK);
        PP_CHECK_EQ_INT(make(which, &b, &d), PP_OK);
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
        content_path(glb[which], path, sizeof path);
        size_t nc = 0;
        uint8_t *bc = read_all(path, &nc);
        PP_CHECK_MSG(bc && nc == na && memcmp(bc, ba, na) == 0,
                     "%s differs from a fresh generation: regenerate with puppet-gen --all content", path);
        char *ja = NULL;
        PP_CHECK_EQ_INT(pp_gen_design_json(a, &ja, &d), PP_OK);
        content_path(design[which], path, sizeof path);
        size_t nj = 0;
        uint8_t *jc = read_all(path, &nj);
        PP_CHECK_MSG(ja && jc && nj == strlen(ja) && memcmp(jc, ja, nj) == 0,
                     "%s differs from a fresh generation: regenerate with puppet-gen --all content", path);
        PP_CHECK(ja && strstr(ja, which == 0 ? "\"forward\": \"+z\"" : "\"forward\": \"-z\""));
        free(ba);
        free(bb);
        free(bc);
        free(ja);
        free(jc);
        pp_gen_destroy(a);
        pp_gen_destroy(b);
    }
    /* a failed design write leaves no file */
    pp_gen_character *q = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_gen_quadruped_create(&q, &d), PP_OK);
    if (q) {
        const char *bad = PP_BINARY_DIR "/no_such_dir/design.json";
        PP_CHECK_EQ_INT(pp_gen_write_design_json(q, bad, &d), PP_ERR_IO);
        FILE *f = fopen(bad, "rb");
        PP_CHECK(f == NULL);
        if (f) fclose(f);
        pp_gen_destroy(q);
    }
}

/* ---- from the files ----------------------------------------------------------------- */

typedef struct posed {
    uint32_t frames, joints, vertices;
    pp_vec3 *joint;   /* [frames * joints] model space */
    pp_vec3 *vertex;  /* [frames * vertices] skinned (mesh 0), or NULL */
} posed;

static void posed_free(posed *p) {
    free(p->joint);
    free(p->vertex);
    memset(p, 0, sizeof *p);
}

/* Poses every key of clip ci with the runtime; skins the mesh when with_mesh. */
static int pose_keys(const pp_imported *imp, uint32_t ci, int with_mesh, posed *out) {
    const pp_skeleton *sk = &imp->skeleton;
    const pp_clip *clip = &imp->clips[ci];
    const uint32_t jc = sk->joint_count, n = clip->frame_count;
    const pp_mesh *m = imp->mesh_count ? &imp->meshes[0] : NULL;
    out->frames = n;
    out->joints = jc;
    out->vertices = with_mesh && m ? m->vertex_count : 0;
    out->joint = calloc((size_t)n * jc, sizeof(pp_vec3));
    out->vertex = out->vertices ? calloc((size_t)n * out->vertices, sizeof(pp_vec3)) : NULL;
    pp_transform *local = calloc(jc, sizeof *local);
    pp_mat4 *model = calloc(jc, sizeof *model), *skin = calloc(jc, sizeof *skin);
    int ok = out->joint && (!out->vertices || out->vertex) && local && model && skin;
    for (uint32_t f = 0; ok && f < n; ++f) {
        pp_sample_job sj = {clip, n > 1 ? (float)f / (float)(n - 1) : 0.0f, local, jc};
        pp_local_to_model_job lj = {sk, local, model, jc, NULL};
        pp_skinning_job kj = {sk, model, skin, jc};
        ok = pp_sample_run(&sj) == PP_OK && pp_local_to_model_run(&lj) == PP_OK && pp_skinning_run(&kj) == PP_OK;
        for (uint32_t j = 0; ok && j < jc; ++j) out->joint[(size_t)f * jc + j] = pp_mat4_translation(&model[j]);
        for (uint32_t v = 0; ok && v < out->vertices; ++v) {
            pp_vec3 p = pp_v3(m->positions[v * 3], m->positions[v * 3 + 1], m->positions[v * 3 + 2]), s = pp_v3(0, 0, 0);
            for (int k = 0; k < 4; ++k) {
                float w = m->weights[v * 4 + k];
                if (w != 0.0f) s = pp_v3_add(s, pp_v3_scale(pp_mat4_point(&skin[m->joints[v * 4 + k]], p), w));
            }
            out->vertex[(size_t)f * out->vertices + v] = s;
        }
    }
    free(local);
    free(model);
    free(skin);
    return ok;
}

static pp_imported *import_all(const char *rel, const char *const *clips, uint32_t count) {
    char path[1024];
    content_path(rel, path, sizeof path);
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_import_desc desc = {0};
    desc.frame_rate = FPS;
    PP_CHECK_MSG(pp_import_character(path, &desc, &imp, &d) == PP_OK, "%s: %s", path, d.message);
    if (!imp) return NULL;
    PP_CHECK_EQ_INT(imp->warning_count, 0);
    for (uint32_t w = 0; w < imp->warning_count; ++w) fprintf(stderr, "import warning: %s\n", imp->warnings[w]);
    PP_CHECK_MSG(pp_skeleton_validate(&imp->skeleton, &d) == PP_OK, "%s", d.message);
    for (uint32_t i = 0; i < count; ++i) {
        pp_import_clip_desc cd = {0};
        cd.animation = clips[i];
        cd.loop = -1;
        PP_CHECK_MSG(pp_import_clip(imp, &cd, &d) == PP_OK, "%s %s: %s", rel, clips[i], d.message);
        if (imp->clip_count != i + 1) break;
        PP_CHECK_MSG(pp_clip_validate(&imp->clips[i], imp->skeleton.joint_count, &d) == PP_OK, "%s", d.message);
    }
    PP_CHECK_EQ_INT(imp->clip_count, count);
    if (imp->clip_count != count) {
        pp_import_destroy(imp);
        return NULL;
    }
    return imp;
}

static void test_quadruped_file(void) {
    pp_imported *imp = import_all("quadruped/quadruped.glb", k_quad_clips, 4);
    pp_gen_character *c = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_gen_quadruped_create(&c, &d), PP_OK);
    if (!imp || !c) {
        pp_import_destroy(imp);
        pp_gen_destroy(c);
        return;
    }
    const pp_skeleton *sk = &imp->skeleton;
    const int32_t root = pp_skeleton_find_joint(sk, "root");
    int32_t paw[4], hock[4];
    for (int l = 0; l < 4; ++l) {
        paw[l] = pp_skeleton_find_joint(sk, k_paws[l]);
        hock[l] = paw[l] >= 0 ? sk->parents[paw[l]] : -1;
    }
    PP_CHECK(root >= 0 && paw[0] >= 0 && paw[1] >= 0 && paw[2] >= 0 && paw[3] >= 0);
    if (root < 0 || paw[0] < 0 || paw[1] < 0 || paw[2] < 0 || paw[3] < 0) goto done;
    for (uint32_t ci = 0; ci < 4; ++ci) {
        const pp_gen_clip *g = &c->clips[ci];
        PP_CHECK((imp->clips[ci].flags & PP_CLIP_LOOP) != 0);
        posed P = {0};
        PP_CHECK_MSG(pose_keys(imp, ci, 1, &P), "%s: posing failed", k_quad_clips[ci]);
        if (!P.joint || P.frames != g->key_count) {
            PP_CHECK(P.frames == g->key_count);
            posed_free(&P);
            continue;
        }
        const uint32_t N = P.frames - 1, jc = P.joints;
#define JP(f, j) P.joint[(size_t)(f) * jc + (uint32_t)(j)]
        float lo = INFINITY;
        for (uint32_t f = 0; f < P.frames; ++f) {
            PP_CHECK(pp_v3_len(JP(f, root)) < 1e-6f); /* in place */
            for (uint32_t v = 0; v < P.vertices; ++v) lo = fminf(lo, P.vertex[(size_t)f * P.vertices + v].y);
            for (int l = 0; l < 4; ++l)
                PP_CHECK_MSG(JP(f, hock[l]).y > 0.08f, "%s key %u: %s at %.3f m", k_quad_clips[ci], f, sk->joint_names[hock[l]],
                             (double)JP(f, hock[l]).y);
        }
        PP_CHECK_MSG(lo > -0.003f && lo < 0.003f, "%s: lowest point %.4f m", k_quad_clips[ci], (double)lo);
        for (int l = 0; l < 4; ++l) {
            const pp_contact *ct = &g->contacts[l];
            const int whole = ct->start == 0.0f && ct->end >= 1.0f;
            float vmin = INFINITY, vmax = -INFINITY;
            for (uint32_t f = 0; f < N; ++f) {
                const float r0 = (float)f / (float)N, r1 = (float)(f + 1) / (float)N;
                if (!whole && !(pp_contact_active(ct, r0 + 1e-5f) && pp_contact_active(ct, r1 - 1e-5f))) continue;
                const pp_vec3 a = JP(f, paw[l]), b = JP(f + 1, paw[l]);
                const float v = -(b.z - a.z) * FPS;
                vmin = fminf(vmin, v);
                vmax = fmaxf(vmax, v);
                PP_CHECK(fabsf(b.x - a.x) < 1e-4f && fabsf(b.y - a.y) < 1e-4f);
                PP_CHECK_NEAR(a.y, PP_QUAD_PAW_Y, 1e-4);
            }
            PP_CHECK(vmin <= vmax);
            if (g->design_speed > 0.0f)
                PP_CHECK_MSG(vmin >= 0.99f * g->design_speed && vmax <= 1.01f * g->design_speed,
                             "%s %s: stance %.4f..%.4f m/s, design %.4f", k_quad_clips[ci], k_paws[l], (double)vmin,
                             (double)vmax, (double)g->design_speed);
            else
                PP_CHECK(vmin > -1e-4f && vmax < 1e-4f);
            /* swing paws stay above their planted height */
            for (uint32_t f = 0; f < N; ++f) PP_CHECK(JP(f, paw[l]).y >= PP_QUAD_PAW_Y - 1e-4f);
        }
#undef JP
        posed_free(&P);
    }
done:
    pp_gen_destroy(c);
    pp_import_destroy(imp);
}

static void test_negz_is_the_puppet_turned(void) {
    pp_imported *a = import_all("puppet/puppet.glb", k_puppet_clips, 7);
    pp_imported *b = import_all("puppet_negz/puppet_negz.glb", k_puppet_clips, 7);
    if (!a || !b) {
        pp_import_destroy(a);
        pp_import_destroy(b);
        return;
    }
    const pp_skeleton *sa = &a->skeleton, *sb = &b->skeleton;
    PP_CHECK_EQ_INT(sa->joint_count, sb->joint_count);
    const int32_t root = pp_skeleton_find_joint(sb, "root");
    PP_CHECK(root >= 0 && sb->parents[root] < 0);
    if (sa->joint_count != sb->joint_count || root < 0) goto done;
    /* the turn lives in the root's rest rotation: 180 degrees about +Y; the rest is the puppet's */
    for (uint32_t j = 0; j < sb->joint_count; ++j) {
        PP_CHECK(strcmp(sa->joint_names[j], sb->joint_names[j]) == 0 && sa->parents[j] == sb->parents[j]);
        const pp_quat q = sb->rest[j].rotation;
        if ((int32_t)j == root)
            PP_CHECK(fabsf(fabsf(q.y) - 1.0f) < 1e-6f && fabsf(q.x) < 1e-6f && fabsf(q.z) < 1e-6f && fabsf(q.w) < 1e-6f);
        else
            PP_CHECK(fabsf(pp_quat_dot(q, sa->rest[j].rotation)) > 1.0f - 1e-6f &&
                     pp_v3_len(pp_v3_sub(sb->rest[j].translation, sa->rest[j].translation)) < 1e-6f);
    }
    for (uint32_t ci = 0; ci < 7; ++ci) {
        posed A = {0}, B = {0};
        const int with_mesh = ci == 1 || ci == 5; /* walk and get_up: every vertex of every key */
        PP_CHECK(pose_keys(a, ci, with_mesh, &A) && pose_keys(b, ci, with_mesh, &B));
        PP_CHECK(A.frames == B.frames && A.vertices == B.vertices);
        if (!A.joint || !B.joint || A.frames != B.frames || A.vertices != B.vertices) {
            posed_free(&A);
            posed_free(&B);
            continue;
        }
        float err = 0.0f;
        for (size_t i = 0; i < (size_t)A.frames * A.joints; ++i) {
            const pp_vec3 p = A.joint[i], q = B.joint[i];
            err = fmaxf(err, pp_v3_len(pp_v3_sub(q, pp_v3(-p.x, p.y, -p.z))));
        }
        for (size_t i = 0; i < (size_t)A.frames * A.vertices; ++i) {
            const pp_vec3 p = A.vertex[i], q = B.vertex[i];
            err = fmaxf(err, pp_v3_len(pp_v3_sub(q, pp_v3(-p.x, p.y, -p.z))));
        }
        PP_CHECK_MSG(err < 2e-5f, "%s: the -Z puppet is %.3g m off the turned puppet", k_puppet_clips[ci], (double)err);
        /* so it walks toward -Z: its planted left foot slides toward +Z */
        if (ci == 1) {
            const int32_t foot = pp_skeleton_find_joint(sb, "foot_l");
            PP_CHECK(foot >= 0 && B.joint[(size_t)1 * B.joints + (uint32_t)foot].z > B.joint[(uint32_t)foot].z);
        }
        posed_free(&A);
        posed_free(&B);
    }
done:
    pp_import_destroy(a);
    pp_import_destroy(b);
}

int main(void) {
    PP_RUN(test_quadruped_rig);
    PP_RUN(test_committed);
    PP_RUN(test_quadruped_file);
    PP_RUN(test_negz_is_the_puppet_turned);
    return pp_test_finish();
}
