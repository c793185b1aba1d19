# KayKit Knight (../shared/data, not in the repo): idle / walk / run in a 1D speed space.
version: 1
character:
  source: ../../../../shared/data/kaykit-knight/Knight.glb
clips:
  idle: Idle
  walk: Walking_A
  run: Running_A
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured, input: stick_speed}]
    points:
      - {clip: idle, at: [0]}
      - {clip: walk, at: [0.5]}
      - {clip: run, at: [1]}
