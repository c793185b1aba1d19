/* pp_import.c: characters and clips into the runtime layout (see pp_import.h).
 *
 * Pipeline of a clip: find the animation (exact name, else the unique "Armature|Name"
 * suffix match) -> map target joints to source nodes by name (or the joint map) ->
 * take every joint at the clip's rate (glTF samplers evaluated with their own
 * interpolation, BVH frames interpolated): the source's own key rate when its keys are
 * uniform, raised by integer multiples until the runtime's sampling of the frames is
 * within clip_tolerance of the source curves in model space (or the fixed frame_rate
 * when one is given) -> quaternion hemisphere continuity ->
 * optional root-motion extraction -> loop detection (last frame := first frame).
 *
 * Conventions used here: model space is the glTF scene's world space (transforms of
 * nodes above the skeleton are baked into its root joints), metres, +Y up. */
#include "pp_import.h"
#include "pp_bvh.h"
#include "pp_gltf_read.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct clip_store {
    char *name;
    pp_transform *frames;
    pp_root_sample *root_motion;
    float source_rate;           /* the rate the frames were taken at, Hz */
    float fit_error;             /* max model-space joint error vs the source curves, m */
} clip_store;

typedef struct import_impl {
    char *path;
    int is_bvh;
    float frame_rate;
    int fixed_rate;              /* frame_rate given: resample at it, no search */
    float clip_tolerance;        /* m: max model-space error of clip frames vs the source */
    float unit_scale;            /* applied to the character source */
    int16_t *parents;
    pp_transform *rest;
    pp_transform *pre;           /* glTF: baked transform of non-joint nodes above each joint */
    pp_mat4 *inverse_bind;
    pp_mat4 *rest_model;
    char **names;
    int32_t *source_index;       /* glTF node / BVH joint of each joint */
    float height;                /* rest-pose height, metres */
    pp_gltf *gltf;               /* the character source, kept for clips of the same file */
    pp_bvh *bvh;
    clip_store *stores;
    uint32_t clip_cap;
} import_impl;

/* ---------------------------------------------------------------------------------- */
/* small math */

static pp_transform xf_compose(const pp_transform *a, const pp_transform *b) {
    /* a * b for TRS transforms (exact when a's scale is uniform) */
    pp_transform r;
    r.rotation = pp_quat_normalize(pp_quat_mul(a->rotation, b->rotation));
    r.translation = pp_v3_add(a->translation, pp_quat_rotate(a->rotation, pp_v3_mul(a->scale, b->translation)));
    r.scale = pp_v3_mul(a->scale, b->scale);
    return r;
}

static void fk(const int16_t *parents, const pp_transform *local, uint32_t n, pp_mat4 *out) {
    for (uint32_t i = 0; i < n; ++i) {
        pp_mat4 l = pp_mat4_from_transform(&local[i]);
        if (parents[i] >= 0) pp_mat4_mul(&out[i], &out[parents[i]], &l);
        else out[i] = l;
    }
}

static int mat4_is_identity(const pp_mat4 *m, float tol) {
    pp_mat4 id = pp_mat4_identity();
    for (int i = 0; i < 16; ++i)
        if (fabsf(m->m[i] - id.m[i]) > tol) return 0;
    return 1;
}

static float quat_angle(pp_quat a, pp_quat b) {
    float d = fabsf(pp_quat_dot(a, b));
    return 2.0f * acosf(d > 1.0f ? 1.0f : d);
}

static pp_quat quat_slerp(pp_quat a, pp_quat b, float t) {
    float d = pp_quat_dot(a, b);
    if (d < 0.0f) {
        b.x = -b.x; b.y = -b.y; b.z = -b.z; b.w = -b.w;
        d = -d;
    }
    if (d > 0.9995f) return pp_quat_nlerp(a, b, t);
    float th = acosf(d), s = sinf(th);
    float wa = sinf((1.0f - t) * th) / s, wb = sinf(t * th) / s;
    pp_quat r = {a.x * wa + b.x * wb, a.y * wa + b.y * wb, a.z * wa + b.z * wb, a.w * wa + b.w * wb};
    return pp_quat_normalize(r);
}

/* ---------------------------------------------------------------------------------- */
/* strings, warnings */

static char *dup_str(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = (char *)malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static void warn(pp_imported *imp, const char *path_or_null, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Adds "path: message" to imp->warnings (the last slot says more were dropped). */
static void warn(pp_imported *imp, const char *path_or_null, const char *fmt, ...) {
    if (imp->warning_count >= PP_IMPORT_MAX_WARNINGS) return;
    uint32_t i = imp->warning_count++;
    if (i == PP_IMPORT_MAX_WARNINGS - 1) {
        snprintf(imp->warnings[i], sizeof imp->warnings[i], "(more warnings not shown)");
        return;
    }
    char *w = imp->warnings[i];
    size_t cap = sizeof imp->warnings[i], used = 0;
    if (path_or_null) {
        int k = snprintf(w, cap, "%s: ", path_or_null);
        used = k < 0 ? 0 : (size_t)k >= cap ? cap - 1 : (size_t)k;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w + used, cap - used, fmt, ap);
    va_end(ap);
}

static int ends_with_ci(const char *s, const char *suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    if (m > n) return 0;
    for (size_t i = 0; i < m; ++i)
        if (tolower((unsigned char)s[n - m + i]) != tolower((unsigned char)suffix[i])) return 0;
    return 1;
}

static int is_bvh_path(const char *path) { return ends_with_ci(path, ".bvh"); }

static void lower_copy(const char *s, char *out, size_t size) {
    size_t i = 0;
    for (; s[i] && i + 1 < size; ++i) out[i] = (char)tolower((unsigned char)s[i]);
    out[i] = '\0';
}

/* Side of a joint name: 'L', 'R' or 0. Handles Left/Right, _l/.l/-l/ l suffixes,
 * l_/l./L prefixes followed by an upper-case letter (LFoot) and "mixamorig:LeftFoot". */
static char name_side(const char *name) {
    char lo[128];
    lower_copy(name, lo, sizeof lo);
    if (strstr(lo, "left")) return 'L';
    if (strstr(lo, "right")) return 'R';
    size_t n = strlen(lo);
    if (n >= 2 && (lo[n - 2] == '_' || lo[n - 2] == '.' || lo[n - 2] == '-' || lo[n - 2] == ' ')) {
        if (lo[n - 1] == 'l') return 'L';
        if (lo[n - 1] == 'r') return 'R';
    }
    const char *base = strrchr(name, ':');
    base = base ? base + 1 : name;
    if ((base[0] == 'L' || base[0] == 'l') && (base[1] == '_' || base[1] == '.' || base[1] == '-')) return 'L';
    if ((base[0] == 'R' || base[0] == 'r') && (base[1] == '_' || base[1] == '.' || base[1] == '-')) return 'R';
    if (base[0] == 'L' && isupper((unsigned char)base[1])) return 'L';
    if (base[0] == 'R' && isupper((unsigned char)base[1])) return 'R';
    /* FootL / Foot_L already handled; "FootL" style: upper-case L at the end after a lower-case letter */
    size_t bn = strlen(base);
    if (bn >= 2 && islower((unsigned char)base[bn - 2])) {
        if (base[bn - 1] == 'L') return 'L';
        if (base[bn - 1] == 'R') return 'R';
    }
    return 0;
}

static int depth_of(const int16_t *parents, uint32_t i) {
    int d = 0;
    for (int p = parents[i]; p >= 0; p = parents[p]) ++d;
    return d;
}

/* Best joint whose (lower-case) name contains one of words (earlier words preferred,
 * then shallower joints), on side ('L'/'R'/0 = any, side-less names only). */
static int32_t find_limb(const pp_imported *imp, const char *const *words, int word_count, char side) {
    int32_t best = -1;
    int best_rank = 1 << 30;
    for (uint32_t i = 0; i < imp->skeleton.joint_count; ++i) {
        const char *nm = imp->skeleton.joint_names[i];
        char lo[128];
        lower_copy(nm, lo, sizeof lo);
        if (strstr(lo, "ik") || strstr(lo, "control") || strstr(lo, "pole") || strstr(lo, "slot") ||
            strstr(lo, "target") || strstr(lo, "_end") || strstr(lo, "twist"))
            continue;
        if (side && name_side(nm) != side) continue;
        for (int w = 0; w < word_count; ++w) {
            if (strstr(lo, words[w])) {
                int rank = w * 1000 + depth_of(imp->skeleton.parents, i);
                if (rank < best_rank) {
                    best_rank = rank;
                    best = (int32_t)i;
                }
                break;
            }
        }
    }
    return best;
}

static void detect_limbs(pp_imported *imp, const char *root_name) {
    static const char *feet[] = {"foot", "ankle", "toe"};
    static const char *hands[] = {"hand", "wrist", "palm", "fist"};
    imp->left_foot = find_limb(imp, feet, 3, 'L');
    imp->right_foot = find_limb(imp, feet, 3, 'R');
    imp->left_hand = find_limb(imp, hands, 4, 'L');
    imp->right_hand = find_limb(imp, hands, 4, 'R');
    imp->root_joint = -1;
    if (root_name) {
        imp->root_joint = pp_skeleton_find_joint(&imp->skeleton, root_name);
        return;
    }
    static const char *roots[] = {"hips", "pelvis", "root"};
    for (int w = 0; w < 3 && imp->root_joint < 0; ++w) {
        for (uint32_t i = 0; i < imp->skeleton.joint_count; ++i) {
            char lo[128];
            lower_copy(imp->skeleton.joint_names[i], lo, sizeof lo);
            const char *base = strrchr(lo, ':');
            base = base ? base + 1 : lo;
            if (strcmp(base, roots[w]) == 0) {
                imp->root_joint = (int32_t)i;
                break;
            }
        }
    }
    if (imp->root_joint < 0) imp->root_joint = find_limb(imp, roots, 3, 0);
    if (imp->root_joint < 0) imp->root_joint = 0;
}

/* ---------------------------------------------------------------------------------- */
/* lifetime */

static void free_mesh(pp_mesh *m) {
    free((void *)m->name);
    free(m->positions);
    free(m->normals);
    free(m->uvs);
    free(m->joints);
    free(m->weights);
    free(m->colors);
    free(m->indices);
}

void pp_import_destroy(pp_imported *imp) {
    if (!imp) return;
    import_impl *im = (import_impl *)imp->impl_;
    if (im) {
        for (uint32_t i = 0; i < imp->clip_count; ++i) {
            free(im->stores[i].name);
            free(im->stores[i].frames);
            free(im->stores[i].root_motion);
        }
        free(im->stores);
        if (im->names)
            for (uint32_t i = 0; i < imp->skeleton.joint_count; ++i) free(im->names[i]);
        free(im->names);
        free(im->parents);
        free(im->rest);
        free(im->pre);
        free(im->inverse_bind);
        free(im->rest_model);
        free(im->source_index);
        free(im->path);
        pp_gltf_free(im->gltf);
        pp_bvh_free(im->bvh);
        free(im);
    }
    free(imp->clips);
    for (uint32_t i = 0; i < imp->mesh_count; ++i) free_mesh(&imp->meshes[i]);
    free(imp->meshes);
    for (uint32_t i = 0; i < imp->texture_count; ++i) pp_image_free(&imp->textures[i]);
    free(imp->textures);
    free(imp);
}

static pp_result oom(pp_diag *diag, const char *path) {
    return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, path, 0, 0, "out of memory");
}

static pp_result alloc_skeleton(import_impl *im, uint32_t n, const char *path, pp_diag *diag) {
    im->parents = (int16_t *)calloc(n, sizeof *im->parents);
    im->rest = (pp_transform *)calloc(n, sizeof *im->rest);
    im->pre = (pp_transform *)calloc(n, sizeof *im->pre);
    im->inverse_bind = (pp_mat4 *)calloc(n, sizeof *im->inverse_bind);
    im->rest_model = (pp_mat4 *)calloc(n, sizeof *im->rest_model);
    im->names = (char **)calloc(n, sizeof *im->names);
    im->source_index = (int32_t *)calloc(n, sizeof *im->source_index);
    if (!im->parents || !im->rest || !im->pre || !im->inverse_bind || !im->rest_model || !im->names ||
        !im->source_index)
        return oom(diag, path);
    return PP_OK;
}

static void flush_tiny(pp_transform *frames, size_t count);

static void publish_skeleton(pp_imported *imp, import_impl *im, uint32_t n) {
    flush_tiny(im->rest, n); /* same rule as the clips, so "keeps the rest pose" stays exact */
    imp->skeleton.joint_count = n;
    imp->skeleton.parents = im->parents;
    imp->skeleton.rest = im->rest;
    imp->skeleton.inverse_bind = im->inverse_bind;
    imp->skeleton.joint_names = (const char *const *)im->names;
    fk(im->parents, im->rest, n, im->rest_model);
    float lo = INFINITY, hi = -INFINITY;
    for (uint32_t i = 0; i < n; ++i) {
        float y = im->rest_model[i].m[13];
        lo = fminf(lo, y);
        hi = fmaxf(hi, y);
    }
    im->height = hi > lo ? hi - lo : 0.0f;
}

/* ---------------------------------------------------------------------------------- */
/* glTF character */

static pp_transform node_local(const pp_gltf_node *n) {
    pp_transform t;
    t.translation = pp_v3(n->translation[0], n->translation[1], n->translation[2]);
    t.rotation.x = n->rotation[0];
    t.rotation.y = n->rotation[1];
    t.rotation.z = n->rotation[2];
    t.rotation.w = n->rotation[3];
    t.scale = pp_v3(n->scale[0], n->scale[1], n->scale[2]);
    return t;
}

static pp_mat4 node_world(const pp_gltf *g, int32_t node) {
    pp_mat4 w = pp_mat4_identity();
    for (int32_t k = node; k >= 0; k = g->nodes[k].parent) {
        pp_mat4 l, r;
        memcpy(l.m, g->nodes[k].matrix, sizeof l.m);
        pp_mat4_mul(&r, &l, &w);
        w = r;
    }
    return w;
}

static pp_result renamed_unique(import_impl *im, uint32_t count, const char *name, pp_imported *imp, char **out) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", name[0] ? name : "joint");
    for (int k = 2;; ++k) {
        int clash = 0;
        for (uint32_t i = 0; i < count; ++i)
            if (strcmp(im->names[i], buf) == 0) clash = 1;
        if (!clash) break;
        snprintf(buf, sizeof buf, "%s#%d", name[0] ? name : "joint", k);
        if (k == 2) warn(imp, im->path, "joint name '%s' is not unique; renamed", name);
    }
    *out = dup_str(buf);
    return *out ? PP_OK : PP_ERR_OUT_OF_MEMORY;
}

static pp_result gltf_meshes(pp_imported *imp, import_impl *im, const pp_gltf *g, const int32_t *joint_of_node,
                             pp_diag *diag);

static pp_result import_gltf_character(pp_imported *imp, import_impl *im, const pp_import_desc *desc,
                                       pp_diag *diag) {
    pp_gltf_load_desc ld = {0};
    ld.skip_meshes = desc->skip_meshes;
    pp_result r = pp_gltf_load(im->path, &ld, &im->gltf, diag);
    if (r) return r;
    const pp_gltf *g = im->gltf;
    for (uint32_t i = 0; i < g->warning_count; ++i) warn(imp, NULL, "%s", g->warnings[i]);
    if (g->node_count == 0)
        return pp_diag_set(diag, PP_ERR_NOT_FOUND, im->path, 0, 0, "no nodes, so no skeleton");
    uint8_t *is_joint = (uint8_t *)calloc(g->node_count, 1);
    int32_t *joint_of_node = (int32_t *)malloc(g->node_count * sizeof(int32_t));
    int32_t *stack = (int32_t *)malloc(g->node_count * sizeof(int32_t));
    int32_t *order = (int32_t *)malloc(g->node_count * sizeof(int32_t));
    if (!is_joint || !joint_of_node || !stack || !order) {
        r = oom(diag, im->path);
        goto done;
    }
    uint32_t jc = 0;
    for (uint32_t s = 0; s < g->skin_count; ++s)
        for (uint32_t k = 0; k < g->skins[s].joint_count; ++k) is_joint[g->skins[s].joints[k]] = 1;
    if (g->skin_count == 0) {
        for (uint32_t i = 0; i < g->node_count; ++i) is_joint[i] = g->nodes[i].mesh < 0;
        warn(imp, im->path, "no skin; the skeleton is the node hierarchy");
    }
    /* depth-first from the scene roots: parents come before children */
    uint32_t sp = 0;
    for (int32_t i = (int32_t)g->node_count - 1; i >= 0; --i)
        if (g->nodes[i].parent < 0) stack[sp++] = i;
    while (sp > 0) {
        int32_t n = stack[--sp];
        if (is_joint[n]) order[jc++] = n;
        const pp_gltf_node *nd = &g->nodes[n];
        for (uint32_t c = nd->child_count; c-- > 0;) {
            if (sp >= g->node_count) break; /* cannot happen: the shim checked the tree */
            stack[sp++] = nd->children[c];
        }
    }
    if (jc == 0) {
        r = pp_diag_set(diag, PP_ERR_NOT_FOUND, im->path, 0, 0, "no joints found (no skin, no plain nodes)");
        goto done;
    }
    if (jc > PP_MAX_JOINTS) {
        r = pp_diag_set(diag, PP_ERR_LIMIT, im->path, 0, 0, "%u joints, the runtime supports at most %u", jc, (unsigned)PP_MAX_JOINTS);
        goto done;
    }
    if ((r = alloc_skeleton(im, jc, im->path, diag))) goto done;
    for (uint32_t i = 0; i < g->node_count; ++i) joint_of_node[i] = -1;
    for (uint32_t j = 0; j < jc; ++j) joint_of_node[order[j]] = (int32_t)j;
    for (uint32_t j = 0; j < jc; ++j) {
        int32_t n = order[j];
        /* bake non-joint ancestors up to the nearest joint */
        pp_transform pre = pp_transform_identity();
        int32_t p = g->nodes[n].parent;
        int nonuniform = 0;
        while (p >= 0 && joint_of_node[p] < 0) {
            pp_transform l = node_local(&g->nodes[p]);
            if (fabsf(l.scale.x - l.scale.y) > 1e-4f || fabsf(l.scale.x - l.scale.z) > 1e-4f) nonuniform = 1;
            pre = xf_compose(&l, &pre);
            p = g->nodes[p].parent;
        }
        if (nonuniform)
            warn(imp, im->path, "node above joint '%s' has a non-uniform scale; baked approximately", g->nodes[n].name);
        im->parents[j] = (int16_t)(p >= 0 ? joint_of_node[p] : -1);
        im->pre[j] = pre;
        pp_transform l = node_local(&g->nodes[n]);
        im->rest[j] = xf_compose(&pre, &l);
        im->source_index[j] = n;
        if ((r = renamed_unique(im, j, g->nodes[n].name, imp, &im->names[j])) != PP_OK) {
            r = oom(diag, im->path);
            goto done;
        }
    }
    publish_skeleton(imp, im, jc);
    /* inverse bind matrices: from the skins, else the inverse rest pose */
    for (uint32_t j = 0; j < jc; ++j) {
        if (!pp_mat4_inverse(&im->rest_model[j], &im->inverse_bind[j])) im->inverse_bind[j] = pp_mat4_identity();
    }
    {
        uint8_t *have = (uint8_t *)calloc(jc, 1);
        if (!have) {
            r = oom(diag, im->path);
            goto done;
        }
        uint32_t mismatch = 0;
        for (uint32_t s = 0; s < g->skin_count; ++s) {
            const pp_gltf_skin *sk = &g->skins[s];
            if (!sk->inverse_bind) continue;
            for (uint32_t k = 0; k < sk->joint_count; ++k) {
                int32_t j = joint_of_node[sk->joints[k]];
                if (j < 0) continue;
                pp_mat4 m;
                memcpy(m.m, sk->inverse_bind + (size_t)k * 16, sizeof m.m);
                if (have[j]) {
                    for (int e = 0; e < 16; ++e)
                        if (fabsf(m.m[e] - im->inverse_bind[j].m[e]) > 1e-4f) {
                            ++mismatch;
                            break;
                        }
                    continue;
                }
                im->inverse_bind[j] = m;
                have[j] = 1;
            }
        }
        free(have);
        if (mismatch)
            warn(imp, im->path, "skins disagree on %u inverse bind matrices; the first skin's are used", mismatch);
    }
    detect_limbs(imp, desc->root_joint);
    if (desc->root_joint && imp->root_joint < 0) {
        r = pp_diag_set(diag, PP_ERR_NOT_FOUND, im->path, 0, 0, "root joint '%s' not found", desc->root_joint);
        goto done;
    }
    if (!desc->skip_meshes) r = gltf_meshes(imp, im, g, joint_of_node, diag);
done:
    free(is_joint);
    free(joint_of_node);
    free(stack);
    free(order);
    return r;
}

static pp_result add_mesh(pp_imported *imp, pp_mesh **out, const char *path, pp_diag *diag) {
    pp_mesh *nm = (pp_mesh *)realloc(imp->meshes, (imp->mesh_count + 1) * sizeof *nm);
    if (!nm) return oom(diag, path);
    imp->meshes = nm;
    *out = &nm[imp->mesh_count++];
    memset(*out, 0, sizeof **out);
    (*out)->texture = -1;
    (*out)->rigid_joint = -1;
    return PP_OK;
}

/* Mean distance from (sampled) vertices, optionally transformed by m, to the bind
 * position of their heaviest joint. */
static double bind_fit(const import_impl *im, const pp_gltf *g, const pp_gltf_mesh *gm, const pp_gltf_skin *skin,
                       const int32_t *remap, const pp_mat4 *m) {
    (void)g;
    double sum = 0.0;
    uint32_t n = 0;
    for (uint32_t pi = 0; pi < gm->primitive_count; ++pi) {
        const pp_gltf_primitive *pr = &gm->primitives[pi];
        if (!pr->joints || !pr->weights) continue;
        uint32_t step = pr->vertex_count / 512 + 1;
        for (uint32_t v = 0; v < pr->vertex_count; v += step) {
            int best = 0;
            for (int k = 1; k < 4; ++k)
                if (pr->weights[v * 4 + k] > pr->weights[v * 4 + best]) best = k;
            uint16_t ji = pr->joints[v * 4 + best];
            if (ji >= skin->joint_count) continue;
            pp_mat4 bind;
            if (!pp_mat4_inverse(&im->inverse_bind[remap[ji]], &bind)) continue;
            pp_vec3 p = pp_v3(pr->positions[v * 3], pr->positions[v * 3 + 1], pr->positions[v * 3 + 2]);
            if (m) p = pp_mat4_point(m, p);
            sum += pp_v3_len(pp_v3_sub(p, pp_mat4_translation(&bind)));
            ++n;
        }
    }
    return n ? sum / n : INFINITY;
}

static pp_result gltf_meshes(pp_imported *imp, import_impl *im, const pp_gltf *g, const int32_t *joint_of_node,
                             pp_diag *diag) {
    /* textures: the decodable images, remapped */
    int32_t *tex_of_image = (int32_t *)malloc((g->image_count + 1) * sizeof(int32_t));
    if (!tex_of_image) return oom(diag, im->path);
    imp->textures = (pp_image *)calloc(g->image_count + 1, sizeof(pp_image));
    if (!imp->textures) {
        free(tex_of_image);
        return oom(diag, im->path);
    }
    for (uint32_t i = 0; i < g->image_count; ++i) {
        tex_of_image[i] = -1;
        const pp_image *src = &g->images[i];
        if (src->width == 0 || !src->pixels) continue;
        size_t n = (size_t)src->width * src->height * src->channels;
        pp_image *dst = &imp->textures[imp->texture_count];
        dst->pixels = (uint8_t *)malloc(n);
        if (!dst->pixels) {
            free(tex_of_image);
            return oom(diag, im->path);
        }
        memcpy(dst->pixels, src->pixels, n);
        dst->width = src->width;
        dst->height = src->height;
        dst->channels = src->channels;
        tex_of_image[i] = (int32_t)imp->texture_count++;
    }
    uint32_t renormalised = 0, zero_weight = 0, baked_nodes = 0, ignored_nodes = 0;
    pp_result r = PP_OK;
    for (uint32_t ni = 0; ni < g->node_count && r == PP_OK; ++ni) {
        const pp_gltf_node *node = &g->nodes[ni];
        if (node->mesh < 0 || (uint32_t)node->mesh >= g->mesh_count) continue;
        const pp_gltf_mesh *gm = &g->meshes[node->mesh];
        pp_mat4 world = node_world(g, (int32_t)ni);
        int skinned = node->skin >= 0 && (uint32_t)node->skin < g->skin_count;
        const pp_gltf_skin *skin = skinned ? &g->skins[node->skin] : NULL;
        int32_t rigid = -1;
        pp_mat4 to_bind = world;
        if (skinned && skin->joint_count == 0) {
            warn(imp, im->path, "mesh '%s' uses a skin without joints; skipped", gm->name);
            continue;
        }
        if (!skinned) {
            for (int32_t p = (int32_t)ni; p >= 0 && rigid < 0; p = g->nodes[p].parent) rigid = joint_of_node[p];
            if (rigid < 0) {
                warn(imp, im->path, "mesh '%s' is neither skinned nor under a joint; skipped", gm->name);
                continue;
            }
            /* p = inv(IBM_j) * inv(rest_model_j) * world * v keeps it rigid on joint j */
            pp_mat4 a, b, t;
            if (!pp_mat4_inverse(&im->inverse_bind[rigid], &a) || !pp_mat4_inverse(&im->rest_model[rigid], &b)) {
                warn(imp, im->path, "mesh '%s': joint matrix not invertible; skipped", gm->name);
                continue;
            }
            pp_mat4_mul(&t, &b, &world);
            pp_mat4_mul(&to_bind, &a, &t);
        }
        int has_remap = 1;
        int32_t *remap = NULL;
        if (skinned) {
            remap = (int32_t *)malloc((skin->joint_count + 1) * sizeof(int32_t));
            if (!remap) {
                r = oom(diag, im->path);
                break;
            }
            for (uint32_t k = 0; k < skin->joint_count; ++k) {
                remap[k] = joint_of_node[skin->joints[k]];
                if (remap[k] < 0) has_remap = 0;
            }
        }
        if (!has_remap) {
            warn(imp, im->path, "mesh '%s' is skinned to joints outside the skeleton; skipped", gm->name);
            free(remap);
            continue;
        }
        if (skinned && !mat4_is_identity(&world, 1e-5f)) {
            /* glTF says a skinned mesh ignores its node transform and Blender writes vertices
             * that way, but FBX2glTF assets rely on it (three.js applies it as the bind
             * matrix). Take the reading that puts vertices next to the joints they follow. */
            double raw = bind_fit(im, g, gm, skin, remap, NULL), baked = bind_fit(im, g, gm, skin, remap, &world);
            if (baked < raw) ++baked_nodes;
            else {
                ++ignored_nodes;
                to_bind = pp_mat4_identity();
            }
        }
        float nm3[9];
        for (int c = 0; c < 3; ++c)
            for (int rr = 0; rr < 3; ++rr) nm3[c * 3 + rr] = to_bind.m[c * 4 + rr];
        for (uint32_t pi = 0; pi < gm->primitive_count && r == PP_OK; ++pi) {
            const pp_gltf_primitive *pr = &gm->primitives[pi];
            if (pr->vertex_count == 0 || pr->index_count == 0) continue; /* nothing to draw */
            /* a skinned node's primitive without weights binds to the skin's first joint (below) */
            pp_mesh *m = NULL;
            if ((r = add_mesh(imp, &m, im->path, diag))) break;
            char name[256];
            if (gm->primitive_count > 1) snprintf(name, sizeof name, "%s.%u", gm->name[0] ? gm->name : node->name, pi);
            else snprintf(name, sizeof name, "%s", gm->name[0] ? gm->name : node->name);
            m->name = dup_str(name);
            uint32_t nv = pr->vertex_count;
            m->vertex_count = nv;
            m->index_count = pr->index_count;
            m->positions = (float *)malloc((size_t)nv * 3 * sizeof(float));
            m->joints = (uint16_t *)calloc((size_t)nv * 4, sizeof(uint16_t));
            m->weights = (float *)calloc((size_t)nv * 4, sizeof(float));
            m->indices = (uint32_t *)malloc(((size_t)pr->index_count + 1) * sizeof(uint32_t));
            if (pr->normals) m->normals = (float *)malloc((size_t)nv * 3 * sizeof(float));
            if (pr->uvs) m->uvs = (float *)malloc((size_t)nv * 2 * sizeof(float));
            if (pr->colors) m->colors = (uint8_t *)malloc((size_t)nv * 4);
            if (!m->name || !m->positions || !m->joints || !m->weights || !m->indices || (pr->normals && !m->normals) ||
                (pr->uvs && !m->uvs) || (pr->colors && !m->colors)) {
                r = oom(diag, im->path);
                break;
            }
            memcpy(m->indices, pr->indices, (size_t)pr->index_count * sizeof(uint32_t));
            if (pr->uvs) memcpy(m->uvs, pr->uvs, (size_t)nv * 2 * sizeof(float));
            if (pr->colors) memcpy(m->colors, pr->colors, (size_t)nv * 4);
            m->texture = pr->image >= 0 && (uint32_t)pr->image < g->image_count ? tex_of_image[pr->image] : -1;
            m->rigid_joint = rigid;
            for (uint32_t v = 0; v < nv; ++v) {
                pp_vec3 p = pp_v3(pr->positions[v * 3], pr->positions[v * 3 + 1], pr->positions[v * 3 + 2]);
                p = pp_mat4_point(&to_bind, p);
                m->positions[v * 3] = p.x;
                m->positions[v * 3 + 1] = p.y;
                m->positions[v * 3 + 2] = p.z;
                if (pr->normals) {
                    const float *n = pr->normals + v * 3;
                    pp_vec3 q = pp_v3(nm3[0] * n[0] + nm3[3] * n[1] + nm3[6] * n[2],
                                      nm3[1] * n[0] + nm3[4] * n[1] + nm3[7] * n[2],
                                      nm3[2] * n[0] + nm3[5] * n[1] + nm3[8] * n[2]);
                    q = pp_v3_normalize(q);
                    m->normals[v * 3] = q.x;
                    m->normals[v * 3 + 1] = q.y;
                    m->normals[v * 3 + 2] = q.z;
                }
                uint16_t *jo = m->joints + v * 4;
                float *wo = m->weights + v * 4;
                if (!skinned || !pr->joints || !pr->weights) {
                    jo[0] = (uint16_t)(skinned ? (uint32_t)remap[0] : (uint32_t)rigid);
                    wo[0] = 1.0f;
                    continue;
                }
                float sum = 0.0f;
                for (int k = 0; k < 4; ++k) {
                    float w = pr->weights[v * 4 + k];
                    uint16_t ji = pr->joints[v * 4 + k];
                    if (!(w > 0.0f) || ji >= skin->joint_count) w = 0.0f; /* negative, or a bad index */
                    wo[k] = w;
                    jo[k] = w > 0.0f ? (uint16_t)remap[ji] : 0;
                    sum += w;
                }
                if (!(sum > 1e-6f)) {
                    ++zero_weight;
                    jo[0] = (uint16_t)remap[0];
                    wo[0] = 1.0f;
                    wo[1] = wo[2] = wo[3] = 0.0f;
                } else if (fabsf(sum - 1.0f) > 1e-3f) {
                    ++renormalised;
                    for (int k = 0; k < 4; ++k) wo[k] /= sum;
                } else {
                    for (int k = 0; k < 4; ++k) wo[k] /= sum;
                }
            }
        }
        free(remap);
    }
    free(tex_of_image);
    if (r) return r;
    if (renormalised)
        warn(imp, im->path, "skin weights renormalised on %u vertices (they did not sum to 1)", renormalised);
    if (zero_weight)
        warn(imp, im->path, "%u vertices had no usable skin weight; bound to the skin's first joint", zero_weight);
    if (baked_nodes)
        warn(imp, im->path, "%u skinned mesh nodes have non-identity transforms; baked into the vertices", baked_nodes);
    if (ignored_nodes)
        warn(imp, im->path,
             "%u skinned mesh nodes have non-identity transforms; ignored as glTF requires (their vertices already "
             "sit at their joints)",
             ignored_nodes);
    return PP_OK;
}

/* ---------------------------------------------------------------------------------- */
/* BVH character */

static pp_result import_bvh_character(pp_imported *imp, import_impl *im, const pp_import_desc *desc, pp_diag *diag) {
    pp_result r = pp_bvh_load(im->path, &im->bvh, diag);
    if (r) return r;
    const pp_bvh *b = im->bvh;
    const char *unit = "given";
    float s = desc->unit_scale > 0.0f ? desc->unit_scale : pp_bvh_guess_unit_scale(b, &unit);
    im->unit_scale = s;
    if (desc->unit_scale <= 0.0f && s != 1.0f)
        warn(imp, im->path, "lengths look like %s; scaled by %g to metres", unit, (double)s);
    if ((r = alloc_skeleton(im, b->joint_count, im->path, diag))) return r;
    for (uint32_t j = 0; j < b->joint_count; ++j) {
        im->parents[j] = (int16_t)b->joints[j].parent;
        im->rest[j] = pp_transform_identity();
        im->rest[j].translation = pp_v3_scale(b->joints[j].offset, s);
        im->pre[j] = pp_transform_identity();
        im->source_index[j] = (int32_t)j;
        if (!(im->names[j] = dup_str(b->joints[j].name))) return oom(diag, im->path);
    }
    publish_skeleton(imp, im, b->joint_count);
    for (uint32_t j = 0; j < b->joint_count; ++j)
        if (!pp_mat4_inverse(&im->rest_model[j], &im->inverse_bind[j])) im->inverse_bind[j] = pp_mat4_identity();
    detect_limbs(imp, desc->root_joint);
    if (desc->root_joint && imp->root_joint < 0)
        return pp_diag_set(diag, PP_ERR_NOT_FOUND, im->path, 0, 0, "root joint '%s' not found", desc->root_joint);
    return PP_OK;
}

pp_result pp_import_character(const char *path, const pp_import_desc *desc_or_null, pp_imported **out, pp_diag *diag) {
    *out = NULL;
    pp_import_desc desc = {0};
    if (desc_or_null) desc = *desc_or_null;
    if (!path) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "import: no path");
    if (!(desc.frame_rate >= 0.0f) || desc.frame_rate > 1000.0f || !isfinite(desc.frame_rate))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, path, 0, 0, "frame rate %g is out of range (0 = 30, max 1000)",
                           (double)desc.frame_rate);
    if (!(desc.clip_tolerance >= 0.0f) || !isfinite(desc.clip_tolerance))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, path, 0, 0, "clip tolerance must be finite and >= 0");
    if (!(desc.unit_scale >= 0.0f) || !isfinite(desc.unit_scale))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, path, 0, 0, "unit scale must be >= 0");
    pp_imported *imp = (pp_imported *)calloc(1, sizeof *imp);
    import_impl *im = (import_impl *)calloc(1, sizeof *im);
    if (!imp || !im) {
        free(imp);
        free(im);
        return oom(diag, path);
    }
    imp->impl_ = im;
    imp->root_joint = imp->left_foot = imp->right_foot = imp->left_hand = imp->right_hand = -1;
    im->fixed_rate = desc.frame_rate > 0.0f;
    im->frame_rate = desc.frame_rate > 0.0f ? desc.frame_rate : 30.0f;
    im->clip_tolerance = desc.clip_tolerance > 0.0f ? desc.clip_tolerance : PP_IMPORT_DEFAULT_CLIP_TOLERANCE;
    im->unit_scale = 1.0f;
    im->path = dup_str(path);
    pp_result r = im->path ? PP_OK : oom(diag, path);
    if (!r) {
        im->is_bvh = is_bvh_path(path);
        r = im->is_bvh ? import_bvh_character(imp, im, &desc, diag) : import_gltf_character(imp, im, &desc, diag);
    }
    float gltf_scale = desc.unit_scale;
    if (!r && !im->is_bvh && gltf_scale == 0.0f && im->height > 20.0f) {
        /* glTF is metres, but exporters write centimetres (a Fox-like asset 80 m tall) */
        gltf_scale = 0.01f;
        warn(imp, path, "the skeleton is %.0f units tall: taken as centimetres, scaled by 0.01 (set unit_scale = 1 to keep)",
             (double)im->height);
    }
    if (!r && !im->is_bvh && gltf_scale > 0.0f && gltf_scale != 1.0f) {
        /* unit scale for glTF (e.g. a Fox-like asset in centimetres) */
        im->unit_scale = gltf_scale;
        for (uint32_t j = 0; j < imp->skeleton.joint_count; ++j) {
            im->rest[j].translation = pp_v3_scale(im->rest[j].translation, gltf_scale);
            im->pre[j].translation = pp_v3_scale(im->pre[j].translation, gltf_scale);
        }
        for (uint32_t m = 0; m < imp->mesh_count; ++m)
            for (uint32_t v = 0; v < imp->meshes[m].vertex_count * 3; ++v) imp->meshes[m].positions[v] *= gltf_scale;
        publish_skeleton(imp, im, imp->skeleton.joint_count);
        pp_mat4 sc = pp_mat4_identity();
        sc.m[0] = sc.m[5] = sc.m[10] = 1.0f / gltf_scale;
        for (uint32_t j = 0; j < imp->skeleton.joint_count; ++j) {
            /* IBM' = S * IBM * S^-1 keeps skinning consistent in the scaled space */
            pp_mat4 a, b2, s2 = pp_mat4_identity();
            s2.m[0] = s2.m[5] = s2.m[10] = gltf_scale;
            pp_mat4_mul(&a, &im->inverse_bind[j], &sc);
            pp_mat4_mul(&b2, &s2, &a);
            im->inverse_bind[j] = b2;
        }
    }
    imp->unit_scale = im->unit_scale;
    if (!r) {
        pp_diag vd = {0};
        if (pp_skeleton_validate(&imp->skeleton, &vd) != PP_OK)
            r = pp_diag_set(diag, PP_ERR_CORRUPT, path, 0, 0, "%s", vd.message);
    }
    if (r) {
        pp_import_destroy(imp);
        return r;
    }
    *out = imp;
    return PP_OK;
}

/* ---------------------------------------------------------------------------------- */
/* animations */

/* Label of animation i in messages: "3 'Walk'" or "3 (unnamed)". */
static void anim_label(const pp_gltf *g, uint32_t i, char *out, size_t size) {
    const char *n = g->animations[i].name;
    if (n[0]) snprintf(out, size, "%u '%s'", i, n);
    else snprintf(out, size, "%u (unnamed)", i);
}

/* Comma list of whole names; when the next name does not fit, "and N more" ends it. */
static void list_gltf_animations(const pp_gltf *g, char *out, size_t size) {
    size_t used = 0;
    if (size == 0) return;
    out[0] = '\0';
    if (g->animation_count == 0) {
        snprintf(out, size, "(none)");
        return;
    }
    for (uint32_t i = 0; i < g->animation_count; ++i) {
        char item[300];
        const char *n = g->animations[i].name;
        if (n[0]) snprintf(item, sizeof item, "%s%s", i ? ", " : "", n);
        else snprintf(item, sizeof item, "%s#%u (unnamed)", i ? ", " : "", i);
        char tail[64], later[64];
        int tl = snprintf(tail, sizeof tail, " and %u more", g->animation_count - i);
        int ll = snprintf(later, sizeof later, " and %u more", g->animation_count - i - 1);
        size_t il = strlen(item);
        /* room for this item and, unless it is the last, the "and N more" that may follow */
        size_t need = il + (i + 1 < g->animation_count ? (size_t)ll : 0);
        if (used + need >= size) {
            if (used + (size_t)tl < size) snprintf(out + used, size - used, "%s", tail);
            return;
        }
        memcpy(out + used, item, il + 1);
        used += il;
    }
}

pp_result pp_import_list_animations(const char *path, char *out, size_t out_size, pp_diag *diag) {
    if (out_size) out[0] = '\0';
    if (is_bvh_path(path)) {
        pp_bvh *b = NULL;
        pp_result r = pp_bvh_load(path, &b, diag);
        if (r) return r;
        pp_bvh_free(b);
        snprintf(out, out_size, "(the whole BVH motion)");
        return PP_OK;
    }
    pp_gltf *g = NULL;
    pp_gltf_load_desc ld = {0};
    ld.skip_meshes = 1;
    pp_result r = pp_gltf_load(path, &ld, &g, diag);
    if (r) return r;
    list_gltf_animations(g, out, out_size);
    pp_gltf_free(g);
    return PP_OK;
}

static int cmp_float(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

/* The distinct key times (sorted, merged closer than 1e-5 s) over the channels of a that
 * drive nodes; malloc'ed into *out. */
static pp_result gltf_key_times(const pp_gltf_animation *a, float **out, uint32_t *out_count) {
    size_t total = 0;
    for (uint32_t c = 0; c < a->channel_count; ++c)
        if (a->channels[c].node >= 0 && a->channels[c].sampler < a->sampler_count)
            total += a->samplers[a->channels[c].sampler].key_count;
    float *t = (float *)malloc((total + 1) * sizeof(float));
    if (!t) return PP_ERR_OUT_OF_MEMORY;
    size_t n = 0;
    for (uint32_t c = 0; c < a->channel_count; ++c) {
        if (a->channels[c].node < 0 || a->channels[c].sampler >= a->sampler_count) continue;
        const pp_gltf_sampler *sm = &a->samplers[a->channels[c].sampler];
        for (uint32_t k = 0; k < sm->key_count; ++k) t[n++] = sm->times[k];
    }
    qsort(t, n, sizeof(float), cmp_float);
    size_t m = 0;
    for (size_t i = 0; i < n; ++i)
        if (m == 0 || t[i] - t[m - 1] > 1e-5f) t[m++] = t[i];
    *out = t;
    *out_count = (uint32_t)m;
    return PP_OK;
}

pp_result pp_import_animations(const char *path, pp_import_animation_info **out, uint32_t *out_count,
                               pp_diag *diag) {
    *out = NULL;
    *out_count = 0;
    if (is_bvh_path(path)) {
        pp_bvh *b = NULL;
        pp_result r = pp_bvh_load(path, &b, diag);
        if (r) return r;
        pp_import_animation_info *a = (pp_import_animation_info *)calloc(1, sizeof *a + 1);
        if (!a) {
            pp_bvh_free(b);
            return oom(diag, path);
        }
        a->name = (const char *)(a + 1); /* "" */
        a->frame_count = b->frame_count;
        a->frame_time = b->frame_time;
        a->duration = (float)(b->frame_count - 1) * b->frame_time;
        a->channel_count = b->channel_count;
        pp_bvh_free(b);
        *out = a;
        *out_count = 1;
        return PP_OK;
    }
    pp_gltf *g = NULL;
    pp_gltf_load_desc ld = {0};
    ld.skip_meshes = 1;
    pp_result r = pp_gltf_load(path, &ld, &g, diag);
    if (r) return r;
    size_t bytes = (size_t)g->animation_count * sizeof(pp_import_animation_info) + 1;
    for (uint32_t i = 0; i < g->animation_count; ++i) {
        bytes += strlen(g->animations[i].name) + 1;
        if (g->animations[i].error) bytes += strlen(g->animations[i].error) + 1;
    }
    pp_import_animation_info *info = (pp_import_animation_info *)calloc(1, bytes);
    if (!info) {
        pp_gltf_free(g);
        return oom(diag, path);
    }
    char *str = (char *)(info + g->animation_count);
    for (uint32_t i = 0; i < g->animation_count; ++i) {
        const pp_gltf_animation *a = &g->animations[i];
        size_t n = strlen(a->name) + 1;
        memcpy(str, a->name, n);
        info[i].name = str;
        str += n;
        if (a->error) {
            n = strlen(a->error) + 1;
            memcpy(str, a->error, n);
            info[i].error = str;
            str += n;
        }
        info[i].duration = a->end > a->start ? a->end - a->start : 0.0f;
        info[i].channel_count = a->channel_count;
        float *times = NULL;
        uint32_t tc = 0;
        if (!a->error && gltf_key_times(a, &times, &tc) == PP_OK) info[i].frame_count = tc;
        free(times);
    }
    *out = info;
    *out_count = g->animation_count;
    pp_gltf_free(g);
    return PP_OK;
}

static int32_t find_animation(const pp_gltf *g, const char *name) {
    int32_t a = pp_gltf_find_animation(g, name);
    if (a >= 0) return a;
    /* "Idle" matches "CharacterArmature|Idle" when exactly one animation ends that way */
    int32_t found = -1;
    for (uint32_t i = 0; i < g->animation_count; ++i) {
        const char *bar = strrchr(g->animations[i].name, '|');
        if (bar && strcmp(bar + 1, name) == 0) {
            if (found >= 0) return -1;
            found = (int32_t)i;
        }
    }
    return found;
}

typedef struct clip_build {
    uint32_t frame_count;
    float duration;
    pp_transform *frames;
    float t_begin;               /* seconds from the source's first key where frame 0 is */
    float rate;                  /* frames per second the clip was taken at */
    float fit_error;             /* max model-space joint error of the runtime's sampling vs the source, m */
} clip_build;

static uint32_t frame_count_for(float duration, float rate);
static pp_result check_clip_size(pp_imported *imp, const pp_import_clip_desc *d, const char *src, float duration,
                                 float rate, uint32_t joint_count, pp_diag *diag);

/* The target's local pose at source time t (seconds from the clip's first key), for the
 * frame builder and its error measurement. */
typedef void (*clip_eval_fn)(void *ctx, float t, pp_transform *out);

/* Max model-space joint distance between the source curves and what the runtime samples
 * (pp_sample_run: frames lerped / nlerped) at PP_IMPORT_FIT_SUBSTEPS - 1 points inside
 * every frame interval (frames themselves are the source's values). */
#define PP_IMPORT_FIT_SUBSTEPS 8
static pp_result clip_fit_error(const import_impl *im, uint32_t jc, const clip_build *cb, clip_eval_fn eval,
                                void *ctx, const float *jumps, uint32_t jump_count, float *out_err) {
    *out_err = 0.0f;
    if (cb->frame_count < 2) return PP_OK;
    pp_transform *truth = (pp_transform *)malloc((size_t)jc * 2 * sizeof(pp_transform));
    pp_mat4 *ma = (pp_mat4 *)malloc((size_t)jc * 2 * sizeof(pp_mat4));
    if (!truth || !ma) {
        free(truth);
        free(ma);
        return PP_ERR_OUT_OF_MEMORY;
    }
    pp_transform *samp = truth + jc;
    pp_mat4 *mb = ma + jc;
    pp_clip c;
    memset(&c, 0, sizeof c);
    c.duration = cb->duration;
    c.frame_count = cb->frame_count;
    c.joint_count = jc;
    c.frames = cb->frames;
    float worst = 0.0f;
    const uint32_t n = cb->frame_count;
    for (uint32_t f = 0; f + 1 < n; ++f) {
        /* a STEP key that jumps inside (frame f, frame f + 1]: the frames ramp over this
         * one interval (uniform frames cannot hold a discontinuity); not measured */
        const double ta = (double)cb->duration * f / (n - 1), tb = (double)cb->duration * (f + 1) / (n - 1);
        int ramp = 0;
        for (uint32_t q = 0; q < jump_count && !ramp; ++q)
            ramp = (double)jumps[q] > ta + 1e-6 && (double)jumps[q] <= tb + 1e-6;
        if (ramp) continue;
        for (uint32_t k = 1; k < PP_IMPORT_FIT_SUBSTEPS; ++k) {
            double u = ((double)f + (double)k / PP_IMPORT_FIT_SUBSTEPS) / (double)(n - 1);
            eval(ctx, cb->t_begin + (float)(u * (double)cb->duration), truth);
            pp_sample_job job = {&c, (float)u, samp, jc};
            if (pp_sample_run(&job) != PP_OK) continue;
            fk(im->parents, truth, jc, ma);
            fk(im->parents, samp, jc, mb);
            for (uint32_t j = 0; j < jc; ++j) {
                float dx = ma[j].m[12] - mb[j].m[12], dy = ma[j].m[13] - mb[j].m[13], dz = ma[j].m[14] - mb[j].m[14];
                float e = sqrtf(dx * dx + dy * dy + dz * dz);
                if (e > worst) worst = e;
            }
        }
    }
    free(truth);
    free(ma);
    *out_err = worst;
    return PP_OK;
}

/* Frames of a clip, faithful to its source: at the source's own rate when its keys are
 * uniform over the range (base_rate = 1 / key step, so every frame is a source key),
 * else starting at base_rate = the manifest's frame_rate; the model-space error of the
 * runtime's sampling against the source curves is measured between frames and the rate
 * raised (an integer multiple of base_rate, so source keys stay frames) until it is
 * within tol, refused past PP_IMPORT_MAX_FIT_RATE or the clip size limits. */
#define PP_IMPORT_MAX_FIT_RATE 480.0f
static pp_result build_clip_frames(pp_imported *imp, import_impl *im, const pp_import_clip_desc *d, const char *src,
                                   float base_rate, float tol, clip_eval_fn eval, void *ctx, const float *jumps,
                                   uint32_t jump_count, clip_build *cb, pp_diag *diag) {
    const uint32_t jc = imp->skeleton.joint_count;
    const char *nm = d->name ? d->name : d->animation ? d->animation : "";
    float best = 0.0f, best_rate = base_rate;
    for (uint32_t mult = 1;; ++mult) {
        float rate = base_rate * (float)mult;
        pp_result r;
        if ((r = check_clip_size(imp, d, src, cb->duration, rate, jc, diag))) {
            if (mult == 1) return r;
            break;
        }
        if (mult > 1 && rate > PP_IMPORT_MAX_FIT_RATE) break;
        free(cb->frames);
        cb->frame_count = frame_count_for(cb->duration, rate);
        cb->frames = (pp_transform *)malloc((size_t)cb->frame_count * jc * sizeof(pp_transform));
        if (!cb->frames) return oom(diag, src);
        for (uint32_t f = 0; f < cb->frame_count; ++f) {
            double u = cb->frame_count > 1 ? (double)f / (double)(cb->frame_count - 1) : 0.0;
            eval(ctx, cb->t_begin + (float)(u * (double)cb->duration), cb->frames + (size_t)f * jc);
        }
        float err = 0.0f;
        if (clip_fit_error(im, jc, cb, eval, ctx, jumps, jump_count, &err) != PP_OK) return oom(diag, src);
        cb->rate = rate;
        cb->fit_error = err;
        if (err <= tol) return PP_OK;
        if (im->fixed_rate) {
            warn(imp, src, "clip '%s': at frame_rate %g Hz the frames differ from the source curves by %.3g mm in "
                 "model space, more than clip_tolerance %.3g mm (leave frame_rate out to keep the source's keys)",
                 nm, (double)rate, (double)err * 1e3, (double)tol * 1e3);
            return PP_OK;
        }
        if (mult == 1 || err < best) {
            best = err;
            best_rate = rate;
        }
    }
    free(cb->frames);
    cb->frames = NULL;
    imp->error_part = PP_IMPORT_PART_RANGE;
    return pp_diag_set(diag, PP_ERR_LIMIT, src, 0, 0,
                       "clip '%s': sampled at up to %g Hz the runtime's frames still differ from the source curves "
                       "by %.3g mm in model space (best %.3g mm at %g Hz), more than the clip tolerance %.3g mm: "
                       "the source is not reproducible within the limits (raise clip_tolerance or simplify the curves)",
                       nm, (double)(cb->rate), (double)cb->fit_error * 1e3, (double)best * 1e3, (double)best_rate,
                       (double)tol * 1e3);
}

/* Uniform key step of keys[0..count) over [t0, t0 + dur]: the step when the keys inside
 * the range are evenly spaced (within 0.1% of a step) and the range starts and ends on
 * keys; 0 otherwise. */
static float uniform_step(const float *keys, uint32_t count, float t0, float dur) {
    if (!(dur > 0.0f)) return 0.0f;
    const float t1 = t0 + dur;
    uint32_t a = 0;
    while (a < count && keys[a] < t0 - 1e-4f) ++a;
    uint32_t b = a;
    while (b < count && keys[b] <= t1 + 1e-4f) ++b;
    if (b - a < 2) return 0.0f;
    double step = (double)(keys[b - 1] - keys[a]) / (double)(b - a - 1);
    if (!(step > 1e-4)) return 0.0f;
    double eps = step * 1e-3;
    if (fabs((double)keys[a] - t0) > eps || fabs((double)keys[b - 1] - t1) > eps) return 0.0f;
    for (uint32_t i = a; i < b; ++i)
        if (fabs((double)keys[i] - ((double)keys[a] + step * (double)(i - a))) > eps) return 0.0f;
    return (float)step;
}

static const char *mapped_name(const pp_import_clip_desc *d, const char *target) {
    if (d->joint_map)
        for (const char *const *p = d->joint_map; p[0] && p[1]; p += 2)
            if (strcmp(p[1], target) == 0) return p[0];
    return target;
}

static uint32_t frame_count_for(float duration, float rate) {
    if (!(duration > 0.0f)) return 1;
    double n = floor((double)duration * rate + 0.5);
    if (n < 1) n = 1;
    if (n > 1e6) n = 1e6;
    return (uint32_t)n + 1;
}

/* The clip's size against the PP_IMPORT_MAX_CLIP_* limits, before anything is allocated. */
static pp_result check_clip_size(pp_imported *imp, const pp_import_clip_desc *d, const char *src, float duration,
                                 float rate, uint32_t joint_count, pp_diag *diag) {
    const char *nm = d->name ? d->name : d->animation ? d->animation : "";
    const pp_import_part before = imp->error_part;
    imp->error_part = PP_IMPORT_PART_RANGE;
    if (!(duration <= PP_IMPORT_MAX_CLIP_SECONDS))
        return pp_diag_set(diag, PP_ERR_LIMIT, src, 0, 0,
                           "clip '%s' lasts %.6g s, more than the limit of %g s per clip "
                           "(PP_IMPORT_MAX_CLIP_SECONDS): import a part of it (manifest: range: [a, b] or frames: [i, j])",
                           nm, (double)duration, (double)PP_IMPORT_MAX_CLIP_SECONDS);
    uint32_t n = frame_count_for(duration, rate);
    if (n > PP_IMPORT_MAX_CLIP_FRAMES)
        return pp_diag_set(diag, PP_ERR_LIMIT, src, 0, 0,
                           "clip '%s': %u frames at %g Hz, more than the limit of %u frames per clip "
                           "(PP_IMPORT_MAX_CLIP_FRAMES): lower frame_rate or shorten the clip",
                           nm, n, (double)rate, PP_IMPORT_MAX_CLIP_FRAMES);
    if ((uint64_t)n * joint_count > PP_IMPORT_MAX_CLIP_TRANSFORMS)
        return pp_diag_set(diag, PP_ERR_LIMIT, src, 0, 0,
                           "clip '%s': %u frames x %u joints = %llu transforms, more than the limit of %u "
                           "(PP_IMPORT_MAX_CLIP_TRANSFORMS): lower frame_rate or shorten the clip",
                           nm, n, joint_count, (unsigned long long)n * joint_count, PP_IMPORT_MAX_CLIP_TRANSFORMS);
    imp->error_part = before;
    return PP_OK;
}

/* The part of a take to import: [start_time, end_time] seconds from its first key, or
 * source frames first_frame..last_frame. The take lasts `full` seconds and has key_count
 * frames, at key_times (seconds from the first key; NULL = k * frame_time). */
static pp_result clip_range(pp_imported *imp, const pp_import_clip_desc *d, float full, const float *key_times,
                            uint32_t key_count, float frame_time, const char *src, float *out_begin,
                            float *out_duration, pp_diag *diag) {
    const char *nm = d->name ? d->name : d->animation ? d->animation : "";
    if (d->use_frames) {
        if (d->last_frame <= d->first_frame || d->last_frame >= key_count) {
            imp->error_part = PP_IMPORT_PART_RANGE;
            if (d->last_frame <= d->first_frame)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0,
                                   "frames %u..%u of clip '%s': the last frame must come after the first",
                                   d->first_frame, d->last_frame, nm);
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0,
                               "frames %u..%u are outside the take: it has %u frames (0..%u), %.4g s",
                               d->first_frame, d->last_frame, key_count, key_count ? key_count - 1 : 0,
                               (double)full);
        }
        float a = key_times ? key_times[d->first_frame] : (float)d->first_frame * frame_time;
        float b = key_times ? key_times[d->last_frame] : (float)d->last_frame * frame_time;
        *out_begin = a;
        *out_duration = b - a;
        return PP_OK;
    }
    float s0 = d->start_time, s1 = d->end_time > 0.0f ? d->end_time : full;
    if (!isfinite(d->start_time) || !isfinite(d->end_time) || s0 < 0.0f || s1 < 0.0f) {
        imp->error_part = PP_IMPORT_PART_RANGE;
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0, "clip '%s': time range must be finite and >= 0",
                           nm);
    }
    if (s0 > 0.0f || d->end_time > 0.0f) {
        if (s1 > full + 1e-4f || !(s1 > s0)) {
            imp->error_part = PP_IMPORT_PART_RANGE;
            if (!(s1 > s0))
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0,
                                   "time range %g..%g s of clip '%s': the end must come after the start",
                                   (double)s0, (double)s1, nm);
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0,
                               "time range %g..%g s is outside the take: it lasts %.4g s (0..%.4g s, %u frames)",
                               (double)s0, (double)s1, (double)full, (double)full, key_count);
        }
        if (s1 > full) s1 = full;
    }
    *out_begin = s0;
    *out_duration = s1 - s0;
    return PP_OK;
}

/* The animation a clip desc selects, as one view: one animation of the file, or the merge
 * of several (channels and samplers concatenated into arrays the view owns). */
typedef struct anim_view {
    pp_gltf_animation a;
    pp_gltf_channel *channels;
    pp_gltf_sampler *samplers;
    char label[256];
} anim_view;

static void anim_view_free(anim_view *v) {
    free(v->channels);
    free(v->samplers);
}

static const char *const path_names[] = {"translation", "rotation", "scale", "weights"};

static pp_result select_gltf_animation(pp_imported *imp, const pp_gltf *g, const pp_import_clip_desc *d,
                                       const char *src, anim_view *v, pp_diag *diag) {
    memset(v, 0, sizeof *v);
    imp->error_part = PP_IMPORT_PART_ANIMATION;
    uint32_t count = d->all_animations ? g->animation_count : d->animation_index_count;
    if (d->all_animations && count == 0)
        return pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0, "animation 'all': the file has no animations");
    if (count == 0) {
        const char *anim_name = d->animation ? d->animation : "";
        int32_t ai = find_animation(g, anim_name);
        if (ai < 0) {
            char list[512];
            list_gltf_animations(g, list, sizeof list);
            return pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0, "animation '%s' not found; animations are %s",
                               anim_name, list);
        }
        count = 1;
        v->a = g->animations[ai];
        if (v->a.error) return pp_diag_set(diag, PP_ERR_CORRUPT, src, 0, 0, "%s", v->a.error);
        imp->error_part = PP_IMPORT_PART_SOURCE;
        return PP_OK;
    }
    for (uint32_t k = 0; k < count; ++k) {
        uint32_t ai = d->all_animations ? k : d->animation_indices[k];
        if (ai >= g->animation_count) {
            if (g->animation_count == 0)
                return pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0,
                                   "animation index %u is out of range: the file has no animations", ai);
            return pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0,
                               "animation index %u is out of range: the file has %u animation%s (0..%u; see "
                               "puppet-bake --inspect)",
                               ai, g->animation_count, g->animation_count == 1 ? "" : "s", g->animation_count - 1);
        }
        for (uint32_t k2 = 0; k2 < k && !d->all_animations; ++k2)
            if (d->animation_indices[k2] == ai)
                return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0, "animation %u is listed twice", ai);
        if (g->animations[ai].error) return pp_diag_set(diag, PP_ERR_CORRUPT, src, 0, 0, "%s", g->animations[ai].error);
    }
    if (count == 1) {
        uint32_t ai = d->all_animations ? 0 : d->animation_indices[0];
        v->a = g->animations[ai];
        if (!v->a.name[0]) {
            snprintf(v->label, sizeof v->label, "#%u", ai);
            v->a.name = v->label;
        }
        imp->error_part = PP_IMPORT_PART_SOURCE;
        return PP_OK;
    }
    size_t nc = 0, ns = 0;
    for (uint32_t k = 0; k < count; ++k) {
        const pp_gltf_animation *a = &g->animations[d->all_animations ? k : d->animation_indices[k]];
        nc += a->channel_count;
        ns += a->sampler_count;
    }
    v->channels = (pp_gltf_channel *)malloc((nc + 1) * sizeof(pp_gltf_channel));
    v->samplers = (pp_gltf_sampler *)malloc((ns + 1) * sizeof(pp_gltf_sampler));
    int32_t *owner = (int32_t *)malloc(((size_t)g->node_count * 4 + 1) * sizeof(int32_t));
    if (!v->channels || !v->samplers || !owner) {
        free(owner);
        anim_view_free(v);
        memset(v, 0, sizeof *v);
        return oom(diag, src);
    }
    for (size_t i = 0; i < (size_t)g->node_count * 4; ++i) owner[i] = -1;
    pp_gltf_animation *m = &v->a;
    m->start = INFINITY;
    m->end = -INFINITY;
    pp_result r = PP_OK;
    for (uint32_t k = 0; k < count && r == PP_OK; ++k) {
        uint32_t ai = d->all_animations ? k : d->animation_indices[k];
        const pp_gltf_animation *a = &g->animations[ai];
        for (uint32_t c = 0; c < a->channel_count; ++c) {
            pp_gltf_channel ch = a->channels[c];
            if (ch.node >= 0 && (uint32_t)ch.node < g->node_count && ch.path <= PP_GLTF_WEIGHTS) {
                int32_t *o = &owner[(size_t)ch.node * 4 + ch.path];
                if (*o >= 0 && (uint32_t)*o != ai) {
                    char la[160], lb[160];
                    anim_label(g, (uint32_t)*o, la, sizeof la);
                    anim_label(g, ai, lb, sizeof lb);
                    r = pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0,
                                    "animations %s and %s both drive node '%s' %s: merge only one of them", la, lb,
                                    g->nodes[ch.node].name, path_names[ch.path]);
                    break;
                }
                *o = (int32_t)ai;
            }
            ch.sampler += m->sampler_count;
            v->channels[m->channel_count++] = ch;
        }
        for (uint32_t sm = 0; sm < a->sampler_count; ++sm) v->samplers[m->sampler_count++] = a->samplers[sm];
        if (a->channel_count) {
            m->start = fminf(m->start, a->start);
            m->end = fmaxf(m->end, a->end);
        }
    }
    free(owner);
    if (r != PP_OK) {
        anim_view_free(v);
        memset(v, 0, sizeof *v);
        return r;
    }
    if (!(m->end >= m->start)) m->start = m->end = 0.0f;
    m->channels = v->channels;
    m->samplers = v->samplers;
    if (d->all_animations) snprintf(v->label, sizeof v->label, "all %u animations", count);
    else snprintf(v->label, sizeof v->label, "%u merged animations", count);
    m->name = v->label;
    imp->error_part = PP_IMPORT_PART_SOURCE;
    return PP_OK;
}

static int32_t gltf_find_node(const pp_gltf *g, const char *name) {
    for (uint32_t s = 0; s < g->skin_count; ++s)
        for (uint32_t k = 0; k < g->skins[s].joint_count; ++k)
            if (strcmp(g->nodes[g->skins[s].joints[k]].name, name) == 0) return g->skins[s].joints[k];
    for (uint32_t i = 0; i < g->node_count; ++i)
        if (g->nodes[i].mesh < 0 && strcmp(g->nodes[i].name, name) == 0) return (int32_t)i;
    return -1;
}

/* Local TRS of node n at time t (static TRS where no channel animates it). */
static pp_transform eval_node(const pp_gltf *g, const pp_gltf_animation *a, const int32_t *chan, int32_t n, float t,
                              int use_anim) {
    pp_transform x = node_local(&g->nodes[n]);
    if (!use_anim) return x;
    float v[4];
    int32_t c;
    if ((c = chan[(size_t)n * 3 + 0]) >= 0) {
        pp_gltf_sampler_eval(&a->samplers[a->channels[c].sampler], t, 0, v);
        x.translation = pp_v3(v[0], v[1], v[2]);
    }
    if ((c = chan[(size_t)n * 3 + 1]) >= 0) {
        pp_gltf_sampler_eval(&a->samplers[a->channels[c].sampler], t, 1, v);
        x.rotation.x = v[0];
        x.rotation.y = v[1];
        x.rotation.z = v[2];
        x.rotation.w = v[3];
    }
    if ((c = chan[(size_t)n * 3 + 2]) >= 0) {
        pp_gltf_sampler_eval(&a->samplers[a->channels[c].sampler], t, 0, v);
        x.scale = pp_v3(v[0], v[1], v[2]);
    }
    return x;
}

/* Source transform of node n relative to node stop (exclusive; -1 = scene root). */
static pp_transform eval_chain(const pp_gltf *g, const pp_gltf_animation *a, const int32_t *chan, int32_t n,
                               int32_t stop, float t, int use_anim) {
    pp_transform x = eval_node(g, a, chan, n, t, use_anim);
    if (stop >= 0) { /* the source hierarchy differs from the target's: take the plain local */
        int32_t p = g->nodes[n].parent;
        while (p >= 0 && p != stop) p = g->nodes[p].parent;
        if (p != stop) return x;
    }
    for (int32_t p = g->nodes[n].parent; p >= 0 && p != stop; p = g->nodes[p].parent) {
        pp_transform l = eval_node(g, a, chan, p, t, use_anim);
        x = xf_compose(&l, &x);
    }
    return x;
}

typedef struct gltf_eval_ctx {
    const import_impl *im;
    const pp_gltf *g;
    const pp_gltf_animation *a;
    const int32_t *chan, *src_node;
    const pp_transform *src_rest;
    uint32_t jc;
    int same_file;
    float scale;
} gltf_eval_ctx;

/* The target pose at t seconds from the clip's first key: the source's samplers evaluated
 * with their own interpolation, mapped onto the target's joints. */
static void gltf_eval_frame(void *ctxp, float t_rel, pp_transform *out) {
    const gltf_eval_ctx *ec = (const gltf_eval_ctx *)ctxp;
    const import_impl *im = ec->im;
    const pp_gltf *g = ec->g;
    const pp_gltf_animation *a = ec->a;
    const int32_t *chan = ec->chan, *src_node = ec->src_node;
    const pp_transform *src_rest = ec->src_rest;
    const int same_file = ec->same_file;
    const float scale = ec->scale;
    const uint32_t jc = ec->jc;
    const float t = a->start + t_rel;
    for (uint32_t j = 0; j < jc; ++j) {
        if (src_node[j] < 0) {
            out[j] = im->rest[j];
            continue;
        }
        if (same_file) {
            pp_transform l = eval_node(g, a, chan, src_node[j], t, 1);
            l.translation = pp_v3_scale(l.translation, scale);
            out[j] = xf_compose(&im->pre[j], &l);
            continue;
        }
        int32_t stop = im->parents[j] >= 0 ? src_node[im->parents[j]] : -1;
        pp_transform s = eval_chain(g, a, chan, src_node[j], stop, t, 1);
        const pp_transform *sr = &src_rest[j], *tr = &im->rest[j];
        pp_transform o;
        o.rotation = pp_quat_normalize(pp_quat_mul(tr->rotation, pp_quat_mul(pp_quat_conjugate(sr->rotation), s.rotation)));
        o.translation = pp_v3_add(tr->translation, pp_v3_scale(pp_v3_sub(s.translation, sr->translation), scale));
        o.scale = pp_v3(tr->scale.x * (sr->scale.x != 0.0f ? s.scale.x / sr->scale.x : 1.0f),
                        tr->scale.y * (sr->scale.y != 0.0f ? s.scale.y / sr->scale.y : 1.0f),
                        tr->scale.z * (sr->scale.z != 0.0f ? s.scale.z / sr->scale.z : 1.0f));
        out[j] = o;
    }
}

static pp_result clip_from_gltf(pp_imported *imp, import_impl *im, const pp_gltf *g, int same_file, const char *src,
                                const pp_import_clip_desc *d, float scale, clip_build *cb, pp_diag *diag) {
    anim_view view;
    pp_result r = select_gltf_animation(imp, g, d, src, &view, diag);
    if (r) return r;
    const pp_gltf_animation *a = &view.a;
    const uint32_t jc = imp->skeleton.joint_count;
    int32_t *chan = (int32_t *)malloc((size_t)g->node_count * 3 * sizeof(int32_t) + 1);
    int32_t *src_node = (int32_t *)malloc((size_t)jc * sizeof(int32_t));
    pp_transform *src_rest = (pp_transform *)malloc((size_t)jc * sizeof(pp_transform));
    float *key_times = NULL;
    uint32_t key_count = 0;
    if (!chan || !src_node || !src_rest || gltf_key_times(a, &key_times, &key_count) != PP_OK) {
        free(chan);
        free(src_node);
        free(src_rest);
        free(key_times);
        anim_view_free(&view);
        return oom(diag, src);
    }
    for (uint32_t k = 0; k < key_count; ++k) key_times[k] -= a->start;
    for (uint32_t i = 0; i < g->node_count * 3; ++i) chan[i] = -1;
    for (uint32_t c = 0; c < a->channel_count; ++c)
        if (a->channels[c].node >= 0 && a->channels[c].path <= PP_GLTF_SCALE)
            chan[(size_t)a->channels[c].node * 3 + a->channels[c].path] = (int32_t)c;
    uint32_t mapped = 0;
    for (uint32_t j = 0; j < jc; ++j) {
        src_node[j] = same_file ? im->source_index[j] : gltf_find_node(g, mapped_name(d, im->names[j]));
        if (src_node[j] >= 0) ++mapped;
    }
    if (mapped == 0) {
        r = pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0,
                        "animation '%s': no joint of the skeleton (e.g. '%s') has a node of the same name; give a "
                        "joint map",
                        a->name, im->names[0]);
        goto done;
    }
    if (!same_file && mapped < jc)
        warn(imp, src, "animation '%s': %u of %u joints have no source node and keep the rest pose", a->name,
             jc - mapped, jc);
    /* the stop node for each joint's chain: the source node of its target parent */
    for (uint32_t j = 0; j < jc; ++j) {
        if (src_node[j] < 0) continue;
        int32_t stop = im->parents[j] >= 0 ? src_node[im->parents[j]] : -1;
        src_rest[j] = same_file ? node_local(&g->nodes[src_node[j]])
                                : eval_chain(g, a, chan, src_node[j], stop, 0.0f, 0);
    }
    float t_begin = 0.0f, duration = a->end - a->start;
    if ((r = clip_range(imp, d, duration, key_times, key_count, 0.0f, src, &t_begin, &duration, diag))) goto done;
    {
        gltf_eval_ctx ec = {im, g, a, chan, src_node, src_rest, jc, same_file, scale};
        float step = uniform_step(key_times, key_count, t_begin, duration);
        cb->t_begin = t_begin;
        cb->duration = duration > 0.0f ? duration : 0.0f;
        /* STEP keys where the value changes, in seconds from the clip's first key */
        uint32_t jn = 0;
        float *jumps = NULL;
        size_t jcap = 0;
        for (uint32_t c = 0; c < a->channel_count; ++c) {
            if (a->channels[c].node < 0 || a->channels[c].sampler >= a->sampler_count) continue;
            const pp_gltf_sampler *sm = &a->samplers[a->channels[c].sampler];
            if (sm->interpolation == PP_GLTF_STEP) jcap += sm->key_count;
        }
        if (jcap) jumps = (float *)malloc(jcap * sizeof(float));
        if (jcap && !jumps) {
            r = oom(diag, src);
            goto done;
        }
        for (uint32_t c = 0; c < a->channel_count; ++c) {
            if (a->channels[c].node < 0 || a->channels[c].sampler >= a->sampler_count) continue;
            const pp_gltf_sampler *sm = &a->samplers[a->channels[c].sampler];
            if (sm->interpolation != PP_GLTF_STEP) continue;
            for (uint32_t k = 1; k < sm->key_count; ++k) {
                const float *v0 = sm->values + (size_t)(k - 1) * sm->components, *v1 = v0 + sm->components;
                int same = 1;
                for (uint32_t q = 0; q < sm->components; ++q) same &= v0[q] == v1[q];
                if (!same) jumps[jn++] = sm->times[k] - a->start - t_begin;
            }
        }
        r = build_clip_frames(imp, im, d, src, step > 0.0f && !im->fixed_rate ? 1.0f / step : im->frame_rate, im->clip_tolerance,
                              gltf_eval_frame, &ec, jumps, jn, cb, diag);
        free(jumps);
        if (!r && cb->frame_count < 2) cb->duration = 0.0f;
        if (!r && jn)
            warn(imp, src, "animation '%s': %u STEP keys jump; frames hold each value exactly and ramp over the "
                 "one frame (%.4g s) before each jump", a->name, jn, cb->frame_count > 1 ? (double)cb->duration / (cb->frame_count - 1) : 0.0);
    }
done:
    free(chan);
    free(src_node);
    free(src_rest);
    free(key_times);
    anim_view_free(&view);
    return r;
}

static int has_position(const pp_bvh_joint *j) {
    for (uint32_t k = 0; k < j->channel_count; ++k)
        if (j->channels[k] <= PP_BVH_ZPOSITION) return 1;
    return 0;
}

typedef struct bvh_eval_ctx {
    const import_impl *im;
    const pp_bvh *b;
    const int32_t *src_joint;
    const float *tscale;
    pp_quat *src_world, *dst_world;
    const pp_quat *rest_world;
    uint32_t jc;
    int same_file;
    float scale;
} bvh_eval_ctx;

/* The target pose at t seconds from the take's first frame: BVH frames slerped, mapped
 * onto the target's joints. */
static void bvh_eval_frame(void *ctxp, float t, pp_transform *out) {
    bvh_eval_ctx *ec = (bvh_eval_ctx *)ctxp;
    const import_impl *im = ec->im;
    const pp_bvh *b = ec->b;
    const int32_t *src_joint = ec->src_joint;
    const float *tscale = ec->tscale;
    pp_quat *src_world = ec->src_world, *dst_world = ec->dst_world;
    const pp_quat *rest_world = ec->rest_world;
    const uint32_t jc = ec->jc;
    const int same_file = ec->same_file;
    const float scale = ec->scale;
    float u = t / b->frame_time;
    uint32_t i0 = (uint32_t)floorf(u);
    if (i0 >= b->frame_count - 1) i0 = b->frame_count > 1 ? b->frame_count - 2 : 0;
    uint32_t i1 = b->frame_count > 1 ? i0 + 1 : 0;
    float w = pp_clampf(u - (float)i0, 0.0f, 1.0f);
    for (uint32_t j = 0; j < jc; ++j) {
        if (src_joint[j] < 0) {
            out[j] = im->rest[j];
            continue;
        }
        pp_transform x0, x1;
        pp_bvh_local(b, i0, (uint32_t)src_joint[j], &x0);
        pp_bvh_local(b, i1, (uint32_t)src_joint[j], &x1);
        pp_transform s;
        s.rotation = quat_slerp(x0.rotation, x1.rotation, w);
        s.translation = pp_v3_lerp(x0.translation, x1.translation, w);
        s.scale = pp_v3(1, 1, 1);
        const pp_bvh_joint *bj = &b->joints[src_joint[j]];
        if (same_file) {
            s.translation = pp_v3_scale(s.translation, scale);
            out[j] = s;
        } else {
            out[j] = im->rest[j];
            if (has_position(bj)) out[j].translation = pp_v3_scale(s.translation, tscale[j]);
        }
    }
    if (same_file) return;
    /* Rotations by world-space deltas: the BVH rest pose has no rotations, so a source
     * joint's world rotation is its turn away from the rest pose; the target joint turns
     * its own rest world rotation by the same amount. Needs rest poses that agree as
     * poses (T-pose onto T-pose), not joint frames that agree. */
    for (uint32_t k = 0; k < b->joint_count; ++k) {
        pp_transform x0, x1;
        pp_bvh_local(b, i0, k, &x0);
        pp_bvh_local(b, i1, k, &x1);
        pp_quat q = quat_slerp(x0.rotation, x1.rotation, w);
        src_world[k] = b->joints[k].parent >= 0 ? pp_quat_mul(src_world[b->joints[k].parent], q) : q;
    }
    for (uint32_t j = 0; j < jc; ++j) {
        int16_t p = im->parents[j];
        pp_quat parent = p >= 0 ? dst_world[p] : pp_quat_identity();
        if (src_joint[j] < 0) { /* unmapped: the rest pose, exactly */
            dst_world[j] = pp_quat_mul(parent, im->rest[j].rotation);
            continue;
        }
        dst_world[j] = pp_quat_normalize(pp_quat_mul(src_world[src_joint[j]], rest_world[j]));
        out[j].rotation = pp_quat_normalize(pp_quat_mul(pp_quat_conjugate(parent), dst_world[j]));
    }
}

static pp_result clip_from_bvh(pp_imported *imp, import_impl *im, const pp_bvh *b, int same_file, const char *src,
                               const pp_import_clip_desc *d, clip_build *cb, pp_diag *diag) {
    const uint32_t jc = imp->skeleton.joint_count;
    const char *unit = "given";
    float scale = d->unit_scale > 0.0f ? d->unit_scale : same_file ? im->unit_scale : pp_bvh_guess_unit_scale(b, &unit);
    if (!same_file && d->unit_scale <= 0.0f && scale != 1.0f)
        warn(imp, src, "lengths look like %s; scaled by %g to metres", unit, (double)scale);
    int32_t *src_joint = (int32_t *)malloc((size_t)jc * sizeof(int32_t));
    float *tscale = (float *)malloc((size_t)jc * sizeof(float));
    pp_quat *src_world = (pp_quat *)malloc((size_t)b->joint_count * sizeof(pp_quat));
    pp_quat *dst_world = (pp_quat *)malloc((size_t)jc * sizeof(pp_quat));
    pp_quat *rest_world = (pp_quat *)malloc((size_t)jc * sizeof(pp_quat));
    if (!src_joint || !tscale || !src_world || !dst_world || !rest_world) {
        free(src_joint);
        free(tscale);
        free(src_world);
        free(dst_world);
        free(rest_world);
        return oom(diag, src);
    }
    for (uint32_t j = 0; j < jc; ++j)
        rest_world[j] = im->parents[j] >= 0 ? pp_quat_normalize(pp_quat_mul(rest_world[im->parents[j]], im->rest[j].rotation))
                                            : im->rest[j].rotation;
    uint32_t mapped = 0;
    for (uint32_t j = 0; j < jc; ++j) {
        src_joint[j] = same_file ? im->source_index[j] : pp_bvh_find_joint(b, mapped_name(d, im->names[j]));
        if (src_joint[j] >= 0) ++mapped;
        tscale[j] = scale;
    }
    pp_result r = PP_OK;
    if (mapped == 0) {
        r = pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0,
                        "no joint of the skeleton (e.g. '%s') has a BVH joint of the same name; give a joint map",
                        im->names[0]);
        goto done;
    }
    if (!same_file) {
        if (mapped < jc)
            warn(imp, src, "%u of %u joints have no BVH joint and keep the rest pose", jc - mapped, jc);
        /* joints with position channels (the hips): scale travel by the height ratio */
        for (uint32_t j = 0; j < jc; ++j) {
            if (src_joint[j] < 0 || !has_position(&b->joints[src_joint[j]])) continue;
            double sum = 0.0;
            pp_transform x;
            for (uint32_t f = 0; f < b->frame_count; ++f) {
                pp_bvh_local(b, f, (uint32_t)src_joint[j], &x);
                sum += x.translation.y;
            }
            float src_h = (float)(sum / b->frame_count) * scale, dst_h = im->rest_model[j].m[13];
            if (src_h > 0.01f && dst_h > 0.01f) tscale[j] = scale * dst_h / src_h;
        }
    }
    float t_begin = 0.0f, duration = (float)(b->frame_count - 1) * b->frame_time;
    if ((r = clip_range(imp, d, duration, NULL, b->frame_count, b->frame_time, src, &t_begin, &duration, diag)))
        goto done;
    {
        bvh_eval_ctx ec = {im, b, src_joint, tscale, src_world, dst_world, rest_world, jc, same_file, scale};
        double fr = (double)b->frame_time, k0 = (double)t_begin / fr, k1 = (double)duration / fr;
        int aligned = fr > 0.0 && fabs(k0 - floor(k0 + 0.5)) < 1e-3 && fabs(k1 - floor(k1 + 0.5)) < 1e-3;
        cb->t_begin = t_begin;
        cb->duration = duration > 0.0f ? duration : 0.0f;
        r = build_clip_frames(imp, im, d, src, aligned && !im->fixed_rate ? 1.0f / b->frame_time : im->frame_rate, im->clip_tolerance,
                              bvh_eval_frame, &ec, NULL, 0, cb, diag);
        if (!r && cb->frame_count < 2) cb->duration = 0.0f;
    }
done:
    free(src_joint);
    free(tscale);
    free(src_world);
    free(dst_world);
    free(rest_world);
    return r;
}

static float wrap_pi(float a) {
    return atan2f(sinf(a), cosf(a)); /* (-pi, pi] */
}

/* Twist of q about +Y (the yaw part of a swing-twist split), in (-pi, pi]: continuous
 * under any pitch or roll that does not reach 180 degrees. */
static float twist_y(pp_quat q) { return wrap_pi(2.0f * atan2f(q.y, q.w)); }

/* Net heading change of a clip, never a per-frame yaw unwrapped (that turned a mocap hop
 * whose hips pitch past the vertical into a full turn: -352 instead of +8 degrees): the
 * twist about +Y of the motion joint's last rotation relative to its first, wrapped to
 * (-180, 180]. The twist is defined under any pitch or roll short of 180 degrees. The two
 * ends are the same phase of a cycle, so a straight cycle whose hips sway turns exactly 0
 * (windows averaged at both ends would not be: they see opposite halves of the sway). The
 * path is not used: a take with a side step before it walks (CMU 131_01) has a path that
 * "turns" 166 degrees while the body does not. */
static float net_turn(const pp_quat *rot, uint32_t n) {
    if (n < 2) return 0.0f;
    return twist_y(pp_quat_mul(rot[n - 1], pp_quat_conjugate(rot[0])));
}

/* Moves the motion joint's horizontal travel and heading into root motion: the pose is
 * re-centred so the motion joint stays above the origin, facing its frame-0 heading. */
static pp_result extract_root_motion(const pp_imported *imp, const import_impl *im, uint32_t motion_joint,
                                     clip_build *cb, pp_root_sample **out_rm, const char *src, pp_diag *diag) {
    const uint32_t jc = imp->skeleton.joint_count, n = cb->frame_count;
    pp_mat4 *model = (pp_mat4 *)malloc((size_t)jc * sizeof(pp_mat4));
    pp_quat *rot = (pp_quat *)malloc((size_t)n * sizeof(pp_quat));
    pp_vec3 *pos = (pp_vec3 *)malloc((size_t)n * sizeof(pp_vec3));
    pp_root_sample *rm = (pp_root_sample *)calloc(n, sizeof(pp_root_sample));
    if (!model || !rot || !pos || !rm) {
        free(model);
        free(rot);
        free(pos);
        free(rm);
        return oom(diag, src);
    }
    for (uint32_t f = 0; f < n; ++f) {
        fk(im->parents, cb->frames + (size_t)f * jc, jc, model);
        const pp_mat4 *m = &model[motion_joint];
        pos[f] = pp_v3(m->m[12], 0.0f, m->m[14]);
        /* rotation of the motion joint in model space: from the accumulated local rotations */
        pp_quat q = pp_quat_identity();
        for (int32_t k = (int32_t)motion_joint; k >= 0; k = im->parents[k])
            q = pp_quat_mul(cb->frames[(size_t)f * jc + (uint32_t)k].rotation, q);
        rot[f] = pp_quat_normalize(q);
    }
    /* Heading: the net turn spread linearly over the clip. The body sways inside a cycle
     * (hips yaw oscillates) but a cycle that ends facing where it started has no heading
     * change; a turning clip turns at its mean rate. */
    float turn = net_turn(rot, n);
    for (uint32_t f = 0; f < n; ++f) {
        float h = n > 1 ? turn * (float)f / (float)(n - 1) : 0.0f;
        rm[f].position = pp_v3_sub(pos[f], pos[0]);
        rm[f].yaw = h;
        /* C = Ry(-h) * T(-pos[f]) applied to every skeleton root */
        pp_quat inv = pp_quat_axis_angle(pp_v3(0, 1, 0), -h);
        for (uint32_t j = 0; j < jc; ++j) {
            if (im->parents[j] >= 0) continue;
            pp_transform *x = &cb->frames[(size_t)f * jc + j];
            x->rotation = pp_quat_normalize(pp_quat_mul(inv, x->rotation));
            x->translation = pp_quat_rotate(inv, pp_v3_sub(x->translation, pos[f]));
        }
    }
    free(model);
    free(rot);
    free(pos);
    *out_rm = rm;
    return PP_OK;
}

static int cmp_f(const void *a, const void *b) {
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

/* A take whose root speed varies more than +-15% (a mocap walk that starts and stops
 * standing is measured at its whole-take average, well below its walking speed): a warning
 * with the steady part as a range. Speeds over 1 s windows centred on each frame; the
 * reference is their 90th percentile (the speed the take reaches and holds); the steady
 * part is the longest run of window centres within +-15% of it. */
static void warn_speed_variation(pp_imported *imp, const char *src, const char *clip_name, const pp_root_sample *rm,
                                 const clip_build *cb) {
    const uint32_t n = cb->frame_count;
    if (n < 2 || !(cb->duration > 0.0f)) return;
    double dt = (double)cb->duration / (n - 1);
    uint32_t h = (uint32_t)floor(0.5 / dt + 0.5);
    if (h < 1 || n < 6 * h + 1) return; /* shorter than 3 s: too short to tell a cycle from a take */
    uint32_t m = n - 2 * h;
    float *v = (float *)malloc((size_t)m * 2 * sizeof(float));
    if (!v) return;
    float *sorted = v + m, lo = INFINITY, hi = 0.0f;
    double mean = 0.0;
    for (uint32_t i = 0; i < m; ++i) {
        pp_vec3 a = rm[i].position, b = rm[i + 2 * h].position;
        v[i] = (float)(hypot((double)(b.x - a.x), (double)(b.z - a.z)) / (2.0 * h * dt));
        sorted[i] = v[i];
        lo = fminf(lo, v[i]);
        hi = fmaxf(hi, v[i]);
        mean += v[i];
    }
    mean /= m;
    qsort(sorted, m, sizeof(float), cmp_f);
    float ref = sorted[(size_t)(0.9 * (m - 1))];
    if (ref >= 0.05f && (lo < 0.85 * mean || hi > 1.15 * mean)) {
        uint32_t best_a = 0, best_len = 0;
        for (uint32_t i = 0; i < m;) {
            if (!(v[i] >= 0.85f * ref && v[i] <= 1.15f * ref)) {
                ++i;
                continue;
            }
            uint32_t a = i;
            while (i < m && v[i] >= 0.85f * ref && v[i] <= 1.15f * ref) ++i;
            if (i - a > best_len) {
                best_len = i - a;
                best_a = a;
            }
        }
        uint32_t fa = best_a + h, fb = best_a + best_len - 1 + h; /* window centres, in clip frames */
        pp_vec3 pa = rm[fa].position, pb = rm[fb].position;
        double part = fb > fa ? hypot((double)(pb.x - pa.x), (double)(pb.z - pa.z)) / ((fb - fa) * dt) : 0.0;
        warn(imp, src,
             "clip '%s': root speed varies from %.2f to %.2f m/s over 1 s windows (mean %.2f m/s, more than +-15%%): "
             "a start or a stop in the take? its steady part is range: [%.2f, %.2f] (%.2f m/s)",
             clip_name, (double)lo, (double)hi, mean, (double)cb->t_begin + fa * dt, (double)cb->t_begin + fb * dt,
             part);
    }
    free(v);
}

/* Largest joint position difference (model space, motion joint's horizontal offset
 * removed) and largest joint rotation difference between the first and last frames. */
static void loop_error(const import_impl *im, uint32_t jc, uint32_t motion_joint, const clip_build *cb, float *pos_err,
                       float *rot_err) {
    *pos_err = 0.0f;
    *rot_err = 0.0f;
    pp_mat4 *a = (pp_mat4 *)malloc((size_t)jc * 2 * sizeof(pp_mat4));
    if (!a) {
        *pos_err = INFINITY;
        return;
    }
    pp_mat4 *b = a + jc;
    const pp_transform *f0 = cb->frames, *f1 = cb->frames + (size_t)(cb->frame_count - 1) * jc;
    fk(im->parents, f0, jc, a);
    fk(im->parents, f1, jc, b);
    pp_vec3 oa = pp_v3(a[motion_joint].m[12], 0, a[motion_joint].m[14]);
    pp_vec3 ob = pp_v3(b[motion_joint].m[12], 0, b[motion_joint].m[14]);
    for (uint32_t j = 0; j < jc; ++j) {
        pp_vec3 pa = pp_v3_sub(pp_mat4_translation(&a[j]), oa), pb = pp_v3_sub(pp_mat4_translation(&b[j]), ob);
        float e = pp_v3_len(pp_v3_sub(pa, pb));
        if (e > *pos_err) *pos_err = e;
        if (im->parents[j] >= 0) { /* root heading may legitimately differ for turning clips */
            float r = quat_angle(f0[j].rotation, f1[j].rotation);
            if (r > *rot_err) *rot_err = r;
        }
    }
    free(a);
}

/* Exporters leave key values like 3e-17 where they mean 0. Multiplied together in the
 * runtime's jobs they become subnormal floats, which are ~100x slower on x86 (the KayKit
 * Knight's clips were 45% slower for it). Below 1e-12 (a picometre, a 1e-12 rad turn)
 * nothing is visible: flush to 0. Identical inputs give identical outputs, so a loop's
 * last frame stays equal to its first. */
static void flush_tiny(pp_transform *frames, size_t count) {
    for (size_t i = 0; i < count; ++i) {
        float *v[10] = {&frames[i].rotation.x, &frames[i].rotation.y, &frames[i].rotation.z,
                        &frames[i].rotation.w, &frames[i].translation.x, &frames[i].translation.y,
                        &frames[i].translation.z, &frames[i].scale.x, &frames[i].scale.y,
                        &frames[i].scale.z};
        for (int k = 0; k < 10; ++k)
            if (fabsf(*v[k]) < 1e-12f) *v[k] = 0.0f;
    }
}

pp_result pp_import_clip(pp_imported *imp, const pp_import_clip_desc *d, pp_diag *diag) {
    if (!imp || !d) return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, NULL, 0, 0, "import clip: NULL argument");
    import_impl *im = (import_impl *)imp->impl_;
    const char *src = d->source_path ? d->source_path : im->path;
    if (!(d->unit_scale >= 0.0f) || !isfinite(d->unit_scale))
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0, "unit scale must be >= 0");
    int same_file = strcmp(src, im->path) == 0;
    int bvh = is_bvh_path(src);
    imp->error_part = PP_IMPORT_PART_ANIMATION;
    if (!bvh && !d->animation && !d->animation_index_count && !d->all_animations)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0, "no animation name or index given");
    if (d->animation_index_count && !d->animation_indices)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0, "animation indices: NULL array");
    if (bvh)
        for (uint32_t k = 0; k < d->animation_index_count; ++k)
            if (d->animation_indices[k] != 0 || k > 0)
                return pp_diag_set(diag, PP_ERR_NOT_FOUND, src, 0, 0,
                                   "animation index %u is out of range: a BVH file holds 1 animation (index 0)",
                                   d->animation_indices[k]);
    imp->error_part = PP_IMPORT_PART_SOURCE;
    const char *clip_name = d->name ? d->name : d->animation ? d->animation : bvh ? "bvh" : "clip";
    for (uint32_t i = 0; i < imp->clip_count; ++i)
        if (strcmp(imp->clips[i].name, clip_name) == 0)
            return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, src, 0, 0, "clip '%s' imported twice", clip_name);
    const uint32_t jc = imp->skeleton.joint_count;
    clip_build cb = {0, 0.0f, NULL, 0.0f, 0.0f, 0.0f};
    pp_root_sample *rm = NULL;
    pp_result r = PP_OK;
    if (bvh) {
        if (same_file && im->bvh) {
            r = clip_from_bvh(imp, im, im->bvh, 1, src, d, &cb, diag);
        } else {
            pp_bvh *b = NULL;
            if (!(r = pp_bvh_load(src, &b, diag))) r = clip_from_bvh(imp, im, b, 0, src, d, &cb, diag);
            pp_bvh_free(b);
        }
    } else if (same_file && im->gltf) {
        float s = d->unit_scale > 0.0f ? d->unit_scale : im->unit_scale;
        r = clip_from_gltf(imp, im, im->gltf, 1, src, d, s, &cb, diag);
    } else if (same_file) {
        r = pp_diag_set(diag, PP_ERR_UNSUPPORTED, src, 0, 0, "a BVH character takes BVH clips only");
    } else {
        pp_gltf *g = NULL;
        pp_gltf_load_desc ld = {0};
        ld.skip_meshes = 1;
        if (!(r = pp_gltf_load(src, &ld, &g, diag))) {
            for (uint32_t i = 0; i < g->warning_count; ++i) warn(imp, NULL, "%s", g->warnings[i]);
            float s = d->unit_scale > 0.0f ? d->unit_scale : im->unit_scale;
            r = clip_from_gltf(imp, im, g, 0, src, d, s, &cb, diag);
        }
        pp_gltf_free(g);
    }
    if (r) {
        free(cb.frames);
        return r;
    }
    /* finite check + hemisphere continuity (runtime nlerp takes the short way between frames) */
    for (uint32_t f = 0; f < cb.frame_count; ++f) {
        for (uint32_t j = 0; j < jc; ++j) {
            pp_transform *x = &cb.frames[(size_t)f * jc + j];
            const float v[10] = {x->rotation.x, x->rotation.y, x->rotation.z, x->rotation.w, x->translation.x,
                                 x->translation.y, x->translation.z, x->scale.x, x->scale.y, x->scale.z};
            for (int k = 0; k < 10; ++k)
                if (!isfinite(v[k])) {
                    free(cb.frames);
                    return pp_diag_set(diag, PP_ERR_CORRUPT, src, 0, 0,
                                       "animation '%s': joint '%s' is not finite at frame %u", clip_name,
                                       im->names[j], f);
                }
            x->rotation = pp_quat_normalize(x->rotation);
            if (f > 0 && pp_quat_dot(x->rotation, cb.frames[(size_t)(f - 1) * jc + j].rotation) < 0.0f) {
                x->rotation.x = -x->rotation.x;
                x->rotation.y = -x->rotation.y;
                x->rotation.z = -x->rotation.z;
                x->rotation.w = -x->rotation.w;
            }
        }
    }
    uint32_t motion_joint = imp->root_joint >= 0 ? (uint32_t)imp->root_joint : 0;
    uint32_t flags = 0;
    float speed = 0.0f;
    if (d->extract_root_motion && cb.frame_count > 1) {
        if ((r = extract_root_motion(imp, im, motion_joint, &cb, &rm, src, diag))) {
            free(cb.frames);
            return r;
        }
        pp_vec3 dsp = rm[cb.frame_count - 1].position;
        float travel = sqrtf(dsp.x * dsp.x + dsp.z * dsp.z);
        flags |= PP_CLIP_ROOT_MOTION;
        if (cb.duration > 0.0f) speed = travel / cb.duration;
        if (d->loop != 1) warn_speed_variation(imp, src, clip_name, rm, &cb);
    }
    int loop = d->loop;
    if (cb.frame_count < 2 || (cb.frame_count < 3 && loop < 0)) loop = 0;
    if (loop < 0) {
        float pe = 0.0f, re = 0.0f;
        loop_error(im, jc, motion_joint, &cb, &pe, &re);
        float tol = fmaxf(0.01f, 0.03f * im->height);
        loop = pe <= tol && re <= 15.0f * (PP_PI / 180.0f);
    }
    if (loop) {
        flags |= PP_CLIP_LOOP;
        memcpy(cb.frames + (size_t)(cb.frame_count - 1) * jc, cb.frames, (size_t)jc * sizeof(pp_transform));
    }
    flush_tiny(cb.frames, (size_t)cb.frame_count * jc);
    /* store */
    if (imp->clip_count == im->clip_cap) {
        uint32_t nc = im->clip_cap ? im->clip_cap * 2 : 8;
        pp_clip *ncl = (pp_clip *)realloc(imp->clips, (size_t)nc * sizeof *ncl);
        if (ncl) imp->clips = ncl;
        clip_store *ns = ncl ? (clip_store *)realloc(im->stores, (size_t)nc * sizeof *ns) : NULL;
        if (!ncl || !ns) {
            free(cb.frames);
            free(rm);
            return oom(diag, src);
        }
        im->stores = ns;
        im->clip_cap = nc;
    }
    char *name = dup_str(clip_name);
    if (!name) {
        free(cb.frames);
        free(rm);
        return oom(diag, src);
    }
    clip_store *st = &im->stores[imp->clip_count];
    st->name = name;
    st->frames = cb.frames;
    st->root_motion = rm;
    st->source_rate = cb.rate;
    st->fit_error = cb.fit_error;
    pp_clip *c = &imp->clips[imp->clip_count++];
    memset(c, 0, sizeof *c);
    c->name = name;
    c->duration = cb.duration;
    c->frame_count = cb.frame_count;
    c->joint_count = jc;
    c->flags = flags;
    c->root_joint = motion_joint;
    c->sync_phase = 0.0f;
    c->speed = speed;
    c->frames = cb.frames;
    c->root_motion = rm;
    return PP_OK;
}

pp_result pp_import_clip_fit(const pp_imported *imp, uint32_t clip, float *out_rate, float *out_error) {
    if (!imp || clip >= imp->clip_count || !imp->impl_) return PP_ERR_INVALID_ARGUMENT;
    const import_impl *im = (const import_impl *)imp->impl_;
    if (out_rate) *out_rate = im->stores[clip].source_rate;
    if (out_error) *out_error = im->stores[clip].fit_error;
    return PP_OK;
}
