# The puppet's state machine: the paper's Fig. 5 (sections 3.2 and 4).
# Schema: schemas/state-machine.schema.json. Loaded by pp_sm (runtime/pp_sm.h), which
# reports mistakes as file:line:col errors and hot-reloads this file in the viewer.
#
#   locomotion --flick up--> jump --landed--> locomotion
#        |                    |
#        | lifted, no jump    | invalid jump (rises twice, turns, stops in the air)
#        v                    v
#      ragdoll (default) <----+          any state --yanked too fast--> ragdoll
#        |  released and settled, face up or down
#        v
#      get_up --clip finished--> locomotion
#
#   locomotion --held still, crouched, next to a small object--> pick_up --grasped--> carry
#        ^                                                          |                  |
#        +---------------- gave up (2 s, or let go) ----------------+                  |
#        +---------------- let go: the object is put down (or thrown) -----------------+
#   locomotion --crouched walk into a snowball in front--> roll --stood up or let go--> locomotion
#
# Context variables (set by the host every frame; see pp_sm_var in pp_sm.h):
#   stick_speed, stick_height, vertical_velocity, ground_distance (numbers, m and m/s),
#   held, touch, clip_finished, jump_valid, jump_landed, ragdoll_settled, facing_up,
#   facing_down (bools), time_in_state (s, kept by the machine); the world's
#   object_distance, object_bearing, object_height, object_size (m, deg), object_kind
#   (0 none, 1 snowball, 2 prop), holding, box_contact (runtime/world/pp_world.h).
# Quote a condition when it starts with '!' (YAML would read it as a tag).
version: 1
name: puppet
description: Walk/run/crouch through the blend space, jump, ragdoll, get up.
initial: locomotion
default: ragdoll
blend: inertialize       # transitions carry the old motion on (crossfade: freeze and fade)

constants:
  flick_speed: 1.2        # m/s upward stick speed that makes a grounded puppet jump
  lift_tolerance: 0.08    # m the feet may leave the ground before the puppet goes limp
  yank_speed: 6.0         # m/s of ground speed no animation can follow
  small_object: 0.25      # m: props up to this radius are picked up
  small_snowball: 0.12    # m: snowballs up to this radius too (bigger ones are rolled)
  pick_distance: 0.5      # m from the root to the object's surface
  crouch_height: 0.9      # m: the stick below this (lowered from 1.2) asks to pick up
  still_speed: 0.3        # m/s: slower than this counts as standing by the object
  reach_height: 1.0       # m: grab points higher than this are out of the crouched puppet's reach
  pick_turn_time: 0.45    # s: pick_up's turn to the object (turn_time 0.4) is not cut short
  roll_distance: 0.35     # m from the root to a snowball's surface to start pushing it
  roll_bearing: 40        # deg: the snowball within this of the facing
  push_speed: 0.05        # m/s: walking at least this fast into it pushes it
  stand_height: 1.0       # m: the stick above this again ends the push

states:
  locomotion:
    description: Speed-true walk, run and crouch through the blend space (paper 3.3).
    logic: locomotion
    params:
      blendspace: locomotion
      turn_rate: 10           # rad/s towards the direction of motion
      facing_min_speed: 0.1   # below this the facing is kept
      stride_match: 1.5       # within a stance, warp the play rate (x 1/1.5 .. 1.5) so the planted foot keeps pace with the root
      foot_ik: true           # lock planted feet where they landed (two-bone IK), let go at toe-off

  jump:
    description: Anticipation squat, take-off, mid-jump following the parabola apex, landing crouch.
    logic: jump
    params:
      clip: mid_jump
      landing_clip: idle_crouched
      anticipation: 0.1       # s of squat between the flick and the take-off
      landing_time: 0.15      # s of landing crouch
      return_time: 0.2        # s to blend back onto the stick after take-off
      max_turn_deg: 45
      turn_min_speed: 0.3
      stop_speed: 0.15
      stop_time: 0.25
      hysteresis: 0.03

  ragdoll:
    description: Physically simulated; hangs from the stick while held (the default state).
    logic: ragdoll
    params:
      settle_speed: 0.1
      settle_time: 0.5
      hang_from_grab: true

  get_up:
    description: Blend from the ragdoll's pose into the get-up clip.
    logic: get_up
    params:
      face_up_clip: get_up
      face_down_clip: get_up
      blend_in: 0.3

  pick_up:
    description: Crouch, turn to the nearest small object, reach it with arm IK and grasp it (paper 3.2).
    logic: pick_up
    params:
      clip: idle_crouched     # the pose under the reach
      reach_time: 0.6         # s from the animated hand to the grab point
      turn_time: 0.4          # s to turn to the object and step to it
      reach_forward: 0.3      # m from the shoulder to the grab point
      max_bend_deg: 85
      max_drop: 0.3
      grasp_tolerance: 0.01

  carry:
    description: Walk, run and crouch with the object in the hand; let go and it is put down (or thrown).
    logic: carry
    params:
      blendspace: locomotion
      turn_rate: 10
      facing_min_speed: 0.1
      stride_match: 1.5
      foot_ik: true
      throw_speed: 1.5        # m/s of the hand at the release above which the object flies

  roll:
    description: The crouched walk pushing a snowball, both hands on it by IK; it rolls and grows (paper 4).
    logic: roll
    params:
      blendspace: locomotion
      turn_rate: 3            # rad/s: a ball turns slowly
      facing_min_speed: 0.1
      stride_match: 1.5
      foot_ik: true
      hand_time: 0.3          # s to bring the hands onto the ball

transitions:
  # Anything, yanked faster than an animation can follow, goes limp.
  - from: any
    to: ragdoll
    when: held && stick_speed > yank_speed
    priority: 0
    crossfade: 0

  - from: locomotion
    to: jump
    when: held && vertical_velocity > flick_speed && ground_distance <= lift_tolerance
    priority: 10
    crossfade: 0.1

  # Held in the air with no jump momentum: nothing fits but the ragdoll (paper 3.2).
  - from: [locomotion, get_up, carry, pick_up, roll]
    to: ragdoll
    when: held && ground_distance > lift_tolerance
    priority: 20
    crossfade: 0

  - from: jump
    to: ragdoll
    when: "!jump_valid"
    priority: 0
    crossfade: 0

  - from: jump
    to: locomotion
    when: jump_landed
    priority: 10
    crossfade: 0.15

  - from: ragdoll
    to: get_up
    when: "!held && ragdoll_settled && (facing_up || facing_down)"
    priority: 10
    crossfade: 0.3

  - from: get_up
    to: locomotion
    when: clip_finished
    priority: 10
    crossfade: 0.2

  # The world (issue 14): brought next to a small object and lowered, the puppet picks it up.
  - from: locomotion
    to: pick_up
    when: held && !holding && (object_kind == 2 && object_size <= small_object || object_kind == 1 && object_size <= small_snowball) && object_distance < pick_distance && object_height < reach_height && stick_speed < still_speed && stick_height < crouch_height
    priority: 30
    crossfade: 0.2

  - from: pick_up
    to: carry
    when: holding
    priority: 10
    crossfade: 0.3

  # gave up (let go, or no grasp in 2 s), never inside the turn to the object: stopping it
  # halfway would stop the body's swing in one frame
  - from: pick_up
    to: locomotion
    when: "!holding && time_in_state > pick_turn_time && (!held || time_in_state > 2)"
    priority: 20
    crossfade: 0.3

  - from: carry
    to: locomotion
    when: "!held"
    priority: 10
    crossfade: 0.3

  - from: locomotion
    to: roll
    when: held && !holding && object_kind == 1 && object_distance < roll_distance && abs(object_bearing) < roll_bearing && stick_height < crouch_height && stick_speed >= push_speed
    priority: 25
    crossfade: 0.3

  - from: roll
    to: locomotion
    when: "!held || stick_height > stand_height"
    priority: 10
    crossfade: 0.3
