# KayKit Knight (../shared/data, not in the repo): a directional space, speed x direction.
# Its walk and run go forwards, its backwards walk back, its running strafes left and
# right; both axes are measured (the ground velocity of every probe blend, in the
# character's frame) and fed the stick's velocity in the character's frame at run time.
version: 1
character:
  source: ../../../../shared/data/kaykit-knight/Knight.glb
clips:
  idle: Idle
  walk: Walking_A
  run: Running_A
  walk_back: Walking_Backwards
  strafe_left: Running_Strafe_Left
  strafe_right: Running_Strafe_Right
blend_spaces:
  directional:
    axes:
      - {name: forward, kind: measured, input: stick_forward}   # m/s along the facing
      - {name: lateral, kind: measured, input: stick_lateral}   # m/s to the right
    points:
      - {clip: walk_back, at: [0, 0.5]}
      - {clip: idle, at: [0.5, 0.5]}
      - {clip: walk, at: [0.75, 0.5]}
      - {clip: run, at: [1, 0.5]}
      - {clip: strafe_left, at: [0.5, 0]}
      - {clip: strafe_right, at: [0.5, 1]}
