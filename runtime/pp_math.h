/* pp_math.h: the small value types every module shares (vectors, quaternions,
 * transforms, 4x4 matrices) and inline helpers on them.
 *
 * Conventions: right-handed, +Y up, metres, seconds. Quaternions are (x, y, z, w),
 * unit length, rotating vectors as q v q*. Matrices are column-major (glTF, OpenGL):
 * m[col*4 + row]; a point transforms as M * (x, y, z, 1).
 * No global state; everything here is reentrant (header-only but for pp_mat4_inverse,
 * in pp_math.c).
 */
#ifndef PP_MATH_H
#define PP_MATH_H

#include <math.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_vec3 { float x, y, z; } pp_vec3;
typedef struct pp_quat { float x, y, z, w; } pp_quat;
/* A joint's local transform: rotation, then translation, then scale (TRS order as glTF:
 * M = T * R * S). 40 bytes, the layout stored in packs. */
typedef struct pp_transform { pp_quat rotation; pp_vec3 translation; pp_vec3 scale; } pp_transform;
typedef struct pp_mat4 { float m[16]; } pp_mat4;

#define PP_PI 3.14159265358979323846f

static inline pp_vec3 pp_v3(float x, float y, float z) { pp_vec3 v = {x, y, z}; return v; }
static inline pp_vec3 pp_v3_add(pp_vec3 a, pp_vec3 b) { return pp_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline pp_vec3 pp_v3_sub(pp_vec3 a, pp_vec3 b) { return pp_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline pp_vec3 pp_v3_scale(pp_vec3 a, float s) { return pp_v3(a.x * s, a.y * s, a.z * s); }
static inline pp_vec3 pp_v3_mul(pp_vec3 a, pp_vec3 b) { return pp_v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline float pp_v3_dot(pp_vec3 a, pp_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline pp_vec3 pp_v3_cross(pp_vec3 a, pp_vec3 b) {
    return pp_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float pp_v3_len(pp_vec3 a) { return sqrtf(pp_v3_dot(a, a)); }
static inline pp_vec3 pp_v3_lerp(pp_vec3 a, pp_vec3 b, float t) {
    return pp_v3(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t);
}
static inline pp_vec3 pp_v3_normalize(pp_vec3 a) {
    float l = pp_v3_len(a);
    return l > 0.0f ? pp_v3_scale(a, 1.0f / l) : a;
}

static inline pp_quat pp_quat_identity(void) { pp_quat q = {0.0f, 0.0f, 0.0f, 1.0f}; return q; }
static inline float pp_quat_dot(pp_quat a, pp_quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
static inline pp_quat pp_quat_normalize(pp_quat q) {
    float n = pp_quat_dot(q, q);
    if (n <= 0.0f) return pp_quat_identity();
    float s = 1.0f / sqrtf(n);
    pp_quat r = {q.x * s, q.y * s, q.z * s, q.w * s};
    return r;
}
static inline pp_quat pp_quat_mul(pp_quat a, pp_quat b) {
    pp_quat r = {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                 a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                 a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
                 a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
    return r;
}
static inline pp_quat pp_quat_conjugate(pp_quat q) { pp_quat r = {-q.x, -q.y, -q.z, q.w}; return r; }
static inline pp_quat pp_quat_axis_angle(pp_vec3 axis, float angle) {
    pp_vec3 a = pp_v3_normalize(axis);
    float s = sinf(0.5f * angle);
    pp_quat q = {a.x * s, a.y * s, a.z * s, cosf(0.5f * angle)};
    return q;
}
static inline pp_vec3 pp_quat_rotate(pp_quat q, pp_vec3 v) {
    pp_vec3 u = {q.x, q.y, q.z};
    pp_vec3 t = pp_v3_scale(pp_v3_cross(u, v), 2.0f);
    return pp_v3_add(pp_v3_add(v, pp_v3_scale(t, q.w)), pp_v3_cross(u, t));
}
/* Normalised lerp along the shortest path (sign fix). */
static inline pp_quat pp_quat_nlerp(pp_quat a, pp_quat b, float t) {
    float s = pp_quat_dot(a, b) < 0.0f ? -t : t;
    float u = 1.0f - t;
    pp_quat r = {a.x * u + b.x * s, a.y * u + b.y * s, a.z * u + b.z * s, a.w * u + b.w * s};
    return pp_quat_normalize(r);
}

static inline pp_transform pp_transform_identity(void) {
    pp_transform t = {{0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}};
    return t;
}

static inline pp_mat4 pp_mat4_identity(void) {
    pp_mat4 m = {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
    return m;
}
/* M = T * R * S */
static inline pp_mat4 pp_mat4_from_transform(const pp_transform *t) {
    const pp_quat q = t->rotation;
    float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    pp_mat4 m;
    m.m[0] = (1.0f - 2.0f * (yy + zz)) * t->scale.x;
    m.m[1] = (2.0f * (xy + wz)) * t->scale.x;
    m.m[2] = (2.0f * (xz - wy)) * t->scale.x;
    m.m[3] = 0.0f;
    m.m[4] = (2.0f * (xy - wz)) * t->scale.y;
    m.m[5] = (1.0f - 2.0f * (xx + zz)) * t->scale.y;
    m.m[6] = (2.0f * (yz + wx)) * t->scale.y;
    m.m[7] = 0.0f;
    m.m[8] = (2.0f * (xz + wy)) * t->scale.z;
    m.m[9] = (2.0f * (yz - wx)) * t->scale.z;
    m.m[10] = (1.0f - 2.0f * (xx + yy)) * t->scale.z;
    m.m[11] = 0.0f;
    m.m[12] = t->translation.x;
    m.m[13] = t->translation.y;
    m.m[14] = t->translation.z;
    m.m[15] = 1.0f;
    return m;
}
/* r = a * b (column-major). r may not alias a or b. */
static inline void pp_mat4_mul(pp_mat4 *r, const pp_mat4 *a, const pp_mat4 *b) {
    for (int c = 0; c < 4; ++c) {
        const float b0 = b->m[c * 4 + 0], b1 = b->m[c * 4 + 1], b2 = b->m[c * 4 + 2], b3 = b->m[c * 4 + 3];
        for (int rr = 0; rr < 4; ++rr)
            r->m[c * 4 + rr] = a->m[rr] * b0 + a->m[4 + rr] * b1 + a->m[8 + rr] * b2 + a->m[12 + rr] * b3;
    }
}
static inline pp_vec3 pp_mat4_point(const pp_mat4 *m, pp_vec3 p) {
    return pp_v3(m->m[0] * p.x + m->m[4] * p.y + m->m[8] * p.z + m->m[12],
                 m->m[1] * p.x + m->m[5] * p.y + m->m[9] * p.z + m->m[13],
                 m->m[2] * p.x + m->m[6] * p.y + m->m[10] * p.z + m->m[14]);
}
static inline pp_vec3 pp_mat4_translation(const pp_mat4 *m) { return pp_v3(m->m[12], m->m[13], m->m[14]); }

static inline float pp_clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }
static inline int pp_isfinitef(float x) { return isfinite(x) ? 1 : 0; }

/* The general 4x4 inverse (cofactors), the one copy of the tree (the importer's inverse
 * binds, the viewer's camera and bone boxes). False, out untouched, when the determinant
 * is 0, tiny (|det| <= 1e-20) or not finite. */
bool pp_mat4_inverse(const pp_mat4 *in, pp_mat4 *out);

#ifdef __cplusplus
}
#endif
#endif /* PP_MATH_H */
