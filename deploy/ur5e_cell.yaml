# The UR5e cell as deployed (issue 16): one NUC beside the arm's controller runs the
# skeleton forecaster, the planner and the UR bridge; the controller (192.168.50.30, set in
# params/ur5e_cell.yaml as ur_bridge.robot_host) is reached over TCP and runs no harc.
#   harc launch deploy/ur5e_cell.yaml             (on the NUC: its address is local)
#   harc security policy deploy/ur5e_cell.yaml    (permissions per enclave)
name: ur5e_cell
domain_id: 22
security: {keystore: keystore}
discovery:
  # Fast DDS profile choice:
  #  - multicast (chosen): every process is on the NUC; shared memory carries the samples
  #    and SPDP stays on the NUC's own network.
  #  - unicast: for a second machine (an operator laptop running `harc topic`), list it as a
  #    host so that it becomes an initial peer.
  #  - server: mode: server, host: nuc, port: 11811 for larger cells.
  mode: multicast
hosts:
  nuc: {address: 192.168.50.11, role: compute}
processes:
  # The 500 Hz servo path: every thread SCHED_FIFO 50 (`harc run --realtime`).
  - name: ur
    host: nuc
    enclave: /ur5e_cell/bridge
    env: {HARC_SHM_SEGMENT_KIB: "1024", HARC_REALTIME_PRIORITY: "50"}
    components: [ur_bridge]
    parameters: [params/ur5e_cell.yaml]
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
  - name: human
    host: nuc
    enclave: /ur5e_cell/nuc
    # The camera driver publishing /human/skeleton is the cell's own (not harc); the
    # forecaster subscribes it.
    components: [skeleton_forecaster]
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
  - name: planner
    host: nuc
    enclave: /ur5e_cell/nuc
    components: [manipulator_planner]
    parameters: [params/ur5e_cell.yaml]
    depends_on: [ur, human]
    respawn: {policy: on_failure, max_restarts: 5, backoff_ms: 500, backoff_max_ms: 8000}
