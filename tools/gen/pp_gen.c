/* pp_gen.c: the generated character container, its checks and its glTF export. */
#include "pp_gen.h"
#include "pp_gltf_write.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void copy_name(char *dst, const char *src) {
    size_t n = strlen(src);
    if (n >= PP_GEN_NAME_MAX) n = PP_GEN_NAME_MAX - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

pp_result pp_gen_create_empty(const char *name, pp_gen_character **out, pp_diag *diag) {
    *out = NULL;
    pp_gen_character *c = (pp_gen_character *)calloc(1, sizeof *c);
    if (!c) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory creating '%s'", name);
    copy_name(c->name, name);
    for (int i = 0; i < PP_GEN_MAX_JOINTS; ++i) c->joint_name_ptrs[i] = c->joint_names[i];
    c->skeleton.parents = c->parents;
    c->skeleton.rest = c->rest;
    c->skeleton.inverse_bind = c->inverse_bind;
    c->skeleton.joint_names = c->joint_name_ptrs;
    c->mesh.name = c->name;
    c->mesh.texture = -1;
    c->mesh.rigid_joint = -1;
    c->base_color[0] = c->base_color[1] = c->base_color[2] = c->base_color[3] = 1.0f;
    c->roughness = 0.7f;
    memcpy(c->forward, "+z", 3);
    *out = c;
    return PP_OK;
}

void pp_gen_destroy(pp_gen_character *c) {
    if (!c) return;
    for (uint32_t i = 0; i < c->clip_count; ++i) free(c->clips[i].frames);
    free(c->mesh.positions);
    free(c->mesh.normals);
    free(c->mesh.uvs);
    free(c->mesh.colors);
    free(c->mesh.joints);
    free(c->mesh.weights);
    free(c->mesh.indices);
    free(c);
}

int32_t pp_gen_add_joint(pp_gen_character *c, const char *name, int32_t parent, pp_vec3 offset) {
    if (c->joint_count >= PP_GEN_MAX_JOINTS || parent >= (int32_t)c->joint_count) return -1;
    int32_t j = (int32_t)c->joint_count++;
    copy_name(c->joint_names[j], name);
    c->parents[j] = (int16_t)parent;
    c->rest[j] = pp_transform_identity();
    c->rest[j].translation = offset;
    c->skeleton.joint_count = c->joint_count;
    pp_vec3 p = pp_gen_joint_bind_position(c, j);
    c->inverse_bind[j] = pp_mat4_identity();
    c->inverse_bind[j].m[12] = -p.x;
    c->inverse_bind[j].m[13] = -p.y;
    c->inverse_bind[j].m[14] = -p.z;
    return j;
}

int32_t pp_gen_find_joint(const pp_gen_character *c, const char *name) {
    for (uint32_t i = 0; i < c->joint_count; ++i)
        if (strcmp(c->joint_names[i], name) == 0) return (int32_t)i;
    return -1;
}

pp_vec3 pp_gen_joint_bind_position(const pp_gen_character *c, int32_t j) {
    pp_vec3 p = pp_v3(0, 0, 0);
    for (int32_t k = j; k >= 0; k = c->parents[k]) p = pp_v3_add(p, c->rest[k].translation);
    return p;
}

pp_gen_clip *pp_gen_add_clip(pp_gen_character *c, const char *name, uint32_t key_count, int loop,
                             pp_diag *diag) {
    if (c->clip_count >= PP_GEN_MAX_CLIPS || key_count < 2) {
        pp_diag_set(diag, PP_ERR_LIMIT, NULL, 0, 0, "clip '%s': too many clips or fewer than 2 keys", name);
        return NULL;
    }
    pp_gen_clip *clip = &c->clips[c->clip_count];
    memset(clip, 0, sizeof *clip);
    clip->frames = (pp_transform *)calloc((size_t)key_count * c->joint_count, sizeof(pp_transform));
    if (!clip->frames) {
        pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory for clip '%s'", name);
        return NULL;
    }
    for (uint32_t k = 0; k < key_count; ++k)
        memcpy(clip->frames + (size_t)k * c->joint_count, c->rest, c->joint_count * sizeof(pp_transform));
    copy_name(clip->name, name);
    clip->key_count = key_count;
    clip->loop = loop;
    c->clip_count++;
    return clip;
}

int32_t pp_gen_find_clip(const pp_gen_character *c, const char *name) {
    for (uint32_t i = 0; i < c->clip_count; ++i)
        if (strcmp(c->clips[i].name, name) == 0) return (int32_t)i;
    return -1;
}

void pp_gen_clip_view(const pp_gen_character *c, int32_t i, pp_clip *out) {
    const pp_gen_clip *g = &c->clips[i];
    memset(out, 0, sizeof *out);
    out->name = g->name;
    out->frame_count = g->key_count;
    out->duration = (float)(g->key_count - 1) / (float)PP_GEN_FPS;
    out->joint_count = c->joint_count;
    out->flags = g->loop ? PP_CLIP_LOOP : 0u;
    out->root_joint = 0;
    out->sync_phase = 0.0f;
    out->speed = g->design_speed;
    out->frames = g->frames;
    out->root_motion = NULL;
    out->contact_count = g->contact_count;
    out->contacts = g->contact_count ? g->contacts : NULL;
}

pp_result pp_gen_mesh_alloc(pp_gen_character *c, uint32_t vertex_count, uint32_t index_count, pp_diag *diag) {
    pp_mesh *m = &c->mesh;
    m->vertex_count = vertex_count;
    m->index_count = index_count;
    m->positions = (float *)calloc((size_t)vertex_count * 3, sizeof(float));
    m->normals = (float *)calloc((size_t)vertex_count * 3, sizeof(float));
    m->uvs = (float *)calloc((size_t)vertex_count * 2, sizeof(float));
    m->colors = (uint8_t *)calloc((size_t)vertex_count * 4, 1);
    m->indices = (uint32_t *)calloc(index_count ? index_count : 1, sizeof(uint32_t));
    int ok = m->positions && m->normals && m->uvs && m->colors && m->indices;
    if (c->joint_count) {
        m->joints = (uint16_t *)calloc((size_t)vertex_count * 4, sizeof(uint16_t));
        m->weights = (float *)calloc((size_t)vertex_count * 4, sizeof(float));
        ok = ok && m->joints && m->weights;
    }
    if (!ok) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory for %u vertices", vertex_count);
    return PP_OK;
}

float pp_gen_mesh_min_y(const pp_gen_character *c, const pp_mat4 *model) {
    const pp_mesh *m = &c->mesh;
    float lo = INFINITY;
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        pp_vec3 p = pp_v3(m->positions[v * 3], m->positions[v * 3 + 1], m->positions[v * 3 + 2]);
        float y = 0.0f;
        if (m->joints) {
            for (int k = 0; k < 4; ++k) {
                float w = m->weights[v * 4 + k];
                if (w == 0.0f) continue;
                uint16_t j = m->joints[v * 4 + k];
                pp_mat4 skin;
                pp_mat4_mul(&skin, &model[j], &c->inverse_bind[j]);
                y += w * pp_mat4_point(&skin, p).y;
            }
        } else {
            y = p.y;
        }
        if (y < lo) lo = y;
    }
    return lo;
}

static int transform_equal(const pp_transform *a, const pp_transform *b) {
    const float eps = 1e-6f;
    return fabsf(a->translation.x - b->translation.x) < eps && fabsf(a->translation.y - b->translation.y) < eps &&
           fabsf(a->translation.z - b->translation.z) < eps &&
           fabsf(pp_quat_dot(a->rotation, b->rotation)) > 1.0f - eps &&
           fabsf(a->scale.x - b->scale.x) < eps && fabsf(a->scale.y - b->scale.y) < eps &&
           fabsf(a->scale.z - b->scale.z) < eps;
}

pp_result pp_gen_validate(const pp_gen_character *c, pp_diag *diag) {
    for (uint32_t j = 0; j < c->joint_count; ++j)
        if (c->parents[j] >= (int16_t)j)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "%s: joint '%s' comes before its parent", c->name,
                               c->joint_names[j]);
    const pp_mesh *m = &c->mesh;
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        for (int k = 0; k < 3; ++k)
            if (!isfinite(m->positions[v * 3 + k]) || !isfinite(m->normals[v * 3 + k]))
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "%s: vertex %u not finite", c->name, v);
        float nl = sqrtf(m->normals[v * 3] * m->normals[v * 3] + m->normals[v * 3 + 1] * m->normals[v * 3 + 1] +
                         m->normals[v * 3 + 2] * m->normals[v * 3 + 2]);
        if (fabsf(nl - 1.0f) > 1e-3f)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "%s: vertex %u normal length %g", c->name, v, (double)nl);
        if (m->weights) {
            float s = 0.0f;
            for (int k = 0; k < 4; ++k) {
                float w = m->weights[v * 4 + k];
                if (!(w >= 0.0f) || m->joints[v * 4 + k] >= c->joint_count)
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "%s: vertex %u bad influence", c->name, v);
                s += w;
            }
            if (fabsf(s - 1.0f) > 1e-5f)
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "%s: vertex %u weights sum to %g", c->name, v, (double)s);
        }
    }
    for (uint32_t i = 0; i < m->index_count; ++i)
        if (m->indices[i] >= m->vertex_count)
            return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "%s: index %u out of range", c->name, i);
    for (uint32_t ci = 0; ci < c->clip_count; ++ci) {
        const pp_gen_clip *g = &c->clips[ci];
        for (size_t i = 0; i < (size_t)g->key_count * c->joint_count; ++i) {
            const pp_transform *t = &g->frames[i];
            float q = pp_quat_dot(t->rotation, t->rotation);
            if (!isfinite(q) || fabsf(q - 1.0f) > 1e-4f || !isfinite(t->translation.x) || !isfinite(t->translation.y) ||
                !isfinite(t->translation.z))
                return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0, "clip '%s': key %zu joint '%s' not finite or not unit",
                                   g->name, i / c->joint_count, c->joint_names[i % c->joint_count]);
        }
        if (g->loop) {
            const pp_transform *first = g->frames, *last = g->frames + (size_t)(g->key_count - 1) * c->joint_count;
            for (uint32_t j = 0; j < c->joint_count; ++j)
                if (!transform_equal(&first[j], &last[j]))
                    return pp_diag_set(diag, PP_ERR_CORRUPT, NULL, 0, 0,
                                       "clip '%s': loop's last key differs from the first at joint '%s'", g->name,
                                       c->joint_names[j]);
        }
    }
    return PP_OK;
}

/* ---- glTF export --------------------------------------------------------------- */

typedef struct export_scratch {
    pp_gltfw_node nodes[PP_GEN_MAX_JOINTS + 1];
    uint32_t skin_joints[PP_GEN_MAX_JOINTS];
    pp_gltfw_channel *channels;
    float *values;
    float *times;
    char extras[PP_GEN_MAX_CLIPS][1024];
    pp_gltfw_animation animations[PP_GEN_MAX_CLIPS];
} export_scratch;

static void format_extras(const pp_gen_character *c, const pp_gen_clip *g, char *out, size_t size) {
    size_t n = 0;
    n += (size_t)snprintf(out + n, size - n, "{\"loop\":%s,\"fps\":%d", g->loop ? "true" : "false", PP_GEN_FPS);
    if (g->locomotion && n < size) {
        n += (size_t)snprintf(out + n, size - n, ",\"design_speed\":%.6g,\"contacts\":[", (double)g->design_speed);
        for (uint32_t i = 0; i < g->contact_count && n < size; ++i)
            n += (size_t)snprintf(out + n, size - n, "%s{\"joint\":\"%s\",\"start\":%.6g,\"end\":%.6g}", i ? "," : "",
                                  c->joint_names[g->contacts[i].joint], (double)g->contacts[i].start,
                                  (double)g->contacts[i].end);
        if (n < size) n += (size_t)snprintf(out + n, size - n, "]");
    }
    if (n < size) snprintf(out + n, size - n, "}");
}

pp_result pp_gen_encode_glb(const pp_gen_character *c, uint8_t **out_bytes, size_t *out_size, pp_diag *diag) {
    pp_result r = pp_gen_validate(c, diag);
    if (r != PP_OK) return r;
    export_scratch *s = (export_scratch *)calloc(1, sizeof *s);
    size_t total_keys = 0;
    for (uint32_t ci = 0; ci < c->clip_count; ++ci) total_keys += c->clips[ci].key_count;
    const size_t max_channels = (size_t)c->clip_count * c->joint_count * 2u + 1u;
    if (s) {
        s->channels = (pp_gltfw_channel *)calloc(max_channels, sizeof(pp_gltfw_channel));
        s->values = (float *)calloc(total_keys * c->joint_count * 7u + 1u, sizeof(float));
        s->times = (float *)calloc(total_keys + 1u, sizeof(float));
    }
    if (!s || !s->channels || !s->values || !s->times) {
        if (s) {
            free(s->channels);
            free(s->values);
            free(s->times);
        }
        free(s);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory exporting '%s'", c->name);
    }
    const int has_mesh = c->mesh.vertex_count > 0;
    uint32_t node_count = 0;
    for (uint32_t j = 0; j < c->joint_count; ++j) {
        pp_gltfw_node *n = &s->nodes[node_count++];
        n->name = c->joint_names[j];
        n->parent = c->parents[j];
        n->translation[0] = c->rest[j].translation.x;
        n->translation[1] = c->rest[j].translation.y;
        n->translation[2] = c->rest[j].translation.z;
        n->rotation[0] = c->rest[j].rotation.x;
        n->rotation[1] = c->rest[j].rotation.y;
        n->rotation[2] = c->rest[j].rotation.z;
        n->rotation[3] = c->rest[j].rotation.w;
        n->scale[0] = n->scale[1] = n->scale[2] = 1.0f;
        n->mesh = -1;
        n->skin = -1;
        s->skin_joints[j] = j;
    }
    if (has_mesh) {
        pp_gltfw_node *n = &s->nodes[node_count++];
        n->name = c->name;
        n->parent = -1;
        n->rotation[3] = 1.0f;
        n->scale[0] = n->scale[1] = n->scale[2] = 1.0f;
        n->mesh = 0;
        n->skin = c->joint_count ? 0 : -1;
    }
    pp_gltfw_mesh mesh = {0};
    char material[PP_GEN_NAME_MAX + 8];
    snprintf(material, sizeof material, "%s_mat", c->name);
    mesh.name = c->name;
    mesh.vertex_count = c->mesh.vertex_count;
    mesh.positions = c->mesh.positions;
    mesh.normals = c->mesh.normals;
    mesh.uvs = c->mesh.uvs;
    mesh.colors = c->mesh.colors;
    mesh.joints = c->joint_count ? c->mesh.joints : NULL;
    mesh.weights = c->joint_count ? c->mesh.weights : NULL;
    mesh.index_count = c->mesh.index_count;
    mesh.indices = c->mesh.indices;
    mesh.material_name = material;
    memcpy(mesh.base_color, c->base_color, sizeof mesh.base_color);
    mesh.metallic = 0.0f;
    mesh.roughness = c->roughness;

    pp_gltfw_skin skin = {0};
    char skin_name[PP_GEN_NAME_MAX + 8];
    snprintf(skin_name, sizeof skin_name, "%s_skin", c->name);
    skin.name = skin_name;
    skin.joint_count = c->joint_count;
    skin.joint_nodes = s->skin_joints;
    skin.inverse_bind = &c->inverse_bind[0].m[0];
    skin.skeleton_node = 0;

    size_t ch = 0, vo = 0, to = 0;
    for (uint32_t ci = 0; ci < c->clip_count; ++ci) {
        const pp_gen_clip *g = &c->clips[ci];
        float *times = s->times + to;
        to += g->key_count;
        for (uint32_t k = 0; k < g->key_count; ++k) times[k] = (float)k / (float)PP_GEN_FPS;
        pp_gltfw_animation *a = &s->animations[ci];
        a->name = g->name;
        a->channels = s->channels + ch;
        for (uint32_t j = 0; j < c->joint_count; ++j) {
            for (int path = 0; path < 2; ++path) {
                int animated = 0;
                for (uint32_t k = 0; k < g->key_count && !animated; ++k) {
                    const pp_transform *t = &g->frames[(size_t)k * c->joint_count + j];
                    if (path == 0)
                        animated = pp_v3_len(pp_v3_sub(t->translation, c->rest[j].translation)) > 1e-7f;
                    else
                        animated = fabsf(pp_quat_dot(t->rotation, c->rest[j].rotation)) < 1.0f - 1e-7f;
                }
                if (!animated) continue;
                pp_gltfw_channel *chan = &s->channels[ch++];
                chan->node = j;
                chan->path = path == 0 ? PP_GLTFW_TRANSLATION : PP_GLTFW_ROTATION;
                chan->key_count = g->key_count;
                chan->times = times;
                chan->values = s->values + vo;
                pp_quat prev = pp_quat_identity();
                for (uint32_t k = 0; k < g->key_count; ++k) {
                    const pp_transform *t = &g->frames[(size_t)k * c->joint_count + j];
                    if (path == 0) {
                        s->values[vo++] = t->translation.x;
                        s->values[vo++] = t->translation.y;
                        s->values[vo++] = t->translation.z;
                    } else {
                        pp_quat q = pp_quat_normalize(t->rotation);
                        /* keep consecutive keys in one hemisphere: LINEAR slerp takes the short way */
                        if (k > 0 && pp_quat_dot(q, prev) < 0.0f) q = (pp_quat){-q.x, -q.y, -q.z, -q.w};
                        prev = q;
                        s->values[vo++] = q.x;
                        s->values[vo++] = q.y;
                        s->values[vo++] = q.z;
                        s->values[vo++] = q.w;
                    }
                }
            }
        }
        a->channel_count = (uint32_t)(s->channels + ch - a->channels);
        format_extras(c, g, s->extras[ci], sizeof s->extras[ci]);
        a->extras_json = s->extras[ci];
    }

    pp_gltfw_doc doc = {0};
    doc.generator = "puppet-gen " PP_GEN_VERSION_STRING " (PuppetPhone)";
    doc.asset_extras_json = c->extras_json[0] ? c->extras_json : NULL;
    doc.node_count = node_count;
    doc.nodes = s->nodes;
    doc.mesh_count = has_mesh ? 1u : 0u;
    doc.meshes = &mesh;
    doc.skin_count = (has_mesh && c->joint_count) ? 1u : 0u;
    doc.skins = &skin;
    doc.animation_count = c->clip_count;
    doc.animations = s->animations;
    r = pp_gltf_encode_glb(&doc, out_bytes, out_size, diag);
    free(s->channels);
    free(s->values);
    free(s->times);
    free(s);
    return r;
}

/* Writes bytes to path atomically (path.tmp, then renamed); frees bytes. */
static pp_result write_atomic(uint8_t *bytes, size_t size, const char *path, pp_diag *diag) {
    char tmp[1024];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) {
        free(bytes);
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, path, 0, 0, "output path too long");
    }
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        free(bytes);
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot open '%s' for writing", tmp);
    }
    int ok = fwrite(bytes, 1, size, f) == size;
    ok = (fclose(f) == 0) && ok;
    free(bytes);
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "write failed");
    }
    return PP_OK;
}

pp_result pp_gen_write_glb(const pp_gen_character *c, const char *path, pp_diag *diag) {
    uint8_t *bytes = NULL;
    size_t size = 0;
    pp_result r = pp_gen_encode_glb(c, &bytes, &size, diag);
    if (r != PP_OK) return r;
    return write_atomic(bytes, size, path, diag);
}

/* ---- facing -Z ------------------------------------------------------------------- */

void pp_gen_face_negative_z(pp_gen_character *c) {
    const pp_quat turn = {0.0f, 1.0f, 0.0f, 0.0f}; /* 180 degrees about +Y, exact */
    for (uint32_t j = 0; j < c->joint_count; ++j) {
        if (c->parents[j] >= 0) continue;
        pp_transform *t = &c->rest[j];
        t->translation = pp_v3(-t->translation.x, t->translation.y, -t->translation.z);
        t->rotation = pp_quat_normalize(pp_quat_mul(turn, t->rotation));
        for (uint32_t ci = 0; ci < c->clip_count; ++ci)
            for (uint32_t k = 0; k < c->clips[ci].key_count; ++k) {
                pp_transform *f = &c->clips[ci].frames[(size_t)k * c->joint_count + j];
                f->translation = pp_v3(-f->translation.x, f->translation.y, -f->translation.z);
                f->rotation = pp_quat_normalize(pp_quat_mul(turn, f->rotation));
            }
    }
    /* inverse binds of the turned rest pose (rigid: transpose the rotation) */
    pp_mat4 model[PP_GEN_MAX_JOINTS];
    for (uint32_t j = 0; j < c->joint_count; ++j) {
        pp_mat4 m = pp_mat4_from_transform(&c->rest[j]);
        if (c->parents[j] < 0)
            model[j] = m;
        else
            pp_mat4_mul(&model[j], &model[c->parents[j]], &m);
        const pp_mat4 *w = &model[j];
        pp_mat4 *ib = &c->inverse_bind[j];
        *ib = pp_mat4_identity();
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) ib->m[k * 4 + r] = w->m[r * 4 + k];
        for (int r = 0; r < 3; ++r)
            ib->m[12 + r] = -(ib->m[r] * w->m[12] + ib->m[4 + r] * w->m[13] + ib->m[8 + r] * w->m[14]);
    }
    for (uint32_t v = 0; v < c->mesh.vertex_count; ++v) {
        c->mesh.positions[v * 3] = -c->mesh.positions[v * 3];
        c->mesh.positions[v * 3 + 2] = -c->mesh.positions[v * 3 + 2];
        c->mesh.normals[v * 3] = -c->mesh.normals[v * 3];
        c->mesh.normals[v * 3 + 2] = -c->mesh.normals[v * 3 + 2];
    }
    c->extras_json[0] = '\0';
    memcpy(c->forward, "-z", 3);
}

/* ---- design figures ---------------------------------------------------------------- */

typedef struct text_buf { char *p; size_t n, cap; int failed; } text_buf;

static void tb_printf(text_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void tb_printf(text_buf *b, const char *fmt, ...) {
    if (b->failed) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(b->p ? b->p + b->n : NULL, b->p ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->failed = 1;
            return;
        }
        if (b->p && (size_t)n < b->cap - b->n) {
            b->n += (size_t)n;
            return;
        }
        size_t cap = b->cap ? b->cap * 2 : 4096;
        while (cap < b->n + (size_t)n + 1) cap *= 2;
        char *q = (char *)realloc(b->p, cap);
        if (!q) {
            b->failed = 1;
            return;
        }
        b->p = q;
        b->cap = cap;
    }
}

static float contact_duty(const pp_contact *ct) {
    if (ct->start == 0.0f && ct->end >= 1.0f) return 1.0f;
    float d = ct->end - ct->start;
    return d < 0.0f ? d + 1.0f : d;
}

pp_result pp_gen_design_json(const pp_gen_character *c, char **out_text, pp_diag *diag) {
    *out_text = NULL;
    text_buf b = {0};
    tb_printf(&b, "{\n  \"character\": \"%s\",\n  \"generator\": \"puppet-gen %s\",\n", c->name, PP_GEN_VERSION_STRING);
    tb_printf(&b, "  \"up\": \"+y\",\n  \"forward\": \"%s\",\n  \"fps\": %d,\n", c->forward, PP_GEN_FPS);
    tb_printf(&b, "  \"speed_definition\": \"m/s the planted feet slide backward (along -forward) in model space, "
                  "constant over each stance\",\n");
    tb_printf(&b, "  \"clips\": [\n");
    for (uint32_t i = 0; i < c->clip_count; ++i) {
        const pp_gen_clip *g = &c->clips[i];
        tb_printf(&b, "    {\"name\": \"%s\", \"loop\": %s, \"frames\": %u, \"duration\": %.6g", g->name,
                  g->loop ? "true" : "false", g->key_count - 1, (double)(g->key_count - 1) / PP_GEN_FPS);
        if (!g->locomotion) {
            tb_printf(&b, ", \"locomotion\": false}%s\n", i + 1 < c->clip_count ? "," : "");
            continue;
        }
        float duty = 0.0f;
        for (uint32_t k = 0; k < g->contact_count; ++k) duty += contact_duty(&g->contacts[k]);
        duty = g->contact_count ? duty / (float)g->contact_count : 0.0f;
        tb_printf(&b, ", \"locomotion\": true,\n     \"design_speed\": %.6g, \"duty_factor\": %.6g,\n     \"contacts\": [",
                  (double)g->design_speed, (double)duty);
        for (uint32_t k = 0; k < g->contact_count; ++k) {
            const pp_contact *ct = &g->contacts[k];
            tb_printf(&b, "%s\n       {\"joint\": \"%s\", \"start\": %.6g, \"end\": %.6g, \"duty\": %.6g}", k ? "," : "",
                      c->joint_names[ct->joint], (double)ct->start, (double)ct->end, (double)contact_duty(ct));
        }
        tb_printf(&b, "]}%s\n", i + 1 < c->clip_count ? "," : "");
    }
    tb_printf(&b, "  ]\n}\n");
    if (b.failed) {
        free(b.p);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory writing the design of '%s'", c->name);
    }
    *out_text = b.p;
    return PP_OK;
}

pp_result pp_gen_write_design_json(const pp_gen_character *c, const char *path, pp_diag *diag) {
    char *text = NULL;
    pp_result r = pp_gen_design_json(c, &text, diag);
    if (r != PP_OK) return r;
    return write_atomic((uint8_t *)text, strlen(text), path, diag);
}
