/* test_bvh.c: the BVH reader (pp_bvh) and BVH import through pp_import.
 *
 * Inline texts check the grammar, channel orders and every error with its exact
 * file:line:col; the CMU clip from ../shared/data (skipped when absent) checks unit
 * detection, root-motion extraction (walking speed ~1 m/s) and FK against an
 * independent Euler-matrix evaluation written here. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "pp_bvh.h"
#include "pp_import.h"
#include "pp_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int g_shared_missing = 0;
static int shared(const char *rel, char *out, size_t size) {
    if (pp_test_shared_path(rel, out, size)) return 1;
    printf("  (../shared/data/%s absent: part skipped)\n", rel);
    g_shared_missing = 1;
    return 0;
}

/* ---- independent reference: 3x3 rotation matrices from Euler channels -------------- */

typedef struct m3 { double m[3][3]; } m3;

static m3 m3_axis(int axis, double deg) {
    double a = deg * 3.14159265358979323846 / 180.0, c = cos(a), s = sin(a);
    m3 r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    r.m[i][i] = c;
    r.m[i][j] = -s;
    r.m[j][i] = s;
    r.m[j][j] = c;
    return r;
}

static m3 m3_mul(m3 a, m3 b) {
    m3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            r.m[i][j] = 0;
            for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
        }
    return r;
}

static void m3_apply(m3 a, const double v[3], double out[3]) {
    for (int i = 0; i < 3; ++i) out[i] = a.m[i][0] * v[0] + a.m[i][1] * v[1] + a.m[i][2] * v[2];
}

/* Checks that q rotates a few vectors like the matrix does. */
static void check_rotation(pp_quat q, m3 r) {
    const double vs[3][3] = {{1, 0, 0}, {0, 1, 0}, {0.3, -0.5, 0.8}};
    for (int k = 0; k < 3; ++k) {
        double e[3];
        m3_apply(r, vs[k], e);
        pp_vec3 g = pp_quat_rotate(q, pp_v3((float)vs[k][0], (float)vs[k][1], (float)vs[k][2]));
        PP_CHECK_NEAR(g.x, e[0], 1e-5);
        PP_CHECK_NEAR(g.y, e[1], 1e-5);
        PP_CHECK_NEAR(g.z, e[2], 1e-5);
    }
}

static const char *k_minimal =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "\tJOINT LeftUpLeg\n"
    "\t{\n"
    "\t\tOFFSET 10 -5 0\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 -40 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.5\n"
    "1 90 3 30 40 50 10 20 30\n"
    "-1 90 -3 0 0 0 0 0 -45\n";

static void test_parse_minimal(void) {
    pp_bvh *b = NULL;
    pp_diag d = {0};
    pp_result r = pp_bvh_parse(k_minimal, strlen(k_minimal), "mini.bvh", &b, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(b->joint_count, 2);
    PP_CHECK_EQ_INT(b->channel_count, 9);
    PP_CHECK_EQ_INT(b->frame_count, 2);
    PP_CHECK_NEAR(b->frame_time, 0.5, 1e-7);
    PP_CHECK(strcmp(b->joints[1].name, "LeftUpLeg") == 0);
    PP_CHECK_EQ_INT(b->joints[1].parent, 0);
    PP_CHECK_EQ_INT(b->joints[1].first_channel, 6);
    PP_CHECK(b->joints[1].has_end_site);
    PP_CHECK_NEAR(pp_bvh_rest_height(b), 45.0, 1e-5);
    pp_transform t;
    pp_bvh_local(b, 0, 0, &t);
    PP_CHECK_NEAR(t.translation.x, 1, 1e-6);
    PP_CHECK_NEAR(t.translation.y, 90, 1e-6);
    PP_CHECK_NEAR(t.translation.z, 3, 1e-6);
    /* "Zrotation Yrotation Xrotation": R = Rz * Ry * Rx */
    check_rotation(t.rotation, m3_mul(m3_mul(m3_axis(2, 30), m3_axis(1, 40)), m3_axis(0, 50)));
    pp_bvh_local(b, 0, 1, &t);
    PP_CHECK_NEAR(t.translation.x, 10, 1e-6); /* no position channels: the OFFSET */
    PP_CHECK_NEAR(t.translation.y, -5, 1e-6);
    /* "Xrotation Yrotation Zrotation": R = Rx * Ry * Rz (a different rotation) */
    check_rotation(t.rotation, m3_mul(m3_mul(m3_axis(0, 10), m3_axis(1, 20)), m3_axis(2, 30)));
    pp_bvh_local(b, 1, 1, &t);
    check_rotation(t.rotation, m3_axis(2, -45));
    PP_CHECK_EQ_INT(pp_bvh_find_joint(b, "LeftUpLeg"), 1);
    PP_CHECK_EQ_INT(pp_bvh_find_joint(b, "RightUpLeg"), -1);
    pp_bvh_free(b);
}

static void test_units(void) {
    /* the same figure written in metres, centimetres and CMU units */
    const struct { float height; float scale; const char *unit; } cases[] = {
        {1.75f, 1.0f, "m"}, {172.0f, 0.01f, "cm"}, {30.5f, 0.056444f, "CMU units"}, {1700.0f, 0.001f, "mm"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char text[512];
        float h = cases[i].height;
        snprintf(text, sizeof text,
                 "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
                 "JOINT Head\n{\nOFFSET 0 %g 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 %g 0\n}\n}\n"
                 "JOINT LeftFoot\n{\nOFFSET 0 %g 0\nCHANNELS 1 Yrotation\n}\n}\n"
                 "MOTION\nFrames: 1\nFrame Time: 0.033333\n0 %g 0 0\n",
                 (double)(h * 0.4f), (double)(h * 0.1f), (double)(-h * 0.5f), (double)(h * 0.5f));
        pp_bvh *b = NULL;
        pp_diag d = {0};
        pp_result r = pp_bvh_parse(text, strlen(text), "units.bvh", &b, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        if (r) continue;
        const char *unit = NULL;
        float s = pp_bvh_guess_unit_scale(b, &unit);
        PP_CHECK_NEAR(s, cases[i].scale, 1e-7);
        PP_CHECK(unit && strcmp(unit, cases[i].unit) == 0);
        PP_CHECK_EQ_INT(b->joints[1].channel_count, 0);
        pp_bvh_free(b);
    }
}

static void test_errors(void) {
    static const struct { const char *text; pp_result code; int line, col; } cases[] = {
        {"HIERARCH\n", PP_ERR_PARSE, 1, 1},
        {"", PP_ERR_TRUNCATED, 1, 1},
        {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Wrotation\n}\n", PP_ERR_PARSE, 5, 34},
        {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 7 Xrotation\n", PP_ERR_PARSE, 5, 12},
        {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 zero 0\n", PP_ERR_PARSE, 4, 12},
        {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xrotation\n", PP_ERR_TRUNCATED, 6, 1},
        {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xrotation\n  JOINT Hips\n  {\n", PP_ERR_PARSE, 6, 9},
        {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xrotation\n  Joint Leg\n", PP_ERR_PARSE, 6, 3},
        {"HIERARCHY\nROOT Hips\n{\n  CHANNELS 1 Xrotation\n}\nMOTION\n", PP_ERR_PARSE, 2, 6},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\nFrames: 2\n"
         "Frame Time: 0.1\n1 2\n3\n", PP_ERR_PARSE, 11, 1},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\nFrames: 2\n"
         "Frame Time: 0.1\n1 2\n3 nan\n", PP_ERR_PARSE, 11, 3},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\nFrames: 2\n"
         "Frame Time: 0.1\n1 2 3\n", PP_ERR_PARSE, 10, 5},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\nFrames: 3\n"
         "Frame Time: 0.1\n1 2\n3 4\n", PP_ERR_TRUNCATED, 12, 1},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: -1\n", PP_ERR_PARSE, 7, 9},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0\n0\n", PP_ERR_PARSE, 8, 13},
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 1e40\n", PP_ERR_PARSE, 8, 13},
        {"HIERARCHY\nMOTION\n", PP_ERR_PARSE, 2, 1},
        /* issue 17: a million declared frames in a few bytes: refused before the allocation */
        {"HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\nFrames: 1000000\n"
         "Frame Time: 0.1\n1 2\n", PP_ERR_TRUNCATED, 9, 13},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        pp_bvh *b = NULL;
        pp_diag d = {0};
        pp_result r = pp_bvh_parse(cases[i].text, strlen(cases[i].text), "bad.bvh", &b, &d);
        PP_CHECK_MSG(r == cases[i].code, "case %zu: %s, expected %s (%s)", i, pp_result_name(r),
                     pp_result_name(cases[i].code), d.message);
        PP_CHECK_MSG(d.line == cases[i].line && d.col == cases[i].col, "case %zu: at %d:%d, expected %d:%d (%s)", i,
                     d.line, d.col, cases[i].line, cases[i].col, d.message);
        char prefix[64];
        snprintf(prefix, sizeof prefix, "bad.bvh:%d:%d: error: ", cases[i].line, cases[i].col);
        PP_CHECK_MSG(strncmp(d.message, prefix, strlen(prefix)) == 0, "case %zu: '%s'", i, d.message);
        PP_CHECK(b == NULL);
        pp_bvh_free(b);
    }
    /* nesting and size limits */
    size_t cap = 64 * 1024, n = 0;
    char *deep = malloc(cap);
    n += (size_t)snprintf(deep + n, cap - n, "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\n");
    for (int k = 1; k < 400 && n + 64 < cap; ++k) n += (size_t)snprintf(deep + n, cap - n, "JOINT J%d\n{\nOFFSET 0 0 0\n", k);
    pp_bvh *b = NULL;
    pp_diag d = {0};
    pp_result r = pp_bvh_parse(deep, n, "deep.bvh", &b, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_LIMIT);
    free(deep);
    const char *big = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: 99999999\n";
    r = pp_bvh_parse(big, strlen(big), "big.bvh", &b, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_PARSE);
    r = pp_bvh_load("/nonexistent/x.bvh", &b, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
}

/* Mutated copies of a valid file: every outcome is a result code, never a crash. */
static void test_mutations(void) {
    size_t n = strlen(k_minimal);
    char *buf = malloc(n + 1);
    uint32_t seed = 12345u, ok = 0, failed = 0;
    for (int it = 0; it < 3000; ++it) {
        memcpy(buf, k_minimal, n + 1);
        size_t len = n;
        for (int m = 0; m < 3; ++m) {
            seed = seed * 1664525u + 1013904223u;
            size_t at = (seed >> 8) % n;
            seed = seed * 1664525u + 1013904223u;
            switch (seed >> 29) {
            case 0: len = at; break;                                   /* cut */
            case 1: buf[at] = (char)(seed >> 16); break;               /* any byte */
            case 2: buf[at] = "{}-.e9 \n"[(seed >> 16) % 8]; break;   /* plausible byte */
            default: buf[at] = ' '; break;
            }
        }
        pp_bvh *b = NULL;
        pp_diag d = {0};
        pp_result r = pp_bvh_parse(buf, len, "fuzz.bvh", &b, &d);
        if (r == PP_OK) {
            ++ok;
            PP_CHECK(b && b->frame_count >= 1 && b->joint_count >= 1);
            for (uint32_t j = 0; j < b->joint_count; ++j) PP_CHECK(b->joints[j].parent < (int32_t)j);
            pp_bvh_free(b);
        } else {
            ++failed;
            PP_CHECK(b == NULL && d.message[0] != '\0');
        }
    }
    PP_CHECK(ok > 0 && failed > 0);
    free(buf);
}

/* Feet, hands and the root found from joint names in the usual conventions. */
static void test_limb_names(void) {
    static const struct { const char *root, *lf, *rf, *lh, *rh; } sets[] = {
        {"Hips", "LeftFoot", "RightFoot", "LeftHand", "RightHand"},
        {"pelvis", "foot_l", "foot_r", "hand_l", "hand_r"},
        {"root", "L_Ankle", "R_Ankle", "L_Wrist", "R_Wrist"},
        {"mixamorig:Hips", "mixamorig:LeftFoot", "mixamorig:RightFoot", "mixamorig:LeftHand", "mixamorig:RightHand"},
        {"Hips", "Foot.L", "Foot.R", "Hand.L", "Hand.R"},
        {"Hips", "LToe", "RToe", "LHand", "RHand"},
    };
    char dir[] = "/tmp/pp_test_bvh_XXXXXX";
    PP_CHECK(mkdtemp(dir) != NULL);
    char path[1100];
    snprintf(path, sizeof path, "%s/names.bvh", dir);
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; ++i) {
        FILE *f = fopen(path, "wb");
        /* decoys first: IK targets and a leg chain named like the foot's parents */
        fprintf(f, "HIERARCHY\nROOT %s\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                   "JOINT ik_foot_target_l\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
                   "JOINT LegA\n{\nOFFSET 0.1 -0.4 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n"
                   "JOINT %s\n{\nOFFSET 0 -0.45 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n}\n}\n"
                   "JOINT LegB\n{\nOFFSET -0.1 -0.4 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n"
                   "JOINT %s\n{\nOFFSET 0 -0.45 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n}\n}\n"
                   "JOINT %s\n{\nOFFSET 0.5 0.5 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n}\n"
                   "JOINT %s\n{\nOFFSET -0.5 0.5 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n}\n}\n"
                   "MOTION\nFrames: 1\nFrame Time: 0.033333\n0 0.9 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n",
                sets[i].root, sets[i].lf, sets[i].rf, sets[i].lh, sets[i].rh);
        fclose(f);
        pp_imported *imp = NULL;
        pp_diag d = {0};
        pp_result r = pp_import_character(path, NULL, &imp, &d);
        PP_CHECK_MSG(r == PP_OK, "set %zu: %s", i, d.message);
        if (r) continue;
        const char *const *n = imp->skeleton.joint_names;
        PP_CHECK_MSG(imp->root_joint >= 0 && strcmp(n[imp->root_joint], sets[i].root) == 0, "set %zu root", i);
        PP_CHECK_MSG(imp->left_foot >= 0 && strcmp(n[imp->left_foot], sets[i].lf) == 0, "set %zu left foot", i);
        PP_CHECK_MSG(imp->right_foot >= 0 && strcmp(n[imp->right_foot], sets[i].rf) == 0, "set %zu right foot", i);
        PP_CHECK_MSG(imp->left_hand >= 0 && strcmp(n[imp->left_hand], sets[i].lh) == 0, "set %zu left hand", i);
        PP_CHECK_MSG(imp->right_hand >= 0 && strcmp(n[imp->right_hand], sets[i].rh) == 0, "set %zu right hand", i);
        pp_import_destroy(imp);
    }
    unlink(path);
    rmdir(dir);
}

/* ---- the CMU clip ------------------------------------------------------------------ */

/* World position of BVH joint j at source frame f, independently (Euler matrices). */
static void ref_world(const pp_bvh *b, uint32_t f, uint32_t j, double scale, double out[3]) {
    /* walk from the root down to j */
    uint32_t chain[64];
    int n = 0;
    for (int32_t k = (int32_t)j; k >= 0 && n < 64; k = b->joints[k].parent) chain[n++] = (uint32_t)k;
    m3 R = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    double p[3] = {0, 0, 0};
    for (int i = n - 1; i >= 0; --i) {
        const pp_bvh_joint *jt = &b->joints[chain[i]];
        const float *row = b->motion + (size_t)f * b->channel_count + jt->first_channel;
        double t[3] = {jt->offset.x, jt->offset.y, jt->offset.z};
        m3 L = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
        for (uint32_t c = 0; c < jt->channel_count; ++c) {
            int ch = jt->channels[c];
            if (ch < 3) t[ch] = row[c];
            else L = m3_mul(L, m3_axis(ch - 3, row[c]));
        }
        double rt[3];
        m3_apply(R, t, rt);
        for (int k = 0; k < 3; ++k) p[k] += rt[k] * scale;
        R = m3_mul(R, L);
    }
    memcpy(out, p, sizeof p);
}

static void fk(const pp_skeleton *sk, const pp_transform *local, pp_mat4 *out) {
    for (uint32_t i = 0; i < sk->joint_count; ++i) {
        pp_mat4 l = pp_mat4_from_transform(&local[i]);
        if (sk->parents[i] >= 0) pp_mat4_mul(&out[i], &out[sk->parents[i]], &l);
        else out[i] = l;
    }
}

static void test_cmu(void) {
    char path[1024], scaled[1024];
    if (!shared("cmu-bvh/131_01.bvh", path, sizeof path) || !shared("cmu-bvh/scaled_131_01.bvh", scaled, sizeof scaled))
        return;
    pp_bvh *b = NULL, *bs = NULL;
    pp_diag d = {0};
    PP_CHECK(pp_bvh_load(path, &b, &d) == PP_OK);
    PP_CHECK(pp_bvh_load(scaled, &bs, &d) == PP_OK);
    if (!b || !bs) {
        pp_bvh_free(b);
        pp_bvh_free(bs);
        return;
    }
    PP_CHECK_EQ_INT(b->joint_count, 31);
    PP_CHECK_EQ_INT(b->frame_count, 994);
    PP_CHECK_EQ_INT(b->channel_count, 96);
    const char *unit = NULL;
    PP_CHECK_NEAR(pp_bvh_guess_unit_scale(b, &unit), 0.056444, 1e-7);
    PP_CHECK(unit && strcmp(unit, "CMU units") == 0);
    PP_CHECK_NEAR(pp_bvh_guess_unit_scale(bs, NULL), 1.0, 1e-7);

    pp_imported *imp = NULL;
    pp_result r = pp_import_character(path, &(pp_import_desc){.frame_rate = 30}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) goto out;
    PP_CHECK_EQ_INT(imp->skeleton.joint_count, 31);
    PP_CHECK(pp_skeleton_validate(&imp->skeleton, &d) == PP_OK);
    PP_CHECK(imp->root_joint == 0 && strcmp(imp->skeleton.joint_names[0], "Hips") == 0);
    PP_CHECK(imp->left_foot >= 0 && strstr(imp->skeleton.joint_names[imp->left_foot], "Left"));
    PP_CHECK(imp->right_foot >= 0 && strstr(imp->skeleton.joint_names[imp->right_foot], "Right"));
    int warned = 0;
    for (uint32_t i = 0; i < imp->warning_count; ++i)
        if (strstr(imp->warnings[i], path) && strstr(imp->warnings[i], "CMU units")) warned = 1;
    PP_CHECK(warned);
    const uint32_t jc = imp->skeleton.joint_count;
    /* 1. in place as authored: FK at the first and last frame (exact source frames) */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = path, .name = "raw", .loop = -1}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    /* 2. with root motion */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = path, .name = "walk", .loop = -1,
                                                   .extract_root_motion = 1}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    /* 3. the metre-scaled file onto this skeleton, by joint names */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = scaled, .name = "walk_scaled", .loop = -1,
                                                   .extract_root_motion = 1}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (imp->clip_count != 3) goto out;
    const pp_clip *raw = &imp->clips[0], *walk = &imp->clips[1], *ws = &imp->clips[2];
    float dur = (float)(b->frame_count - 1) * b->frame_time;
    PP_CHECK_EQ_INT(raw->frame_count, (uint32_t)floor(dur * 30.0 + 0.5) + 1);
    PP_CHECK_NEAR(raw->duration, dur, 1e-4);
    PP_CHECK((raw->flags & PP_CLIP_LOOP) == 0); /* start, walk, stop: not a cycle */
    pp_mat4 *model = malloc(jc * sizeof *model);
    double worst = 0;
    const uint32_t frames[2] = {0, raw->frame_count - 1}, src_frames[2] = {0, b->frame_count - 1};
    for (int k = 0; k < 2; ++k) {
        fk(&imp->skeleton, raw->frames + (size_t)frames[k] * jc, model);
        for (uint32_t j = 0; j < jc; ++j) {
            double e[3];
            ref_world(b, src_frames[k], j, 0.056444, e);
            pp_vec3 g = pp_mat4_translation(&model[j]);
            worst = fmax(worst, fabs(g.x - e[0]) + fabs(g.y - e[1]) + fabs(g.z - e[2]));
        }
    }
    PP_CHECK_MSG(worst < 1e-4, "FK vs Euler reference: %g m", worst);
    /* root motion: flags, net travel equals the hips' own travel, the pose stays in place */
    PP_CHECK(walk->flags & PP_CLIP_ROOT_MOTION);
    PP_CHECK(walk->root_motion != NULL && walk->root_joint == 0);
    double h0[3], h1[3];
    ref_world(b, 0, 0, 0.056444, h0);
    ref_world(b, b->frame_count - 1, 0, 0.056444, h1);
    pp_root_sample last = walk->root_motion[walk->frame_count - 1];
    PP_CHECK_NEAR(last.position.x, h1[0] - h0[0], 0.01);
    PP_CHECK_NEAR(last.position.z, h1[2] - h0[2], 0.01);
    PP_CHECK_NEAR(last.position.y, 0.0, 1e-6);
    double drift = 0, peak = 0;
    for (uint32_t f = 0; f < walk->frame_count; ++f) {
        fk(&imp->skeleton, walk->frames + (size_t)f * jc, model);
        drift = fmax(drift, hypot(model[0].m[12], model[0].m[14]));
    }
    PP_CHECK_MSG(drift < 1e-3, "hips drift %g m in the in-place pose", drift);
    /* the walking part: best 1-second window of horizontal root speed ~ a human walk */
    uint32_t win = 30;
    for (uint32_t f = 0; f + win < walk->frame_count; ++f) {
        pp_vec3 a = walk->root_motion[f].position, c = walk->root_motion[f + win].position;
        double v = hypot(c.x - a.x, c.z - a.z) / (win * walk->duration / (walk->frame_count - 1));
        peak = fmax(peak, v);
    }
    printf("  131_01: %u frames, net travel %.2f m, walking speed (best 1 s) %.2f m/s, FK err %.1g m\n",
           walk->frame_count, hypot(last.position.x, last.position.z), peak, worst);
    PP_CHECK_MSG(peak > 0.8 && peak < 1.6, "walking speed %g m/s", peak);
    /* the scaled file agrees (different frame count by a few frames, same motion) */
    pp_root_sample ls = ws->root_motion[ws->frame_count - 1];
    double t0 = hypot(last.position.x, last.position.z), t1 = hypot(ls.position.x, ls.position.z);
    PP_CHECK_MSG(fabs(t0 - t1) < 0.05 * t0, "net travel %g m vs %g m (scaled file)", t0, t1);
    /* the walking part only (4.0 .. 5.5 s of the take) */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = path, .name = "walk_part", .extract_root_motion = 1,
                                                   .start_time = 4.0f, .end_time = 5.5f}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        const pp_clip *wp = &imp->clips[imp->clip_count - 1];
        PP_CHECK_EQ_INT(wp->frame_count, 46);
        PP_CHECK_NEAR(wp->duration, 1.5, 1e-5);
        PP_CHECK_MSG(wp->speed > 0.8f && wp->speed < 1.6f, "walk part speed %g m/s", wp->speed);
        fk(&imp->skeleton, wp->frames, model);
        double e[3];
        ref_world(b, 480, 0, 0.056444, e); /* 4.0 s at 120 Hz */
        PP_CHECK_NEAR(model[0].m[13], e[1], 1e-4);
        printf("  131_01 4.0-5.5 s: %u frames, root-motion speed %.2f m/s\n", wp->frame_count, wp->speed);
    }
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = path, .name = "bad_range", .end_time = 100.0f}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = path, .name = "bad_range", .start_time = 3.0f,
                                                   .end_time = 2.0f}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    free(model);
out:
    pp_import_destroy(imp);
    pp_bvh_free(b);
    pp_bvh_free(bs);
}

/* ---- root-motion heading: a synthetic hop with a known turn and speed ---------------- */

/* Writes a BVH hop of `frames` frames at 60 Hz in metres: the hips travel an arc whose
 * tangent turns by turn_deg in total (chord speed `speed` m/s; travel 0 = in place), face
 * along it (Yrotation), and pitch forward past the vertical (up to 100 deg) mid-take: the
 * motion that once unwrapped a +8 deg hop into -352 deg. */
static void write_hop(const char *path, uint32_t frames, double turn_deg, double speed, int travel, double sway_deg) {
    FILE *f = fopen(path, "wb");
    if (!f) return;
    fputs("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 1 0\n  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation "
          "Zrotation\n  JOINT Spine\n  {\n    OFFSET 0 0.5 0\n    CHANNELS 3 Yrotation Xrotation Zrotation\n"
          "    End Site\n    {\n      OFFSET 0 0.5 0\n    }\n  }\n  JOINT LeftUpLeg\n  {\n    OFFSET 0.1 -0.05 0\n"
          "    CHANNELS 3 Yrotation Xrotation Zrotation\n    JOINT LeftFoot\n    {\n      OFFSET 0 -0.9 0\n"
          "      CHANNELS 3 Yrotation Xrotation Zrotation\n      End Site\n      {\n        OFFSET 0 0 0.1\n      }\n"
          "    }\n  }\n  JOINT RightUpLeg\n  {\n    OFFSET -0.1 -0.05 0\n    CHANNELS 3 Yrotation Xrotation Zrotation\n"
          "    JOINT RightFoot\n    {\n      OFFSET 0 -0.9 0\n      CHANNELS 3 Yrotation Xrotation Zrotation\n"
          "      End Site\n      {\n        OFFSET 0 0 0.1\n      }\n    }\n  }\n}\nMOTION\n",
          f);
    fprintf(f, "Frames: %u\nFrame Time: %.9f\n", frames, 1.0 / 60.0);
    double T = (frames - 1) / 60.0, th = turn_deg * PP_PI / 180.0; /* duration, total turn */
    double R = speed * T / (2.0 * sin(th / 2.0)); /* chord = 2 R sin(th / 2) = speed * T */
    for (uint32_t i = 0; i < frames; ++i) {
        double u = (double)i / (frames - 1), h = th * u;
        double x = travel && th != 0.0 ? R * (1.0 - cos(h)) : 0.0;
        double z = !travel ? 0.0 : th != 0.0 ? R * sin(h) : speed * T * u;
        double pitch = 100.0 * sin(PP_PI * u) * sin(PP_PI * u);
        fprintf(f, "%.9f %.9f %.9f %.9f %.9f 0  0 -10 0  0 %.9f 0  0 0 0  0 %.9f 0  0 0 0\n", x,
                1.0 + 0.1 * sin(PP_PI * u), z, h * 180.0 / PP_PI + sway_deg * sin(2.0 * PP_PI * u), pitch, 20.0 * sin(2 * PP_PI * u),
                -20.0 * sin(2 * PP_PI * u));
    }
    fclose(f);
}

static void test_heading(void) {
    char dir[] = "/tmp/pp_test_hop_XXXXXX";
    if (!mkdtemp(dir)) {
        PP_CHECK_MSG(0, "mkdtemp failed");
        return;
    }
    char path[256], still[256], straight[256];
    snprintf(path, sizeof path, "%s/hop.bvh", dir);
    snprintf(straight, sizeof straight, "%s/straight_sway.bvh", dir);
    snprintf(still, sizeof still, "%s/turn_in_place.bvh", dir);
    write_hop(path, 241, 8.0, 0.356, 1, 0.0); /* 4 s */
    write_hop(still, 121, 8.0, 0.0, 0, 0.0);
    write_hop(straight, 121, 0.0, 0.8, 1, 12.0);
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, &(pp_import_desc){.frame_rate = 30, .unit_scale = 1}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "hop", .extract_root_motion = 1, .loop = 0}, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        r = pp_import_clip(imp, &(pp_import_clip_desc){.source_path = still, .name = "turn", .extract_root_motion = 1,
                                                       .loop = 0, .unit_scale = 1}, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    }
    /* a straight cycle whose hips sway 12 deg either way (and pitch past vertical): no turn */
    pp_imported *sti = NULL;
    if (pp_import_character(straight, &(pp_import_desc){.frame_rate = 30, .unit_scale = 1}, &sti, &d) == PP_OK &&
        pp_import_clip(sti, &(pp_import_clip_desc){.name = "straight", .extract_root_motion = 1, .loop = 0}, &d) ==
            PP_OK) {
        const pp_clip *st = &sti->clips[0];
        double sy = st->root_motion[st->frame_count - 1].yaw * 180.0 / PP_PI;
        printf("  synthetic straight walk, hips swaying +-12 deg: net turn %+.4f deg, speed %.4f m/s\n", sy, st->speed);
        PP_CHECK_MSG(fabs(sy) < 1e-3, "straight swaying walk turns %g deg", sy);
        PP_CHECK_NEAR(st->speed, 0.8, 1e-4);
    } else {
        PP_CHECK_MSG(0, "%s", d.message);
    }
    pp_import_destroy(sti);
    if (r == PP_OK && imp->clip_count == 2) {
        const pp_clip *hop = &imp->clips[0], *turn = &imp->clips[1];
        for (uint32_t i = 0; i < imp->warning_count; ++i) /* a steady take: no speed warning */
            PP_CHECK_MSG(!strstr(imp->warnings[i], "speed varies"), "%s", imp->warnings[i]);
        double yaw = hop->root_motion[hop->frame_count - 1].yaw * 180.0 / PP_PI;
        printf("  synthetic hop (+8 deg, 0.356 m/s, hips pitched to 100 deg): net turn %+.3f deg, speed %.4f m/s\n", yaw,
               hop->speed);
        PP_CHECK_MSG(fabs(yaw - 8.0) < 0.05, "hop net turn %g deg, expected +8", yaw);
        PP_CHECK_NEAR(hop->speed, 0.356, 0.001);
        /* the heading spreads linearly, and never leaves (-180, 180] on the way */
        for (uint32_t f = 0; f < hop->frame_count; ++f)
            PP_CHECK_NEAR(hop->root_motion[f].yaw, 8.0 * PP_PI / 180.0 * f / (hop->frame_count - 1), 1e-5);
        /* the re-centred last pose faces frame 0's heading: its hips twist about +Y is ~0 */
        pp_quat q = hop->frames[(size_t)(hop->frame_count - 1) * hop->joint_count].rotation;
        double tw = 2.0 * atan2(q.y, q.w) * 180.0 / PP_PI;
        if (tw > 180) tw -= 360;
        PP_CHECK_MSG(fabs(tw) < 0.05, "last hips twist %g deg", tw);
        /* the travel along the path, seen from the character (what the runtime integrates):
         * the local velocity keeps pointing ahead, so the local displacement ~ the arc length */
        double lx = 0, lz = 0;
        for (uint32_t f = 0; f + 1 < hop->frame_count; ++f) {
            pp_vec3 a = hop->root_motion[f].position, b = hop->root_motion[f + 1].position;
            double y = hop->root_motion[f].yaw, dx = b.x - a.x, dz = b.z - a.z;
            lx += dx * cos(y) - dz * sin(y);
            lz += dx * sin(y) + dz * cos(y);
        }
        double arc = 0.356 * hop->duration / (2.0 * sin(4.0 * PP_PI / 180.0)) * (8.0 * PP_PI / 180.0);
        PP_CHECK_MSG(fabs(hypot(lx, lz) - arc) < 0.005 && lz > 0.99 * arc, "local travel (%g, %g), arc %g m", lx, lz,
                     arc);
        /* in place: the wrapped turn of the facing, not a full turn */
        double tyaw = turn->root_motion[turn->frame_count - 1].yaw * 180.0 / PP_PI;
        printf("  synthetic turn in place (+8 deg, hips pitched to 100 deg): net turn %+.3f deg, speed %.4f m/s\n",
               tyaw, turn->speed);
        PP_CHECK_MSG(fabs(tyaw - 8.0) < 0.05, "in-place net turn %g deg, expected +8", tyaw);
        PP_CHECK(turn->speed < 1e-4f);
    }
    pp_import_destroy(imp);
    /* loop detection sees the trimmed part only: the legs swing one cycle in 0 .. 1 s, then
     * drift 40 deg by 2 s; the whole take does not loop, its first second does */
    FILE *f = fopen(path, "wb");
    if (f) {
        fputs("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 1 0\n  CHANNELS 6 Xposition Yposition Zposition Yrotation "
              "Xrotation Zrotation\n  JOINT LeftUpLeg\n  {\n    OFFSET 0.1 -0.05 0\n    CHANNELS 3 Yrotation "
              "Xrotation Zrotation\n    JOINT LeftFoot\n    {\n      OFFSET 0 -0.9 0\n      CHANNELS 3 Yrotation "
              "Xrotation Zrotation\n      End Site\n      {\n        OFFSET 0 0 0.1\n      }\n    }\n  }\n}\n"
              "MOTION\nFrames: 121\nFrame Time: 0.0166666667\n",
              f);
        for (int i = 0; i < 121; ++i) {
            double t = i / 60.0, a = 30.0 * sin(2.0 * PP_PI * t) + (t > 1.0 ? 40.0 * (t - 1.0) : 0.0);
            fprintf(f, "0 1 0 0 0 0  0 %.9f 0  0 0 0\n", a);
        }
        fclose(f);
    }
    r = pp_import_character(path, &(pp_import_desc){.frame_rate = 30, .unit_scale = 1}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK) {
        PP_CHECK(pp_import_clip(imp, &(pp_import_clip_desc){.name = "whole", .loop = -1}, &d) == PP_OK);
        PP_CHECK(pp_import_clip(imp, &(pp_import_clip_desc){.name = "cycle", .loop = -1, .end_time = 1.0f}, &d) ==
                 PP_OK);
        PP_CHECK(pp_import_clip(imp, &(pp_import_clip_desc){.name = "cycle_frames", .loop = -1, .use_frames = 1,
                                                            .first_frame = 0, .last_frame = 60}, &d) == PP_OK);
        if (imp->clip_count == 3) {
            PP_CHECK((imp->clips[0].flags & PP_CLIP_LOOP) == 0);
            PP_CHECK((imp->clips[1].flags & PP_CLIP_LOOP) != 0);
            PP_CHECK((imp->clips[2].flags & PP_CLIP_LOOP) != 0);
            PP_CHECK_EQ_INT(imp->clips[1].frame_count, 31);
            PP_CHECK_NEAR(imp->clips[2].duration, 1.0, 1e-5);
        }
        pp_import_destroy(imp);
    }
    unlink(path);
    unlink(still);
    unlink(straight);
    rmdir(dir);
}

/* Runs a command; its first output line into line (empty on failure). */
static void run_line(const char *cmd, char *line, size_t size) {
    line[0] = '\0';
    FILE *p = popen(cmd, "r");
    if (!p) return;
    if (!fgets(line, (int)size, p)) line[0] = '\0';
    while (fgetc(p) != EOF) {
    }
    if (pclose(p) != 0) line[0] = '\0';
}

/* CMU 131_01 root motion against figures computed from the BVH text by python (the
 * project's tests/bake/bvh_root_path.py and ../shared/data/tools/inspect_bvh.py, no
 * project code): the speed (chord / duration) and the body's net turn. */
static void test_cmu_heading(void) {
    char path[1024], tool[1024];
    if (!shared("cmu-bvh/131_01.bvh", path, sizeof path) || !shared("tools/inspect_bvh.py", tool, sizeof tool)) return;
    if (system("python3 -c 'pass' >/dev/null 2>&1") != 0) {
        printf("  (python3 absent: part skipped)\n");
        g_shared_missing = 1;
        return;
    }
    pp_imported *imp = NULL;
    pp_diag d = {0};
    pp_result r = pp_import_character(path, &(pp_import_desc){.frame_rate = 30}, &imp, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    static const uint32_t spans[2][2] = {{1, 993}, {240, 720}};
    for (int k = 0; k < 2; ++k) {
        char name[32], cmd[3000];
        snprintf(name, sizeof name, "part%d", k);
        r = pp_import_clip(imp, &(pp_import_clip_desc){.name = name, .extract_root_motion = 1, .loop = 0,
                                                       .use_frames = 1, .first_frame = spans[k][0],
                                                       .last_frame = spans[k][1]}, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        if (r) break;
        const pp_clip *c = &imp->clips[imp->clip_count - 1];
        snprintf(cmd, sizeof cmd, "python3 '%s/tests/bake/bvh_root_path.py' '%s' %.9g %u %u", PP_SOURCE_DIR, path,
                 (double)imp->unit_scale, spans[k][0], spans[k][1]);
        double dur = 0, chord = 0, speed = 0, turn = 0;
        char line[1024];
        run_line(cmd, line, sizeof line);
        int n = sscanf(line, "duration=%lf chord=%lf speed=%lf turn=%lf", &dur, &chord, &speed, &turn);
        PP_CHECK_MSG(n == 4, "%s: no figures", cmd);
        if (n != 4) break;
        double yaw = c->root_motion[c->frame_count - 1].yaw * 180.0 / PP_PI;
        printf("  131_01 frames %u..%u: bake speed %.4f m/s turn %+.2f deg; python speed %.4f m/s turn %+.2f deg\n",
               spans[k][0], spans[k][1], c->speed, yaw, speed, turn);
        PP_CHECK_NEAR(c->duration, dur, 1e-4);
        PP_CHECK_MSG(fabs(c->speed - speed) < 0.002 * speed, "speed %g vs %g m/s", c->speed, speed);
        PP_CHECK_MSG(fabs(yaw - turn) < 1.0, "turn %g vs %g deg", yaw, turn);
        PP_CHECK_MSG(fabs(yaw) < 30.0, "a walk does not turn %g deg", yaw);
    }
    /* the whole take against inspect_bvh.py's "avg horiz speed" (frame 1 to the last) */
    char cmd[3000];
    snprintf(cmd, sizeof cmd, "python3 '%s' '%s' | sed -n 's/.*avg horiz speed=\\([0-9.]*\\) units.*/speed=\\1/p'",
             tool, path);
    double units = 0;
    char line[1024];
    run_line(cmd, line, sizeof line);
    if (sscanf(line, "speed=%lf", &units) == 1 && imp->clip_count > 0) {
        double v = units * imp->unit_scale;
        printf("  131_01 inspect_bvh.py: %.2f units/s = %.4f m/s; bake %.4f m/s\n", units, v, imp->clips[0].speed);
        PP_CHECK_MSG(fabs(imp->clips[0].speed - v) < 0.005 * v, "speed %g vs inspect_bvh.py %g m/s",
                     imp->clips[0].speed, v);
    } else {
        PP_CHECK_MSG(0, "inspect_bvh.py gave no speed (%s)", cmd);
    }
    /* the whole take starts and stops standing: a warning suggests its steady part */
    const char *w = NULL;
    for (uint32_t i = 0; i < imp->warning_count; ++i)
        if (strstr(imp->warnings[i], "clip 'part0': root speed varies")) w = imp->warnings[i];
    PP_CHECK_MSG(w != NULL, "no speed-variation warning on the whole 131_01 take (%u warnings)", imp->warning_count);
    const char *rg = w ? strstr(w, "range: [") : NULL;
    float ra = 0, rb = 0;
    PP_CHECK(rg && sscanf(rg, "range: [%f, %f]", &ra, &rb) == 2);
    if (w) printf("  warning: %s\n", w);
    if (rb > ra) {
        uint32_t wc = imp->warning_count;
        r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "steady", .extract_root_motion = 1, .loop = 0,
                                                       .start_time = ra, .end_time = rb}, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        if (r == PP_OK) {
            const pp_clip *st = &imp->clips[imp->clip_count - 1];
            printf("  131_01 steady part %.2f..%.2f s: %.3f m/s (whole take %.3f m/s)\n", ra, rb, st->speed,
                   imp->clips[0].speed);
            PP_CHECK_MSG(st->speed > 3.0f * imp->clips[0].speed, "steady %g vs whole %g m/s", st->speed,
                         imp->clips[0].speed);
            for (uint32_t i = wc; i < imp->warning_count; ++i)
                PP_CHECK_MSG(!strstr(imp->warnings[i], "speed varies"), "%s", imp->warnings[i]);
        }
    }
    /* a time range trims the same way: 2.0 .. 6.0 s is about frames 240 .. 720 */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "range", .extract_root_motion = 1, .loop = 0,
                                                   .start_time = 2.0f, .end_time = 6.0f}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r == PP_OK && imp->clip_count == 4) {
        const pp_clip *a = &imp->clips[1], *b = &imp->clips[3];
        PP_CHECK_NEAR(b->duration, 4.0, 1e-4);
        PP_CHECK_MSG(fabs(a->speed - b->speed) < 0.01 * a->speed, "range speed %g vs frames %g", b->speed, a->speed);
    }
    /* outside the take: errors naming its length, about the range */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "late", .use_frames = 1, .first_frame = 10,
                                                   .last_frame = 994}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_RANGE);
    PP_CHECK_MSG(strstr(d.message, "994 frames (0..993)") != NULL, "%s", d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "late", .start_time = 1.0f, .end_time = 9.0f}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_INVALID_ARGUMENT);
    PP_CHECK_MSG(strstr(d.message, "lasts 8.275 s") != NULL, "%s", d.message);
    /* a BVH holds one animation */
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "second", .animation_indices = (const uint32_t[]){1},
                                                   .animation_index_count = 1}, &d);
    PP_CHECK_EQ_INT(r, PP_ERR_NOT_FOUND);
    PP_CHECK_EQ_INT(imp->error_part, PP_IMPORT_PART_ANIMATION);
    PP_CHECK_MSG(strstr(d.message, "index 1 is out of range: a BVH file holds 1 animation") != NULL, "%s", d.message);
    r = pp_import_clip(imp, &(pp_import_clip_desc){.name = "first", .animation_indices = (const uint32_t[]){0},
                                                   .animation_index_count = 1, .end_time = 1.0f}, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    pp_import_destroy(imp);
}

int main(void) {
    PP_RUN(test_parse_minimal);
    PP_RUN(test_units);
    PP_RUN(test_errors);
    PP_RUN(test_mutations);
    PP_RUN(test_limb_names);
    PP_RUN(test_heading);
    PP_RUN(test_cmu);
    PP_RUN(test_cmu_heading);
    int rc = pp_test_finish();
    if (rc == 0 && g_shared_missing) pp_test_skip("../shared/data absent: the CMU checks did not run");
    return rc;
}
