#!/usr/bin/env bash
# Two hosts on one machine: two network namespaces joined by a veth pair, multicast off,
# shared memory off, unicast discovery peers from the deployment file. Each namespace runs
# `harc launch FILE --host X`; a talker on host a must reach a listener on host b, and
# `harc topic list` inside b must list a's publisher.
#   two_host_test.sh PATH/TO/harc [unicast|server]
# server: host a also runs the discovery server; b finds a through it alone.
# Exit 77 (ctest: skipped) with a reason where network namespaces cannot be created.
set -u
HARC=$(readlink -f "$1")
mode=${2:-unicast}
case "$mode" in
  unicast) discovery="{mode: unicast, shared_memory: false, lease_duration_s: 6, announcement_period_s: 1}" ;;
  server) discovery="{mode: server, host: a, port: 11811, shared_memory: false, lease_duration_s: 6, announcement_period_s: 1}" ;;
  *) echo "usage: $0 HARC [unicast|server]"; exit 2 ;;
esac
id=$(( $$ % 200 + 20 ))
ns_a=harc_a_$$; ns_b=harc_b_$$
veth_a=hva$$; veth_b=hvb$$
addr_a=10.231.$id.1; addr_b=10.231.$id.2
domain=$(( 100 + $$ % 100 ))
. "$(dirname "$0")/lib.sh"
start_work two_host
stop_grace_s=1
fail_tail=30
require_netns "$ns_a"
add_netns "$ns_b"
veth_pair "$ns_a" "$veth_a" "$addr_a" "$ns_b" "$veth_b" "$addr_b"

cat > "$work/two_host.yaml" <<YAML
name: netns_two_host
domain_id: $domain
discovery: $discovery
hosts:
  a: {address: $addr_a, role: compute}
  b: {address: $addr_b, role: bridge}
processes:
  - name: talker
    host: a
    components: [demo_talker]
    args: [-p, "demo_talker.rate_hz:=5"]
  - name: listener
    host: b
    components: [demo_listener]
YAML

ip netns exec "$ns_a" "$HARC" launch "$work/two_host.yaml" --host a --runtime-dir "$work/a" >"$work/a.log" 2>&1 &
pids+=($!)
ip netns exec "$ns_b" "$HARC" launch "$work/two_host.yaml" --host b --runtime-dir "$work/b" >"$work/b.log" 2>&1 &
pids+=($!)

for _ in $(seq 1 200); do
  grep -q "\[listener\].*I heard" "$work/b.log" && break
  sleep 0.1
done
grep -q "\[listener\].*I heard" "$work/b.log" || fail "no data crossed from host a to host b within 20 s"
echo "data crossed: $(grep -m1 '\[listener\].*I heard' "$work/b.log")"

profile_b="$work/b/netns_two_host-b.xml"
[ -f "$profile_b" ] || fail "launcher on b wrote no profile"
grep -q "<address>$addr_a</address>" "$profile_b" || fail "b's profile does not point at a (peer or server)"
grep -qi "multicast" "$profile_b" && fail "b's profile mentions multicast"
list=$(ip netns exec "$ns_b" env HARC_DDS_PROFILE="$profile_b" HARC_DOMAIN_ID=$domain "$HARC" topic list -v --wait 4 2>&1)
echo "harc topic list -v in b:"; echo "$list"
echo "$list" | grep -q "^/chatter \[std_msgs/msg/String\] 1 publisher" || fail "topic list in b does not show a's publisher on /chatter"
info=$(ip netns exec "$ns_b" env HARC_DDS_PROFILE="$profile_b" HARC_DOMAIN_ID=$domain "$HARC" topic info /chatter --wait 4 2>&1)
echo "$info" | grep -q "process: talker" || fail "topic info in b does not name a's talker process: $info"
echo "two-host test ($mode discovery): OK"
