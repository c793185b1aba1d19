# KayKit mannequin (../shared/data) with its clips from separate clip-library files
# (Med_*.glb) that share the skeleton by joint names.
version: 1
character:
  source: ../../../../shared/data/kaykit-rig-medium/mannequin/manny_med_mod.gltf
clips:
  idle: {source: ../../../../shared/data/kaykit-rig-medium/Med_General.glb, animation: "Rig_Medium|Idle_A"}
  walk: {source: ../../../../shared/data/kaykit-rig-medium/Med_MovementBasic.glb, animation: "Rig_Medium|Walking_A"}
  run: {source: ../../../../shared/data/kaykit-rig-medium/Med_MovementBasic.glb, animation: "Rig_Medium|Running_A"}
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured, input: stick_speed}]
    points:
      - {clip: idle, at: [0]}
      - {clip: walk, at: [0.5]}
      - {clip: run, at: [1]}
