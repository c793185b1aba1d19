# A typo'd top-level key: must fail at 9:1 with a did-you-mean.
version: 1
character:
  source: truncated.glb
clips:
  idle: Idle
  walk: Walk
  run: Run
blendspaces:
  locomotion:
    axes: [{name: speed, kind: measured}]
    points: [{clip: idle, at: [0]}, {clip: walk, at: [1]}]
