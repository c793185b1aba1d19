/* test_scene.c: the scene file loader (runtime/world/pp_scene.h): the default scene, every
 * error kind with its code and file:line:col, limits, paths, a failing allocator. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pp_scene.h"
#include "pp_test.h"

static const char *snow_path(void) { return PP_SOURCE_DIR "/content/scenes/snow.scene.yaml"; }

static void test_default_scene(void) {
    pp_scene *s = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_scene_load_file(snow_path(), NULL, &s, &d) == PP_OK, "%s", d.message);
    if (!s) return;
    PP_CHECK(strcmp(s->name, "snow") == 0);
    PP_CHECK_NEAR(s->floor_y, 0.0, 0.0);
    PP_CHECK_EQ_INT(s->box_count, 2);
    int32_t table = pp_scene_find_box(s, "table");
    PP_CHECK(table >= 0);
    if (table >= 0) {
        PP_CHECK_NEAR(s->boxes[table].max.y, 0.75, 1e-6);
        PP_CHECK_NEAR(s->boxes[table].min.x, 1.2, 1e-6);
    }
    PP_CHECK_EQ_INT(s->object_count, 5);
    int32_t base = pp_scene_find_object(s, "ball_base"), gift = pp_scene_find_object(s, "box_gift");
    PP_CHECK(base >= 0 && gift >= 0);
    if (base >= 0) {
        const pp_scene_object *o = &s->objects[base];
        PP_CHECK_EQ_INT(o->kind, PP_OBJECT_SNOWBALL);
        PP_CHECK_EQ_INT(o->shape, PP_SHAPE_SPHERE);
        PP_CHECK_NEAR(o->radius, 0.2, 1e-6);
        PP_CHECK_NEAR(o->max_radius, 0.5, 1e-6);
        PP_CHECK_NEAR(o->growth, PP_SNOWBALL_DEFAULT_GROWTH, 0.0);
    }
    if (gift >= 0) {
        const pp_scene_object *o = &s->objects[gift];
        PP_CHECK_EQ_INT(o->kind, PP_OBJECT_PROP);
        PP_CHECK_EQ_INT(o->shape, PP_SHAPE_BOX);
        PP_CHECK_NEAR(o->half_extents.y, 0.08, 1e-6);
        PP_CHECK_NEAR(o->yaw, 30.0 * 3.14159265358979 / 180.0, 1e-6);
        PP_CHECK_NEAR(o->grab.y, 0.08, 1e-6);
        /* it rests on the table: its bottom is the table top */
        if (table >= 0) PP_CHECK_NEAR(o->position.y - o->half_extents.y, s->boxes[table].max.y, 1e-5);
    }
    PP_CHECK_EQ_INT(s->character_count, 1);
    PP_CHECK(pp_scene_find_character(s, "puppet") == 0);
    PP_CHECK(pp_scene_find_character(s, "nobody") == -1);
    char buf[512];
    PP_CHECK(pp_scene_resolve_path(s, s->characters[0].state_machine, buf, sizeof buf) == PP_OK);
    PP_CHECK_MSG(strcmp(buf, PP_SOURCE_DIR "/content/scenes/../puppet/puppet.sm.yaml") == 0, "%s", buf);
    FILE *f = fopen(buf, "rb");   /* the scene names a state machine that exists */
    PP_CHECK_MSG(f != NULL, "%s", buf);
    if (f) fclose(f);
    PP_CHECK(pp_scene_resolve_path(s, "/abs/x.pack", buf, sizeof buf) == PP_OK && strcmp(buf, "/abs/x.pack") == 0);
    PP_CHECK(pp_scene_resolve_path(s, "x.pack", buf, 8) == PP_ERR_LIMIT && buf[0] == '\0');
    pp_scene_destroy(s);
}

static void test_snowman_key(void) {
    static const char text[] = "version: 1\nsnowman: {pack: s.pack, state_machine: s.sm.yaml}\n";
    static const char text2[] = "version: 1\nsnowman: {pack: s.pack, state_machine: s.sm.yaml, objects: 2, wake: 0}\n";
    pp_scene *s = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_scene_load_memory(text, sizeof text - 1, NULL, NULL, &s, &d) == PP_OK, "%s", d.message);
    if (s) {
        PP_CHECK(s->snowman.present);
        PP_CHECK(strcmp(s->snowman.pack, "s.pack") == 0 && strcmp(s->snowman.state_machine, "s.sm.yaml") == 0);
        PP_CHECK_EQ_INT(s->snowman.objects, PP_SCENE_SNOWMAN_DEFAULT_OBJECTS);
        PP_CHECK_NEAR(s->snowman.wake, PP_SCENE_SNOWMAN_DEFAULT_WAKE, 0.0);
        pp_scene_destroy(s);
    }
    s = NULL;
    PP_CHECK_MSG(pp_scene_load_memory(text2, sizeof text2 - 1, NULL, NULL, &s, &d) == PP_OK, "%s", d.message);
    if (s) {
        PP_CHECK_EQ_INT(s->snowman.objects, 2);
        PP_CHECK_NEAR(s->snowman.wake, 0.0, 0.0);
        pp_scene_destroy(s);
    }
}

static void test_defaults(void) {
    static const char text[] =
        "version: 1\n"
        "objects:\n"
        "  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2}\n"
        "  big: {kind: snowball, position: [3, 0.9, 0], radius: 0.9}\n"
        "  p: {kind: prop, shape: sphere, radius: 0.1, position: [1, 0.1, 0]}\n"
        "characters:\n"
        "  c: {pack: a.pack, state_machine: a.sm.yaml, position: [2, -1], yaw: -90}\n";
    pp_scene *s = NULL;
    pp_diag d = {0};
    PP_CHECK_MSG(pp_scene_load_memory(text, sizeof text - 1, NULL, NULL, &s, &d) == PP_OK, "%s", d.message);
    if (!s) return;
    PP_CHECK_NEAR(s->objects[0].max_radius, PP_SNOWBALL_DEFAULT_MAX_RADIUS, 1e-6);
    PP_CHECK_NEAR(s->objects[1].max_radius, 0.9, 1e-6);   /* never below the radius */
    PP_CHECK_NEAR(s->objects[0].growth, PP_SNOWBALL_DEFAULT_GROWTH, 0.0);
    PP_CHECK_NEAR(s->objects[2].growth, 0.0, 0.0);        /* props do not grow */
    PP_CHECK_NEAR(s->objects[2].grab.x + s->objects[2].grab.y + s->objects[2].grab.z, 0.0, 0.0);
    PP_CHECK_NEAR(s->objects[2].max_radius, 0.1, 1e-6);
    PP_CHECK_NEAR(s->characters[0].position.x, 2.0, 0.0);
    PP_CHECK_NEAR(s->characters[0].position.y, 0.0, 0.0);
    PP_CHECK_NEAR(s->characters[0].position.z, -1.0, 0.0);
    PP_CHECK_NEAR(s->characters[0].yaw, -3.14159265358979 / 2.0, 1e-6);
    PP_CHECK(!s->snowman.present);   /* no snowman key: nothing comes alive */
    char buf[64];
    PP_CHECK(pp_scene_resolve_path(s, "a.pack", buf, sizeof buf) == PP_OK && strcmp(buf, "a.pack") == 0);
    pp_scene_destroy(s);
}

/* Each bad text, its code, its line (1 = the first) and where on that line the error must
 * point: at the first occurrence of `at` (NULL: column col). */
typedef struct bad_text {
    const char *name, *text;
    pp_result code;
    int line, col;
    const char *at, *needle;
} bad_text;

static const bad_text bad[] = {
    {"yaml syntax", "version: 1\nboxes: {a: [1, 2\n", PP_ERR_PARSE, 3, 1, NULL, "YAML"},
    {"second document", "version: 1\n---\nversion: 1\n", PP_ERR_PARSE, 3, 1, NULL, "second YAML document"},
    {"unknown top key", "version: 1\nobjetcs: {}\n", PP_ERR_SCHEMA, 2, 0, "objetcs", "did you mean 'objects'"},
    {"unknown object key", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], raduis: 0.2}\n",
     PP_ERR_SCHEMA, 3, 0, "raduis", "'objects.b.raduis' (did you mean 'radius'?)"},
    {"unknown box key, no near name", "version: 1\nboxes:\n  t: {min: [0, 0, 0], max: [1, 1, 1], colour: red}\n",
     PP_ERR_SCHEMA, 3, 0, "colour", "allowed: min, max, description"},
    {"missing version", "boxes: {}\n", PP_ERR_SCHEMA, 1, 1, NULL, "missing key 'version'"},
    {"wrong version", "version: 2\n", PP_ERR_VERSION, 1, 0, "2", "version 2"},
    {"duplicate name", "version: 1\nboxes:\n  t: {min: [0, 0, 0], max: [1, 1, 1]}\n  t: {min: [0, 0, 0], max: [1, 1, 1]}\n",
     PP_ERR_SCHEMA, 4, 0, "t", "duplicate key 't'"},
    {"bad name", "version: 1\nboxes:\n  2nd: {min: [0, 0, 0], max: [1, 1, 1]}\n", PP_ERR_SCHEMA, 3, 0, "2nd",
     "not a valid name"},
    {"map instead of list", "version: 1\nboxes:\n  t: {min: {x: 0}, max: [1, 1, 1]}\n", PP_ERR_SCHEMA, 3, 0, "{x: 0}",
     "boxes.t.min must be a list of 3 numbers"},
    {"list instead of map", "version: 1\nobjects: [a, b]\n", PP_ERR_SCHEMA, 2, 0, "[a, b]", "objects must be a map"},
    {"two numbers for three", "version: 1\nboxes:\n  t: {min: [0, 0], max: [1, 1, 1]}\n", PP_ERR_SCHEMA, 3, 0, "[0, 0]",
     "must have 3 numbers, has 2"},
    {"quoted number", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: \"0.2\"}\n",
     PP_ERR_SCHEMA, 3, 0, "\"0.2\"", "remove the quotes"},
    {"word for number", "version: 1\nfloor: {y: low}\n", PP_ERR_SCHEMA, 2, 0, "low", "floor.y must be a number, got 'low'"},
    {"nan", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, .nan, 0], radius: 0.2}\n", PP_ERR_SCHEMA, 3, 0,
     ".nan", "objects.b.position[1] must be a finite number"},
    {"inf", "version: 1\nboxes:\n  t: {min: [0, 0, 0], max: [1, -.Inf, 1]}\n", PP_ERR_SCHEMA, 3, 0, "-.Inf",
     "boxes.t.max[1] must be a finite number"},
    {"overflow", "version: 1\nfloor: {y: 1e999}\n", PP_ERR_SCHEMA, 2, 0, "1e999", "floor.y must be a number"},
    {"radius out of range", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: -0.2}\n",
     PP_ERR_SCHEMA, 3, 0, "-0.2", "objects.b.radius = -0.2 is out of range [0.001, 10]"},
    {"max_radius below radius", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.3, 0], radius: 0.3, max_radius: 0.2}\n",
     PP_ERR_SCHEMA, 3, 0, "0.2}", "max_radius = 0.2 is out of range [0.3"},
    {"yaw out of range", "version: 1\nobjects:\n  p: {kind: prop, shape: sphere, radius: 0.1, position: [0, 1, 0], yaw: 720}\n",
     PP_ERR_SCHEMA, 3, 0, "720", "yaw = 720"},
    {"coordinate out of range", "version: 1\ncharacters:\n  c: {pack: a, state_machine: b, position: [0, 20000]}\n",
     PP_ERR_SCHEMA, 3, 0, "20000", "characters.c.position[1] = 20000"},
    {"box min above max", "version: 1\nboxes:\n  t: {min: [0, 2, 0], max: [1, 1, 1]}\n", PP_ERR_SCHEMA, 3, 0, "[1, 1, 1]",
     "min.y = 2 is above max.y = 1"},
    {"below the floor", "version: 1\nfloor: {y: 0.5}\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2}\n",
     PP_ERR_SCHEMA, 4, 0, "[0, 0.2, 0]", "below the floor"},
    {"grab outside", "version: 1\nobjects:\n  p: {kind: prop, shape: box, size: [0.2, 0.2, 0.2], position: [0, 0.1, 0], grab: [0, 0.3, 0]}\n",
     PP_ERR_SCHEMA, 3, 0, "[0, 0.3, 0]", "lies outside the box"},
    {"missing kind", "version: 1\nobjects:\n  b: {position: [0, 0.2, 0], radius: 0.2}\n", PP_ERR_SCHEMA, 3, 0, "{position",
     "missing key 'kind'"},
    {"unknown kind", "version: 1\nobjects:\n  b: {kind: snowbal, position: [0, 0.2, 0], radius: 0.2}\n", PP_ERR_SCHEMA, 3,
     0, "snowbal", "did you mean 'snowball'"},
    {"snowball with size", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2, size: [1, 1, 1]}\n",
     PP_ERR_SCHEMA, 3, 0, "[1, 1, 1]", "only props take 'size'"},
    {"prop without shape", "version: 1\nobjects:\n  p: {kind: prop, position: [0, 0.2, 0], radius: 0.2}\n", PP_ERR_SCHEMA,
     3, 0, "{kind", "missing key 'shape'"},
    {"prop with growth", "version: 1\nobjects:\n  p: {kind: prop, shape: sphere, position: [0, 0.2, 0], radius: 0.2, growth: 0.1}\n",
     PP_ERR_SCHEMA, 3, 0, "0.1}", "only snowballs grow"},
    {"growth out of range", "version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], radius: 0.2, growth: 2}\n",
     PP_ERR_SCHEMA, 3, 0, "2}", "growth = 2 is out of range [0, 1]"},
    {"prop with max_radius", "version: 1\nobjects:\n  p: {kind: prop, shape: sphere, position: [0, 0.2, 0], radius: 0.2, max_radius: 1}\n",
     PP_ERR_SCHEMA, 3, 0, "1}", "only snowballs grow"},
    {"box prop with radius", "version: 1\nobjects:\n  p: {kind: prop, shape: box, size: [1, 1, 1], radius: 0.2, position: [0, 1, 0]}\n",
     PP_ERR_SCHEMA, 3, 0, "0.2, position", "a box takes 'size'"},
    {"character without pack", "version: 1\ncharacters:\n  c: {state_machine: a.sm.yaml, position: [0, 0]}\n",
     PP_ERR_SCHEMA, 3, 0, "{state", "missing key 'pack'"},
    {"empty path", "version: 1\ncharacters:\n  c: {pack: '', state_machine: a.sm.yaml, position: [0, 0]}\n",
     PP_ERR_SCHEMA, 3, 0, "''", "must not be empty"},
    {"yaml tag", "version: 1\nfloor: {y: !num 1}\n", PP_ERR_PARSE, 2, 0, "!num", "YAML tag"},
    {"snowman without machine", "version: 1\nsnowman: {pack: s.pack}\n", PP_ERR_SCHEMA, 2, 0, "{pack",
     "snowman: missing key 'state_machine'"},
    {"snowman key typo", "version: 1\nsnowman: {pack: s.pack, state_machine: a.sm.yaml, wkae: 1}\n", PP_ERR_SCHEMA, 2, 0,
     "wkae", "did you mean 'wake'"},
    {"snowman of one object", "version: 1\nsnowman: {pack: s.pack, state_machine: a.sm.yaml, objects: 1}\n",
     PP_ERR_SCHEMA, 2, 0, "1}", "snowman.objects = 1 is out of range [2, 4]"},
    {"snowman half an object", "version: 1\nsnowman: {pack: s.pack, state_machine: a.sm.yaml, objects: 2.5}\n",
     PP_ERR_SCHEMA, 2, 0, "2.5", "not a whole number"},
    {"snowman wake negative", "version: 1\nsnowman:\n  pack: s.pack\n  state_machine: a.sm.yaml\n  wake: -1\n",
     PP_ERR_SCHEMA, 5, 0, "-1", "snowman.wake = -1 is out of range [0, 60]"},
};

/* 1-based column of the first `at` on line `line` of text, 0 when absent. */
static int column_of(const char *text, int line, const char *at) {
    const char *p = text;
    for (int l = 1; l < line && p; ++l) {
        p = strchr(p, '\n');
        if (p) ++p;
    }
    if (!p) return 0;
    const char *eol = strchr(p, '\n');
    const char *hit = strstr(p, at);
    if (!hit || (eol && hit > eol)) return 0;
    return (int)(hit - p) + 1;
}

static void test_errors(void) {
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const bad_text *b = &bad[i];
        const int col = b->at ? column_of(b->text, b->line, b->at) : b->col;
        PP_CHECK_MSG(col > 0, "%s: '%s' not on line %d", b->name, b->at, b->line);
        pp_scene *s = (pp_scene *)(uintptr_t)1;
        pp_diag d = {0};
        pp_result r = pp_scene_load_memory(b->text, strlen(b->text), "bad.scene.yaml", NULL, &s, &d);
        PP_CHECK_MSG(r == b->code, "%s: got %s, expected %s (%s)", b->name, pp_result_name(r), pp_result_name(b->code),
                     d.message);
        PP_CHECK_MSG(s == NULL, "%s: a failed load must not return a scene", b->name);
        char prefix[64];
        snprintf(prefix, sizeof prefix, "bad.scene.yaml:%d:%d: error: ", b->line, col);
        PP_CHECK_MSG(d.line == b->line && d.col == col, "%s: at %d:%d, expected %d:%d (%s)", b->name, d.line, d.col,
                     b->line, col, d.message);
        PP_CHECK_MSG(strncmp(d.message, prefix, strlen(prefix)) == 0, "%s: '%s' does not start with '%s'", b->name,
                     d.message, prefix);
        PP_CHECK_MSG(strstr(d.message, b->needle) != NULL, "%s: message '%s' lacks '%s'", b->name, d.message, b->needle);
    }
}

static void test_limits(void) {
    /* 65 boxes: one too many */
    size_t cap = 16384, used = 0;
    char *text = (char *)malloc(cap);
    PP_CHECK(text != NULL);
    if (!text) return;
    used += (size_t)snprintf(text + used, cap - used, "version: 1\nboxes:\n");
    for (int i = 0; i <= PP_SCENE_MAX_BOXES; ++i)
        used += (size_t)snprintf(text + used, cap - used, "  b%d: {min: [0, 0, 0], max: [1, 1, 1]}\n", i);
    pp_scene *s = NULL;
    pp_diag d = {0};
    PP_CHECK(pp_scene_load_memory(text, used, "many.yaml", NULL, &s, &d) == PP_ERR_LIMIT);
    PP_CHECK_EQ_INT(d.line, 3 + PP_SCENE_MAX_BOXES);
    /* a path of 256 bytes */
    used = (size_t)snprintf(text, cap, "version: 1\ncharacters:\n  c: {pack: ");
    for (int i = 0; i < PP_SCENE_PATH_MAX; ++i) text[used++] = 'a';
    used += (size_t)snprintf(text + used, cap - used, ", state_machine: b, position: [0, 0]}\n");
    PP_CHECK(pp_scene_load_memory(text, used, "long.yaml", NULL, &s, &d) == PP_ERR_LIMIT);
    PP_CHECK(strstr(d.message, "characters.c.pack") != NULL);
    free(text);
    PP_CHECK(pp_scene_load_file(PP_SOURCE_DIR "/content/scenes/no_such.scene.yaml", NULL, &s, &d) == PP_ERR_IO);
    PP_CHECK(s == NULL);
    PP_CHECK(pp_scene_load_memory("", 0, "empty.yaml", NULL, &s, &d) == PP_ERR_SCHEMA);
}

/* The loader agrees with the schema: every schema-level mistake of the schema test
 * (runtime/world.cmake writes them into the build tree) fails to load, the minimal one
 * loads. */
static void test_schema_cases(void) {
    const char *dir = PP_BINARY_DIR "/test-tmp/scene-schema";
    DIR *d = opendir(dir);
    PP_CHECK_MSG(d != NULL, "%s missing (configure writes it)", dir);
    if (!d) return;
    int bad_count = 0, ok_count = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        size_t n = strlen(e->d_name);
        if (n < 11 || strcmp(e->d_name + n - 11, ".scene.yaml") != 0) continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        pp_scene *s = NULL;
        pp_diag dg = {0};
        pp_result r = pp_scene_load_file(path, NULL, &s, &dg);
        if (strcmp(e->d_name, "minimal_ok.scene.yaml") == 0) {
            PP_CHECK_MSG(r == PP_OK, "%s", dg.message);
            ++ok_count;
        } else {
            PP_CHECK_MSG(r != PP_OK && dg.line > 0, "%s loads but the schema rejects it", e->d_name);
            ++bad_count;
        }
        pp_scene_destroy(s);
    }
    closedir(d);
    PP_CHECK(ok_count == 1 && bad_count >= 10);
}

static int allocs_left;
static void *failing_alloc(size_t size, size_t align, void *user) {
    (void)user;
    if (allocs_left-- <= 0) return NULL;
    return aligned_alloc(align, (size + align - 1) / align * align);
}
static void plain_free(void *p, void *user) {
    (void)user;
    free(p);
}

static void test_allocator(void) {
    pp_scene_desc desc = {{failing_alloc, plain_free, NULL}};
    pp_scene *s = NULL;
    pp_diag d = {0};
    allocs_left = 0;
    PP_CHECK(pp_scene_load_file(snow_path(), &desc, &s, &d) == PP_ERR_OUT_OF_MEMORY && s == NULL);
    allocs_left = 1;   /* the file buffer, not the scene */
    PP_CHECK(pp_scene_load_file(snow_path(), &desc, &s, &d) == PP_ERR_OUT_OF_MEMORY && s == NULL);
    allocs_left = 2;
    PP_CHECK_MSG(pp_scene_load_file(snow_path(), &desc, &s, &d) == PP_OK, "%s", d.message);
    pp_scene_destroy(s);
}

int main(void) {
    PP_RUN(test_default_scene);
    PP_RUN(test_defaults);
    PP_RUN(test_snowman_key);
    PP_RUN(test_errors);
    PP_RUN(test_limits);
    PP_RUN(test_schema_cases);
    PP_RUN(test_allocator);
    return pp_test_finish();
}
