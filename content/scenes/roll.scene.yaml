# Rolling a snowball from 0.2 to 0.5 m (issue 14; content/puppet/traces/roll_ball.trace):
# the ball lies 0.3 m in front of the puppet (its surface; the centre 0.5 m ahead). It grows
# by r^2 = r0^2 + growth * distance rolled (runtime/world/pp_world.h): 0.2 -> 0.5 m after
# (0.25 - 0.04) / 0.1 = 2.1 m, then stays at max_radius. Schema: schemas/scene.schema.json.
version: 1
name: roll
description: One snowball in front of the puppet.

floor: {y: 0}

objects:
  ball: {kind: snowball, position: [0.0, 0.2, 0.5], radius: 0.2, max_radius: 0.5, growth: 0.1}

characters:
  puppet:
    pack: ../../build/demo/puppet.pack
    state_machine: ../puppet/puppet.sm.yaml
    position: [0, 0]
    yaw: 0
