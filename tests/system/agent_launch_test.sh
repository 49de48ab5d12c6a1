#!/usr/bin/env bash
# One-command launch through host agents, network namespaces as hosts (issue 16 item 1):
# a launcher namespace and two hosts (nuc, bbb) on a bridge of their own. `harc agent`
# runs in each host; `harc launch FILE` in the launcher namespace hands the FriWalk split
# (bbb: walker_can_sim + can_bridge, nuc: walker_arbitration) to them, prints their merged
# output, and the time from the command to the NUC's first wheel state from the bridge
# (every component active, DDS across the hosts) is measured. Then: --status from another
# terminal, --stop from another terminal, Ctrl-C, a refused deployment (unknown component:
# nothing left running anywhere), a host without an agent.
#   agent_launch_test.sh HARC        (run from the source tree: parameter paths)
set -u
HARC=$(readlink -f "$1")
id=$(( $$ % 200 + 20 ))
ns_l=harc_l_$$; ns_n=harc_n_$$; ns_b=harc_b_$$; ns_s=harc_s_$$
addr_l=10.232.$id.1; addr_n=10.232.$id.10; addr_b=10.232.$id.20
domain=$(( 60 + $$ % 100 ))
work=$(mktemp -d /tmp/harc_agents.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  for ns in "$ns_l" "$ns_n" "$ns_b" "$ns_s"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
  done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; tail -30 "$f"; done; exit 1; }

if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
  echo "SKIP: network namespaces need root and iproute2 (ip netns)"; exit 77
fi
if ! ip netns add "$ns_s" 2>"$work/netns.err"; then
  echo "SKIP: ip netns is not permitted here: $(cat "$work/netns.err")"; exit 77
fi
ip -n "$ns_s" link add br0 type bridge mcast_snooping 0 || fail "bridge"
ip -n "$ns_s" link set br0 up
for x in l n b; do
  ns=ns_$x; addr=addr_$x
  ip netns add "${!ns}" || fail "netns ${!ns}"
  ip link add "h$x$$" type veth peer name "s$x$$" || fail "veth $x"
  ip link set "h$x$$" netns "${!ns}" && ip link set "s$x$$" netns "$ns_s" || fail "move veth $x"
  ip -n "$ns_s" link set "s$x$$" master br0 up
  ip -n "${!ns}" addr add "${!addr}/24" dev "h$x$$"
  ip -n "${!ns}" link set "h$x$$" up && ip -n "${!ns}" link set lo up
  # The agents and the launcher find each other by SPDP multicast on this LAN.
  ip -n "${!ns}" route add 224.0.0.0/4 dev "h$x$$"
done
export HARC_DOMAIN_ID=$domain

bus=udp-bus:127.0.0.1:$(( 10000 + ($$ % 500) * 8 ))/8
cat > "$work/friwalk.yaml" <<YAML
name: netns_friwalk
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
    depends_on: [walker_sim]
  - name: walker
    host: nuc
    components: [walker_arbitration]
    parameters: [$PWD/deploy/params/walker_sim.yaml]
YAML

ip netns exec "$ns_n" "$HARC" agent --host nuc --runtime-dir "$work/rt_n" >"$work/agent_nuc.log" 2>&1 &
pids+=($!)
ip netns exec "$ns_b" "$HARC" agent --host bbb --runtime-dir "$work/rt_b" >"$work/agent_bbb.log" 2>&1 &
agent_b=$!
pids+=($agent_b)
sleep 2  # the agents are up before the launch is timed (as systemd units would be)

t0=$(date +%s%N)
ip netns exec "$ns_l" "$HARC" launch "$work/friwalk.yaml" >"$work/launch.log" 2>&1 &
launcher=$!
pids+=($launcher)
active=""
for _ in $(seq 1 300); do
  if grep -q "\[walker@nuc\].*first wheel state from the bridge" "$work/launch.log"; then
    active=$(( ($(date +%s%N) - t0) / 1000000 )); break
  fi
  sleep 0.02
done
[ -n "$active" ] || fail "the NUC never reported a wheel state from the bridge within 6 s"
echo "launch to all components active (first wheel state on the NUC): $active ms"
grep -q "\[can@bbb\]" "$work/launch.log" || fail "no prefixed output of can@bbb"
grep -q "every host accepted" "$work/launch.log" || fail "launcher did not report acceptance"
echo "$(grep -m1 'every host accepted' "$work/launch.log")"

status=$(ip netns exec "$ns_l" "$HARC" launch "$work/friwalk.yaml" --status 2>&1) || fail "--status: $status"
echo "--status from another terminal:"; echo "$status"
echo "$status" | grep -q "^bbb: agent pid [0-9]*, running netns_friwalk@" || fail "--status does not show bbb running"
echo "$status" | grep -q "can" || fail "--status lists no process of bbb"

# --stop from another terminal ends the launch everywhere; the launcher exits.
stop=$(ip netns exec "$ns_l" "$HARC" launch "$work/friwalk.yaml" --stop 2>&1) || fail "--stop: $stop"
for _ in $(seq 1 100); do kill -0 $launcher 2>/dev/null || break; sleep 0.1; done
kill -0 $launcher 2>/dev/null && fail "the launcher still runs after --stop"
wait $launcher; echo "--stop: launcher exited with $?"
[ "$(ip netns pids "$ns_b" | wc -l)" -eq 1 ] || fail "processes left on bbb after --stop: $(ip netns pids "$ns_b")"
[ "$(ip netns pids "$ns_n" | wc -l)" -eq 1 ] || fail "processes left on nuc after --stop"

# Ctrl-C of the launcher stops them everywhere: the launcher exits within 1 s, and every
# process but the agents is gone within 1.5 s (the SIGINT standard: each process within 1 s
# of its own SIGINT, which comes through the agent; `harc run` bounds its orderly stop).
ip netns exec "$ns_l" "$HARC" launch "$work/friwalk.yaml" >"$work/launch2.log" 2>&1 &
launcher=$!
pids+=($launcher)
for _ in $(seq 1 200); do grep -q "\[can@bbb\]" "$work/launch2.log" && break; sleep 0.05; done
grep -q "\[can@bbb\]" "$work/launch2.log" || fail "second launch did not start"
kill -INT $launcher
t_int=$(date +%s%N)
wait $launcher; rc=$?
ms=$(( ($(date +%s%N) - t_int) / 1000000 ))
left_b=$(( $(ip netns pids "$ns_b" | wc -l) - 1 )); left_n=$(( $(ip netns pids "$ns_n" | wc -l) - 1 ))
echo "Ctrl-C: launcher exited with $rc after $ms ms; processes left then: bbb $left_b, nuc $left_n"
[ $left_b -eq 0 ] || ps -o pid=,args= -p "$(ip netns pids "$ns_b" | paste -sd,)"
[ $ms -le 1000 ] || fail "Ctrl-C: the launcher took $ms ms (> 1000 ms)"
# Exit 1: a host had not reported "ended" within the launcher's 0.8 s (its processes must
# still be gone within 1.5 s).
[ $rc -eq 0 ] || [ $rc -eq 1 ] || fail "Ctrl-C: launcher exited with $rc"
while [ $(( ($(date +%s%N) - t_int) / 1000000 )) -lt 1500 ]; do
  [ "$(ip netns pids "$ns_b" | wc -l)" -eq 1 ] && [ "$(ip netns pids "$ns_n" | wc -l)" -eq 1 ] && break
  sleep 0.02
done
all_ms=$(( ($(date +%s%N) - t_int) / 1000000 ))
[ "$(ip netns pids "$ns_b" | wc -l)" -eq 1 ] || fail "processes left on bbb $all_ms ms after Ctrl-C: $(ps -o pid=,args= -p "$(ip netns pids "$ns_b" | paste -sd,)")"
[ "$(ip netns pids "$ns_n" | wc -l)" -eq 1 ] || fail "processes left on nuc $all_ms ms after Ctrl-C"
echo "Ctrl-C: every process gone $all_ms ms after Ctrl-C"
grep "orderly stop took longer" "$work/launch2.log" "$work"/agent_*.log && echo "(a stop deadline cut a teardown short)"

# A host that lacks a component refuses; the other host is left with nothing running.
sed 's/components: \[can_bridge\]/components: [can_bridge, no_such_component]/' "$work/friwalk.yaml" > "$work/bad.yaml"
out=$(ip netns exec "$ns_l" "$HARC" launch "$work/bad.yaml" 2>&1); rc=$?
echo "refused: $(echo "$out" | tail -1)"
[ $rc -eq 2 ] || fail "refused deployment: rc $rc: $out"
echo "$out" | tail -1 | grep -q "host 'bbb' refused: process 'can': host 'bbb' has no component 'no_such_component'" ||
  fail "refusal line: $out"
sleep 1
[ "$(ip netns pids "$ns_n" | wc -l)" -eq 1 ] || fail "nuc left running after bbb refused"

# A host without an agent: one line, exit 2.
sed "s/  bbb: {address: $addr_b, role: bridge}/  bbb: {address: $addr_b, role: bridge}\n  spare: {address: 10.232.$id.30}/; s/    host: nuc/    host: spare/" \
  "$work/friwalk.yaml" > "$work/noagent.yaml"
out=$(ip netns exec "$ns_l" "$HARC" launch "$work/noagent.yaml" --wait 2 2>&1); rc=$?
echo "no agent: $out"
[ $rc -eq 2 ] && echo "$out" | grep -q "no agent for host 'spare'" || fail "missing agent: rc $rc: $out"

# kill -9 of the bbb agent mid-launch: its processes die with it (PR_SET_PDEATHSIG), the
# launcher says which agent it lost, stops nuc's processes and exits 1.
ip netns exec "$ns_l" "$HARC" launch "$work/friwalk.yaml" >"$work/launch3.log" 2>&1 &
launcher=$!
pids+=($launcher)
for _ in $(seq 1 200); do grep -q "\[walker@nuc\]" "$work/launch3.log" && grep -q "\[can@bbb\]" "$work/launch3.log" && break; sleep 0.05; done
grep -q "\[can@bbb\]" "$work/launch3.log" || fail "third launch did not start"
kill -KILL $agent_b
t_kill=$(date +%s%N)
for _ in $(seq 1 100); do kill -0 $launcher 2>/dev/null || break; sleep 0.05; done
kill -0 $launcher 2>/dev/null && fail "the launcher still runs 5 s after the bbb agent died"
wait $launcher; rc=$?
ms=$(( ($(date +%s%N) - t_kill) / 1000000 ))
lost=$(grep "agent of host" "$work/launch3.log")
left_b=$(ip netns pids "$ns_b" | wc -l); left_n=$(( $(ip netns pids "$ns_n" | wc -l) - 1 ))
echo "kill -9 of the bbb agent: launcher exited with $rc after $ms ms: $lost; processes left: bbb $left_b, nuc $left_n"
[ $rc -ne 0 ] || fail "the launcher exited 0 after losing an agent"
[ "$(echo "$lost" | wc -l)" -eq 1 ] && echo "$lost" | grep -q "agent of host bbb lost (no heartbeat for [0-9.]* s)" ||
  fail "no single 'agent of host bbb lost' line: $lost"
[ $left_b -eq 0 ] || fail "the dead agent's processes live on: $(ip netns pids "$ns_b" | xargs -r ps -o pid,args -p)"
[ $left_n -eq 0 ] || fail "processes left on nuc after the bbb agent was lost"
echo "agent launch test: OK"
