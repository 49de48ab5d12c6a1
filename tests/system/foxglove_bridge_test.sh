#!/usr/bin/env bash
# foxglove_bridge end to end with Foxglove's own client (foxglove_client_test.mjs): the demo
# talker at 100 Hz, the walker's CAN simulator and bridge (a std_srvs/Trigger service and a
# dynamic parameter), a 256 KiB topic at 10 Hz, and the bridge; then the bridge's counters
# must show the stalled client's drops, and it must stop within 1 s of SIGINT.
#   foxglove_bridge_test.sh PATH/TO/harc PATH/TO/foxglove_client_test.mjs
# Needs FOXGLOVE_NODE_MODULES (npm_setup.sh).
set -u
HARC=$(readlink -f "$1"); CHECK=$2
export HARC_DOMAIN_ID=$(( 100 + $$ % 30 ))
export FOXGLOVE_HARC=$HARC
. "$(dirname "$0")/lib.sh"
start_work foxglove
fail() { echo "FAIL $*"; dump_logs 20; exit 1; }

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
# From the repository root: the bridge's default device file is deploy/walker/walker_can.yaml.
(cd "$(dirname "$0")/../.." &&
  exec "$HARC" run demo_talker walker_can_sim can_bridge --process robot -p demo_talker.rate_hz:=100) \
  >"$work/robot.log" 2>&1 &
pids+=($!)
python3 -c 'print("{seq: 1, sent_ns: 0, data: [" + ", ".join(["7"] * 262144) + "]}")' >"$work/blob.yaml"
"$HARC" topic pub /blob harc_msgs/msg/BenchPayload --file "$work/blob.yaml" --rate 10 \
  >"$work/blob.log" 2>&1 &
pids+=($!)
# A small send queue so that the stalled client's drops start within seconds.
"$HARC" run foxglove_bridge --process foxglove -p foxglove_bridge.port:=$port \
  -p 'foxglove_bridge.client_topic_whitelist:=["/foxglove_test/.*"]' \
  -p foxglove_bridge.send_buffer_limit:=1048576 -p foxglove_bridge.max_queued_messages:=100 \
  >"$work/bridge.log" 2>&1 &
bridge=$!
for _ in $(seq 100); do grep -q "Foxglove WebSocket server on" "$work/bridge.log" && break; sleep 0.1; done
grep -q "Foxglove WebSocket server on" "$work/bridge.log" || fail "the bridge did not start"
sleep 2  # discovery

node "$CHECK" "ws://127.0.0.1:$port" || fail "Foxglove client checks"

info=$("$HARC" node info foxglove_bridge --wait 6 2>&1)
dropped=$(echo "$info" | sed -n 's/^ *foxglove.frames_dropped: \([0-9]*\)$/\1/p')
echo "$info" | grep "foxglove\." | sed 's/^ */bridge counter: /'
[ -n "$dropped" ] && [ "$dropped" -gt 0 ] || { echo "$info"; fail "no dropped frames counted for the stalled client"; }
echo "ok   the stalled client's drops are counted: $dropped"

# Simulated time: a second bridge on --clock sim forwards /clock as time messages.
port2=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
"$HARC" topic pub /clock rosgraph_msgs/msg/Clock '{clock: {sec: 42, nanosec: 5}}' --rate 20 \
  >"$work/clock.log" 2>&1 &
pids+=($!)
"$HARC" run foxglove_bridge --process foxglove_sim --clock sim -p foxglove_bridge.port:=$port2 \
  >"$work/bridge_sim.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "Foxglove WebSocket server on" "$work/bridge_sim.log" && break; sleep 0.1; done
node "$CHECK" "ws://127.0.0.1:$port2" --time || fail "simulated time"

start=$(date +%s%N)
kill -INT $bridge
wait $bridge
ms=$(( ($(date +%s%N) - start) / 1000000 ))
[ $ms -lt 1000 ] || fail "the bridge took $ms ms to stop after SIGINT"
echo "ok   the bridge stopped $ms ms after SIGINT"
echo "foxglove bridge system test: OK"
