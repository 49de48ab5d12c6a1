# The FriWalk in simulation, split as on the robot (issue 13): the BeagleBone runs the CAN
# bridge next to the (simulated) drives, the NUC runs the arbitration and a loop of goals.
#   build/bin/harc launch deploy/walker_sim.yaml --all        (both hosts on this machine)
#   build/bin/harc launch deploy/walker_sim.yaml --host bbb   (on the BeagleBone)
#   build/bin/harc launch deploy/walker_sim.yaml --host nuc   (on the NUC)
# The drives stay off until asked: `build/bin/harc service call /can_bridge/enable`. Watch
# it with `build/bin/harc topic echo /walker/arbitration` and `... /walker/sim/world`.
name: walker_sim
domain_id: 21
discovery:
  mode: unicast
hosts:
  nuc: {address: 192.168.50.10, role: compute}
  bbb: {address: 192.168.50.20, role: bridge}
processes:
  # BeagleBone side: the walker and its simulated user on the user-space CAN bus, and the bridge.
  - name: walker_sim
    host: bbb
    env: {HARC_SHM_SEGMENT_KIB: "1024"}
    components: [walker_can_sim]
    parameters: [params/walker_sim.yaml]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  - name: can
    host: bbb
    env: {HARC_SHM_SEGMENT_KIB: "1024"}
    components: [can_bridge]
    parameters: [params/walker_sim.yaml]
    depends_on: [walker_sim]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
  # NUC side: the behavioural-map arbitration and the goals it guides the user to.
  - name: walker
    host: nuc
    components: [walker_arbitration, walker_goal_sequencer]
    parameters: [params/walker_sim.yaml]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 4000}
