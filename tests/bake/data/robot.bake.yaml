# three.js RobotExpressive (../shared/data): messy asset (752 validator errors) that must still bake.
version: 1
character:
  source: ../../../../shared/data/robot-expressive/RobotExpressive.glb
clips:
  idle: Idle
  walk: Walking
  run: Running
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured, input: stick_speed}]
    points:
      - {clip: idle, at: [0]}
      - {clip: walk, at: [0.5]}
      - {clip: run, at: [1]}
