/* test_manifest.c: the bake manifest loader: contents, defaults, and compiler-grade
 * errors (code, file:line:col, key path, did-you-mean, name resolution). */
#include "pp_manifest.h"
#include "pp_input.h"
#include "pp_lookup.h"
#include "pp_pose.h"
#include "pp_test.h"

#include <stdlib.h>
#include <string.h>

static const pp_manifest_desc no_files = {{0}, 1};

static pp_result load_text(const char *text, pp_manifest **m, pp_diag *d) {
    memset(d, 0, sizeof *d);
    return pp_manifest_load_memory(text, strlen(text), "dir/test.bake.yaml", &no_files, m, d);
}

/* Loads text expecting failure with code at line:col and a message containing needle. */
static void expect_error(const char *text, pp_result code, int line, int col, const char *needle) {
    pp_manifest *m = (pp_manifest *)0x1;
    pp_diag d;
    pp_result r = load_text(text, &m, &d);
    PP_CHECK_MSG(r == code, "expected %s, got %s: %s", pp_result_name(code), pp_result_name(r), d.message);
    PP_CHECK(m == NULL);
    PP_CHECK_EQ_INT(d.code, code);
    PP_CHECK_EQ_INT(d.line, line);
    PP_CHECK_EQ_INT(d.col, col);
    char prefix[64];
    snprintf(prefix, sizeof prefix, "dir/test.bake.yaml:%d:%d: error: ", line, col);
    PP_CHECK_MSG(strncmp(d.message, prefix, strlen(prefix)) == 0, "message lacks '%s': %s", prefix, d.message);
    PP_CHECK_MSG(strstr(d.message, needle) != NULL, "message lacks '%s': %s", needle, d.message);
}

static const char *full =
    "version: 1\n"
    "character:\n"
    "  source: chars/hero.glb\n"
    "  root: hips\n"
    "  left_foot: foot_l\n"
    "  right_foot: foot_r\n"
    "frame_rate: 60\n"
    "analysis: {contact_height: 0.3, contact_speed: 0.4, min_contact: 0.1}\n"
    "clips:\n"
    "  idle: Idle\n"
    "  walk: {animation: Walking_A, loop: true}\n"
    "  run: {source: lib/Med_MovementBasic.glb, animation: Running_A}\n"
    "  mocap:\n"
    "    source: /abs/131_01.bvh\n"
    "    root_motion: true\n"
    "    unit_scale: 0.01\n"
    "    joint_map: {Hips: hips, LeftFoot: foot_l}\n"
    "blend_spaces:\n"
    "  loco:\n"
    "    axes:\n"
    "      - {name: speed, kind: measured}\n"
    "      - {name: height, kind: linear, range: [0.4, 1.2]}\n"
    "    points:\n"
    "      - {clip: idle, at: [0, 1]}\n"
    "      - {clip: walk, at: [0.5, 1]}\n"
    "      - {clip: run, at: [1, 1]}\n"
    "    grid: 17\n"
    "    idw_power: 5\n"
    "    sync: phase\n"
    "    border: concave\n"
    "  line:\n"
    "    axes: [{name: speed, kind: measured, measure: speed}]\n"
    "    points: [{clip: idle, at: [0]}, {clip: run, at: [1]}]\n"
    "meshes:\n"
    "  quantization: {position: 12, uv: 10}\n"
    "snowball: {levels: 2}\n";

static void test_full_manifest(void) {
    pp_manifest *m = NULL;
    pp_diag d;
    pp_result r = load_text(full, &m, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (!m) return;
    PP_CHECK(strcmp(m->character_source, "dir/chars/hero.glb") == 0);
    PP_CHECK_EQ_INT(m->character_pos.line, 3);
    PP_CHECK_EQ_INT(m->character_pos.col, 11);
    PP_CHECK(strcmp(m->root_joint, "hips") == 0);
    PP_CHECK(strcmp(m->left_foot, "foot_l") == 0 && strcmp(m->right_foot, "foot_r") == 0);
    PP_CHECK_NEAR(m->frame_rate, 60.0, 0);
    PP_CHECK_EQ_INT(m->frame_rate_given, 1);
    PP_CHECK_NEAR(m->analysis.contact_height, 0.3, 1e-6);
    PP_CHECK_NEAR(m->analysis.contact_speed, 0.4, 1e-6);
    PP_CHECK_NEAR(m->analysis.min_contact, 0.1, 1e-6);
    PP_CHECK_EQ_INT(m->clip_count, 4);
    PP_CHECK(strcmp(m->clips[0].name, "idle") == 0 && strcmp(m->clips[0].animation, "Idle") == 0);
    PP_CHECK(m->clips[0].source == NULL && m->clips[0].loop == -1);
    PP_CHECK(m->clips[1].loop == 1 && strcmp(m->clips[1].animation, "Walking_A") == 0);
    PP_CHECK(strcmp(m->clips[2].source, "dir/lib/Med_MovementBasic.glb") == 0);
    PP_CHECK_EQ_INT(m->clips[2].source_pos.line, 12);
    PP_CHECK(strcmp(m->clips[3].source, "/abs/131_01.bvh") == 0);
    PP_CHECK(m->clips[3].animation == NULL); /* BVH: no animation name */
    PP_CHECK(m->clips[3].root_motion == 1);
    PP_CHECK_NEAR(m->clips[3].unit_scale, 0.01, 1e-7);
    const char *const *jm = m->clips[3].joint_map;
    PP_CHECK(jm && strcmp(jm[0], "Hips") == 0 && strcmp(jm[1], "hips") == 0 &&
             strcmp(jm[2], "LeftFoot") == 0 && strcmp(jm[3], "foot_l") == 0 && jm[4] == NULL);
    PP_CHECK_EQ_INT(pp_manifest_find_clip(m, "run"), 2);
    PP_CHECK_EQ_INT(pp_manifest_find_clip(m, "jump"), -1);
    PP_CHECK_EQ_INT(m->blend_space_count, 2);
    const pp_manifest_blend_space *bs = &m->blend_spaces[0];
    PP_CHECK(strcmp(bs->name, "loco") == 0 && bs->dim == 2 && bs->point_count == 3);
    PP_CHECK(bs->axes[0].kind == PP_MANIFEST_AXIS_MEASURED && bs->axes[0].measure == PP_MANIFEST_MEASURE_SPEED);
    PP_CHECK(bs->axes[1].kind == PP_MANIFEST_AXIS_LINEAR);
    PP_CHECK_NEAR(bs->axes[1].range[0], 0.4, 1e-6);
    PP_CHECK_NEAR(bs->axes[1].range[1], 1.2, 1e-6);
    PP_CHECK(bs->points[1].clip == 1 && bs->points[1].at[0] == 0.5f && bs->points[1].at[1] == 1.0f);
    PP_CHECK(bs->grid == 17 && bs->idw_power == 5.0f && bs->border == PP_MANIFEST_BORDER_CONCAVE);
    PP_CHECK(bs->sync == PP_SYNC_PHASE);
    /* defaults */
    const pp_manifest_blend_space *b2 = &m->blend_spaces[1];
    PP_CHECK(b2->dim == 1 && b2->grid == PP_MANIFEST_DEFAULT_GRID);
    PP_CHECK(b2->idw_power == PP_MANIFEST_DEFAULT_IDW_POWER && b2->border == PP_MANIFEST_BORDER_CONVEX);
    PP_CHECK(b2->sync == PP_SYNC_CONTACTS && b2->idw_nodal == PP_LOOKUP_NODAL_LINEAR);
    PP_CHECK(m->meshes.enabled == 1 && m->meshes.position_bits == 12 && m->meshes.uv_bits == 10);
    PP_CHECK(m->meshes.normal_bits == 10 && m->meshes.weight_bits == 8);
    PP_CHECK(m->snowball.enabled == 1 && m->snowball.levels == 2);
    pp_manifest_destroy(m);
}

static void test_defaults(void) {
    pp_manifest *m = NULL;
    pp_diag d;
    pp_result r = load_text("character: {source: a.glb}\nclips: {walk: {}}\n", &m, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (!m) return;
    PP_CHECK_NEAR(m->frame_rate, 30.0, 0);
    PP_CHECK_EQ_INT(m->frame_rate_given, 0); /* absent: the bake keeps the source's keys */
    PP_CHECK_NEAR(m->clip_tolerance, 0.0, 0);  /* absent: the import's default, 0.5 mm */
    {
        pp_manifest *m2 = NULL;
        r = load_text("character: {source: a.glb}\nclip_tolerance: 0.001\nclips: {walk: {}}\n", &m2, &d);
        PP_CHECK_MSG(r == PP_OK, "%s", d.message);
        if (m2) PP_CHECK_NEAR(m2->clip_tolerance, 0.001, 1e-9);
        pp_manifest_destroy(m2);
    }
    PP_CHECK(strcmp(m->clips[0].animation, "walk") == 0); /* defaults to the clip name */
    PP_CHECK(m->root_joint == NULL && m->left_foot == NULL);
    PP_CHECK(m->snowball.enabled == 0 && m->blend_space_count == 0);
    PP_CHECK_NEAR(m->analysis.contact_height, 0.25, 1e-6);
    pp_manifest_destroy(m);
}

static void test_content_puppet(void) {
    pp_manifest *m = NULL;
    pp_diag d = {0};
    pp_result r = pp_manifest_load_file("content/puppet/puppet.bake.yaml", &no_files, &m, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (!m) return;
    PP_CHECK(strcmp(m->character_source, "content/puppet/puppet.glb") == 0);
    PP_CHECK_EQ_INT(m->blend_space_count, 1);
    const pp_manifest_blend_space *bs = &m->blend_spaces[0];
    /* paper Fig. 3 */
    static const struct { const char *clip; float v, h; } fig3[] = {
        {"idle", 0, 1}, {"walk", 0.5f, 1}, {"run", 1, 1}, {"idle_crouched", 0, 0}, {"walk_crouched", 1, 0}};
    PP_CHECK_EQ_INT(bs->point_count, 5);
    PP_CHECK(bs->dim == 2 && bs->axes[0].kind == PP_MANIFEST_AXIS_MEASURED &&
             bs->axes[1].kind == PP_MANIFEST_AXIS_LINEAR && bs->grid == 33);
    PP_CHECK(bs->axes[0].input == PP_INPUT_STICK_SPEED && bs->axes[1].input == PP_INPUT_STICK_HEIGHT &&
             bs->axes[0].input_declared && bs->axes[1].input_declared);
    for (uint32_t i = 0; i < 5 && i < bs->point_count; ++i) {
        PP_CHECK(strcmp(m->clips[bs->points[i].clip].name, fig3[i].clip) == 0);
        PP_CHECK(bs->points[i].at[0] == fig3[i].v && bs->points[i].at[1] == fig3[i].h);
    }
    pp_manifest_destroy(m);
}

static void test_bad_files(void) {
    /* the data files used by the CLI test, through the file loader (with file checks) */
    static const struct { const char *path; pp_result code; int line, col; const char *needle; } cases[] = {
        {"tests/bake/data/bad_typo_key.bake.yaml", PP_ERR_SCHEMA, 9, 1,
         "unknown key 'blendspaces' at /; did you mean 'blend_spaces'?"},
        {"tests/bake/data/bad_unknown_clip.bake.yaml", PP_ERR_NOT_FOUND, 14, 16,
         "blend space 'locomotion': clip 'wlak' not found; did you mean 'walk'? clips are idle, walk, run"},
        {"tests/bake/data/bad_missing_file.bake.yaml", PP_ERR_NOT_FOUND, 4, 11,
         "source file 'no_such_character.glb' not found"},
        {"tests/bake/data/bad_nan.bake.yaml", PP_ERR_SCHEMA, 12, 16,
         "'idw_power' is '.nan': must be a finite number (at /blend_spaces/locomotion/idw_power)"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        pp_manifest *m = NULL;
        pp_diag d = {0};
        pp_result r = pp_manifest_load_file(cases[i].path, NULL, &m, &d);
        PP_CHECK_MSG(r == cases[i].code, "%s: got %s: %s", cases[i].path, pp_result_name(r), d.message);
        PP_CHECK(m == NULL);
        char prefix[160];
        snprintf(prefix, sizeof prefix, "%s:%d:%d: error: ", cases[i].path, cases[i].line, cases[i].col);
        PP_CHECK_MSG(strncmp(d.message, prefix, strlen(prefix)) == 0, "want '%s': %s", prefix, d.message);
        PP_CHECK_MSG(strstr(d.message, cases[i].needle) != NULL, "want '%s': %s", cases[i].needle, d.message);
    }
    pp_manifest *m = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_manifest_load_file("tests/bake/data/does_not_exist.yaml", NULL, &m, &d), PP_ERR_IO);
    PP_CHECK(strstr(d.message, "does_not_exist.yaml") != NULL);
}

/* Declared axis inputs (pp_input.h): parsed, defaulted to today's rule when absent,
 * refused where the bake cannot measure them or two axes share one. */
static void test_inputs(void) {
    const char *head = "character: {source: a.glb}\nclips: {idle: Idle, walk: Walk, left: L}\n";
    char buf[1024];
    pp_manifest *m = NULL;
    pp_diag d = {0};
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  dir:\n    axes:\n"
             "      - {name: f, kind: measured, input: stick_forward}\n"
             "      - {name: l, kind: measured, input: stick_lateral}\n"
             "      - {name: t, kind: linear, range: [-0.5, 0.5], input: phone_tilt}\n"
             "    points: [{clip: idle, at: [0, 0, 0]}, {clip: walk, at: [1, 0, 0]}, {clip: left, at: [0, 1, 1]}]\n"
             "  old:\n    axes: [{name: v, kind: measured}, {name: h, kind: linear, range: [0, 1]}, "
             "{name: w, kind: linear, range: [0, 1]}]\n"
             "    points: [{clip: idle, at: [0, 0, 0]}, {clip: walk, at: [1, 1, 1]}]\n", head);
    pp_result r = pp_manifest_load_memory(buf, strlen(buf), "in.yaml", &no_files, &m, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (m) {
        const pp_manifest_blend_space *bs = &m->blend_spaces[0];
        PP_CHECK(bs->axes[0].input == PP_INPUT_STICK_FORWARD && bs->axes[0].input_declared);
        PP_CHECK(bs->axes[1].input == PP_INPUT_STICK_LATERAL && bs->axes[2].input == PP_INPUT_PHONE_TILT);
        PP_CHECK_EQ_INT(bs->axes[0].input_pos.line, 6);
        PP_CHECK_EQ_INT(bs->axes[0].input_pos.col, 42);
        const pp_manifest_blend_space *old = &m->blend_spaces[1];
        PP_CHECK(old->axes[0].input == PP_INPUT_STICK_SPEED && !old->axes[0].input_declared);
        PP_CHECK(old->axes[1].input == PP_INPUT_STICK_HEIGHT && old->axes[2].input == PP_INPUT_NONE);
        pp_manifest_destroy(m);
    }
    /* a measured axis cannot take an input the bake cannot measure on a blend */
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured, input: stick_height}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_UNSUPPORTED, 5, 45, "axis 'v' is measured, but the bake cannot measure 'stick_height'");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured, input: stick_heading_rate}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_UNSUPPORTED, 5, 45, "a measured axis takes stick_speed, stick_forward or stick_lateral");
    /* unknown input: did you mean, the list */
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured, input: stick_sped}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 45, "'input' is 'stick_sped'; did you mean 'stick_speed'? (one of stick_speed, "
                 "stick_forward, stick_lateral, stick_height, stick_heading_rate, phone_tilt)");
    /* two axes, one input */
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}, "
             "{name: w, kind: measured, input: stick_speed}]\n"
             "    points: [{clip: idle, at: [0, 0]}, {clip: walk, at: [1, 1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 72, "axes 'v' and 'w' both take input 'stick_speed'");
}

static void test_errors(void) {
    const char *head = "character: {source: a.glb}\nclips: {idle: Idle, walk: Walk}\n";
    char buf[1024];
    /* YAML syntax */
    expect_error("character: {source: a.glb\nclips: x\n", PP_ERR_PARSE, 2, 6, "YAML syntax");
    /* nested unknown key with path and suggestion */
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, knd: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 22, "unknown key 'knd' at /blend_spaces/loco/axes/0; did you mean 'kind'?");
    /* unknown key far from any: the list of valid keys */
    expect_error("character: {source: a.glb, zzzzzzzz: 1}\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 1, 28,
                 "expected one of source, root, left_foot, right_foot, feet, forward, unit_scale");
    /* duplicate key */
    expect_error("character: {source: a.glb}\nclips: {idle: Idle, idle: Walk}\n", PP_ERR_SCHEMA, 2, 21,
                 "duplicate key 'idle'");
    /* missing required keys */
    expect_error("clips: {idle: Idle}\n", PP_ERR_SCHEMA, 1, 1, "missing key 'character' at /");
    expect_error("character: {source: a.glb}\n", PP_ERR_SCHEMA, 1, 1, "missing key 'clips'");
    expect_error("", PP_ERR_SCHEMA, 1, 1, "the manifest is empty");
    /* types and ranges */
    expect_error("character: {source: a.glb}\nframe_rate: fast\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 2, 13,
                 "'frame_rate' must be a number, got 'fast' (at /frame_rate)");
    expect_error("character: {source: a.glb}\nframe_rate: \"30\"\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 2, 13,
                 "got the string");
    expect_error("character: {source: a.glb}\nframe_rate: -.inf\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 2, 13,
                 "must be a finite number");
    expect_error("character: {source: a.glb}\nframe_rate: 0\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 2, 13,
                 "must be in [1, 1000]");
    expect_error("character: {source: a.glb}\nclip_tolerance: 0\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 2, 17,
                 "clip_tolerance");
    expect_error("character: {source: a.glb}\nclip_tolerance: 1\nclips: {idle: Idle}\n", PP_ERR_SCHEMA, 2, 17,
                 "clip_tolerance");
    expect_error("version: 2\ncharacter: {source: a.glb}\nclips: {idle: Idle}\n", PP_ERR_VERSION, 1, 10,
                 "manifest version 2");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n    grid: 1.5\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 7, 11, "'grid' must be an integer, got '1.5'");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1.5]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 6, 55, "'at' is 1.5: must be in [0, 1]");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0, 1]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 6, 31, "must be a list of 1 numbers (one per axis)");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [0]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 6, 37, "clips 'idle' and 'walk' are at the same point");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: h, kind: linear}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 12, "linear axis 'h' needs a 'range: [a, b]'");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: h, kind: linear, range: [1, 1]}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 43, "'range' of axis 'h' is [1, 1]: empty, its two ends must differ");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measurd}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 28, "'kind' is 'measurd'; did you mean 'measured'?");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n    border: round\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 7, 13, "must be one of convex, concave");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n    sync: contact\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 7, 11, "'sync' is 'contact'; did you mean 'contacts'?");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: sprint, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_NOT_FOUND, 6, 44, "clip 'sprint' not found; clips are idle, walk");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: v, kind: measured, measure: turn_rate}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n", head);
    expect_error(buf, PP_ERR_UNSUPPORTED, 5, 12, "'turn_rate' is reserved");
    snprintf(buf, sizeof buf, "%sblend_spaces:\n  loco:\n    axes: [{name: a, kind: measured}, {name: b, kind: measured}, {name: c, kind: measured}]\n"
             "    points: [{clip: idle, at: [0, 0, 0]}, {clip: walk, at: [1, 1, 1]}]\n    grid: 80\n", head);
    expect_error(buf, PP_ERR_LIMIT, 4, 3, "at most 300000");
    expect_error("character: {source: a.glb}\nclips: {idle: {loop: maybe}}\n", PP_ERR_SCHEMA, 2, 22,
                 "'loop' must be true or false, got 'maybe'");
    expect_error("character: {source: a.glb}\nclips: {}\n", PP_ERR_SCHEMA, 2, 8, "'clips' is empty");
    expect_error("character: {source: a.glb}\nclips: [idle]\n", PP_ERR_SCHEMA, 2, 8, "'clips' must be a mapping");
    expect_error("character: {source: a.glb}\nclips: {idle: Idle}\n---\nx: 1\n", PP_ERR_PARSE, 4, 1,
                 "a second YAML document");
}

/* An allocator that fails the Nth allocation: every error path frees what it took. */
typedef struct failing { int left; int live; } failing;
static void *fail_alloc(size_t size, size_t align, void *user) {
    failing *f = (failing *)user;
    if (f->left-- == 0) return NULL;
    f->live++;
    (void)align;
    return aligned_alloc(16, (size + 15) & ~(size_t)15);
}
static void fail_free(void *p, void *user) {
    failing *f = (failing *)user;
    if (p) f->live--;
    free(p);
}

static void test_out_of_memory(void) {
    int succeeded = 0;
    for (int n = 0; n < 64 && !succeeded; ++n) {
        failing f = {n, 0};
        pp_manifest_desc desc = {{fail_alloc, fail_free, &f}, 1};
        pp_manifest *m = NULL;
        pp_diag d = {0};
        pp_result r = pp_manifest_load_memory(full, strlen(full), "x.yaml", &desc, &m, &d);
        if (r == PP_OK) {
            succeeded = 1;
            pp_manifest_destroy(m);
        } else {
            PP_CHECK_MSG(r == PP_ERR_OUT_OF_MEMORY, "n=%d: %s", n, d.message);
            PP_CHECK(m == NULL);
        }
        PP_CHECK_EQ_INT(f.live, 0);
    }
    PP_CHECK(succeeded);
}

static void test_edit_distance(void) {
    PP_CHECK_EQ_INT(pp_manifest_edit_distance("blendspaces", "blend_spaces"), 1);
    PP_CHECK_EQ_INT(pp_manifest_edit_distance("wlak", "walk"), 2);
    PP_CHECK_EQ_INT(pp_manifest_edit_distance("", "abc"), 3);
    PP_CHECK_EQ_INT(pp_manifest_edit_distance("same", "same"), 0);
}

/* meshes: include / exclude (the names are checked against the file by the bake). */
static void test_mesh_selection(void) {
    const char *head = "character: {source: a.glb}\nclips: {idle: Idle}\n";
    char buf[1024];
    pp_manifest *m = NULL;
    pp_diag d;
    snprintf(buf, sizeof buf, "%smeshes:\n  include: [Body, 'Sword.1']\n  max_texture_size: 512\n", head);
    PP_CHECK_MSG(load_text(buf, &m, &d) == PP_OK, "%s", d.message);
    if (m) {
        PP_CHECK_EQ_INT(m->meshes.select, PP_MANIFEST_MESHES_INCLUDE);
        PP_CHECK_EQ_INT(m->meshes.name_count, 2);
        PP_CHECK(strcmp(m->meshes.names[0], "Body") == 0 && strcmp(m->meshes.names[1], "Sword.1") == 0);
        PP_CHECK_EQ_INT(m->meshes.name_pos[1].line, 4);
        PP_CHECK_EQ_INT(m->meshes.name_pos[1].col, 19);
        PP_CHECK_EQ_INT(m->meshes.max_texture_size, 512);
        pp_manifest_destroy(m);
    }
    snprintf(buf, sizeof buf, "%smeshes:\n  exclude:\n    - Shield\n", head);
    PP_CHECK_MSG(load_text(buf, &m, &d) == PP_OK, "%s", d.message);
    if (m) {
        PP_CHECK_EQ_INT(m->meshes.select, PP_MANIFEST_MESHES_EXCLUDE);
        PP_CHECK_EQ_INT(m->meshes.name_count, 1);
        PP_CHECK_EQ_INT(m->meshes.name_pos[0].line, 5);
        pp_manifest_destroy(m);
    }
    PP_CHECK(load_text(head, &m, &d) == PP_OK);
    if (m) {
        PP_CHECK_EQ_INT(m->meshes.select, PP_MANIFEST_MESHES_ALL);
        PP_CHECK_EQ_INT(m->meshes.name_count, 0);
        pp_manifest_destroy(m);
    }
    snprintf(buf, sizeof buf, "%smeshes:\n  include: [A]\n  exclude: [B]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 3, "has both 'include' and 'exclude'");
    snprintf(buf, sizeof buf, "%smeshes:\n  include: []\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 4, 12, "'include' is empty");
    snprintf(buf, sizeof buf, "%smeshes:\n  exclude: Shield\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 4, 12, "'exclude' must be a list of mesh names, got a scalar (at /meshes/exclude)");
    snprintf(buf, sizeof buf, "%smeshes:\n  include: [A, B, A]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 4, 19, "mesh 'A' is listed twice in 'include'");
    snprintf(buf, sizeof buf, "%smeshes:\n  include: [A, {x: 1}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 4, 16, "(at /meshes/include/1)");
    snprintf(buf, sizeof buf, "%smeshes:\n  inclde: [A]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 4, 3, "did you mean 'include'?");
}

/* Clip selection: animation by name, index, list (merged) or all; range and frames. */
static void test_clip_selection(void) {
    const char *text =
        "character: {source: a.glb}\n"
        "clips:\n"
        "  byname: {animation: Walk}\n"
        "  byindex: {animation: 3}\n"
        "  quoted: {animation: \"3\"}\n"
        "  merged: {animation: [0, 1, 2], range: [0.5, 8.0]}\n"
        "  every: {animation: all, frames: [10, 250]}\n"
        "  allname: {animation: 'all'}\n"
        "  short: 7\n"
        "  plain: Idle\n";
    pp_manifest *m = NULL;
    pp_diag d;
    pp_result r = load_text(text, &m, &d);
    PP_CHECK_MSG(r == PP_OK, "%s", d.message);
    if (r) return;
    PP_CHECK_EQ_INT(m->clip_count, 8);
    const pp_manifest_clip *c = m->clips;
    PP_CHECK(strcmp(c[0].animation, "Walk") == 0 && c[0].animation_index_count == 0 && !c[0].all_animations);
    PP_CHECK(c[1].animation == NULL && c[1].animation_index_count == 1 && c[1].animation_indices[0] == 3);
    PP_CHECK_EQ_INT(c[1].animation_pos.line, 4);
    PP_CHECK_EQ_INT(c[1].animation_pos.col, 24);
    PP_CHECK(c[2].animation && strcmp(c[2].animation, "3") == 0 && c[2].animation_index_count == 0);
    PP_CHECK_EQ_INT(c[3].animation_index_count, 3);
    if (c[3].animation_index_count == 3)
        PP_CHECK(c[3].animation_indices[0] == 0 && c[3].animation_indices[1] == 1 && c[3].animation_indices[2] == 2);
    PP_CHECK(c[3].has_range && !c[3].has_frames);
    PP_CHECK_NEAR(c[3].range[0], 0.5, 1e-7);
    PP_CHECK_NEAR(c[3].range[1], 8.0, 1e-7);
    PP_CHECK_EQ_INT(c[3].range_pos.line, 6);
    PP_CHECK_EQ_INT(c[3].range_pos.col, 41);
    PP_CHECK(c[4].all_animations && c[4].animation == NULL && c[4].has_frames && !c[4].has_range);
    PP_CHECK(c[4].frames[0] == 10 && c[4].frames[1] == 250);
    PP_CHECK_EQ_INT(c[4].frames_pos.line, 7);
    PP_CHECK(!c[5].all_animations && c[5].animation && strcmp(c[5].animation, "all") == 0);
    PP_CHECK(c[6].animation_index_count == 1 && c[6].animation_indices[0] == 7);
    PP_CHECK(c[7].animation && strcmp(c[7].animation, "Idle") == 0);
    pp_manifest_destroy(m);

    /* every bad value at its own line:col */
    const char *head = "character: {source: a.glb}\nclips:\n  walk: ";
    struct { const char *clip; int col; const char *needle; } bad[] = {
        {"{animation: -1}", 21, "'animation' is -1: an index must be >= 0"},
        {"{animation: 99999999999}", 21, "too large for an index"},
        {"{animation: []}", 21, "'animation' is an empty list"},
        {"{animation: [0, x]}", 25, "a list under 'animation' holds animation indices"},
        {"{animation: [1, 2, 1]}", 28, "animation 1 is listed twice"},
        {"{animation: {a: 1}}", 21, "'animation' must be a name, an index or a list of indices, got a mapping"},
        {"{range: [0.5]}", 17, "'range' must be a list of two numbers"},
        {"{range: 3}", 17, "'range' must be a list of two numbers"},
        {"{range: [1, .nan]}", 21, "'range' is '.nan': must be a finite number"},
        {"{range: [-.inf, 1]}", 18, "'range' is '-.inf': must be a finite number"},
        {"{range: [0, 1e39]}", 21, "'range' value '1e39' is out of range for a 32-bit float"},
        {"{range: [0, 1e400]}", 21, "'range' value '1e400' is out of range for a 32-bit float"},
        {"{range: [-1, 2]}", 18, "'range' starts at -1 s: times are >= 0"},
        {"{range: [2, 2]}", 21, "'range' is [2, 2]: the end must come after the start"},
        {"{range: [0, \"2\"]}", 21, "'range' must be a number, got the string \"2\""},
        {"{frames: [5, 5]}", 22, "'frames' is [5, 5]: the last frame must come after the first"},
        {"{frames: [1.5, 9]}", 19, "'frames' holds source frame numbers (integers >= 0), got '1.5'"},
        {"{frames: [-3, 9]}", 19, "'frames' is -3: an index must be >= 0"},
        {"{range: [0, 1], frames: [0, 9]}", 25, "a clip takes 'range' (seconds) or 'frames' (source frames), not both"},
        {"{animation: 1, rnage: [0, 1]}", 24, "unknown key 'rnage' at /clips/walk; did you mean 'range'?"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s%s\n", head, bad[i].clip);
        expect_error(buf, PP_ERR_SCHEMA, 3, bad[i].col, bad[i].needle);
    }
}

/* issue 17: numbers beyond float range at their own line:col with a message that says so;
 * nesting, entries and size bounded before the document is built (20,000 clips took 1.5 s,
 * 10^6 clips past 15 minutes). */
static void test_fuzz_findings(void) {
    char path[512];
    snprintf(path, sizeof path, "%s/tests/fuzz/corpus/manifest/manifest_inf_range_hand.bake.yaml", PP_SOURCE_DIR);
    pp_manifest *m = NULL;
    pp_diag d = {0};
    PP_CHECK_EQ_INT(pp_manifest_load_file(path, &no_files, &m, &d), PP_ERR_SCHEMA);
    PP_CHECK_MSG(d.line == 9 && d.col == 44 && strstr(d.message, "'range' value '-1e39' is out of range for a 32-bit float"),
                 "%s", d.message);
    const char *head = "character: {source: a.glb}\nclips: {idle: Idle}\n";
    char buf[512];
    snprintf(buf, sizeof buf, "%sframe_rate: 1e400\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 3, 13, "'frame_rate' value '1e400' is out of range for a 32-bit float");
    snprintf(buf, sizeof buf, "%sframe_rate: 0x1e\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 3, 13, "must be a decimal number");
    snprintf(buf, sizeof buf,
             "%sblend_spaces:\n  b:\n    axes: [{name: h, kind: linear, range: [0, 1e-300]}]\n"
             "    points: [{clip: idle, at: [0]}]\n", head);
    expect_error(buf, PP_ERR_SCHEMA, 5, 47, "'range' value '1e-300' is too small for a 32-bit float");
    snprintf(buf, sizeof buf,
             "%sblend_spaces:\n  b:\n    axes: [{name: h, kind: linear, range: [0, 1]}]\n"
             "    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]\n    grid: 12345678901234567890123\n",
             "character: {source: a.glb}\nclips: {idle: Idle, walk: Walk}\n");
    expect_error(buf, PP_ERR_SCHEMA, 7, 11, "'grid' is 12345678901234567890123: out of range, must be in [2, 257]");
    const size_t cap = PP_MANIFEST_MAX_TEXT + 64;
    char *t = (char *)malloc(cap + 1);
    PP_CHECK(t != NULL);
    if (!t) return;
    size_t n = (size_t)snprintf(t, cap, "%sdescription: ", head);
    memset(t + n, '[', PP_MANIFEST_MAX_TEXT - n);
    t[PP_MANIFEST_MAX_TEXT] = '\0';
    expect_error(t, PP_ERR_LIMIT, 3, 77, "nesting deeper than 64 levels");
    n = (size_t)snprintf(t, cap, "character: {source: a.glb}\nclips:\n");
    for (int i = 0; i < 20000; ++i) n += (size_t)snprintf(t + n, cap - n, "  c%d: Idle\n", i);
    expect_error(t, PP_ERR_LIMIT, 4099, 3, "a mapping with more than 4096 keys");
    while (n < PP_MANIFEST_MAX_TEXT + 8) t[n++] = '#';
    t[n] = '\0';
    m = NULL;
    PP_CHECK_EQ_INT(pp_manifest_load_memory(t, n, "x.bake.yaml", &no_files, &m, &d), PP_ERR_LIMIT);
    PP_CHECK_MSG(strstr(d.message, "more than the limit of 1048576 bytes") != NULL, "%s", d.message);
    free(t);
}

int main(void) {
    PP_RUN(test_full_manifest);
    PP_RUN(test_defaults);
    PP_RUN(test_content_puppet);
    PP_RUN(test_bad_files);
    PP_RUN(test_errors);
    PP_RUN(test_inputs);
    PP_RUN(test_clip_selection);
    PP_RUN(test_out_of_memory);
    PP_RUN(test_edit_distance);
    PP_RUN(test_mesh_selection);
    PP_RUN(test_fuzz_findings);
    return pp_test_finish();
}
