/* pp_gen_shape.h: building smooth skinned surfaces for the generated content.
 *
 * A surface is a stack of elliptical rings (a "tube"): rings of radius 0 close it at
 * the ends. Each ring carries its skin influence (two joints blended by a weight), so
 * capsule chains blend smoothly across the joints they span. Normals are computed from
 * the triangles (seam and poles merged), then a colour callback paints each vertex from
 * its bind position and normal. The builder grows its own arrays; pp_gen_shape_finish
 * moves them into a character's mesh.
 *
 *   pp_gen_shape sh; pp_gen_shape_init(&sh);
 *   pp_gen_shape_capsule_chain(&sh, &chain);   pp_gen_shape_ellipsoid(&sh, &ell);
 *   pp_gen_shape_finish(&sh, character, &diag);  // also frees the builder on failure
 */
#ifndef PP_GEN_SHAPE_H
#define PP_GEN_SHAPE_H

#include "pp_gen.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pp_gen_ring {
    pp_vec3 centre, axis_a, axis_b; /* axis_a x axis_b points along the tube */
    float ra, rb;                   /* radii along axis_a, axis_b (0 = pole) */
    float v;                        /* texture coordinate along the tube */
    uint16_t joint0, joint1;
    float weight1;                  /* joint0 gets 1 - weight1 */
} pp_gen_ring;

typedef void (*pp_gen_color_fn)(pp_vec3 p, pp_vec3 n, void *user, uint8_t rgba[4]);

typedef struct pp_gen_shape {
    float *pos, *nrm, *uv, *wgt;
    uint8_t *col;
    uint16_t *jnt;
    uint32_t *idx;
    uint32_t vcount, vcap, icount, icap;
    int failed;
} pp_gen_shape;

void pp_gen_shape_init(pp_gen_shape *sh);
void pp_gen_shape_free(pp_gen_shape *sh);

/* Adds the rings as one closed surface with `segments` vertices around (plus a seam
 * column), computes its normals and paints it with color(user). */
void pp_gen_shape_tube(pp_gen_shape *sh, const pp_gen_ring *rings, uint32_t ring_count, uint32_t segments,
                       pp_gen_color_fn color, void *user);

/* A capsule through points[0..count-1] (radius radii[i], cross-section squashed to
 * aspect = rb/ra), rounded caps at both ends. Segment i (points i..i+1) is skinned to
 * joints[i]; at an interior point the weights blend over +-blend metres of arc. The
 * side axis is `side` projected off the tube direction. */
typedef struct pp_gen_chain {
    const pp_vec3 *points;
    const float *radii;
    const uint16_t *joints;        /* [count - 1] */
    uint32_t count;
    float aspect;
    float blend;
    pp_vec3 side;
    uint32_t segments;
    float step;                    /* ring spacing, metres */
    pp_gen_color_fn color;
    void *user;
} pp_gen_chain;
void pp_gen_shape_capsule_chain(pp_gen_shape *sh, const pp_gen_chain *chain);

/* An ellipsoid: centre, pole axis u with radius ru, side axes a (ra) and b (rb) with
 * a x b = u. Rings along u; influence from joint_of(t, user) with t in [-1, 1] along u
 * (NULL: all joint0). floor_y clamps the surface from below (a flat sole); use -INFINITY
 * for none. */
typedef void (*pp_gen_influence_fn)(float t, void *user, uint16_t *j0, uint16_t *j1, float *w1);
typedef struct pp_gen_ellipsoid {
    pp_vec3 centre, u, a, b;
    float ru, ra, rb;
    uint32_t rings, segments;
    uint16_t joint0;
    pp_gen_influence_fn influence;
    void *influence_user;
    float floor_y;
    pp_gen_color_fn color;
    void *user;
} pp_gen_ellipsoid;
void pp_gen_shape_ellipsoid(pp_gen_shape *sh, const pp_gen_ellipsoid *e);

/* Moves the arrays into c->mesh (replacing it). On failure frees the builder. */
pp_result pp_gen_shape_finish(pp_gen_shape *sh, pp_gen_character *c, pp_diag *diag);

/* Small helpers shared by builders. */
float pp_gen_smoothstep(float e0, float e1, float x);
void pp_gen_rgb(uint8_t rgba[4], uint32_t hex);

#ifdef __cplusplus
}
#endif
#endif
