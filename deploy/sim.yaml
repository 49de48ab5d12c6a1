# The simulated robot stack on one machine — the README's main job:
#   build/bin/harc launch deploy/sim.yaml --all
# Every component and simulator that exists, mirroring the robot's split into processes:
# the BeagleBone's CAN bridge and the walker's CAN simulator, the UR bridge and the UR
# controller simulator, the human side (skeleton player and forecaster) and the semantic priors.
# The bridges and simulators carry small samples only: their processes run with a 1 MiB
# shared-memory segment instead of 8 MiB (7 MB less resident memory, docs/architecture.md).
# Look at it from another terminal: `build/bin/harc node list`, `build/bin/harc topic list -v`,
# `build/bin/harc topic hz /ur/joint_states`, `build/bin/harc topic echo /walker/wheels/state`.
name: sim
domain_id: 0
discovery:
  mode: multicast
hosts:
  local: {address: 127.0.0.1, role: development}
processes:
  # The walker: simulated CiA 402 drives and encoders on the user-space CAN bus, and the
  # bridge that the BeagleBone runs on the robot.
  - name: walker_sim
    host: local
    env: {HARC_SHM_SEGMENT_KIB: "1024"}
    components: [walker_can_sim]
    parameters: [params/walker_sim.yaml]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  - name: can
    host: local
    env: {HARC_SHM_SEGMENT_KIB: "1024"}
    components: [can_bridge]
    depends_on: [walker_sim]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  # The walker's NUC side (issue 13): the behavioural-map arbitration guiding the simulated
  # user around the department floor, a loop of goals (params/walker_sim.yaml). The drives
  # stay off until `harc service call /can_bridge/enable`; `harc topic echo /walker/arbitration`.
  - name: walker
    host: local
    components: [walker_arbitration, walker_goal_sequencer]
    parameters: [params/walker_sim.yaml]
    depends_on: [can]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  # The arm: a UR5e controller simulator speaking RTDE, primary/secondary and External Control.
  - name: ur_sim
    host: local
    env: {HARC_SHM_SEGMENT_KIB: "1024"}
    components: [ur_sim]
    parameters: [params/sim_planner.yaml]  # the arm starts at the cell's home (issue 15)
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  - name: ur
    host: local
    env: {HARC_SHM_SEGMENT_KIB: "1024"}
    components: [ur_bridge]
    depends_on: [ur_sim]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  # The person across the table: a synthetic operator and the 2 s forecaster.
  - name: human
    host: local
    components: [skeleton_player, skeleton_forecaster]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  # The arm's planner (issue 15): the cell's pick-and-place loop beside the operator, through
  # the UR bridge; `harc topic echo /planner/status` shows its mode and plan time.
  - name: planner
    host: local
    components: [manipulator_planner]
    parameters: [params/sim_planner.yaml]
    depends_on: [ur, human]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  # The semantic priors (issue 14): the shipped campus map (components/semantic_prior/maps/
  # campus_demo.yaml, the publisher's default) latched on /semantic/map, and the semapp2
  # server answering it on /semantic/priors (latched) and /semantic_prior/predict.
  # `harc topic echo /semantic/priors -n 1 --max-elements 4`. The campus is not the department
  # floor: its map is in frame "campus", which the walker refuses (it wants "map").
  - name: semantic
    host: local
    components: [semantic_map_publisher, semantic_prior]
    parameters: [params/sim_semantic.yaml]
  # The live view (issue 17): Foxglove or Lichtblick on ws://localhost:8765 (the bridge listens
  # on 127.0.0.1 only), with the layout deploy/foxglove/harc_sim_layout.json.
  - name: foxglove
    host: local
    components: [foxglove_bridge]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
