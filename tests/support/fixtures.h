/* fixtures.h: skeletons and clips built in code for tests and benchmarks (no
 * third-party files). Everything a fixture points to is owned by the fixture.
 *
 *   pp_fixture *f = pp_fixture_create(&(pp_fixture_desc){.joint_count = 41});
 *   const pp_skeleton *sk = &f->skeleton;  const pp_clip *walk = &f->clips[1];
 *   pp_fixture_destroy(f);
 */
#ifndef PP_FIXTURES_H
#define PP_FIXTURES_H

#include "pp_skeleton.h"
#include "pp_clip.h"
#include "pp_blendspace.h"

#define PP_FIXTURE_MAX_CLIPS 8

typedef struct pp_fixture_desc {
    uint32_t joint_count;      /* >= 12 (a humanoid core: root, pelvis, spine, legs, feet); 0 = 24 */
    uint32_t frame_rate;       /* 0 = 30 */
    uint32_t seed;             /* varies the motion deterministically */
    int root_motion;           /* nonzero: travelling clips carry root motion instead of in-place feet */
} pp_fixture_desc;

typedef struct pp_fixture {
    pp_skeleton skeleton;
    /* clips[0] idle (standing), [1] walk, [2] run, [3] crouch idle, [4] crouch walk:
     * locomotion cycles whose stance foot slides backward at exactly design_speed[i]
     * (in-place) or whose root travels at design_speed[i] (root_motion). */
    pp_clip clips[PP_FIXTURE_MAX_CLIPS];
    float design_speed[PP_FIXTURE_MAX_CLIPS];
    uint32_t clip_count;
    int32_t left_foot, right_foot, pelvis;
    void *storage_;            /* owned arrays */
} pp_fixture;

pp_fixture *pp_fixture_create(const pp_fixture_desc *desc);
void pp_fixture_destroy(pp_fixture *fixture);

#endif
