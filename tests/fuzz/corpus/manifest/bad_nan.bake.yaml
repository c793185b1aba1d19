# A non-finite number where a number matters.
version: 1
character:
  source: truncated.glb
clips:
  idle: Idle
  walk: Walk
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured}]
    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]
    idw_power: .nan
