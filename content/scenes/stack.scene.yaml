# Building a snowman of three balls with the phone (issue 14; content/puppet/traces/stack_three.trace):
# the phone points at a ball, grabs it, carries it over the biggest one and lets go (it
# rests on top, centred: runtime/world/pp_world.h), then the smallest onto that. The
# world then reports a stack of three balls (pp_world_find_stacks: a snowman). The puppet
# stands aside. Schema: schemas/scene.schema.json.
version: 1
name: stack
description: Three snowballs to stack into a snowman.

floor: {y: 0}

objects:
  ball_base: {kind: snowball, position: [0.0, 0.35, 1.5], radius: 0.35}
  ball_body: {kind: snowball, position: [1.0, 0.25, 1.0], radius: 0.25}
  ball_head: {kind: snowball, position: [-1.0, 0.15, 1.0], radius: 0.15}

characters:
  puppet:
    pack: ../../build/demo/puppet.pack
    state_machine: ../puppet/puppet.sm.yaml
    position: [0, 0]
    yaw: 0
