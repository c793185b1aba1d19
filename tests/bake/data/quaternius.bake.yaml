# Quaternius character (../shared/data).
version: 1
character:
  source: ../../../../shared/data/quaternius-character/Character.glb
clips:
  idle: "CharacterArmature|Idle"
  walk: "CharacterArmature|Walk"
  run: "CharacterArmature|Run"
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured, input: stick_speed}]
    points:
      - {clip: idle, at: [0]}
      - {clip: walk, at: [0.5]}
      - {clip: run, at: [1]}
