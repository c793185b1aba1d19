/* pp_manifest.c: the bake manifest loader (libyaml document API, compiler-grade errors). */
#include "pp_manifest.h"
#include "pp_yaml.h"

#include <yaml.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "pp_blendspace.h"
#include "pp_input.h"

/* ---- arena: every string and array of a manifest lives here ----------------------- */

typedef struct arena_block { struct arena_block *next; size_t used, cap; } arena_block;
typedef struct arena { pp_allocator a; arena_block *head; } arena;

static void *arena_alloc(arena *ar, size_t size) {
    size = (size + 15u) & ~(size_t)15u;
    if (!ar->head || ar->head->cap - ar->head->used < size) {
        size_t cap = size > 16384 ? size : 16384;
        size_t total;
        if (!pp_size_add(cap, sizeof(arena_block) + 16u, &total)) return NULL;
        arena_block *b = (arena_block *)pp_alloc(&ar->a, total, 16);
        if (!b) return NULL;
        b->next = ar->head;
        b->used = 0;
        b->cap = cap;
        ar->head = b;
    }
    unsigned char *base = (unsigned char *)(ar->head + 1);
    size_t off = (size_t)((16u - ((uintptr_t)base & 15u)) & 15u);
    void *p = base + off + ar->head->used;
    ar->head->used += size;
    memset(p, 0, size);
    return p;
}

static void arena_free(arena *ar) {
    arena_block *b = ar->head;
    while (b) {
        arena_block *n = b->next;
        pp_free(&ar->a, b);
        b = n;
    }
    ar->head = NULL;
}

static char *arena_strdup(arena *ar, const char *s) {
    size_t n = strlen(s);
    char *d = (char *)arena_alloc(ar, n + 1);
    if (d) memcpy(d, s, n + 1);
    return d;
}

/* ---- parse context --------------------------------------------------------------- */

typedef struct ctx {
    yaml_document_t doc;
    const char *file;
    const char *dir;
    pp_diag *diag;
    arena *ar;
    pp_manifest *m;
    int skip_files;
    char path[512];
    pp_result err;
} ctx;

static pp_manifest_pos node_pos(const yaml_node_t *n) {
    pp_manifest_pos p = {(int)n->start_mark.line + 1, (int)n->start_mark.column + 1};
    return p;
}

#if defined(__GNUC__)
__attribute__((format(printf, 4, 0)))
#endif
static int failv(ctx *c, pp_manifest_pos pos, pp_result code, const char *fmt, va_list ap) {
    char body[600];
    vsnprintf(body, sizeof body, fmt, ap);
    if (c->err == PP_OK) {
        c->err = code;
        if (strstr(body, "unknown key '")) /* already names where */
            pp_diag_set(c->diag, code, c->file, pos.line, pos.col, "%s", body);
        else
            pp_diag_set(c->diag, code, c->file, pos.line, pos.col, "%s (at %s)", body,
                        c->path[0] ? c->path : "/");
    }
    return 0;
}

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int fail_at(ctx *c, pp_manifest_pos pos, pp_result code, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    failv(c, pos, code, fmt, ap);
    va_end(ap);
    return 0;
}

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int fail(ctx *c, const yaml_node_t *n, pp_result code, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    failv(c, node_pos(n), code, fmt, ap);
    va_end(ap);
    return 0;
}

static yaml_node_t *get_node(ctx *c, int idx) { return yaml_document_get_node(&c->doc, idx); }

static const char *scalar(const yaml_node_t *n) {
    return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static size_t path_push(ctx *c, const char *seg) {
    size_t len = strlen(c->path);
    snprintf(c->path + len, sizeof c->path - len, "/%s", seg);
    return len;
}
static size_t path_push_index(ctx *c, size_t i) {
    char buf[32];
    snprintf(buf, sizeof buf, "%zu", i);
    return path_push(c, buf);
}
static void path_pop(ctx *c, size_t len) { c->path[len] = '\0'; }

static const char *type_name(const yaml_node_t *n) {
    switch (n->type) {
    case YAML_SCALAR_NODE: return "a scalar";
    case YAML_SEQUENCE_NODE: return "a list";
    case YAML_MAPPING_NODE: return "a mapping";
    default: return "nothing";
    }
}

size_t pp_manifest_edit_distance(const char *a, const char *b) {
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return la > lb ? la : lb;
    size_t row[64];
    for (size_t j = 0; j <= lb; ++j) row[j] = j;
    for (size_t i = 1; i <= la; ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= lb; ++j) {
            size_t up = row[j];
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            size_t best = diag + cost;
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

static const char *closest(const char *word, const char *const *options) {
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    for (size_t i = 0; options[i]; ++i) {
        size_t d = pp_manifest_edit_distance(word, options[i]);
        if (d < best_d) {
            best_d = d;
            best = options[i];
        }
    }
    size_t limit = strlen(word) / 3 + 1;
    if (limit < 2) limit = 2;
    return best_d <= limit ? best : NULL;
}

static void join_options(const char *const *options, char *out, size_t size) {
    out[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; options[i]; ++i) {
        int n = snprintf(out + used, size - used, "%s%s", i ? ", " : "", options[i]);
        if (n < 0 || (size_t)n >= size - used) break;
        used += (size_t)n;
    }
}

/* Checks that node is a mapping whose keys are unique scalars from allowed. */
static int check_map(ctx *c, const yaml_node_t *n, const char *const *allowed, const char *what) {
    if (n->type != YAML_MAPPING_NODE)
        return fail(c, n, PP_ERR_SCHEMA, "%s must be a mapping, got %s", what, type_name(n));
    int first_dup = -1;
    const int dup = pp_yaml_find_duplicate(&c->doc, n, &first_dup); /* linear */
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = get_node(c, p->key);
        const char *ks = scalar(k);
        if (!ks) return fail(c, k, PP_ERR_SCHEMA, "keys of %s must be scalars", what);
        if (p - n->data.mapping.pairs.start == dup) {
            pp_manifest_pos first = node_pos(get_node(c, n->data.mapping.pairs.start[first_dup].key));
            return fail(c, k, PP_ERR_SCHEMA, "duplicate key '%s' in %s (first at line %d)", ks, what, first.line);
        }
        if (!allowed) continue;
        int ok = 0;
        for (size_t i = 0; allowed[i]; ++i)
            if (strcmp(allowed[i], ks) == 0) ok = 1;
        if (!ok) {
            const char *sug = closest(ks, allowed);
            char list[400];
            join_options(allowed, list, sizeof list);
            if (sug)
                return fail(c, k, PP_ERR_SCHEMA, "unknown key '%s' at %s; did you mean '%s'?", ks,
                            c->path[0] ? c->path : "/", sug);
            return fail(c, k, PP_ERR_SCHEMA, "unknown key '%s' at %s; expected one of %s", ks,
                        c->path[0] ? c->path : "/", list);
        }
    }
    return 1;
}

static yaml_node_t *find_key(ctx *c, const yaml_node_t *map, const char *key, yaml_node_t **out_key) {
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = get_node(c, p->key);
        const char *ks = scalar(k);
        if (ks && strcmp(ks, key) == 0) {
            if (out_key) *out_key = k;
            return get_node(c, p->value);
        }
    }
    return NULL;
}

static int is_nonfinite_word(const char *s) {
    static const char *const words[] = {".nan", ".inf", "-.inf", "+.inf", "nan", "inf",
                                        "-inf", "+inf", "infinity", "-infinity", NULL};
    char low[16];
    size_t n = strlen(s);
    if (n >= sizeof low) return 0;
    for (size_t i = 0; i <= n; ++i) low[i] = (char)tolower((unsigned char)s[i]);
    for (size_t i = 0; words[i]; ++i)
        if (strcmp(low, words[i]) == 0) return 1;
    return 0;
}

static int get_double(ctx *c, const yaml_node_t *n, const char *key, double *out) {
    const char *s = scalar(n);
    if (!s) return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a number, got %s", key, type_name(n));
    if (is_nonfinite_word(s))
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is '%s': must be a finite number", key, s);
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a number, got the string \"%s\"", key, s);
    errno = 0;
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a number, got '%s'", key, s);
    if (strpbrk(s, "xX"))
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a decimal number, got '%s'", key, s);
    /* every manifest number ends up in a 32-bit float: say so rather than "malformed" */
    if (!isfinite(v) || fabs(v) > 3.4028234663852886e38)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' value '%s' is out of range for a 32-bit float (at most 3.4e38)", key, s);
    if (v != 0.0 && fabs(v) < 1.17549435e-38)
        return fail(c, n, PP_ERR_SCHEMA,
                    "'%s' value '%s' is too small for a 32-bit float (it would become 0 or denormal): "
                    "use 0 or a value of at least 1.2e-38", key, s);
    *out = v;
    return 1;
}

static int get_float_range(ctx *c, const yaml_node_t *n, const char *key, double lo, double hi,
                           int lo_open, float *out) {
    double v;
    if (!get_double(c, n, key, &v)) return 0;
    if (v < lo || v > hi || (lo_open && v <= lo)) {
        if (lo_open)
            return fail(c, n, PP_ERR_SCHEMA, "'%s' is %g: must be > %g and <= %g", key, v, lo, hi);
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is %g: must be in [%g, %g]", key, v, lo, hi);
    }
    *out = (float)v;
    return 1;
}

static int get_int_range(ctx *c, const yaml_node_t *n, const char *key, long lo, long hi, int *out) {
    const char *s = scalar(n);
    if (!s || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be an integer", key);
    errno = 0;
    char *end = NULL;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0')
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be an integer, got '%s'", key, s);
    if (errno == ERANGE)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is %s: out of range, must be in [%ld, %ld]", key, s, lo, hi);
    if (v < lo || v > hi)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is %ld: must be in [%ld, %ld]", key, v, lo, hi);
    *out = (int)v;
    return 1;
}

static int get_bool(ctx *c, const yaml_node_t *n, const char *key, int *out) {
    const char *s = scalar(n);
    if (s && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
        if (strcmp(s, "true") == 0) { *out = 1; return 1; }
        if (strcmp(s, "false") == 0) { *out = 0; return 1; }
    }
    return fail(c, n, PP_ERR_SCHEMA, "'%s' must be true or false, got %s%s%s", key,
                s ? "'" : "", s ? s : type_name(n), s ? "'" : "");
}

static int get_string(ctx *c, const yaml_node_t *n, const char *key, const char **out) {
    const char *s = scalar(n);
    if (!s) return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a string, got %s", key, type_name(n));
    if (!s[0]) return fail(c, n, PP_ERR_SCHEMA, "'%s' must not be empty", key);
    *out = arena_strdup(c->ar, s);
    if (!*out) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
    return 1;
}

static int get_enum(ctx *c, const yaml_node_t *n, const char *key, const char *const *options,
                    int *out) {
    const char *s = scalar(n);
    char list[200];
    join_options(options, list, sizeof list);
    if (s)
        for (int i = 0; options[i]; ++i)
            if (strcmp(options[i], s) == 0) {
                *out = i;
                return 1;
            }
    if (s) {
        const char *sug = closest(s, options);
        if (sug)
            return fail(c, n, PP_ERR_SCHEMA, "'%s' is '%s'; did you mean '%s'? (one of %s)", key, s,
                        sug, list);
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is '%s': must be one of %s", key, s, list);
    }
    return fail(c, n, PP_ERR_SCHEMA, "'%s' must be one of %s", key, list);
}

/* Resolves rel against the manifest's directory and (unless skipped) checks it exists. */
static int get_path(ctx *c, const yaml_node_t *n, const char *key, const char **out) {
    const char *rel;
    if (!get_string(c, n, key, &rel)) return 0;
    const char *resolved = rel;
    if (rel[0] != '/' && strcmp(c->dir, ".") != 0) {
        size_t len = strlen(c->dir) + strlen(rel) + 2;
        char *buf = (char *)arena_alloc(c->ar, len);
        if (!buf) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
        snprintf(buf, len, "%s/%s", c->dir, rel);
        resolved = buf;
    }
    if (!c->skip_files) {
        struct stat st;
        if (stat(resolved, &st) != 0)
            return fail(c, n, PP_ERR_NOT_FOUND, "%s file '%s' not found (looked for '%s')", key, rel,
                        resolved);
        if (!S_ISREG(st.st_mode))
            return fail(c, n, PP_ERR_IO, "%s '%s' is not a regular file", key, resolved);
    }
    *out = resolved;
    return 1;
}

/* ---- sections -------------------------------------------------------------------- */

static int parse_character(ctx *c, const yaml_node_t *n) {
    static const char *const keys[] = {"source", "root", "left_foot", "right_foot", "feet", "forward",
                                       "unit_scale", NULL};
    size_t mark = path_push(c, "character");
    pp_manifest *m = c->m;
    if (!check_map(c, n, keys, "'character'")) return 0;
    yaml_node_t *v;
    if (!(v = find_key(c, n, "source", NULL)))
        return fail(c, n, PP_ERR_SCHEMA, "'character' needs a 'source' (a .gltf or .glb file)");
    size_t m2 = path_push(c, "source");
    if (!get_path(c, v, "source", &m->character_source)) return 0;
    m->character_pos = node_pos(v);
    path_pop(c, m2);
    struct { const char *key; const char **dst; pp_manifest_pos *pos; } strs[] = {
        {"root", &m->root_joint, &m->root_pos},
        {"left_foot", &m->left_foot, &m->left_foot_pos},
        {"right_foot", &m->right_foot, &m->right_foot_pos},
    };
    for (size_t i = 0; i < 3; ++i)
        if ((v = find_key(c, n, strs[i].key, NULL))) {
            size_t m3 = path_push(c, strs[i].key);
            if (!get_string(c, v, strs[i].key, strs[i].dst)) return 0;
            *strs[i].pos = node_pos(v);
            path_pop(c, m3);
        }
    if ((v = find_key(c, n, "unit_scale", NULL))) {
        size_t m3 = path_push(c, "unit_scale");
        if (!get_float_range(c, v, "unit_scale", 0.0, 1e6, 1, &m->unit_scale)) return 0;
        path_pop(c, m3);
    }
    if ((v = find_key(c, n, "feet", NULL))) {
        size_t m3 = path_push(c, "feet");
        if (m->left_foot || m->right_foot)
            return fail(c, v, PP_ERR_SCHEMA, "'feet' and 'left_foot'/'right_foot' name the same thing: use "
                        "one of them ('feet: [left, right, ...]')");
        if (v->type != YAML_SEQUENCE_NODE)
            return fail(c, v, PP_ERR_SCHEMA, "'feet' must be a list of joint names, e.g. [foot_l, foot_r]");
        size_t count = (size_t)(v->data.sequence.items.top - v->data.sequence.items.start);
        if (count == 0 || count > PP_MANIFEST_MAX_FEET)
            return fail(c, v, PP_ERR_SCHEMA, "'feet' lists %zu joints; a character has 1 to %d feet", count,
                        PP_MANIFEST_MAX_FEET);
        for (size_t i = 0; i < count; ++i) {
            size_t m4 = path_push_index(c, i);
            const yaml_node_t *item = get_node(c, v->data.sequence.items.start[i]);
            if (!get_string(c, item, "feet", &m->feet[i])) return 0;
            m->feet_pos[i] = node_pos(item);
            for (size_t k = 0; k < i; ++k)
                if (strcmp(m->feet[k], m->feet[i]) == 0)
                    return fail(c, item, PP_ERR_SCHEMA, "foot '%s' is listed twice", m->feet[i]);
            path_pop(c, m4);
        }
        m->foot_count = (uint32_t)count;
        path_pop(c, m3);
    } else {
        /* the shorthand: left_foot / right_foot */
        if (m->left_foot) { m->feet[m->foot_count] = m->left_foot; m->feet_pos[m->foot_count++] = m->left_foot_pos; }
        if (m->right_foot) { m->feet[m->foot_count] = m->right_foot; m->feet_pos[m->foot_count++] = m->right_foot_pos; }
    }
    m->forward = PP_MANIFEST_FORWARD_AUTO;
    if ((v = find_key(c, n, "forward", NULL))) {
        static const char *const names[] = {"auto", "+z", "-z", "+x", "-x", NULL};
        size_t m3 = path_push(c, "forward");
        const char *f = NULL;
        if (!get_string(c, v, "forward", &f)) return 0;
        int k = 0;
        while (names[k] && strcmp(names[k], f) != 0) ++k;
        if (!names[k])
            return fail(c, v, PP_ERR_SCHEMA, "'forward' is '%s'; expected one of auto, +z, -z, +x, -x (the "
                        "direction the character's clips walk in the source file)", f);
        m->forward = (pp_manifest_forward)k;
        m->forward_pos = node_pos(v);
        path_pop(c, m3);
    }
    path_pop(c, mark);
    return 1;
}

static int parse_analysis(ctx *c, const yaml_node_t *n) {
    static const char *const keys[] = {"contact_height", "contact_speed", "min_contact", NULL};
    size_t mark = path_push(c, "analysis");
    if (!check_map(c, n, keys, "'analysis'")) return 0;
    float *dst[] = {&c->m->analysis.contact_height, &c->m->analysis.contact_speed,
                    &c->m->analysis.min_contact};
    for (size_t i = 0; i < 3; ++i) {
        yaml_node_t *v = find_key(c, n, keys[i], NULL);
        if (!v) continue;
        size_t m2 = path_push(c, keys[i]);
        if (!get_float_range(c, v, keys[i], 0.0, 1.0, 1, dst[i])) return 0;
        path_pop(c, m2);
    }
    path_pop(c, mark);
    return 1;
}

static int ends_with(const char *s, const char *suffix) {
    size_t a = strlen(s), b = strlen(suffix);
    if (b > a) return 0;
    for (size_t i = 0; i < b; ++i)
        if (tolower((unsigned char)s[a - b + i]) != tolower((unsigned char)suffix[i])) return 0;
    return 1;
}

/* Whether n is a plain scalar of digits (an index: *is_index = 1, *out = its value; a
 * sign makes an error); 0 after an error. Quoted "3" is no index (it is a name). */
static int plain_index(ctx *c, const yaml_node_t *n, const char *key, uint32_t *out, int *is_index) {
    const char *s = scalar(n);
    *is_index = 0;
    if (!s || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return 1;
    const char *p = s[0] == '-' || s[0] == '+' ? s + 1 : s;
    if (!*p) return 1;
    for (const char *q = p; *q; ++q)
        if (!isdigit((unsigned char)*q)) return 1;
    *is_index = 1;
    if (s[0] == '-') return fail(c, n, PP_ERR_SCHEMA, "'%s' is %s: an index must be >= 0", key, s);
    errno = 0;
    unsigned long v = strtoul(p, NULL, 10);
    if (errno == ERANGE || v > 1000000ul)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is %s: too large for an index", key, s);
    *out = (uint32_t)v;
    return 1;
}

/* animation: Name | 3 | [0, 1, 2] | all */
static int parse_animation(ctx *c, const yaml_node_t *n, pp_manifest_clip *clip) {
    clip->animation_pos = node_pos(n);
    if (n->type == YAML_SEQUENCE_NODE) {
        size_t count = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
        if (count == 0) return fail(c, n, PP_ERR_SCHEMA, "'animation' is an empty list: give animation indices");
        if (count > 4096) return fail(c, n, PP_ERR_LIMIT, "'animation' lists %zu animations (> 4096)", count);
        uint32_t *idx = (uint32_t *)arena_alloc(c->ar, count * sizeof(uint32_t));
        if (!idx) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
        for (size_t i = 0; i < count; ++i) {
            yaml_node_t *e = get_node(c, n->data.sequence.items.start[i]);
            size_t m2 = path_push_index(c, i);
            int is_index = 0;
            if (!plain_index(c, e, "animation", &idx[i], &is_index)) return 0;
            if (!is_index)
                return fail(c, e, PP_ERR_SCHEMA,
                            "a list under 'animation' holds animation indices (0-based, as puppet-bake --inspect "
                            "lists them), got %s%s%s",
                            scalar(e) ? "'" : "", scalar(e) ? scalar(e) : type_name(e), scalar(e) ? "'" : "");
            for (size_t k = 0; k < i; ++k)
                if (idx[k] == idx[i])
                    return fail(c, e, PP_ERR_SCHEMA, "animation %u is listed twice", idx[i]);
            path_pop(c, m2);
        }
        clip->animation_indices = idx;
        clip->animation_index_count = (uint32_t)count;
        return 1;
    }
    uint32_t v = 0;
    int is_index = 0;
    if (!plain_index(c, n, "animation", &v, &is_index)) return 0;
    if (is_index) {
        uint32_t *idx = (uint32_t *)arena_alloc(c->ar, sizeof(uint32_t));
        if (!idx) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
        *idx = v;
        clip->animation_indices = idx;
        clip->animation_index_count = 1;
        return 1;
    }
    const char *s = scalar(n);
    if (s && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && strcmp(s, "all") == 0) {
        clip->all_animations = 1;
        return 1;
    }
    if (!s)
        return fail(c, n, PP_ERR_SCHEMA,
                    "'animation' must be a name, an index or a list of indices, got %s", type_name(n));
    return get_string(c, n, "animation", &clip->animation);
}

/* A finite number that fits a float (errors name the value: "1e400", ".nan"). */
static int get_clip_float(ctx *c, const yaml_node_t *n, const char *key, float *out) {
    const char *s = scalar(n);
    if (s && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && !is_nonfinite_word(s)) {
        errno = 0;
        char *end = NULL;
        double v = strtod(s, &end);
        if (end != s && *end == '\0' && (errno == ERANGE || !(fabs(v) <= 3.4028234663852886e38)))
            return fail(c, n, PP_ERR_SCHEMA, "'%s' value '%s' is out of range for a 32-bit float (at most 3.4e38)",
                        key, s);
    }
    double v;
    if (!get_double(c, n, key, &v)) return 0;
    *out = (float)v;
    return 1;
}

/* range: [start, end] seconds, or frames: [first, last] */
static int parse_clip_span(ctx *c, const yaml_node_t *n, const char *key, pp_manifest_clip *clip) {
    int frames = strcmp(key, "frames") == 0;
    const char *unit = frames ? "source frames" : "seconds from the source's first key";
    if (n->type != YAML_SEQUENCE_NODE || n->data.sequence.items.top - n->data.sequence.items.start != 2)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a list of two numbers [first, last] (%s), got %s%s", key, unit,
                    type_name(n),
                    n->type == YAML_SEQUENCE_NODE ? " of another length" : "");
    yaml_node_t *e[2] = {get_node(c, n->data.sequence.items.start[0]), get_node(c, n->data.sequence.items.start[1])};
    if (frames) {
        clip->frames_pos = node_pos(n);
        for (int i = 0; i < 2; ++i) {
            size_t m2 = path_push_index(c, (size_t)i);
            int is_index = 0;
            if (!plain_index(c, e[i], "frames", &clip->frames[i], &is_index)) return 0;
            if (!is_index)
                return fail(c, e[i], PP_ERR_SCHEMA, "'frames' holds source frame numbers (integers >= 0), got %s%s%s",
                            scalar(e[i]) ? "'" : "", scalar(e[i]) ? scalar(e[i]) : type_name(e[i]),
                            scalar(e[i]) ? "'" : "");
            path_pop(c, m2);
        }
        if (clip->frames[1] <= clip->frames[0]) {
            path_push_index(c, 1);
            return fail(c, e[1], PP_ERR_SCHEMA, "'frames' is [%u, %u]: the last frame must come after the first",
                        clip->frames[0], clip->frames[1]);
        }
        clip->has_frames = 1;
        return 1;
    }
    clip->range_pos = node_pos(n);
    for (int i = 0; i < 2; ++i) {
        size_t m2 = path_push_index(c, (size_t)i);
        if (!get_clip_float(c, e[i], "range", &clip->range[i])) return 0;
        if (clip->range[i] < 0.0f)
            return fail(c, e[i], PP_ERR_SCHEMA, "'range' %s at %g s: times are >= 0 (%s)", i ? "ends" : "starts",
                        (double)clip->range[i], unit);
        path_pop(c, m2);
    }
    if (!(clip->range[1] > clip->range[0])) {
        path_push_index(c, 1);
        return fail(c, e[1], PP_ERR_SCHEMA, "'range' is [%g, %g]: the end must come after the start",
                    (double)clip->range[0], (double)clip->range[1]);
    }
    clip->has_range = 1;
    return 1;
}

static int parse_clip(ctx *c, const yaml_node_t *key, const yaml_node_t *n, pp_manifest_clip *clip) {
    static const char *const keys[] = {"source", "animation", "loop", "root_motion", "unit_scale",
                                       "joint_map", "range", "frames", NULL};
    clip->pos = node_pos(key);
    clip->source_pos = clip->pos;
    clip->loop = -1;
    if (!get_string(c, key, "clip name", &clip->name)) return 0;
    if (n->type == YAML_SCALAR_NODE) { /* shorthand: name: Animation (or an index, or all) */
        return parse_animation(c, n, clip);
    }
    if (!check_map(c, n, keys, "a clip")) return 0;
    yaml_node_t *v;
    if ((v = find_key(c, n, "source", NULL))) {
        size_t m2 = path_push(c, "source");
        if (!get_path(c, v, "source", &clip->source)) return 0;
        clip->source_pos = node_pos(v);
        path_pop(c, m2);
    }
    int is_bvh = clip->source && ends_with(clip->source, ".bvh");
    if ((v = find_key(c, n, "animation", NULL))) {
        size_t m2 = path_push(c, "animation");
        if (!parse_animation(c, v, clip)) return 0;
        path_pop(c, m2);
    } else if (!is_bvh) {
        clip->animation = clip->name; /* default: the animation of the same name */
        clip->animation_pos = clip->pos;
    }
    if ((v = find_key(c, n, "loop", NULL))) {
        size_t m2 = path_push(c, "loop");
        const char *s = scalar(v);
        if (s && strcmp(s, "auto") == 0) clip->loop = -1;
        else if (!get_bool(c, v, "loop", &clip->loop)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "root_motion", NULL))) {
        size_t m2 = path_push(c, "root_motion");
        if (!get_bool(c, v, "root_motion", &clip->root_motion)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "unit_scale", NULL))) {
        size_t m2 = path_push(c, "unit_scale");
        if (!get_float_range(c, v, "unit_scale", 0.0, 1e6, 1, &clip->unit_scale)) return 0;
        path_pop(c, m2);
    }
    yaml_node_t *rk = NULL, *fk = NULL;
    yaml_node_t *rv = find_key(c, n, "range", &rk), *fv = find_key(c, n, "frames", &fk);
    if (rv && fv)
        return fail(c, node_pos(rk).line > node_pos(fk).line ? rk : fk, PP_ERR_SCHEMA,
                    "a clip takes 'range' (seconds) or 'frames' (source frames), not both");
    if (rv || fv) {
        const char *k = rv ? "range" : "frames";
        size_t m2 = path_push(c, k);
        if (!parse_clip_span(c, rv ? rv : fv, k, clip)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "joint_map", NULL))) {
        size_t m2 = path_push(c, "joint_map");
        if (!check_map(c, v, NULL, "'joint_map'")) return 0;
        size_t count = (size_t)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
        const char **map = (const char **)arena_alloc(c->ar, (2 * count + 1) * sizeof(char *));
        if (!map) return fail(c, v, PP_ERR_OUT_OF_MEMORY, "out of memory");
        size_t i = 0;
        for (yaml_node_pair_t *p = v->data.mapping.pairs.start; p < v->data.mapping.pairs.top; ++p) {
            yaml_node_t *kk = get_node(c, p->key), *vv = get_node(c, p->value);
            size_t m3 = path_push(c, scalar(kk));
            if (!get_string(c, kk, "source joint", &map[i]) ||
                !get_string(c, vv, "target joint", &map[i + 1]))
                return 0;
            path_pop(c, m3);
            i += 2;
        }
        map[i] = NULL;
        clip->joint_map = map;
        path_pop(c, m2);
    }
    return 1;
}

static int parse_clips(ctx *c, const yaml_node_t *n) {
    size_t mark = path_push(c, "clips");
    if (!check_map(c, n, NULL, "'clips'")) return 0;
    size_t count = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (count == 0) return fail(c, n, PP_ERR_SCHEMA, "'clips' is empty: name at least one clip");
    if (count > 4096) return fail(c, n, PP_ERR_LIMIT, "too many clips (%zu > 4096)", count);
    c->m->clips = (pp_manifest_clip *)arena_alloc(c->ar, count * sizeof(pp_manifest_clip));
    if (!c->m->clips) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
    size_t i = 0;
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; ++p, ++i) {
        yaml_node_t *k = get_node(c, p->key);
        size_t m2 = path_push(c, scalar(k) ? scalar(k) : "?");
        if (!parse_clip(c, k, get_node(c, p->value), &c->m->clips[i])) return 0;
        path_pop(c, m2);
        c->m->clip_count = (uint32_t)(i + 1);
    }
    path_pop(c, mark);
    return 1;
}

static void clip_list(const pp_manifest *m, char *out, size_t size) {
    out[0] = '\0';
    size_t used = 0;
    for (uint32_t i = 0; i < m->clip_count; ++i) {
        int n = snprintf(out + used, size - used, "%s%s", i ? ", " : "", m->clips[i].name);
        if (n < 0 || (size_t)n >= size - used) {
            if (size > 4) snprintf(out + size - 5, 5, ", ..");
            break;
        }
        used += (size_t)n;
    }
}

static int parse_axis(ctx *c, const yaml_node_t *n, pp_manifest_axis *ax) {
    static const char *const keys[] = {"name", "kind", "measure", "range", "input", NULL};
    static const char *const kinds[] = {"measured", "linear", NULL};
    static const char *const measures[] = {"speed", "turn_rate", NULL};
    if (!check_map(c, n, keys, "an axis")) return 0;
    ax->pos = node_pos(n);
    ax->input_pos = ax->pos;
    yaml_node_t *v;
    if (!(v = find_key(c, n, "name", NULL))) return fail(c, n, PP_ERR_SCHEMA, "an axis needs a 'name'");
    size_t m2 = path_push(c, "name");
    if (!get_string(c, v, "name", &ax->name)) return 0;
    path_pop(c, m2);
    if (!(v = find_key(c, n, "kind", NULL)))
        return fail(c, n, PP_ERR_SCHEMA, "axis '%s' needs a 'kind' (measured or linear)", ax->name);
    m2 = path_push(c, "kind");
    int kind = 0;
    if (!get_enum(c, v, "kind", kinds, &kind)) return 0;
    ax->kind = (pp_manifest_axis_kind)kind;
    path_pop(c, m2);
    yaml_node_t *input = find_key(c, n, "input", NULL);
    if (input) {
        m2 = path_push(c, "input");
        int in = 0;
        if (!get_enum(c, input, "input", pp_input_names(), &in)) return 0;
        ax->input = (uint32_t)(in + 1);
        ax->input_declared = 1;
        ax->input_pos = node_pos(input);
        if (ax->kind == PP_MANIFEST_AXIS_MEASURED && !pp_input_measurable((pp_input)ax->input))
            return fail(c, input, PP_ERR_UNSUPPORTED,
                        "axis '%s' is measured, but the bake cannot measure '%s' on a blend (it measures the "
                        "ground speed and velocity): a measured axis takes stick_speed, stick_forward or "
                        "stick_lateral; make it 'kind: linear' with a 'range' to feed %s directly",
                        ax->name, pp_input_name((pp_input)ax->input), pp_input_name((pp_input)ax->input));
        path_pop(c, m2);
    }
    yaml_node_t *measure = find_key(c, n, "measure", NULL);
    yaml_node_t *range = find_key(c, n, "range", NULL);
    if (ax->kind == PP_MANIFEST_AXIS_MEASURED) {
        if (range)
            return fail(c, range, PP_ERR_SCHEMA,
                        "axis '%s' is measured: 'range' applies to linear axes only", ax->name);
        if (measure) {
            m2 = path_push(c, "measure");
            int ms = 0;
            if (!get_enum(c, measure, "measure", measures, &ms)) return 0;
            ax->measure = (pp_manifest_measure)ms;
            path_pop(c, m2);
        }
    } else {
        if (measure)
            return fail(c, measure, PP_ERR_SCHEMA,
                        "axis '%s' is linear: 'measure' applies to measured axes only", ax->name);
        if (!range)
            return fail(c, n, PP_ERR_SCHEMA, "linear axis '%s' needs a 'range: [a, b]'", ax->name);
        m2 = path_push(c, "range");
        if (range->type != YAML_SEQUENCE_NODE ||
            range->data.sequence.items.top - range->data.sequence.items.start != 2)
            return fail(c, range, PP_ERR_SCHEMA, "'range' must be a list of two numbers [a, b]");
        for (int i = 0; i < 2; ++i) {
            size_t m3 = path_push_index(c, (size_t)i);
            double d;
            if (!get_double(c, get_node(c, range->data.sequence.items.start[i]), "range", &d)) return 0;
            ax->range[i] = (float)d;
            path_pop(c, m3);
        }
        if (!(ax->range[0] != ax->range[1]))
            return fail(c, range, PP_ERR_SCHEMA, "'range' of axis '%s' is [%g, %g]: empty, its two ends must differ",
                        ax->name, (double)ax->range[0], (double)ax->range[1]);
        path_pop(c, m2);
    }
    return 1;
}

static int parse_point(ctx *c, const yaml_node_t *n, pp_manifest_blend_space *bs, pp_manifest_point *pt) {
    static const char *const keys[] = {"clip", "at", NULL};
    if (!check_map(c, n, keys, "a blend-space point")) return 0;
    pt->pos = node_pos(n);
    yaml_node_t *v;
    if (!(v = find_key(c, n, "clip", NULL)))
        return fail(c, n, PP_ERR_SCHEMA, "a point needs a 'clip'");
    size_t m2 = path_push(c, "clip");
    const char *name = scalar(v);
    if (!name) return fail(c, v, PP_ERR_SCHEMA, "'clip' must be a clip name");
    int32_t idx = pp_manifest_find_clip(c->m, name);
    if (idx < 0) {
        char list[400];
        clip_list(c->m, list, sizeof list);
        const char *sug = NULL;
        size_t best = (size_t)-1;
        for (uint32_t i = 0; i < c->m->clip_count; ++i) {
            size_t d = pp_manifest_edit_distance(name, c->m->clips[i].name);
            if (d < best) { best = d; sug = c->m->clips[i].name; }
        }
        if (sug && best <= strlen(name) / 3 + 1)
            return fail(c, v, PP_ERR_NOT_FOUND,
                        "blend space '%s': clip '%s' not found; did you mean '%s'? clips are %s",
                        bs->name, name, sug, list);
        return fail(c, v, PP_ERR_NOT_FOUND, "blend space '%s': clip '%s' not found; clips are %s",
                    bs->name, name, list);
    }
    pt->clip = (uint32_t)idx;
    path_pop(c, m2);
    if (!(v = find_key(c, n, "at", NULL)))
        return fail(c, n, PP_ERR_SCHEMA, "point of clip '%s' needs 'at: [...]' (%u numbers in [0, 1])",
                    name, bs->dim);
    m2 = path_push(c, "at");
    size_t len = v->type == YAML_SEQUENCE_NODE
                     ? (size_t)(v->data.sequence.items.top - v->data.sequence.items.start) : 0;
    if (v->type != YAML_SEQUENCE_NODE || len != bs->dim)
        return fail(c, v, PP_ERR_SCHEMA,
                    "'at' of clip '%s' must be a list of %u numbers (one per axis), got %s of %zu",
                    name, bs->dim, type_name(v), len);
    for (size_t i = 0; i < len; ++i) {
        size_t m3 = path_push_index(c, i);
        if (!get_float_range(c, get_node(c, v->data.sequence.items.start[i]), "at", 0.0, 1.0, 0,
                             &pt->at[i]))
            return 0;
        path_pop(c, m3);
    }
    path_pop(c, m2);
    return 1;
}

static int parse_blend_space(ctx *c, const yaml_node_t *key, const yaml_node_t *n,
                             pp_manifest_blend_space *bs) {
    static const char *const keys[] = {"axes", "points", "grid", "idw_power", "idw_nodal", "sync", "border", NULL};
    static const char *const nodals[] = {"constant", "linear", NULL};
    static const char *const syncs[] = {"phase", "contacts", NULL};
    static const char *const borders[] = {"convex", "concave", NULL};
    bs->pos = node_pos(key);
    bs->grid = PP_MANIFEST_DEFAULT_GRID;
    bs->idw_power = PP_MANIFEST_DEFAULT_IDW_POWER;
    bs->idw_nodal = 1u; /* linear nodal functions (pp_lookup.h) */
    bs->sync = 1u;      /* registration by contact events (pp_pose.h) */
    if (!get_string(c, key, "blend space name", &bs->name)) return 0;
    if (!check_map(c, n, keys, "a blend space")) return 0;
    yaml_node_t *axes = find_key(c, n, "axes", NULL);
    if (!axes) return fail(c, n, PP_ERR_SCHEMA, "blend space '%s' needs 'axes'", bs->name);
    size_t m2 = path_push(c, "axes");
    size_t na = axes->type == YAML_SEQUENCE_NODE
                    ? (size_t)(axes->data.sequence.items.top - axes->data.sequence.items.start) : 0;
    if (axes->type != YAML_SEQUENCE_NODE || na < 1 || na > PP_MANIFEST_MAX_DIM)
        return fail(c, axes, PP_ERR_SCHEMA, "'axes' of blend space '%s' must be a list of 1 to 3 axes",
                    bs->name);
    bs->dim = (uint32_t)na;
    for (size_t i = 0; i < na; ++i) {
        size_t m3 = path_push_index(c, i);
        if (!parse_axis(c, get_node(c, axes->data.sequence.items.start[i]), &bs->axes[i])) return 0;
        for (size_t j = 0; j < i; ++j)
            if (strcmp(bs->axes[i].name, bs->axes[j].name) == 0)
                return fail_at(c, bs->axes[i].pos, PP_ERR_SCHEMA, "duplicate axis name '%s'",
                               bs->axes[i].name);
        if (bs->axes[i].kind == PP_MANIFEST_AXIS_MEASURED &&
            bs->axes[i].measure == PP_MANIFEST_MEASURE_TURN_RATE)
            return fail_at(c, bs->axes[i].pos, PP_ERR_UNSUPPORTED,
                           "axis '%s': measure 'turn_rate' is reserved and not supported by this "
                           "version; use 'speed' or a linear axis", bs->axes[i].name);
        path_pop(c, m3);
    }
    /* undeclared axes keep today's rule: the first measured axis stick_speed, the first
     * linear axis stick_height, any other none (fed 0); the bake warns (input-default) */
    int linear_seen = 0, measured_seen = 0;
    for (size_t i = 0; i < na; ++i) {
        pp_manifest_axis *ax = &bs->axes[i];
        const int linear = ax->kind == PP_MANIFEST_AXIS_LINEAR;
        if (!ax->input_declared && !(linear ? linear_seen : measured_seen))
            ax->input = linear ? PP_INPUT_STICK_HEIGHT : PP_INPUT_STICK_SPEED;
        if (linear) linear_seen = 1; else measured_seen = 1;
    }
    for (size_t i = 0; i < na; ++i)
        for (size_t j = 0; j < i; ++j)
            if (bs->axes[i].input != PP_INPUT_NONE && bs->axes[i].input == bs->axes[j].input)
                return fail_at(c, bs->axes[i].input_pos, PP_ERR_SCHEMA,
                               "blend space '%s': axes '%s' and '%s' both take input '%s'; each input drives one "
                               "axis", bs->name, bs->axes[j].name, bs->axes[i].name,
                               pp_input_name((pp_input)bs->axes[i].input));
    path_pop(c, m2);
    yaml_node_t *pts = find_key(c, n, "points", NULL);
    if (!pts) return fail(c, n, PP_ERR_SCHEMA, "blend space '%s' needs 'points'", bs->name);
    m2 = path_push(c, "points");
    size_t np = pts->type == YAML_SEQUENCE_NODE
                    ? (size_t)(pts->data.sequence.items.top - pts->data.sequence.items.start) : 0;
    if (pts->type != YAML_SEQUENCE_NODE || np < 2)
        return fail(c, pts, PP_ERR_SCHEMA, "'points' of blend space '%s' must list at least 2 points",
                    bs->name);
    if (np > PP_BLENDSPACE_MAX_POINTS)
        return fail(c, pts, PP_ERR_LIMIT, "blend space '%s' has %zu points; at most %d", bs->name, np,
                    PP_BLENDSPACE_MAX_POINTS);
    bs->points = (pp_manifest_point *)arena_alloc(c->ar, np * sizeof(pp_manifest_point));
    if (!bs->points) return fail(c, pts, PP_ERR_OUT_OF_MEMORY, "out of memory");
    for (size_t i = 0; i < np; ++i) {
        size_t m3 = path_push_index(c, i);
        if (!parse_point(c, get_node(c, pts->data.sequence.items.start[i]), bs, &bs->points[i])) return 0;
        for (size_t j = 0; j < i; ++j) {
            int same = 1;
            for (uint32_t d = 0; d < bs->dim; ++d)
                if (bs->points[i].at[d] != bs->points[j].at[d]) same = 0;
            if (same)
                return fail_at(c, bs->points[i].pos, PP_ERR_SCHEMA,
                               "blend space '%s': clips '%s' and '%s' are at the same point", bs->name,
                               c->m->clips[bs->points[j].clip].name, c->m->clips[bs->points[i].clip].name);
        }
        path_pop(c, m3);
        bs->point_count = (uint32_t)(i + 1);
    }
    path_pop(c, m2);
    yaml_node_t *v;
    if ((v = find_key(c, n, "grid", NULL))) {
        m2 = path_push(c, "grid");
        int g = 0;
        if (!get_int_range(c, v, "grid", 2, 257, &g)) return 0;
        bs->grid = (uint32_t)g;
        path_pop(c, m2);
    }
    double total = 1.0;
    for (uint32_t d = 0; d < bs->dim; ++d) total *= bs->grid;
    if (total > 300000.0)
        return fail_at(c, bs->pos, PP_ERR_LIMIT,
                       "blend space '%s': %u^%u = %.0f probes; at most 300000: lower 'grid'", bs->name,
                       bs->grid, bs->dim, total);
    if ((v = find_key(c, n, "idw_power", NULL))) {
        m2 = path_push(c, "idw_power");
        if (!get_float_range(c, v, "idw_power", 0.0, 64.0, 1, &bs->idw_power)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "idw_nodal", NULL))) {
        m2 = path_push(c, "idw_nodal");
        int k = 0;
        if (!get_enum(c, v, "idw_nodal", nodals, &k)) return 0;
        bs->idw_nodal = (uint32_t)k;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "sync", NULL))) {
        m2 = path_push(c, "sync");
        int k = 0;
        if (!get_enum(c, v, "sync", syncs, &k)) return 0;
        bs->sync = (uint32_t)k;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "border", NULL))) {
        m2 = path_push(c, "border");
        int b = 0;
        if (!get_enum(c, v, "border", borders, &b)) return 0;
        bs->border = (pp_manifest_border)b;
        path_pop(c, m2);
    }
    return 1;
}

static int parse_blend_spaces(ctx *c, const yaml_node_t *n) {
    size_t mark = path_push(c, "blend_spaces");
    if (!check_map(c, n, NULL, "'blend_spaces'")) return 0;
    size_t count = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (count > 256) return fail(c, n, PP_ERR_LIMIT, "too many blend spaces (%zu > 256)", count);
    if (count) {
        c->m->blend_spaces =
            (pp_manifest_blend_space *)arena_alloc(c->ar, count * sizeof(pp_manifest_blend_space));
        if (!c->m->blend_spaces) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
    }
    size_t i = 0;
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; ++p, ++i) {
        yaml_node_t *k = get_node(c, p->key);
        size_t m2 = path_push(c, scalar(k) ? scalar(k) : "?");
        if (!parse_blend_space(c, k, get_node(c, p->value), &c->m->blend_spaces[i])) return 0;
        path_pop(c, m2);
        c->m->blend_space_count = (uint32_t)(i + 1);
    }
    path_pop(c, mark);
    return 1;
}

/* meshes.include / meshes.exclude: a non-empty list of unique mesh names. */
static int parse_mesh_names(ctx *c, const yaml_node_t *n, const char *key, pp_manifest_meshes *me) {
    size_t m2 = path_push(c, key);
    if (n->type != YAML_SEQUENCE_NODE)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' must be a list of mesh names, got %s", key, type_name(n));
    size_t count = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count == 0)
        return fail(c, n, PP_ERR_SCHEMA, "'%s' is empty: name at least one mesh (or use 'enabled: false' for none)",
                    key);
    if (count > 4096) return fail(c, n, PP_ERR_LIMIT, "too many mesh names in '%s' (%zu > 4096)", key, count);
    const char **names = (const char **)arena_alloc(c->ar, count * sizeof(char *));
    pp_manifest_pos *pos = (pp_manifest_pos *)arena_alloc(c->ar, count * sizeof(pp_manifest_pos));
    if (!names || !pos) return fail(c, n, PP_ERR_OUT_OF_MEMORY, "out of memory");
    size_t i = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; ++it, ++i) {
        yaml_node_t *v = get_node(c, *it);
        size_t m3 = path_push_index(c, i);
        if (!get_string(c, v, "mesh name", &names[i])) return 0;
        pos[i] = node_pos(v);
        for (size_t j = 0; j < i; ++j)
            if (strcmp(names[j], names[i]) == 0)
                return fail(c, v, PP_ERR_SCHEMA, "mesh '%s' is listed twice in '%s' (first at line %d)", names[i], key,
                            pos[j].line);
        path_pop(c, m3);
    }
    me->select = strcmp(key, "include") == 0 ? PP_MANIFEST_MESHES_INCLUDE : PP_MANIFEST_MESHES_EXCLUDE;
    me->name_count = (uint32_t)count;
    me->names = names;
    me->name_pos = pos;
    path_pop(c, m2);
    return 1;
}

static int parse_meshes(ctx *c, const yaml_node_t *n) {
    static const char *const keys[] = {"enabled", "quantization", "compression_level",
                                       "max_texture_size", "include", "exclude", NULL};
    static const char *const qkeys[] = {"position", "normal", "uv", "weight", NULL};
    size_t mark = path_push(c, "meshes");
    pp_manifest_meshes *me = &c->m->meshes;
    if (!check_map(c, n, keys, "'meshes'")) return 0;
    yaml_node_t *v;
    if ((v = find_key(c, n, "enabled", NULL))) {
        size_t m2 = path_push(c, "enabled");
        if (!get_bool(c, v, "enabled", &me->enabled)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "quantization", NULL))) {
        size_t m2 = path_push(c, "quantization");
        if (!check_map(c, v, qkeys, "'quantization'")) return 0;
        int *dst[] = {&me->position_bits, &me->normal_bits, &me->uv_bits, &me->weight_bits};
        for (size_t i = 0; i < 4; ++i) {
            yaml_node_t *q = find_key(c, v, qkeys[i], NULL);
            if (!q) continue;
            size_t m3 = path_push(c, qkeys[i]);
            if (!get_int_range(c, q, qkeys[i], 4, 30, dst[i])) return 0;
            path_pop(c, m3);
        }
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "compression_level", NULL))) {
        size_t m2 = path_push(c, "compression_level");
        if (!get_int_range(c, v, "compression_level", 0, 10, &me->compression_level)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "max_texture_size", NULL))) {
        size_t m2 = path_push(c, "max_texture_size");
        if (!get_int_range(c, v, "max_texture_size", 1, 16384, &me->max_texture_size)) return 0;
        path_pop(c, m2);
    }
    yaml_node_t *inc = find_key(c, n, "include", NULL), *exc_key = NULL, *exc = find_key(c, n, "exclude", &exc_key);
    if (inc && exc)
        return fail(c, exc_key, PP_ERR_SCHEMA, "'meshes' has both 'include' and 'exclude': give one (include keeps "
                    "only the named meshes, exclude drops them)");
    if (inc && !parse_mesh_names(c, inc, "include", me)) return 0;
    if (exc && !parse_mesh_names(c, exc, "exclude", me)) return 0;
    path_pop(c, mark);
    return 1;
}

static int parse_snowball(ctx *c, const yaml_node_t *n) {
    static const char *const keys[] = {"levels", "position_bits", NULL};
    size_t mark = path_push(c, "snowball");
    if (!check_map(c, n, keys, "'snowball'")) return 0;
    c->m->snowball.enabled = 1;
    yaml_node_t *v;
    if ((v = find_key(c, n, "levels", NULL))) {
        size_t m2 = path_push(c, "levels");
        if (!get_int_range(c, v, "levels", 1, 6, &c->m->snowball.levels)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, n, "position_bits", NULL))) {
        size_t m2 = path_push(c, "position_bits");
        if (!get_int_range(c, v, "position_bits", 4, 30, &c->m->snowball.position_bits)) return 0;
        path_pop(c, m2);
    }
    path_pop(c, mark);
    return 1;
}

static int parse_root(ctx *c, const yaml_node_t *root) {
    static const char *const keys[] = {"version", "character", "frame_rate", "clip_tolerance", "clip_compact_tolerance", "analysis", "clips",
                                       "blend_spaces", "meshes", "snowball", NULL};
    c->path[0] = '\0';
    if (!check_map(c, root, keys, "the manifest")) return 0;
    yaml_node_t *v;
    if ((v = find_key(c, root, "version", NULL))) {
        size_t m2 = path_push(c, "version");
        int ver = 0;
        if (!get_int_range(c, v, "version", 1, 1000, &ver)) return 0;
        if (ver != PP_MANIFEST_VERSION)
            return fail(c, v, PP_ERR_VERSION, "manifest version %d; this puppet-bake reads version %d",
                        ver, PP_MANIFEST_VERSION);
        path_pop(c, m2);
    }
    if (!(v = find_key(c, root, "character", NULL)))
        return fail(c, root, PP_ERR_SCHEMA, "missing key 'character' at /");
    if (!parse_character(c, v)) return 0;
    if ((v = find_key(c, root, "frame_rate", NULL))) {
        size_t m2 = path_push(c, "frame_rate");
        if (!get_float_range(c, v, "frame_rate", 1.0, 1000.0, 0, &c->m->frame_rate)) return 0;
        c->m->frame_rate_given = 1;
        path_pop(c, m2);
    }
    if ((v = find_key(c, root, "clip_tolerance", NULL))) {
        size_t m2 = path_push(c, "clip_tolerance");
        if (!get_float_range(c, v, "clip_tolerance", 1e-6, 0.1, 0, &c->m->clip_tolerance)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, root, "clip_compact_tolerance", NULL))) {
        size_t m2 = path_push(c, "clip_compact_tolerance");
        if (!get_float_range(c, v, "clip_compact_tolerance", 1e-6, 0.1, 0, &c->m->clip_compact_tolerance)) return 0;
        path_pop(c, m2);
    }
    if ((v = find_key(c, root, "analysis", NULL)) && !parse_analysis(c, v)) return 0;
    if (!(v = find_key(c, root, "clips", NULL)))
        return fail(c, root, PP_ERR_SCHEMA, "missing key 'clips' at /");
    if (!parse_clips(c, v)) return 0;
    if ((v = find_key(c, root, "blend_spaces", NULL)) && !parse_blend_spaces(c, v)) return 0;
    if ((v = find_key(c, root, "meshes", NULL)) && !parse_meshes(c, v)) return 0;
    if ((v = find_key(c, root, "snowball", NULL)) && !parse_snowball(c, v)) return 0;
    return 1;
}

/* ---- public API ------------------------------------------------------------------ */

int32_t pp_manifest_find_clip(const pp_manifest *m, const char *name) {
    for (uint32_t i = 0; i < m->clip_count; ++i)
        if (strcmp(m->clips[i].name, name) == 0) return (int32_t)i;
    return -1;
}

pp_result pp_manifest_error(const pp_manifest *m, pp_manifest_pos pos, pp_diag *diag, pp_result code,
                            const char *body) {
    return pp_diag_set(diag, code, m->path, pos.line, pos.col, "%s", body);
}

void pp_manifest_destroy(pp_manifest *m) {
    if (!m) return;
    arena ar = {m->allocator_, (arena_block *)m->arena_};
    arena_free(&ar); /* m itself lives in the arena */
}

pp_result pp_manifest_load_memory(const char *text, size_t size, const char *name,
                                  const pp_manifest_desc *desc, pp_manifest **out, pp_diag *diag) {
    if (!out || (!text && size)) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bad arguments");
    *out = NULL;
    if (!name) name = "<manifest>";
    arena ar = {pp_allocator_resolve(desc ? &desc->allocator : NULL), NULL};
    pp_manifest *m = (pp_manifest *)arena_alloc(&ar, sizeof *m);
    char *path = m ? arena_strdup(&ar, name) : NULL;
    char *dir = path ? arena_strdup(&ar, name) : NULL;
    if (!dir) {
        arena_free(&ar);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, name, 0, 0, "out of memory");
    }
    char *slash = strrchr(dir, '/');
    if (slash == dir) dir[1] = '\0';
    else if (slash) *slash = '\0';
    else strcpy(dir, ".");
    m->path = path;
    m->dir = dir;
    m->frame_rate = PP_MANIFEST_DEFAULT_FRAME_RATE;
    m->analysis.contact_height = 0.25f;
    m->analysis.contact_speed = 0.35f;
    m->analysis.min_contact = 0.05f;
    m->meshes.enabled = 1;
    m->meshes.position_bits = 14;
    m->meshes.normal_bits = 10;
    m->meshes.uv_bits = 12;
    m->meshes.weight_bits = 8;
    m->meshes.compression_level = 7;
    m->meshes.max_texture_size = 1024;
    m->snowball.levels = 3;
    m->snowball.position_bits = 14;

    ctx c;
    memset(&c, 0, sizeof c);
    c.file = path;
    c.dir = dir;
    c.diag = diag;
    c.ar = &ar;
    c.m = m;
    c.skip_files = desc ? desc->skip_file_checks : 0;

    /* nesting and counts bounded on events, before libyaml builds the document */
    const pp_yaml_limits lim = {PP_MANIFEST_MAX_TEXT, 0, 0, 0, "manifest"};
    pp_result lr = pp_yaml_check(text, size, name, &lim, diag);
    if (lr != PP_OK) {
        arena_free(&ar);
        return lr;
    }
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        arena_free(&ar);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, name, 0, 0, "out of memory (yaml parser)");
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)(text ? text : ""), size);
    if (!yaml_parser_load(&parser, &c.doc)) {
        pp_result r = pp_diag_set(diag, PP_ERR_PARSE, name, (int)parser.problem_mark.line + 1,
                                  (int)parser.problem_mark.column + 1, "YAML syntax: %s%s%s",
                                  parser.problem ? parser.problem : "unknown error",
                                  parser.context ? " " : "", parser.context ? parser.context : "");
        yaml_parser_delete(&parser);
        arena_free(&ar);
        return r;
    }
    yaml_node_t *root = yaml_document_get_root_node(&c.doc);
    if (!root) {
        c.err = pp_diag_set(diag, PP_ERR_SCHEMA, name, 1, 1, "the manifest is empty: it needs "
                            "'character' and 'clips' (see schemas/bake-manifest.schema.json)");
    } else {
        /* A second document is a mistake (a stray '---'). */
        yaml_document_t extra;
        if (yaml_parser_load(&parser, &extra)) {
            yaml_node_t *r2 = yaml_document_get_root_node(&extra);
            if (r2)
                c.err = pp_diag_set(diag, PP_ERR_PARSE, name, (int)r2->start_mark.line + 1,
                                    (int)r2->start_mark.column + 1,
                                    "a second YAML document: a manifest is one document");
            yaml_document_delete(&extra);
        }
        if (c.err == PP_OK) parse_root(&c, root);
    }
    yaml_document_delete(&c.doc);
    yaml_parser_delete(&parser);
    if (c.err != PP_OK) {
        arena_free(&ar);
        return c.err;
    }
    m->allocator_ = ar.a;
    m->arena_ = ar.head;
    *out = m;
    return PP_OK;
}

pp_result pp_manifest_load_file(const char *path, const pp_manifest_desc *desc, pp_manifest **out,
                                pp_diag *diag) {
    if (!path || !out) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "bad arguments");
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot open manifest: %s", strerror(errno));
    char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (cap - len < 4096) {
            size_t ncap = cap ? cap * 2 : 8192;
            if (ncap > 2 * PP_MANIFEST_MAX_TEXT) {
                free(buf);
                fclose(f);
                return pp_diag_set(diag, PP_ERR_LIMIT, path, 0, 0,
                                   "the manifest is more than %zu bytes, the limit (PP_MANIFEST_MAX_TEXT)",
                                   PP_MANIFEST_MAX_TEXT);
            }
            char *nb = (char *)realloc(buf, ncap);
            if (!nb) {
                free(buf);
                fclose(f);
                return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
            }
            buf = nb;
            cap = ncap;
        }
        size_t n = fread(buf + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "read error");
    }
    pp_result r = pp_manifest_load_memory(buf, len, path, desc, out, diag);
    free(buf);
    return r;
}
