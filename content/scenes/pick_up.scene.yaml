# Picking up from behind (issue 14; content/puppet/traces/pick_up_behind.trace): the toy
# ball lies 0.35 m behind the puppet, which faces +Z. Schema: schemas/scene.schema.json.
version: 1
name: pick_up
description: One small ball behind the puppet.

floor: {y: 0}

objects:
  toy_ball: {kind: prop, shape: sphere, radius: 0.06, position: [0.0, 0.06, -0.35]}

characters:
  puppet:
    pack: ../../build/demo/puppet.pack
    state_machine: ../puppet/puppet.sm.yaml
    position: [0, 0]
    yaw: 0
