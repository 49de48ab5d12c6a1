# Two-host example of the launch mechanics with the demo pair. The robots' own deployments
# are deploy/friwalk.yaml and deploy/ur5e_cell.yaml (docs/deploy.md); this file stays as the
# smallest two-host example.
# The FriWalk split (DESIGN.md "Hosts"). The NUC runs the heavy
# components, the BeagleBone Black runs the CAN bridge next to the motors.
#   harc launch deploy/two_host.yaml --host nuc     (on the NUC)
#   harc launch deploy/two_host.yaml --host bbb     (on the BeagleBone)
#   harc launch deploy/two_host.yaml --all          (everything on one machine, development)
#   harc launch deploy/two_host.yaml --dry-run      (what would start where, and the DDS profile)
# Without --host, harc launch picks the host whose address belongs to this machine.
# Components named here that are not built yet make `harc run` exit with status 2 naming
# the closest registered ones; the demo talker/listener stand in until they land.
name: two_host
domain_id: 17
discovery:
  # unicast: no multicast at all; every host's address is an initial peer (lab networks and
  # Wi-Fi often drop multicast). multicast | unicast | server
  mode: unicast
  lease_duration_s: 10
  announcement_period_s: 2
hosts:
  nuc: {address: 192.168.50.10, role: compute}
  bbb: {address: 192.168.50.20, role: bridge}
processes:
  - name: can
    host: bbb
    components: [demo_talker]          # later: can_bridge
    parameters: [params/two_host.yaml]
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
  - name: walker
    host: nuc
    components: [demo_listener]        # later: walker_arbitration, semantic_prior
    parameters: [params/two_host.yaml]
    env: {HARC_LOG_LEVEL: info}
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
    depends_on: [can]
