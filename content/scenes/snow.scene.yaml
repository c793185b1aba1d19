# The default scene (issue 14, paper Fig. 7): a snowy floor, a table and a low wall, three
# snowballs to roll and stack into a snowman, two small props to pick up, and the puppet.
# Schema: schemas/scene.schema.json. Loaded by pp_scene (runtime/world/pp_scene.h), which
# reports mistakes as file:line:col errors. Metres, yaw in degrees about +Y (0 faces +Z).
# Paths are relative to this file; the pack is the one `make demo` bakes.
version: 1
name: snow
description: Snowballs, a table and a wall on a flat floor.

floor: {y: 0}

boxes:
  table: {min: [1.2, 0.0, -0.45], max: [2.2, 0.75, 0.45], description: "a table top to put props on"}
  wall:  {min: [-3.0, 0.0, 3.0], max: [3.0, 0.6, 3.3], description: "a low wall the stick stops at"}

objects:
  ball_base:  {kind: snowball, position: [-1.0, 0.2, 1.0], radius: 0.2, max_radius: 0.5, growth: 0.03}
  ball_body:  {kind: snowball, position: [0.8, 0.15, 1.6], radius: 0.15, max_radius: 0.35}
  ball_head:  {kind: snowball, position: [-0.6, 0.1, -1.2], radius: 0.1, max_radius: 0.25}
  box_gift:
    kind: prop
    shape: box
    size: [0.2, 0.16, 0.2]
    position: [1.6, 0.83, 0.1]
    yaw: 30
    grab: [0, 0.08, 0]
    description: "on the table; grabbed at the middle of its lid"
  toy_ball: {kind: prop, shape: sphere, radius: 0.08, position: [0.5, 0.08, -0.8]}

characters:
  puppet:
    pack: ../../build/demo/puppet.pack
    state_machine: ../puppet/puppet.sm.yaml
    position: [0, 0]
    yaw: 0
