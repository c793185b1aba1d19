# The snowman comes alive (issue 14, paper 4; content/puppet/traces/snowman_alive.trace):
# the phone stacks three balls (the body on the base, the head on the body); the stack,
# standing untouched for snowman.wake seconds, becomes a living snowman
# (runtime/character/pp_snowmen.h): the snowman pack at pp_snowman_from_stack's scale
# (bottom radius / 0.35) where the bottom ball stood, its balls its body. The phone then
# grabs it like the puppet: it walks, crouches and jumps. Schema: schemas/scene.schema.json.
version: 1
name: snowman
description: Three snowballs to stack into a snowman that comes alive.

floor: {y: 0}

objects:
  ball_base: {kind: snowball, position: [0.0, 0.35, 1.5], radius: 0.35}
  ball_body: {kind: snowball, position: [1.0, 0.25, 1.0], radius: 0.25}
  ball_head: {kind: snowball, position: [-1.0, 0.15, 1.0], radius: 0.15}
  # the second, smaller snowman: a ball the snowman rolls from 0.15 to 0.3 m, then two
  # stacked on it by the phone
  ball_roll: {kind: snowball, position: [0.0, 0.15, -7.5], radius: 0.15, growth: 0.1, max_radius: 0.3}
  ball_body2: {kind: snowball, position: [1.2, 0.2, -10.5], radius: 0.2}
  ball_head2: {kind: snowball, position: [-1.2, 0.12, -10.5], radius: 0.12}

characters:
  puppet:
    pack: ../../build/demo/puppet.pack
    state_machine: ../puppet/puppet.sm.yaml
    position: [-2.5, 0]
    yaw: 0

snowman:
  pack: ../../build/demo/snowman.pack
  state_machine: ../puppet/puppet.sm.yaml
  objects: 3
  wake: 0.5
