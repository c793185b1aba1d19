# A locomotion-only machine for the directional Knight (knight-directional.bake.yaml):
# turn_rate 0 keeps the facing, so the stick's travel sideways or backwards reaches the
# space as stick_lateral / stick_forward and the strafes and the backwards walk play.
version: 1
name: directional
initial: locomotion
default: ragdoll
constants:
  lift_tolerance: 0.08
states:
  locomotion:
    logic: locomotion
    params: {blendspace: directional, turn_rate: 0, facing_min_speed: 0.1, stride_match: 1.5, foot_ik: true}
  ragdoll:
    logic: ragdoll
    params: {settle_speed: 0.1, settle_time: 0.5, hang_from_grab: true}
transitions:
  - {from: locomotion, to: ragdoll, when: held && ground_distance > lift_tolerance, priority: 20, crossfade: 0}
  - {from: ragdoll, to: locomotion, when: "!held && ragdoll_settled", priority: 10, crossfade: 0.3}
