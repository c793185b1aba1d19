# KayKit Knight (../shared/data, not in the repo) with one weapon set: the file holds every
# weapon and shield of the pack on the hands at once; keep the body, helmet and cape, the
# one-handed sword (right hand) and the round shield (left hand). The names are the glTF
# mesh names the importer gives the meshes (node names in the comments); a bake error lists
# them all.
version: 1
character:
  source: ../../../../shared/data/kaykit-knight/Knight.glb
clips:
  idle: Idle
  walk: Walking_A
  run: Running_A
meshes:
  exclude:
    - Cube.003        # 1H_Sword_Offhand
    - Cube.12993      # 2H_Sword
    - Cylinder.280    # Badge_Shield
    - Cylinder.005    # Rectangle_Shield
    - Cylinder.022    # Spike_Shield
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured, input: stick_speed}]
    points:
      - {clip: idle, at: [0]}
      - {clip: walk, at: [0.5]}
      - {clip: run, at: [1]}
