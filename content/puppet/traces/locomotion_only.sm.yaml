# A locomotion-only machine for packs without jump and get-up clips (puppet-run metrics on
# the speed sweep, tests): locomotion through the blend space, ragdoll as the default.
version: 1
name: locomotion_only
initial: locomotion
default: ragdoll
constants:
  lift_tolerance: 0.08
states:
  locomotion:
    logic: locomotion
    params: {blendspace: locomotion, turn_rate: 10, facing_min_speed: 0.1, stride_match: 1.5, foot_ik: true}
  ragdoll:
    logic: ragdoll
    params: {settle_speed: 0.1, settle_time: 0.5, hang_from_grab: true}
transitions:
  - {from: locomotion, to: ragdoll, when: held && ground_distance > lift_tolerance, priority: 20, crossfade: 0}
  - {from: ragdoll, to: locomotion, when: "!held && ragdoll_settled", priority: 10, crossfade: 0.3}
