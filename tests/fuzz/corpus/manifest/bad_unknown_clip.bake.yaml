# A blend space point naming a clip that does not exist ('wlak').
version: 1
character:
  source: truncated.glb
clips:
  idle: Idle
  walk: Walk
  run: Run
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured}]
    points:
      - {clip: idle, at: [0]}
      - {clip: wlak, at: [0.5]}
      - {clip: run, at: [1]}
