# The FriWalk as deployed (issue 16): the NUC runs the arbitration (and the semantic priors,
# once the building has a semantic map), the BeagleBone Black runs the CAN bridge.
#   harc launch deploy/friwalk.yaml --host nuc   /   --host bbb    (one terminal per machine)
#   harc launch deploy/friwalk.yaml --dry-run                      (what starts where)
#   harc security policy deploy/friwalk.yaml                       (permissions per enclave)
# Secured: every process runs in its enclave of the keystore below; make it once with
#   harc security create-keystore deploy/keystore && harc security policy deploy/friwalk.yaml
# and copy KS/enclaves/friwalk/bbb to the BeagleBone (an enclave directory is complete).
# Remove the `security:` line to run unsecured on a bench.
name: friwalk
domain_id: 21
security: {keystore: keystore}
discovery:
  # Fast DDS profile choice (tools/launch/dds_profile.hpp writes the XML):
  #  - multicast: a wired LAN that passes multicast; nothing to configure.
  #  - unicast (chosen): the NUC and the BeagleBone share a point-to-point Ethernet link and
  #    the NUC's Wi-Fi drops multicast; each host's address below is an initial peer.
  #  - server: a discovery server on the NUC, for a larger network (host: nuc, port: 11811);
  #    with security on, the server must run secured too (not yet done by harc launch).
  mode: unicast
  lease_duration_s: 4          # a vanished peer is dropped after 4 s
  announcement_period_s: 1
hosts:
  nuc: {address: 192.168.50.10, role: compute}
  bbb: {address: 192.168.50.20, role: bridge}
processes:
  # BeagleBone (bridge profile: runtime + bridges, 512 MB): SocketCAN on DCAN1, the drives'
  # device file, a 1 MiB shared-memory segment (small samples only), every thread SCHED_FIFO
  # 50 (`harc run --realtime`: the command path's p99 is scheduling delay under load,
  # docs/benchmarks.md "Real-time scheduling"; the agent runs as root or with LimitRTPRIO).
  - name: can
    host: bbb
    enclave: /friwalk/bbb
    env: {HARC_SHM_SEGMENT_KIB: "1024", HARC_REALTIME_PRIORITY: "50"}
    components: [can_bridge]
    parameters: [params/friwalk.yaml]
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
  # NUC: shared control of the walker.
  - name: walker
    host: nuc
    enclave: /friwalk/nuc
    components: [walker_arbitration]
    parameters: [params/friwalk.yaml]
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
  # The semantic priors need a semantic map of the building the walker drives in, in the
  # walker's frame (semantic_map_publisher.map_file, frame_id: map); the shipped one is a
  # campus, which walker_arbitration would refuse anyway. With such a map, uncomment:
  # - name: semantic
  #   host: nuc
  #   enclave: /friwalk/nuc
  #   components: [semantic_map_publisher, semantic_prior]
  #   parameters: [params/friwalk.yaml]
  #   respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
