# The held-out suites of `rlnav reproduce generalization` (docs/results/generalization.md): every
# policy of experiments/sweeps/generalization.yaml and each planner, greedy, on each suite. None of
# these worlds is in any training run: BARN and the shipped held-out worlds are never trained on, and
# generated evaluation seeds stay below 2^63, where training's never are (docs/worlds.md).
planners: [dwa, pure_pursuit]
# BARN's files as published, read at run time (--barn DIR overrides; relative to this file).
barn: ../../../shared/testdata/barn
suites:
  barn_ros_jackal_test_50:
    what: BARN, the ros_jackal generalization split's 50 test worlds, BARN's start and goal; the Burger
    barn: {split: ros_jackal_test_50}
    episodes: 10
  barn_challenge_50:
    what: BARN, the challenge's local list of 50 worlds (0, 6, ..., 294); the Burger
    barn: {split: challenge_50}
    episodes: 10
  # At BARN's intended difficulty: our Waffle (0.28 x 0.31 m) is about as wide as the Jackal (0.33 m)
  # relative to BARN's 0.15 m cells; the policies were trained with the Burger.
  barn_ros_jackal_test_50_waffle:
    what: the same 50 worlds with our Waffle model
    barn: {split: ros_jackal_test_50, robot: ../../robots/turtlebot3_waffle/turtlebot3_waffle.urdf}
    episodes: 10
  barn_challenge_50_waffle:
    what: the challenge's 50 worlds with our Waffle model
    barn: {split: challenge_50, robot: ../../robots/turtlebot3_waffle/turtlebot3_waffle.urdf}
    episodes: 10
  paper30:
    what: the paper's world, its start and goal, the moving obstacle
    worlds: [../../worlds/paper30.yaml]
    episodes: 100
  heldout_rooms:
    what: the shipped held-out rooms world, its start and goal
    worlds: [../../worlds/heldout_rooms.yaml]
    episodes: 100
  heldout_rooms_pairs:
    what: the same world, random start/goal pairs
    worlds: [../../worlds/heldout_rooms.yaml]
    random_pairs: true
    episodes: 100
  heldout_zigzag:
    what: the shipped held-out folded corridor, its start and goal
    worlds: [../../worlds/heldout_zigzag.yaml]
    episodes: 100
  heldout_zigzag_pairs:
    what: the same world, random start/goal pairs
    worlds: [../../worlds/heldout_zigzag.yaml]
    random_pairs: true
    episodes: 100
  generated:
    what: 100 generated 30 x 30 worlds per kind from evaluation seeds, their start and goal, one moving obstacle where the kind has them
    generate: {kinds: [cave, rooms, maze, pillars, corridor], seed: 5000000, count: 100, params: {moving: 1}}
    episodes: 1
# Published success on BARN (../shared/testdata/barn/README.md), for a Clearpath Jackal (0.42 x 0.33 m,
# up to 2 m/s, a 270-degree lidar, no prior map): not our robot, speed or harness.
anchors:
  - {method: "end-to-end TD3 (ros_jackal), trained on 5 BARN worlds, 4 M steps", on: "held-out BARN worlds", success: 0.43}
  - {method: "end-to-end TD3 (ros_jackal), trained on 250 BARN worlds, 4 M steps", on: "the ros_jackal split's 50 test worlds", success: 0.74}
  - {method: "DWA (move_base, the challenge repository's committed log)", on: "BARN", success: 0.85}
  - {method: "Nav2 MPPI", on: "BARN (about)", success: 0.76}
  - {method: "Follow-the-Gap", on: "all 300 worlds", success: 0.79}
  - {method: "LiCS, the 2024 winner (imitation of an optimizing expert plus a safety check)", on: "the challenge's local list", success: 0.978}
