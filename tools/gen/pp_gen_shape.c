/* pp_gen_shape.c: ring-stack surfaces (capsule chains, ellipsoids) with skin weights. */
#include "pp_gen_shape.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void pp_gen_shape_init(pp_gen_shape *sh) { memset(sh, 0, sizeof *sh); }

void pp_gen_shape_free(pp_gen_shape *sh) {
    free(sh->pos);
    free(sh->nrm);
    free(sh->uv);
    free(sh->wgt);
    free(sh->col);
    free(sh->jnt);
    free(sh->idx);
    memset(sh, 0, sizeof *sh);
}

float pp_gen_smoothstep(float e0, float e1, float x) {
    float t = pp_clampf((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

void pp_gen_rgb(uint8_t rgba[4], uint32_t hex) {
    rgba[0] = (uint8_t)(hex >> 16);
    rgba[1] = (uint8_t)(hex >> 8);
    rgba[2] = (uint8_t)hex;
    rgba[3] = 255;
}

static int grow(void **p, uint32_t *cap, uint32_t need, size_t elem, uint32_t per) {
    (void)cap;
    void *n = realloc(*p, (size_t)need * elem * per);
    if (!n) return 0;
    *p = n;
    return 1;
}

static int reserve(pp_gen_shape *sh, uint32_t vadd, uint32_t iadd) {
    if (sh->failed) return 0;
    if (sh->vcount + vadd > sh->vcap) {
        uint32_t cap = sh->vcap ? sh->vcap : 1024;
        while (cap < sh->vcount + vadd) cap *= 2;
        if (!grow((void **)&sh->pos, &cap, cap, sizeof(float), 3) || !grow((void **)&sh->nrm, &cap, cap, sizeof(float), 3) ||
            !grow((void **)&sh->uv, &cap, cap, sizeof(float), 2) || !grow((void **)&sh->wgt, &cap, cap, sizeof(float), 4) ||
            !grow((void **)&sh->col, &cap, cap, 1, 4) || !grow((void **)&sh->jnt, &cap, cap, sizeof(uint16_t), 4)) {
            sh->failed = 1;
            return 0;
        }
        sh->vcap = cap;
    }
    if (sh->icount + iadd > sh->icap) {
        uint32_t cap = sh->icap ? sh->icap : 4096;
        while (cap < sh->icount + iadd) cap *= 2;
        if (!grow((void **)&sh->idx, &cap, cap, sizeof(uint32_t), 1)) {
            sh->failed = 1;
            return 0;
        }
        sh->icap = cap;
    }
    return 1;
}

static pp_vec3 vload(const float *f) { return pp_v3(f[0], f[1], f[2]); }
static void vstore(float *f, pp_vec3 v) {
    f[0] = v.x;
    f[1] = v.y;
    f[2] = v.z;
}

void pp_gen_shape_tube(pp_gen_shape *sh, const pp_gen_ring *rings, uint32_t ring_count, uint32_t segments,
                       pp_gen_color_fn color, void *user) {
    const uint32_t cols = segments + 1;
    if (ring_count < 2 || segments < 3) return;
    if (!reserve(sh, ring_count * cols, (ring_count - 1) * segments * 6)) return;
    const uint32_t base = sh->vcount;
    for (uint32_t i = 0; i < ring_count; ++i) {
        const pp_gen_ring *r = &rings[i];
        for (uint32_t j = 0; j < cols; ++j) {
            float th = 2.0f * PP_PI * (float)(j % segments) / (float)segments;
            pp_vec3 p = pp_v3_add(r->centre, pp_v3_add(pp_v3_scale(r->axis_a, r->ra * cosf(th)),
                                                       pp_v3_scale(r->axis_b, r->rb * sinf(th))));
            uint32_t v = base + i * cols + j;
            vstore(sh->pos + v * 3, p);
            vstore(sh->nrm + v * 3, pp_v3(0, 0, 0));
            sh->uv[v * 2] = (float)j / (float)segments;
            sh->uv[v * 2 + 1] = r->v;
            sh->jnt[v * 4] = r->joint0;
            sh->jnt[v * 4 + 1] = r->joint1;
            sh->jnt[v * 4 + 2] = 0;
            sh->jnt[v * 4 + 3] = 0;
            float w1 = r->joint0 == r->joint1 ? 0.0f : pp_clampf(r->weight1, 0.0f, 1.0f);
            if (w1 >= 1.0f) { /* all on joint1: no zero-weight influence left behind */
                sh->jnt[v * 4] = r->joint1;
                w1 = 0.0f;
            }
            sh->wgt[v * 4] = 1.0f - w1;
            sh->wgt[v * 4 + 1] = w1;
            sh->wgt[v * 4 + 2] = 0.0f;
            sh->wgt[v * 4 + 3] = 0.0f;
            if (w1 == 0.0f) sh->jnt[v * 4 + 1] = 0;
        }
    }
    sh->vcount += ring_count * cols;
    /* triangles, skipping the zero-area ones at poles; normals accumulate face normals */
    for (uint32_t i = 0; i + 1 < ring_count; ++i) {
        const int pole0 = rings[i].ra == 0.0f && rings[i].rb == 0.0f;
        const int pole1 = rings[i + 1].ra == 0.0f && rings[i + 1].rb == 0.0f;
        for (uint32_t j = 0; j < segments; ++j) {
            uint32_t a = base + i * cols + j, b = a + 1, c = a + cols, d = c + 1;
            uint32_t tri[2][3] = {{a, b, c}, {b, d, c}};
            for (int t = 0; t < 2; ++t) {
                if ((t == 0 && pole0) || (t == 1 && pole1)) continue;
                pp_vec3 p0 = vload(sh->pos + tri[t][0] * 3), p1 = vload(sh->pos + tri[t][1] * 3),
                        p2 = vload(sh->pos + tri[t][2] * 3);
                pp_vec3 fn = pp_v3_cross(pp_v3_sub(p1, p0), pp_v3_sub(p2, p0));
                for (int k = 0; k < 3; ++k) {
                    sh->idx[sh->icount++] = tri[t][k];
                    float *n = sh->nrm + tri[t][k] * 3;
                    vstore(n, pp_v3_add(vload(n), fn));
                }
            }
        }
    }
    /* merge the seam column and the poles */
    for (uint32_t i = 0; i < ring_count; ++i) {
        uint32_t r0 = base + i * cols;
        const int pole = rings[i].ra == 0.0f && rings[i].rb == 0.0f;
        if (pole) {
            pp_vec3 sum = pp_v3(0, 0, 0);
            for (uint32_t j = 0; j < cols; ++j) sum = pp_v3_add(sum, vload(sh->nrm + (r0 + j) * 3));
            for (uint32_t j = 0; j < cols; ++j) vstore(sh->nrm + (r0 + j) * 3, sum);
        } else {
            pp_vec3 sum = pp_v3_add(vload(sh->nrm + r0 * 3), vload(sh->nrm + (r0 + segments) * 3));
            vstore(sh->nrm + r0 * 3, sum);
            vstore(sh->nrm + (r0 + segments) * 3, sum);
        }
    }
    for (uint32_t v = base; v < sh->vcount; ++v) {
        pp_vec3 n = vload(sh->nrm + v * 3);
        float l = pp_v3_len(n);
        if (!(l > 0.0f)) {
            /* a pole with no faces around it cannot happen with ring_count >= 2; keep finite */
            n = pp_v3(0, 1, 0);
        } else {
            n = pp_v3_scale(n, 1.0f / l);
        }
        vstore(sh->nrm + v * 3, n);
        if (color)
            color(vload(sh->pos + v * 3), n, user, sh->col + v * 4);
        else
            pp_gen_rgb(sh->col + v * 4, 0xffffff);
    }
}

static pp_vec3 point_on_chain(const pp_gen_chain *ch, float s, uint32_t *seg, float *t) {
    float acc = 0.0f;
    for (uint32_t i = 0; i + 1 < ch->count; ++i) {
        float len = pp_v3_len(pp_v3_sub(ch->points[i + 1], ch->points[i]));
        if (s <= acc + len || i + 2 == ch->count) {
            float u = len > 0.0f ? pp_clampf((s - acc) / len, 0.0f, 1.0f) : 0.0f;
            *seg = i;
            *t = u;
            return pp_v3_lerp(ch->points[i], ch->points[i + 1], u);
        }
        acc += len;
    }
    *seg = 0;
    *t = 0.0f;
    return ch->points[0];
}

static void ring_frame(pp_vec3 tangent, pp_vec3 side, pp_vec3 *a, pp_vec3 *b) {
    pp_vec3 s = pp_v3_sub(side, pp_v3_scale(tangent, pp_v3_dot(side, tangent)));
    if (pp_v3_len(s) < 1e-4f) s = pp_v3_cross(tangent, pp_v3(0, 0, 1));
    *a = pp_v3_normalize(s);
    *b = pp_v3_cross(tangent, *a); /* a x b = tangent */
}

void pp_gen_shape_capsule_chain(pp_gen_shape *sh, const pp_gen_chain *ch) {
    enum { CAP = 7, MAXR = 256 };
    pp_gen_ring rings[MAXR];
    uint32_t n = 0;
    float total = 0.0f;
    float arc[64];
    arc[0] = 0.0f;
    for (uint32_t i = 0; i + 1 < ch->count && i < 63; ++i) {
        total += pp_v3_len(pp_v3_sub(ch->points[i + 1], ch->points[i]));
        arc[i + 1] = total;
    }
    uint32_t body = (uint32_t)ceilf(total / ch->step);
    if (body < 2) body = 2;
    if (body + 2 * CAP + 2 > MAXR) body = MAXR - 2 * CAP - 2;
    const float r_first = ch->radii[0], r_last = ch->radii[ch->count - 1];
    const float length_total = total + r_first + r_last;
    /* influence and radius at arc length s */
    for (int part = 0; part < 3; ++part) {
        uint32_t count = part == 1 ? body + 1 : CAP;
        for (uint32_t k = 0; k < count; ++k) {
            float s, r_scale, along;
            if (part == 0) { /* start cap: pole to equator */
                float phi = 0.5f * PP_PI * (float)k / (float)CAP;
                s = 0.0f;
                r_scale = sinf(phi);
                along = -r_first * cosf(phi);
            } else if (part == 1) {
                s = total * (float)k / (float)body;
                r_scale = 1.0f;
                along = 0.0f;
            } else { /* end cap: equator (excluded) to pole */
                float phi = 0.5f * PP_PI * (float)(k + 1) / (float)CAP;
                s = total;
                r_scale = cosf(phi);
                along = r_last * sinf(phi);
            }
            uint32_t seg;
            float t;
            pp_vec3 c = point_on_chain(ch, s, &seg, &t);
            pp_vec3 tangent = pp_v3_normalize(pp_v3_sub(ch->points[seg + 1], ch->points[seg]));
            /* average tangents near interior points so rings do not fold */
            if (t > 0.999f && seg + 2 < ch->count)
                tangent = pp_v3_normalize(pp_v3_add(tangent, pp_v3_normalize(pp_v3_sub(ch->points[seg + 2], ch->points[seg + 1]))));
            float r = ch->radii[seg] + (ch->radii[seg + 1] - ch->radii[seg]) * pp_gen_smoothstep(0.0f, 1.0f, t);
            pp_gen_ring *rg = &rings[n++];
            rg->centre = pp_v3_add(c, pp_v3_scale(tangent, along));
            ring_frame(tangent, ch->side, &rg->axis_a, &rg->axis_b);
            rg->ra = r * r_scale;
            rg->rb = r * r_scale * ch->aspect;
            if (part == 0 && k == 0) rg->ra = rg->rb = 0.0f;
            if (part == 2 && k + 1 == CAP) rg->ra = rg->rb = 0.0f;
            rg->v = (s + along + r_first) / length_total;
            /* skin: segment joint, blended near interior points */
            rg->joint0 = rg->joint1 = ch->joints[seg];
            rg->weight1 = 0.0f;
            for (uint32_t p = 1; p + 1 < ch->count; ++p) {
                float d = s - arc[p];
                if (fabsf(d) < ch->blend) {
                    rg->joint0 = ch->joints[p - 1];
                    rg->joint1 = ch->joints[p];
                    rg->weight1 = pp_gen_smoothstep(-ch->blend, ch->blend, d);
                }
            }
        }
    }
    pp_gen_shape_tube(sh, rings, n, ch->segments, ch->color, ch->user);
}

void pp_gen_shape_ellipsoid(pp_gen_shape *sh, const pp_gen_ellipsoid *e) {
    enum { MAXR = 256 };
    pp_gen_ring rings[MAXR];
    uint32_t n = e->rings < 3 ? 3 : (e->rings > MAXR ? MAXR : e->rings);
    for (uint32_t i = 0; i < n; ++i) {
        float phi = PP_PI * (float)i / (float)(n - 1);
        float t = -cosf(phi);
        pp_gen_ring *r = &rings[i];
        r->centre = pp_v3_add(e->centre, pp_v3_scale(e->u, e->ru * t));
        r->axis_a = e->a;
        r->axis_b = e->b;
        r->ra = (i == 0 || i + 1 == n) ? 0.0f : e->ra * sinf(phi);
        r->rb = (i == 0 || i + 1 == n) ? 0.0f : e->rb * sinf(phi);
        r->v = (float)i / (float)(n - 1);
        r->joint0 = r->joint1 = e->joint0;
        r->weight1 = 0.0f;
        if (e->influence) e->influence(t, e->influence_user, &r->joint0, &r->joint1, &r->weight1);
    }
    uint32_t first = sh->vcount;
    pp_gen_shape_tube(sh, rings, n, e->segments, NULL, NULL);
    if (sh->failed) return;
    if (isfinite(e->floor_y)) {
        for (uint32_t v = first; v < sh->vcount; ++v)
            if (sh->pos[v * 3 + 1] < e->floor_y) {
                sh->pos[v * 3 + 1] = e->floor_y;
            }
        /* recompute normals of this surface after flattening */
        for (uint32_t v = first; v < sh->vcount; ++v) vstore(sh->nrm + v * 3, pp_v3(0, 0, 0));
        for (uint32_t i = 0; i < sh->icount; i += 3) {
            if (sh->idx[i] < first) continue;
            pp_vec3 p0 = vload(sh->pos + sh->idx[i] * 3), p1 = vload(sh->pos + sh->idx[i + 1] * 3),
                    p2 = vload(sh->pos + sh->idx[i + 2] * 3);
            pp_vec3 fn = pp_v3_cross(pp_v3_sub(p1, p0), pp_v3_sub(p2, p0));
            for (int k = 0; k < 3; ++k) {
                float *nn = sh->nrm + sh->idx[i + k] * 3;
                vstore(nn, pp_v3_add(vload(nn), fn));
            }
        }
        const uint32_t cols = e->segments + 1;
        for (uint32_t i = 0; i < n; ++i) {
            uint32_t r0 = first + i * cols;
            if (i == 0 || i + 1 == n) {
                pp_vec3 sum = pp_v3(0, 0, 0);
                for (uint32_t j = 0; j < cols; ++j) sum = pp_v3_add(sum, vload(sh->nrm + (r0 + j) * 3));
                for (uint32_t j = 0; j < cols; ++j) vstore(sh->nrm + (r0 + j) * 3, sum);
            } else {
                pp_vec3 sum = pp_v3_add(vload(sh->nrm + r0 * 3), vload(sh->nrm + (r0 + e->segments) * 3));
                vstore(sh->nrm + r0 * 3, sum);
                vstore(sh->nrm + (r0 + e->segments) * 3, sum);
            }
        }
        for (uint32_t v = first; v < sh->vcount; ++v) {
            pp_vec3 nn = vload(sh->nrm + v * 3);
            float l = pp_v3_len(nn);
            vstore(sh->nrm + v * 3, l > 0.0f ? pp_v3_scale(nn, 1.0f / l) : e->u);
        }
    }
    for (uint32_t v = first; v < sh->vcount; ++v) {
        if (e->color)
            e->color(vload(sh->pos + v * 3), vload(sh->nrm + v * 3), e->user, sh->col + v * 4);
        else
            pp_gen_rgb(sh->col + v * 4, 0xffffff);
    }
}

pp_result pp_gen_shape_finish(pp_gen_shape *sh, pp_gen_character *c, pp_diag *diag) {
    if (sh->failed) {
        pp_gen_shape_free(sh);
        return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, NULL, 0, 0, "out of memory building the mesh of '%s'", c->name);
    }
    pp_mesh *m = &c->mesh;
    free(m->positions);
    free(m->normals);
    free(m->uvs);
    free(m->colors);
    free(m->joints);
    free(m->weights);
    free(m->indices);
    m->vertex_count = sh->vcount;
    m->index_count = sh->icount;
    m->positions = sh->pos;
    m->normals = sh->nrm;
    m->uvs = sh->uv;
    m->colors = sh->col;
    m->indices = sh->idx;
    if (c->joint_count) {
        m->joints = sh->jnt;
        m->weights = sh->wgt;
    } else {
        free(sh->jnt);
        free(sh->wgt);
        m->joints = NULL;
        m->weights = NULL;
    }
    memset(sh, 0, sizeof *sh);
    return PP_OK;
}
