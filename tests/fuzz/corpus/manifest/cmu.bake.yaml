# CMU mocap 131_01 "Start Walk Stop" (../shared/data): BVH skeleton and clip, root motion extracted.
version: 1
character:
  source: ../../../../shared/data/cmu-bvh/131_01.bvh
clips:
  walk: {root_motion: true, loop: false}
meshes: {enabled: false}
