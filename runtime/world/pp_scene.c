/* pp_scene.c: YAML -> checked, fixed-size scene tables (see pp_scene.h for the format).
 * One libyaml document, walked once; the first error stops the load. */
#include "pp_scene.h"

#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "pp_expr.h"

const char *pp_object_kind_name(pp_object_kind kind) {
    static const char *const n[PP_OBJECT_KIND_COUNT_] = {"none", "snowball", "prop"};
    return (unsigned)kind < (unsigned)PP_OBJECT_KIND_COUNT_ ? n[kind] : NULL;
}

typedef struct loader {
    const char *file;
    pp_diag *diag;
    pp_result err;
    yaml_document_t doc;
    pp_scene *scene;
} loader;

static int errf(loader *l, pp_result code, const yaml_node_t *at, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static int errf(loader *l, pp_result code, const yaml_node_t *at, const char *fmt, ...) {
    if (l->err != PP_OK) return -1;
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    pp_diag_set(l->diag, code, l->file, at ? (int)at->start_mark.line + 1 : 1, at ? (int)at->start_mark.column + 1 : 1,
                "%s", msg);
    l->err = code;
    return -1;
}

static yaml_node_t *node_at(loader *l, int i) { return yaml_document_get_node(&l->doc, i); }
static const char *sval(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static size_t slen(const yaml_node_t *n) { return n->data.scalar.length; }
static bool is_scalar(const yaml_node_t *n) { return n && n->type == YAML_SCALAR_NODE; }
static bool seq(const yaml_node_t *n, const char *s) {
    return is_scalar(n) && slen(n) == strlen(s) && memcmp(sval(n), s, slen(n)) == 0;
}

static int expect_kind(loader *l, const yaml_node_t *n, yaml_node_type_t kind, const char *path) {
    static const char *const kinds[] = {"nothing", "a scalar", "a list", "a map"};
    if (n->type != kind)
        return errf(l, PP_ERR_SCHEMA, n, "%s must be %s, found %s", path, kinds[kind], kinds[n->type < 4 ? n->type : 0]);
    const char *tag = (const char *)n->tag;
    if (tag && strncmp(tag, "tag:yaml.org,2002:", 18) != 0)
        return errf(l, PP_ERR_PARSE, n, "%s: YAML tag '%.40s' is not supported", path, tag);
    return 0;
}

static const char *suggest(const char *name, size_t len, const char *const *cands, size_t count) {
    const char *best = NULL;
    uint32_t best_d = len <= 3 ? 2u : 3u;
    for (size_t i = 0; i < count; ++i) {
        uint32_t d = pp_expr_edit_distance(name, len, cands[i]);
        if (d < best_d) best_d = d, best = cands[i];
    }
    return best;
}

/* Every key a plain scalar, no duplicates, each one in allowed (allowed NULL: any name). */
static int check_keys(loader *l, const yaml_node_t *map, const char *path, const char *const *allowed, size_t count) {
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(l, p->key);
        if (!is_scalar(k)) return errf(l, PP_ERR_SCHEMA, k, "%s: keys must be plain names", path);
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; ++q) {
            yaml_node_t *k2 = node_at(l, q->key);
            if (is_scalar(k2) && slen(k2) == slen(k) && memcmp(sval(k2), sval(k), slen(k)) == 0)
                return errf(l, PP_ERR_SCHEMA, k, "duplicate key '%.64s' in %s (first at line %d)", sval(k), path,
                            (int)k2->start_mark.line + 1);
        }
        if (!allowed) continue;
        bool ok = false;
        for (size_t i = 0; i < count && !ok; ++i) ok = seq(k, allowed[i]);
        if (!ok) {
            const char *s = suggest(sval(k), slen(k), allowed, count);
            char list[256];
            size_t used = 0;
            list[0] = '\0';
            for (size_t i = 0; i < count && used + 1 < sizeof list; ++i) {
                int w = snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", allowed[i]);
                if (w < 0) break;
                used += (size_t)w;
            }
            if (s) return errf(l, PP_ERR_SCHEMA, k, "unknown key '%s.%.64s' (did you mean '%s'?)", path, sval(k), s);
            return errf(l, PP_ERR_SCHEMA, k, "unknown key '%s.%.64s' (allowed: %s)", path, sval(k), list);
        }
    }
    return 0;
}

static yaml_node_t *map_get(loader *l, const yaml_node_t *map, const char *key) {
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p)
        if (seq(node_at(l, p->key), key)) return node_at(l, p->value);
    return NULL;
}

static bool is_identifier(const char *s, size_t len) {
    if (len == 0 || len > PP_SCENE_NAME_MAX - 1) return false;
    if (!((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z') || s[0] == '_')) return false;
    for (size_t i = 1; i < len; ++i)
        if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= '0' && s[i] <= '9') ||
              s[i] == '_'))
            return false;
    return true;
}

static bool ieq(const char *s, size_t len, const char *lit) {
    size_t n = strlen(lit);
    if (len != n) return false;
    for (size_t i = 0; i < n; ++i) {
        char c = s[i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != lit[i]) return false;
    }
    return true;
}

static int get_number(loader *l, const yaml_node_t *n, const char *path, double lo, double hi, float *out) {
    if (expect_kind(l, n, YAML_SCALAR_NODE, path) < 0) return -1;
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return errf(l, PP_ERR_SCHEMA, n, "%s must be a number; remove the quotes around '%.32s'", path, sval(n));
    const char *s = sval(n);
    size_t len = slen(n), o = (len && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
    if (ieq(s + o, len - o, ".nan") || ieq(s + o, len - o, ".inf") || ieq(s + o, len - o, "nan") ||
        ieq(s + o, len - o, "inf") || ieq(s + o, len - o, "infinity"))
        return errf(l, PP_ERR_SCHEMA, n, "%s must be a finite number, got '%.32s'", path, s);
    double v;
    if (!pp_expr_parse_number(s, len, &v)) return errf(l, PP_ERR_SCHEMA, n, "%s must be a number, got '%.32s'", path, s);
    if (!isfinite(v)) return errf(l, PP_ERR_SCHEMA, n, "%s must be a finite number, got '%.32s'", path, s);
    if (v < lo || v > hi) return errf(l, PP_ERR_SCHEMA, n, "%s = %g is out of range [%g, %g]", path, v, lo, hi);
    *out = (float)v;
    return 0;
}

/* A list of exactly count numbers, each in [lo, hi]. */
static int get_vec(loader *l, const yaml_node_t *n, const char *path, uint32_t count, double lo, double hi,
                   float *out) {
    if (n->type != YAML_SEQUENCE_NODE)
        return errf(l, PP_ERR_SCHEMA, n, "%s must be a list of %u numbers ([x, y%s])", path, count,
                    count == 3 ? ", z" : "");
    if (expect_kind(l, n, YAML_SEQUENCE_NODE, path) < 0) return -1;
    uint32_t have = (uint32_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (have != count) return errf(l, PP_ERR_SCHEMA, n, "%s must have %u numbers, has %u", path, count, have);
    char sub[160];
    for (uint32_t i = 0; i < count; ++i) {
        snprintf(sub, sizeof sub, "%s[%u]", path, i);
        if (get_number(l, node_at(l, n->data.sequence.items.start[i]), sub, lo, hi, &out[i]) < 0) return -1;
    }
    return 0;
}

static int get_string(loader *l, const yaml_node_t *n, const char *path, char *out, size_t cap) {
    if (expect_kind(l, n, YAML_SCALAR_NODE, path) < 0) return -1;
    if (slen(n) == 0) return errf(l, PP_ERR_SCHEMA, n, "%s must not be empty", path);
    if (slen(n) >= cap) return errf(l, PP_ERR_LIMIT, n, "%s is %zu bytes long, at most %zu", path, slen(n), cap - 1);
    memcpy(out, sval(n), slen(n));
    out[slen(n)] = '\0';
    return 0;
}

/* The name of a map entry (boxes.x, objects.x, characters.x) into out. */
static int get_entry_name(loader *l, const yaml_node_t *k, const char *section, char *out) {
    if (!is_identifier(sval(k), slen(k)))
        return errf(l, PP_ERR_SCHEMA, k, "%s: '%.64s' is not a valid name (letters, digits, '_', at most 63)", section,
                    sval(k));
    memcpy(out, sval(k), slen(k));
    out[slen(k)] = '\0';
    return 0;
}

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))
#define C PP_SCENE_MAX_COORD

static int load_boxes(loader *l, const yaml_node_t *map) {
    static const char *const keys[] = {"min", "max", "description"};
    if (expect_kind(l, map, YAML_MAPPING_NODE, "boxes") < 0 || check_keys(l, map, "boxes", NULL, 0) < 0) return -1;
    pp_scene *s = l->scene;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(l, p->key), *v = node_at(l, p->value);
        if (s->box_count >= PP_SCENE_MAX_BOXES)
            return errf(l, PP_ERR_LIMIT, k, "more than %d boxes", PP_SCENE_MAX_BOXES);
        char *name = s->box_names[s->box_count];
        if (get_entry_name(l, k, "boxes", name) < 0) return -1;
        char path[128];
        snprintf(path, sizeof path, "boxes.%s", name);
        if (expect_kind(l, v, YAML_MAPPING_NODE, path) < 0 || check_keys(l, v, path, keys, COUNT(keys)) < 0) return -1;
        pp_aabb *b = &s->boxes[s->box_count];
        yaml_node_t *mn = map_get(l, v, "min"), *mx = map_get(l, v, "max");
        if (!mn || !mx) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key '%s'", path, mn ? "max" : "min");
        char sub[160];
        snprintf(sub, sizeof sub, "%s.min", path);
        if (get_vec(l, mn, sub, 3, -C, C, &b->min.x) < 0) return -1;
        snprintf(sub, sizeof sub, "%s.max", path);
        if (get_vec(l, mx, sub, 3, -C, C, &b->max.x) < 0) return -1;
        const float *lo = &b->min.x, *hi = &b->max.x;
        for (int i = 0; i < 3; ++i)
            if (lo[i] > hi[i])
                return errf(l, PP_ERR_SCHEMA, mx, "%s: min.%c = %g is above max.%c = %g", path, "xyz"[i], (double)lo[i],
                            "xyz"[i], (double)hi[i]);
        ++s->box_count;
    }
    return 0;
}

static int load_objects(loader *l, const yaml_node_t *map) {
    static const char *const keys[] = {"kind", "position", "radius", "max_radius", "growth", "shape", "size", "yaw",
                                       "grab", "description"};
    if (expect_kind(l, map, YAML_MAPPING_NODE, "objects") < 0 || check_keys(l, map, "objects", NULL, 0) < 0) return -1;
    pp_scene *s = l->scene;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(l, p->key), *v = node_at(l, p->value);
        if (s->object_count >= PP_SCENE_MAX_OBJECTS)
            return errf(l, PP_ERR_LIMIT, k, "more than %d objects", PP_SCENE_MAX_OBJECTS);
        pp_scene_object *o = &s->objects[s->object_count];
        memset(o, 0, sizeof *o);
        if (get_entry_name(l, k, "objects", o->name) < 0) return -1;
        char path[128], sub[160];
        snprintf(path, sizeof path, "objects.%s", o->name);
        if (expect_kind(l, v, YAML_MAPPING_NODE, path) < 0 || check_keys(l, v, path, keys, COUNT(keys)) < 0) return -1;
        yaml_node_t *kind = map_get(l, v, "kind"), *pos = map_get(l, v, "position");
        if (!kind) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key 'kind' (snowball or prop)", path);
        if (!pos) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key 'position'", path);
        snprintf(sub, sizeof sub, "%s.kind", path);
        if (expect_kind(l, kind, YAML_SCALAR_NODE, sub) < 0) return -1;
        if (seq(kind, "snowball")) o->kind = PP_OBJECT_SNOWBALL;
        else if (seq(kind, "prop")) o->kind = PP_OBJECT_PROP;
        else {
            static const char *const kinds[] = {"snowball", "prop"};
            const char *m = suggest(sval(kind), slen(kind), kinds, 2);
            return errf(l, PP_ERR_SCHEMA, kind, "%s: unknown kind '%.32s' (%s%s%s)", sub, sval(kind),
                        m ? "did you mean '" : "snowball or prop", m ? m : "", m ? "'?" : "");
        }
        snprintf(sub, sizeof sub, "%s.position", path);
        if (get_vec(l, pos, sub, 3, -C, C, &o->position.x) < 0) return -1;
        /* keys that belong to another kind or shape */
        const bool snow = o->kind == PP_OBJECT_SNOWBALL;
        yaml_node_t *shape = map_get(l, v, "shape"), *radius = map_get(l, v, "radius"), *size = map_get(l, v, "size");
        yaml_node_t *maxr = map_get(l, v, "max_radius"), *yaw = map_get(l, v, "yaw"), *grab = map_get(l, v, "grab");
        if (snow) {
            yaml_node_t *bad = shape ? shape : size ? size : yaw ? yaw : grab;
            if (bad) {
                const char *what = shape ? "shape" : size ? "size" : yaw ? "yaw" : "grab";
                return errf(l, PP_ERR_SCHEMA, bad, "%s.%s: only props take '%s' (a snowball is a sphere grabbed anywhere)",
                            path, what, what);
            }
            o->shape = PP_SHAPE_SPHERE;
        } else {
            if (maxr) return errf(l, PP_ERR_SCHEMA, maxr, "%s.max_radius: only snowballs grow", path);
            yaml_node_t *gr = map_get(l, v, "growth");
            if (gr) return errf(l, PP_ERR_SCHEMA, gr, "%s.growth: only snowballs grow", path);
            if (!shape) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key 'shape' (box or sphere)", path);
            snprintf(sub, sizeof sub, "%s.shape", path);
            if (expect_kind(l, shape, YAML_SCALAR_NODE, sub) < 0) return -1;
            if (seq(shape, "box")) o->shape = PP_SHAPE_BOX;
            else if (seq(shape, "sphere")) o->shape = PP_SHAPE_SPHERE;
            else return errf(l, PP_ERR_SCHEMA, shape, "%s: unknown shape '%.32s' (box or sphere)", sub, sval(shape));
        }
        if (o->shape == PP_SHAPE_SPHERE) {
            if (size) return errf(l, PP_ERR_SCHEMA, size, "%s.size: a sphere takes 'radius', not 'size'", path);
            if (!radius) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key 'radius'", path);
            snprintf(sub, sizeof sub, "%s.radius", path);
            if (get_number(l, radius, sub, 1e-3, 10.0, &o->radius) < 0) return -1;
            o->half_extents = pp_v3(o->radius, o->radius, o->radius);
        } else {
            if (radius) return errf(l, PP_ERR_SCHEMA, radius, "%s.radius: a box takes 'size', not 'radius'", path);
            if (!size) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key 'size' ([x, y, z] full extents)", path);
            snprintf(sub, sizeof sub, "%s.size", path);
            if (get_vec(l, size, sub, 3, 1e-3, 20.0, &o->half_extents.x) < 0) return -1;
            o->half_extents = pp_v3_scale(o->half_extents, 0.5f);
            o->radius = pp_v3_len(o->half_extents);
        }
        o->max_radius = o->radius;
        if (snow) {
            o->max_radius = fmaxf(o->radius, PP_SNOWBALL_DEFAULT_MAX_RADIUS);
            snprintf(sub, sizeof sub, "%s.max_radius", path);
            if (maxr && get_number(l, maxr, sub, (double)o->radius, 10.0, &o->max_radius) < 0) return -1;
            o->growth = PP_SNOWBALL_DEFAULT_GROWTH;
            yaml_node_t *gr = map_get(l, v, "growth");
            snprintf(sub, sizeof sub, "%s.growth", path);
            if (gr && get_number(l, gr, sub, 0.0, 1.0, &o->growth) < 0) return -1;
        }
        if (yaw) {
            snprintf(sub, sizeof sub, "%s.yaw", path);
            float deg = 0.0f;
            if (get_number(l, yaw, sub, -360.0, 360.0, &deg) < 0) return -1;
            o->yaw = deg * (PP_PI / 180.0f);
        }
        if (grab) {
            snprintf(sub, sizeof sub, "%s.grab", path);
            if (get_vec(l, grab, sub, 3, -C, C, &o->grab.x) < 0) return -1;
            const float tol = 1e-3f;
            bool inside = o->shape == PP_SHAPE_SPHERE
                              ? pp_v3_len(o->grab) <= o->radius + tol
                              : fabsf(o->grab.x) <= o->half_extents.x + tol && fabsf(o->grab.y) <= o->half_extents.y + tol &&
                                    fabsf(o->grab.z) <= o->half_extents.z + tol;
            if (!inside)
                return errf(l, PP_ERR_SCHEMA, grab, "%s: the grab point (%g, %g, %g) lies outside the %s", sub,
                            (double)o->grab.x, (double)o->grab.y, (double)o->grab.z,
                            o->shape == PP_SHAPE_SPHERE ? "sphere" : "box");
        }
        const float bottom = o->position.y - (o->shape == PP_SHAPE_SPHERE ? o->radius : o->half_extents.y);
        if (bottom < s->floor_y - 1e-3f)
            return errf(l, PP_ERR_SCHEMA, pos, "%s.position: the object reaches y = %g, below the floor (y = %g)", path,
                        (double)bottom, (double)s->floor_y);
        ++s->object_count;
    }
    return 0;
}

static int load_characters(loader *l, const yaml_node_t *map) {
    static const char *const keys[] = {"pack", "state_machine", "position", "yaw", "description"};
    if (expect_kind(l, map, YAML_MAPPING_NODE, "characters") < 0 || check_keys(l, map, "characters", NULL, 0) < 0)
        return -1;
    pp_scene *s = l->scene;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = node_at(l, p->key), *v = node_at(l, p->value);
        if (s->character_count >= PP_SCENE_MAX_CHARACTERS)
            return errf(l, PP_ERR_LIMIT, k, "more than %d characters", PP_SCENE_MAX_CHARACTERS);
        pp_scene_character *c = &s->characters[s->character_count];
        memset(c, 0, sizeof *c);
        if (get_entry_name(l, k, "characters", c->name) < 0) return -1;
        char path[128], sub[160];
        snprintf(path, sizeof path, "characters.%s", c->name);
        if (expect_kind(l, v, YAML_MAPPING_NODE, path) < 0 || check_keys(l, v, path, keys, COUNT(keys)) < 0) return -1;
        static const char *const required[] = {"pack", "state_machine", "position"};
        for (size_t i = 0; i < COUNT(required); ++i)
            if (!map_get(l, v, required[i])) return errf(l, PP_ERR_SCHEMA, v, "%s: missing key '%s'", path, required[i]);
        snprintf(sub, sizeof sub, "%s.pack", path);
        if (get_string(l, map_get(l, v, "pack"), sub, c->pack, sizeof c->pack) < 0) return -1;
        snprintf(sub, sizeof sub, "%s.state_machine", path);
        if (get_string(l, map_get(l, v, "state_machine"), sub, c->state_machine, sizeof c->state_machine) < 0) return -1;
        float xz[2];
        snprintf(sub, sizeof sub, "%s.position", path);
        if (get_vec(l, map_get(l, v, "position"), sub, 2, -C, C, xz) < 0) return -1;
        c->position = pp_v3(xz[0], s->floor_y, xz[1]);
        yaml_node_t *yaw = map_get(l, v, "yaw");
        if (yaw) {
            float deg = 0.0f;
            snprintf(sub, sizeof sub, "%s.yaw", path);
            if (get_number(l, yaw, sub, -360.0, 360.0, &deg) < 0) return -1;
            c->yaw = deg * (PP_PI / 180.0f);
        }
        ++s->character_count;
    }
    return 0;
}

/* snowman: {pack, state_machine, objects, wake}: the character a stack of balls becomes. */
static int load_snowman(loader *l, const yaml_node_t *v) {
    static const char *const keys[] = {"pack", "state_machine", "objects", "wake", "description"};
    if (expect_kind(l, v, YAML_MAPPING_NODE, "snowman") < 0 || check_keys(l, v, "snowman", keys, COUNT(keys)) < 0)
        return -1;
    pp_scene_snowman *sn = &l->scene->snowman;
    static const char *const required[] = {"pack", "state_machine"};
    for (size_t i = 0; i < COUNT(required); ++i)
        if (!map_get(l, v, required[i])) return errf(l, PP_ERR_SCHEMA, v, "snowman: missing key '%s'", required[i]);
    if (get_string(l, map_get(l, v, "pack"), "snowman.pack", sn->pack, sizeof sn->pack) < 0) return -1;
    if (get_string(l, map_get(l, v, "state_machine"), "snowman.state_machine", sn->state_machine,
                   sizeof sn->state_machine) < 0)
        return -1;
    sn->objects = PP_SCENE_SNOWMAN_DEFAULT_OBJECTS;
    sn->wake = PP_SCENE_SNOWMAN_DEFAULT_WAKE;
    yaml_node_t *n = map_get(l, v, "objects");
    if (n) {
        float k = 0.0f;
        if (get_number(l, n, "snowman.objects", 2.0, 4.0, &k) < 0) return -1;
        if (k != floorf(k)) return errf(l, PP_ERR_SCHEMA, n, "snowman.objects: %g is not a whole number (2, 3 or 4)", (double)k);
        sn->objects = (uint32_t)k;
    }
    if ((n = map_get(l, v, "wake")) && get_number(l, n, "snowman.wake", 0.0, 60.0, &sn->wake) < 0) return -1;
    sn->present = true;
    return 0;
}

static int load_document(loader *l) {
    static const char *const keys[] = {"version", "name", "description", "floor", "boxes", "objects", "characters",
                                       "snowman"};
    yaml_node_t *root = yaml_document_get_root_node(&l->doc);
    if (!root) return errf(l, PP_ERR_SCHEMA, NULL, "empty scene: expected a map with 'version: 1'");
    if (expect_kind(l, root, YAML_MAPPING_NODE, "the scene") < 0 || check_keys(l, root, "scene", keys, COUNT(keys)) < 0)
        return -1;
    yaml_node_t *version = map_get(l, root, "version");
    if (!version) return errf(l, PP_ERR_SCHEMA, root, "missing key 'version' (version: 1)");
    float ver = 0.0f;
    if (get_number(l, version, "version", -1e9, 1e9, &ver) < 0) return -1;
    if (ver != (float)PP_SCENE_FORMAT_VERSION)
        return errf(l, PP_ERR_VERSION, version, "scene version %g, this runtime reads version %d", (double)ver,
                    PP_SCENE_FORMAT_VERSION);
    pp_scene *s = l->scene;
    yaml_node_t *name = map_get(l, root, "name");
    if (name) {
        if (expect_kind(l, name, YAML_SCALAR_NODE, "name") < 0) return -1;
        if (!is_identifier(sval(name), slen(name)))
            return errf(l, PP_ERR_SCHEMA, name, "name: '%.64s' is not a valid name (letters, digits, '_', at most 63)",
                        sval(name));
        memcpy(s->name, sval(name), slen(name));
        s->name[slen(name)] = '\0';
    }
    yaml_node_t *desc = map_get(l, root, "description");
    if (desc && expect_kind(l, desc, YAML_SCALAR_NODE, "description") < 0) return -1;
    yaml_node_t *floor = map_get(l, root, "floor");
    if (floor) {
        static const char *const fkeys[] = {"y", "description"};
        if (expect_kind(l, floor, YAML_MAPPING_NODE, "floor") < 0 || check_keys(l, floor, "floor", fkeys, 2) < 0)
            return -1;
        yaml_node_t *y = map_get(l, floor, "y");
        if (y && get_number(l, y, "floor.y", -C, C, &s->floor_y) < 0) return -1;
    }
    yaml_node_t *n;
    if ((n = map_get(l, root, "boxes")) && load_boxes(l, n) < 0) return -1;
    if ((n = map_get(l, root, "objects")) && load_objects(l, n) < 0) return -1;
    if ((n = map_get(l, root, "characters")) && load_characters(l, n) < 0) return -1;
    if ((n = map_get(l, root, "snowman")) && load_snowman(l, n) < 0) return -1;
    return 0;
}

#undef C

static void set_dir(pp_scene *s, const char *file) {
    const char *slash = strrchr(file, '/');
    size_t n = slash ? (size_t)(slash - file) + 1 : 0;
    if (n >= sizeof s->dir) n = 0;
    memcpy(s->dir, file, n);
    s->dir[n] = '\0';
}

pp_result pp_scene_load_memory(const char *text, size_t size, const char *file, const pp_scene_desc *desc_or_null,
                               pp_scene **out_scene, pp_diag *diag) {
    assert(out_scene && (text || size == 0));
    *out_scene = NULL;
    const bool named = file != NULL;
    if (!file) file = "<memory>";
    if (size > PP_SCENE_MAX_TEXT)
        return pp_diag_set(diag, PP_ERR_LIMIT, file, 0, 0, "scene text is %zu bytes, at most %u", size, PP_SCENE_MAX_TEXT);
    const pp_allocator a = pp_allocator_resolve(desc_or_null ? &desc_or_null->allocator : NULL);
    pp_scene *s = (pp_scene *)a.alloc(sizeof(pp_scene), 16, a.user);
    if (!s) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, file, 0, 0, "out of memory (scene)");
    memset(s, 0, sizeof *s);
    s->allocator = a;
    if (named) set_dir(s, file);
    loader l;
    memset(&l, 0, sizeof l);
    l.file = file;
    l.diag = diag;
    l.scene = s;
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        a.free(s, a.user);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, file, 0, 0, "out of memory (YAML parser)");
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)(text ? text : ""), size);
    if (!yaml_parser_load(&parser, &l.doc)) {
        pp_result r = pp_diag_set(diag, parser.error == YAML_MEMORY_ERROR ? PP_ERR_OUT_OF_MEMORY : PP_ERR_PARSE, file,
                                  (int)parser.problem_mark.line + 1, (int)parser.problem_mark.column + 1, "YAML: %s%s%s",
                                  parser.problem ? parser.problem : "syntax error", parser.context ? " " : "",
                                  parser.context ? parser.context : "");
        yaml_parser_delete(&parser);
        a.free(s, a.user);
        return r;
    }
    yaml_document_t extra;
    if (yaml_parser_load(&parser, &extra)) {
        yaml_node_t *root2 = yaml_document_get_root_node(&extra);
        if (root2) errf(&l, PP_ERR_PARSE, root2, "a second YAML document ('---'): one scene per file");
        yaml_document_delete(&extra);
    } else {
        l.err = pp_diag_set(diag, PP_ERR_PARSE, file, (int)parser.problem_mark.line + 1,
                            (int)parser.problem_mark.column + 1, "YAML: %s",
                            parser.problem ? parser.problem : "syntax error after the document");
    }
    yaml_parser_delete(&parser);
    if (l.err == PP_OK) load_document(&l);
    yaml_document_delete(&l.doc);
    if (l.err != PP_OK) {
        a.free(s, a.user);
        return l.err;
    }
    *out_scene = s;
    return PP_OK;
}

pp_result pp_scene_load_file(const char *path, const pp_scene_desc *desc_or_null, pp_scene **out_scene,
                             pp_diag *diag) {
    assert(path && out_scene);
    *out_scene = NULL;
    const pp_allocator a = pp_allocator_resolve(desc_or_null ? &desc_or_null->allocator : NULL);
    char *buf = NULL;
    size_t n = 0;
    pp_result r = pp_file_read_text(path, PP_SCENE_MAX_TEXT, &a, "scene", &buf, &n, diag);
    if (r != PP_OK) return r;
    r = pp_scene_load_memory(buf, n, path, desc_or_null, out_scene, diag);
    a.free(buf, a.user);
    return r;
}

void pp_scene_destroy(pp_scene *scene) {
    if (!scene) return;
    pp_allocator a = scene->allocator;
    a.free(scene, a.user);
}

int32_t pp_scene_find_object(const pp_scene *s, const char *name) {
    for (uint32_t i = 0; i < s->object_count; ++i)
        if (strcmp(s->objects[i].name, name) == 0) return (int32_t)i;
    return -1;
}
int32_t pp_scene_find_box(const pp_scene *s, const char *name) {
    for (uint32_t i = 0; i < s->box_count; ++i)
        if (strcmp(s->box_names[i], name) == 0) return (int32_t)i;
    return -1;
}
int32_t pp_scene_find_character(const pp_scene *s, const char *name) {
    for (uint32_t i = 0; i < s->character_count; ++i)
        if (strcmp(s->characters[i].name, name) == 0) return (int32_t)i;
    return -1;
}

pp_result pp_scene_resolve_path(const pp_scene *scene, const char *path, char *buf, size_t cap) {
    assert(scene && path && buf && cap > 0);
    const char *dir = path[0] == '/' ? "" : scene->dir;
    int n = snprintf(buf, cap, "%s%s", dir, path);
    if (n < 0 || (size_t)n >= cap) {
        buf[0] = '\0';
        return PP_ERR_LIMIT;
    }
    return PP_OK;
}
