#!/usr/bin/env bash
# Faults the FriWalk meets (issue 16 item 4 b, c), network namespaces as hosts: the NUC
# (walker_arbitration + goal sequencer) and the BeagleBone (can_bridge + walker_can_sim)
# joined by a veth pair, UDP only. A separate "operator" (the goal sequencer with
# enable_drives) switches the drives on, then leaves. Then
#   (b) the link is cut while torque is commanded: the bridge's watchdog zeroes the torque,
#       and says after how long without a command (target 50 +- 10 ms); when the link
#       returns, the drives stay off (no enable, wheel state disabled) until the operator
#       enables them again;
#   (c) kill -9 of the NUC's process mid-run: the same watchdog figure; the launcher
#       respawns the process and the drives stay off.
#   fault_test.sh HARC      (run from the source tree: parameter paths)
set -u
HARC=$(readlink -f "$1")
id=$(( $$ % 200 + 20 ))
ns_n=harc_fn_$$; ns_b=harc_fb_$$
addr_n=10.233.$id.1; addr_b=10.233.$id.2
domain=$(( 30 + $$ % 100 ))
. "$(dirname "$0")/lib.sh"
start_work fault
stop_grace_s=1
fail_skip="I heard"
require_netns "$ns_n"
add_netns "$ns_b"
veth_pair "$ns_n" "fn$$" "$addr_n" "$ns_b" "fb$$" "$addr_b"

bus=udp-bus:127.0.0.1:$(( 14000 + ($$ % 500) * 8 ))/8
cat > "$work/fault.yaml" <<YAML
name: netns_fault
domain_id: $domain
discovery: {mode: unicast, shared_memory: false, lease_duration_s: 4, announcement_period_s: 1}
hosts:
  nuc: {address: $addr_n, role: compute}
  bbb: {address: $addr_b, role: bridge}
processes:
  - name: walker_sim
    host: bbb
    components: [walker_can_sim]
    parameters: [$PWD/deploy/params/walker_sim.yaml]
    args: [-p, "walker_can_sim.transport:=$bus"]
  - name: can
    host: bbb
    components: [can_bridge]
    args: [-p, "can_bridge.transport:=$bus"]
  - name: walker
    host: nuc
    components: [walker_arbitration, walker_goal_sequencer]
    parameters: [$PWD/deploy/params/walker_sim.yaml]
    args: [-p, "walker_goal_sequencer.enable_drives:=false"]
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 200}
YAML
ip netns exec "$ns_b" "$HARC" launch "$work/fault.yaml" --host bbb --runtime-dir "$work/rb" >"$work/bbb.log" 2>&1 &
pids+=($!)
ip netns exec "$ns_n" "$HARC" launch "$work/fault.yaml" --host nuc --runtime-dir "$work/rn" >"$work/nuc.log" 2>&1 &
pids+=($!)
operator() {  # the goal sequencer that switches the drives on, as an operator would
  ip netns exec "$ns_n" env HARC_DOMAIN_ID=$domain "$HARC" run walker_goal_sequencer:operator \
    --profile "$work/rn/netns_fault-nuc.xml" -p operator.enable_drives:=true \
    --process operator >>"$work/operator.log" 2>&1 &
  op=$!
}
wait_for() {  # PATTERN FILE SECONDS [COUNT]
  for _ in $(seq 1 $(( $3 * 20 ))); do
    [ "$(grep -c "$1" "$2")" -ge "${4:-1}" ] && return 0; sleep 0.05
  done
  return 1
}
watchdog_ms() {  # the N-th watchdog trip's figure
  grep "torque command watchdog (" "$work/bbb.log" | sed -n "${1}p" | sed 's/.*watchdog (\([0-9.]*\) ms.*/\1/'
}
in_range() { awk -v v="$1" 'BEGIN { exit !(v >= 40 && v <= 60) }'; }

wait_for "\[walker\].*first wheel state from the bridge" "$work/nuc.log" 30 || fail "the NUC never heard the bridge"
operator
wait_for "\[can\].*enable requested" "$work/bbb.log" 20 || fail "the operator never enabled the drives"
sleep 2
kill -INT $op; wait $op
grep -q "torque command watchdog" "$work/bbb.log" && fail "the watchdog tripped before any fault"

# (b) link cut while the NUC commands torque.
ip -n "$ns_n" link set "fn$$" down
wait_for "torque command watchdog (" "$work/bbb.log" 5 || fail "no watchdog trip after the link cut"
cut_ms=$(watchdog_ms 1)
echo "link cut: bridge zeroed the torque after $cut_ms ms without a command"
in_range "$cut_ms" || fail "link cut: $cut_ms ms outside 50 +- 10 ms"
enables=$(grep -c "\[can\].*enable requested" "$work/bbb.log")
ip -n "$ns_n" link set "fn$$" up
sleep 5
[ "$(grep -c "\[can\].*enable requested" "$work/bbb.log")" -eq "$enables" ] || fail "drives re-enabled without a request"
state=$(ip netns exec "$ns_b" env HARC_DDS_PROFILE="$work/rb/netns_fault-bbb.xml" HARC_DOMAIN_ID=$domain \
  "$HARC" topic echo /walker/wheels/state --field enabled -n 1 --wait 4 2>&1 | head -1)
[ "$state" = "false" ] || fail "after the link returned the wheel state says enabled: '$state'"
echo "link back: drives still disabled (wheel state enabled: $state), no enable without a request"

# (c) kill -9 of the NUC's process while it commands torque.
operator
wait_for "\[can\].*enable requested" "$work/bbb.log" 20 $(( enables + 1 )) || fail "the operator could not re-enable"
sleep 2
kill -INT $op; wait $op
walker=$(pgrep -f -- "--process walker --profile $work/rn" | head -1)
[ -n "$walker" ] || fail "no walker process found"
kill -KILL "$walker"
wait_for "torque command watchdog (" "$work/bbb.log" 5 2 || fail "no watchdog trip after kill -9"
kill_ms=$(watchdog_ms 2)
echo "kill -9: bridge zeroed the torque after $kill_ms ms without a command"
in_range "$kill_ms" || fail "kill -9: $kill_ms ms outside 50 +- 10 ms"
wait_for "\[launch\] walker.*restart 1" "$work/nuc.log" 5 || fail "the launcher did not respawn the walker"
wait_for "\[walker\].*first wheel state from the bridge" "$work/nuc.log" 30 2 || fail "the respawned walker never heard the bridge"
enables2=$(grep -c "\[can\].*enable requested" "$work/bbb.log")
sleep 2
[ "$(grep -c "\[can\].*enable requested" "$work/bbb.log")" -eq "$enables2" ] || fail "enabled after the respawn without a request"
state=$(ip netns exec "$ns_b" env HARC_DDS_PROFILE="$work/rb/netns_fault-bbb.xml" HARC_DOMAIN_ID=$domain \
  "$HARC" topic echo /walker/wheels/state --field enabled -n 1 --wait 4 2>&1 | head -1)
[ "$state" = "false" ] || fail "after the respawn the wheel state says enabled: '$state'"
echo "respawned walker: drives still disabled"
echo "fault test: OK (link cut $cut_ms ms, kill -9 $kill_ms ms)"
