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
/* Model-space height of a planted foot joint (metres). */
#define PP_FIXTURE_FOOT_HEIGHT 0.06f

typedef struct pp_fixture_desc {
    uint32_t joint_count;      /* >= 12 (a humanoid core: root, pelvis, spine, legs, feet); 0 = 24 */
    uint32_t frame_rate;       /* 0 = 30 */
    uint32_t seed;             /* 0 = nominal values; others jitter durations, speeds and
                                  amplitudes by up to ~8%, deterministically */
    int root_motion;           /* nonzero: travelling clips carry root motion instead of in-place feet */
} pp_fixture_desc;

typedef struct pp_fixture {
    pp_skeleton skeleton;
    /* clips[0] idle (standing), [1] walk, [2] run, [3] crouch_idle, [4] crouch_walk
     * (seed 0: 2.0, 1.1, 0.7, 2.0, 1.4 s; 0, 1.4, 3.5, 0, 0.7 m/s), all looping, left foot
     * planting at ratio 0 (sync_phase 0), contacts[0] left foot [0, stance), contacts[1]
     * right foot half a cycle later. In stance a foot joint is at height
     * PP_FIXTURE_FOOT_HEIGHT and moves backward (-Z) relative to the root at exactly
     * design_speed[i] (model space, analytic; see fixtures.c); with root_motion the
     * travelling clips also carry a root_motion track advancing along +Z at
     * design_speed[i], so a planted foot is fixed in world space. The pose frames are the
     * same in both modes. clip.speed == design_speed. */
    pp_clip clips[PP_FIXTURE_MAX_CLIPS];
    float design_speed[PP_FIXTURE_MAX_CLIPS];
    uint32_t clip_count;
    int32_t left_foot, right_foot, pelvis;
    void *storage_;            /* owned arrays */
} pp_fixture;

/* NULL desc = all defaults. Returns NULL for joint_count < 12 or > PP_MAX_JOINTS, or when
 * out of memory. One allocation holds the fixture and everything it points to. */
pp_fixture *pp_fixture_create(const pp_fixture_desc *desc);
void pp_fixture_destroy(pp_fixture *fixture);

#endif
