#!/usr/bin/env bash
# harc and a ROS 2 machine on Cyclone DDS, both ways (issue 11): cyclone_peer (Eclipse
# Cyclone DDS 0.10, no harc code) against real harc processes.
#   cyclone_interop_test.sh PATH/TO/harc PATH/TO/cyclone_peer PATH/TO/deploy/sim.yaml
# 1. The whole simulated stack (deploy/sim.yaml): Cyclone accepts every harc endpoint in
#    discovery (it lists as many writers and readers per topic as harc's own tool does, and
#    its trace shows no rejected endpoint), receives sensor_msgs/JointState from ur_bridge at
#    its 500 Hz and harc_msgs/Health (harc's IDL through Cyclone's idlc), and calls the CAN
#    bridge's std_srvs/Trigger service the way rmw_cyclonedds does.
# 2. std_msgs/String on rt/chatter: demo_talker -> Cyclone, Cyclone -> demo_listener and
#    `harc topic echo`; `harc topic info` still knows the talker's type.
set -u
HARC=$(readlink -f "$1"); PEER=$(readlink -f "$2"); SIM=$(readlink -f "$3")
. "$(dirname "$0")/../lib.sh"
cd "$(dirname "$SIM")/.."  # deployment files name their parameter files from the repository root
domain=$(( 150 + $$ % 20 ))
export HARC_DOMAIN_ID=$domain
start_work cyclone
failures=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# Runs the peer with Cyclone tracing what it rejects in discovery into $work/TAG.trace.
cyclone() {
  local tag=$1; shift
  CYCLONEDDS_URI="<Tracing><Category>discovery,plist,warning,error</Category><OutputFile>$work/$tag.trace</OutputFile></Tracing>" \
    "$PEER" "$@"
}
rejections() {
  grep -hE 'TYPE_INFORMATION\) invalid|Invalid (Publication|Subscription)BuiltinTopicData|invalid qos/parameters' \
    "$work"/*.trace 2>/dev/null
}

# --- 1. the simulated stack ----------------------------------------------------------------
start_sim_stack "$SIM"
wait_for_sim_stack "$SIM" 30

# Discovery, seen by both implementations at the same time.
cyclone discover discover "$domain" 4 - | grep -v ' rt/_harc/type_information .*' > "$work/cyclone.eps" &
cy=$!
"$HARC" topic list --all -v --wait 4 > "$work/harc.topics" 2>&1
wait $cy
# harc's list counts its own type-description endpoints; Cyclone's excludes itself and
# (above) the type descriptions, so compare every other topic.
mismatch=0; topics=0
while read -r topic type pubs _ subs _; do
  case "$topic" in /_harc/*) continue ;; esac
  [ -n "$topic" ] || continue
  topics=$((topics + 1))
  case "$topic" in /*) dds="rt$topic" ;; *) dds="$topic" ;; esac
  cw=$(awk -v t="$dds" '$1 == "writer" && $2 == t' "$work/cyclone.eps" | wc -l)
  cr=$(awk -v t="$dds" '$1 == "reader" && $2 == t' "$work/cyclone.eps" | wc -l)
  if [ "$cw" != "$pubs" ] || [ "$cr" != "$subs" ]; then
    echo "  $topic: harc sees $pubs writers / $subs readers, Cyclone $cw / $cr"
    mismatch=$((mismatch + 1))
  fi
done < <(sed -nE 's/^([^ ]+) \[([^]]+)\] ([0-9]+) publishers?, ([0-9]+) subscribers?.*/\1 \2 \3 x \4 x/p' "$work/harc.topics")
if [ "$topics" -ge 30 ] && [ "$mismatch" = 0 ]; then
  ok "Cyclone discovered every endpoint of the simulated stack ($topics topics, $(wc -l < "$work/cyclone.eps") endpoints)"
else
  fail "Cyclone and harc disagree on $mismatch of $topics topics"; cat "$work/harc.topics"
fi
# Cyclone names the types as ROS 2 does.
grep -q '^writer rt/ur/joint_states sensor_msgs::msg::dds_::JointState_$' "$work/cyclone.eps" \
  && ok "rt/ur/joint_states is a sensor_msgs::msg::dds_::JointState_ to Cyclone" \
  || fail "Cyclone lists no JointState_ writer on rt/ur/joint_states"

out=$(cyclone joint_states listen "$domain" rt/ur/joint_states joint_state 3)
echo "$out" | sed 's/^/  /'
n=$(echo "$out" | sed -n 's/^received //p')
# 500 Hz for 3 s is 1500; a loaded 2-core machine may lose some, a dropped endpoint all.
if [ "${n:-0}" -ge 750 ] && echo "$out" | grep -q '^first: 6 joints, shoulder_pan_joint'; then
  ok "Cyclone received $n JointState samples from ur_bridge in 3 s"
else
  fail "Cyclone received ${n:-0} JointState samples from ur_bridge in 3 s (expected >= 750 of 1500)"
fi

out=$(cyclone health listen "$domain" rt/harc/health health 3)
echo "$out" | sed 's/^/  /'
n=$(echo "$out" | sed -n 's/^received //p')
[ "${n:-0}" -ge 5 ] && echo "$out" | grep -qE '^first: node=[a-z_]+ component_type=[a-z_]+ pid=[1-9]' \
  && ok "Cyclone decoded $n harc_msgs/Health samples (harc's IDL through idlc)" \
  || fail "Cyclone received ${n:-0} harc_msgs/Health samples in 3 s (6 components at 1 Hz)"

out=$(cyclone trigger call "$domain" can_bridge/fault_reset 3 5)
echo "$out" | sed 's/^/  /'
echo "$out" | grep -q '^replies 3 of 3$' && [ "$(echo "$out" | grep -c '^reply [123] success=1 message=.')" = 3 ] \
  && ok "a Cyclone client called can_bridge/fault_reset (rmw_cyclonedds request header) 3 times" \
  || fail "Cyclone's std_srvs/Trigger calls to can_bridge/fault_reset were not all answered"
grep -q 'fault reset' "$work/launch.log" && ok "the CAN bridge ran the calls" \
  || { fail "the CAN bridge logged no fault reset"; grep -E '^\[(can|launch)\]' "$work/launch.log" | tail -20; }

kill -INT "${pids[0]}"; wait "${pids[0]}" 2>/dev/null; pids=()

# --- 2. rt/chatter both ways ---------------------------------------------------------------
"$HARC" run demo_talker -p demo_talker.rate_hz:=20 > "$work/talker.log" 2>&1 &
pids+=($!)
sleep 1
out=$(cyclone chatter_in listen "$domain" rt/chatter string 3)
echo "$out" | sed 's/^/  /'
n=$(echo "$out" | sed -n 's/^received //p')
[ "${n:-0}" -ge 20 ] && echo "$out" | grep -q '^first: Hello World: [0-9]' \
  && ok "Cyclone received $n std_msgs/String from demo_talker" \
  || fail "Cyclone received ${n:-0} std_msgs/String from demo_talker in 3 s (20 Hz)"
info=$("$HARC" topic info /chatter --wait 3 2>&1)
echo "$info" | grep -q '^  type: std_msgs/msg/String$' \
  && ok "harc topic info knows the talker's type without TypeInformation in discovery" \
  || { fail "harc topic info: no type for the talker"; echo "$info"; }
kill -INT "${pids[0]}"; wait "${pids[0]}" 2>/dev/null; pids=()

"$HARC" run demo_listener > "$work/listener.log" 2>&1 &
pids+=($!)
"$HARC" topic echo /chatter -n 3 --wait 10 --timeout 15 > "$work/echo.log" 2>&1 &
echo_pid=$!
sleep 1
out=$(cyclone chatter_out talk "$domain" rt/chatter 3 10)
echo "  $out"
wait $echo_pid
heard=$(grep -c 'I heard: \[cyclone [0-9]*\]' "$work/listener.log")
[ "$heard" -ge 20 ] && ok "demo_listener heard $heard of 30 Cyclone samples" \
  || { fail "demo_listener heard $heard of 30 Cyclone samples"; tail -5 "$work/listener.log"; }
grep -qE "^data: '?cyclone [0-9]+'?$" "$work/echo.log" && ok "harc topic echo printed the Cyclone samples" \
  || { fail "harc topic echo did not print Cyclone's samples"; cat "$work/echo.log"; }

# --- nothing harc sent made Cyclone drop an endpoint ----------------------------------------
r=$(rejections | wc -l)
traces=$(ls "$work"/*.trace 2>/dev/null | wc -l)
[ "$traces" -ge 6 ] || fail "only $traces Cyclone traces were written"
[ "$r" = 0 ] && ok "Cyclone rejected no harc endpoint in discovery" \
  || { fail "Cyclone rejected $r discovery messages:"; rejections | head -5; }

[ $failures = 0 ] && { echo "cyclone interop: OK"; exit 0; }
echo "cyclone interop: $failures FAILED"; exit 1
