#!/usr/bin/env bash
# The `harc` command line against real processes: a demo talker/listener runs under
# `harc run` on a private domain; each check runs a real `harc ...` command and looks at
# what it printed and its exit status.
#   cli_test.sh PATH/TO/harc
set -u
HARC=$(readlink -f "$1")
export HARC_DOMAIN_ID=$(( 150 + $$ % 80 ))
work=$(mktemp -d /tmp/harc_cli.XXXXXX)
passed=0; failed=0
talker=""
cleanup() {
  [ -n "$talker" ] && kill -INT "$talker" 2>/dev/null && wait "$talker" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

check() {   # check NAME EXPECTED_RC PATTERN -- command...
  local name=$1 want_rc=$2 pattern=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" = "$want_rc" ] && echo "$out" | grep -Eq -- "$pattern"; then
    passed=$((passed + 1)); echo "ok   $name"
  else
    failed=$((failed + 1)); echo "FAIL $name (rc $rc, wanted $want_rc; pattern '$pattern')"; echo "$out" | sed 's/^/     | /' | head -20
  fi
}

"$HARC" run demo_talker demo_listener --process demo -p demo_talker.rate_hz:=20 >"$work/demo.log" 2>&1 &
talker=$!
sleep 1

check "topic list shows /chatter" 0 '^/chatter$' -- "$HARC" topic list --wait 4
check "topic list -v shows type and counts" 0 '^/chatter \[std_msgs/msg/String\] 1 publisher, 1 subscriber' -- "$HARC" topic list -v --wait 4
check "topic list --json" 0 '"name":"/chatter","types":\["std_msgs/msg/String"\],"publishers":1' -- "$HARC" topic list --json --wait 4
check "topic info names the process and QoS" 0 'process: demo \(pid [0-9]+\)' -- "$HARC" topic info /chatter
check "topic info shows the QoS" 0 'qos: reliable, volatile' -- "$HARC" topic info /chatter
check "topic echo prints YAML samples" 0 "^data: 'Hello World: [0-9]+'$" -- "$HARC" topic echo /chatter -n 2
check "topic echo --json" 0 '^\{"data":"Hello World: [0-9]+"\}$' -- "$HARC" topic echo /chatter -n 1 --json
check "topic echo --field of a nested type" 0 '^demo_(talker|listener)$' -- "$HARC" topic echo /harc/health -n 1 --field node
check "topic echo prints nested sequences in full" 0 '^- key: published$' -- "$HARC" topic echo /harc/health -n 3 --timeout 5
check "unknown topic: exit 1 and the closest names" 1 'did you mean:' -- "$HARC" topic echo /chatt -n 1 --wait 3
check "unknown topic suggests /chatter" 1 '^  /chatter$' -- "$HARC" topic info /chatterr --wait 3
check "topic hz measures the rate" 0 'average rate: (1[5-9]|2[0-5])\.[0-9]+ Hz' -- "$HARC" topic hz /chatter --duration 2.2
check "topic bw reports bytes per second" 0 'B/s from [0-9]+ messages' -- "$HARC" topic bw /chatter --duration 1.5
check "topic delay from the header stamp" 0 'average delay: -?[0-9.]+s' -- "$HARC" topic delay /harc/health --duration 2.5
check "topic delay without a header says so" 1 'has no header.stamp' -- "$HARC" topic delay /chatter --duration 1
check "pub: malformed YAML gives line and shape" 2 '<command line>:1:[0-9]+: malformed YAML \(YAML syntax error.*|line 1: data' -- "$HARC" topic pub /x std_msgs/msg/String '{data: [1'
check "pub: wrong field names the field and the shape" 2 'unknown field \(expected one of data\).*the shape is: \{data: ""\}' -- "$HARC" topic pub /x std_msgs/msg/String '{dat: hi}'
check "pub: unknown type says type information is missing" 1 'type information for foo/msg/Bar is not available' -- "$HARC" topic pub /x foo/msg/Bar '{}'
check "pub --template prints the shape" 0 'header: \{stamp: \{sec: 0, nanosec: 0\}, frame_id: ""\}' -- "$HARC" topic pub /x sensor_msgs/msg/JointState --template

# pub -> echo across processes
"$HARC" topic echo /cli_test/pub -n 1 --timeout 15 --wait 15 >"$work/echo_pub.out" 2>&1 &
echo_pid=$!
sleep 1.5
check "pub --once publishes" 0 'publishing #1: \{"data":"from the cli"\}' -- "$HARC" topic pub /cli_test/pub std_msgs/msg/String '{data: from the cli}' --once
wait $echo_pid
check "echo received what pub sent" 0 "^data: from the cli$" -- cat "$work/echo_pub.out"

# pub --qos control offers a deadline and liveliness lease (what a watchdog-guarded
# subscriber such as the CAN bridge's torque command requests)
"$HARC" topic pub /cli_test/control std_msgs/msg/String '{data: cmd}' --qos control:20 --rate 100 -n 600 >/dev/null 2>&1 &
control_pid=$!
check "pub --qos control offers deadline and lease" 0 'qos: reliable, volatile, deadline 0.02 s, liveliness automatic 0.02 s' -- "$HARC" topic info /cli_test/control --wait 3
kill -INT "$control_pid" 2>/dev/null; wait "$control_pid" 2>/dev/null
check "pub --qos control with a bad deadline" 2 'the deadline is milliseconds in \[1, 60000\]' -- "$HARC" topic pub /x std_msgs/msg/String '{}' --qos control:0

# A best-effort writer next to the listener's reliable reader: topic info names the policy.
"$HARC" topic pub /chatter std_msgs/msg/String '{data: best effort}' --qos sensor --rate 5 -n 40 >/dev/null 2>&1 &
be_pub=$!
sleep 1.5
check "topic info names the QoS policy that breaks a match" 0 'reliability: writer offers best_effort, reader requests reliable' -- "$HARC" topic info /chatter
kill -INT $be_pub 2>/dev/null; wait $be_pub 2>/dev/null

check "node list" 0 '^/demo_talker$' -- "$HARC" node list --wait 6
check "node list -v shows health" 0 '^/demo_talker  process demo \(pid [0-9]+\) on .*: active' -- "$HARC" node list -v --wait 6
check "node info shows counters" 0 'published: [0-9]+' -- "$HARC" node info demo_talker --wait 6
check "node info unknown" 1 'unknown node /demo_talk; did you mean: /demo_talker' -- "$HARC" node info demo_talk
check "param list" 0 '^rate_hz \(double\) = 20' -- "$HARC" param list demo_talker --timeout 8
check "param get" 0 '^20' -- "$HARC" param get demo_talker rate_hz --timeout 8
check "param set rejected with the reason" 1 "rejected by /demo_talker: .*read-only" -- "$HARC" param set demo_talker rate_hz 5 --timeout 8
check "param on a missing node" 1 'no component /nobody answers' -- "$HARC" param list nobody --timeout 1

# --- issue 17: services, interfaces, topic type/find, param dump/load, completion ----------
# The walker's CAN simulator and bridge: std_srvs/Trigger services and dynamic parameters.
# From the repository root: the bridge's default device file is deploy/walker/walker_can.yaml.
(cd "$(dirname "$0")/../.." && exec "$HARC" run walker_can_sim can_bridge --process robot) >"$work/robot.log" 2>&1 &
robot=$!
sleep 1
check "service list" 0 '^/can_bridge/enable$' -- "$HARC" service list --wait 4
check "service list -t" 0 '^/can_bridge/enable \[std_srvs/srv/Trigger\]$' -- "$HARC" service list -t --wait 4
check "service type" 0 '^std_srvs/srv/Trigger$' -- "$HARC" service type /can_bridge/enable
check "service type unknown: exit 1 and the closest names" 1 'unknown service /can_bridge/enabl.*did you mean' -- "$HARC" service type /can_bridge/enabl --wait 3
check "service call Trigger" 0 '^success: true$' -- "$HARC" service call /can_bridge/enable std_srvs/srv/Trigger
check "service call prints the request" 0 '^requester: making request: std_srvs/srv/Trigger_Request' -- "$HARC" service call /can_bridge/disable std_srvs/srv/Trigger '{}'
check "service call: a wrong field names it" 2 'unknown field \(expected one of structure_needs_at_least_one_member\)' -- "$HARC" service call /can_bridge/enable std_srvs/srv/Trigger '{x: 1}'
check "service call: not a service type" 2 "'std_msgs/msg/String' is not a service type" -- "$HARC" service call /can_bridge/enable std_msgs/msg/String
check "service call: nobody serves it" 1 'no server answers' -- "$HARC" service call /nobody std_srvs/srv/Trigger --timeout 0.5
check "interface list: messages" 0 '^    std_msgs/msg/String$' -- "$HARC" interface list
check "interface list: services" 0 '^    std_srvs/srv/Trigger$' -- "$HARC" interface list
check "interface show a message" 0 'string data' -- "$HARC" interface show std_msgs/msg/String
check "interface show a service: request --- response" 0 '^---$' -- "$HARC" interface show std_srvs/srv/Trigger
check "interface show unknown" 1 'unknown type std_msgs/msg/Strin; did you mean' -- "$HARC" interface show std_msgs/msg/Strin
check "topic type" 0 '^std_msgs/msg/String$' -- "$HARC" topic type /chatter
check "topic type unknown" 1 'unknown topic /chatte' -- "$HARC" topic type /chatte --wait 2
check "topic find" 0 '^/chatter$' -- "$HARC" topic find std_msgs/msg/String
check "param dump" 0 '^  ros__parameters:$' -- "$HARC" param dump walker_can_sim --timeout 8
# Round trip: a dump, changed, loaded by `harc run --params` and dumped again.
"$HARC" param dump demo_talker --timeout 8 | sed -e 's/^demo_talker:/talker2:/' -e 's/rate_hz: .*/rate_hz: 7.0/' >"$work/talker2.yaml"
"$HARC" run demo_talker:talker2 --params "$work/talker2.yaml" --process t2 >"$work/t2.log" 2>&1 &
t2=$!
sleep 1
check "param dump loads back with harc run --params" 0 '^7' -- "$HARC" param get talker2 rate_hz --timeout 8
"$HARC" param dump talker2 --timeout 8 >"$work/talker2.again.yaml"
check "param dump of the reloaded node is the file" 0 '^$' -- diff "$work/talker2.yaml" "$work/talker2.again.yaml"
kill -INT $t2; wait $t2
"$HARC" param dump walker_can_sim --timeout 8 | sed 's/hand_torque_right: .*/hand_torque_right: 1.25/' >"$work/sim.yaml"
check "param load sets what changed" 0 'Set parameter hand_torque_right successful' -- "$HARC" param load walker_can_sim "$work/sim.yaml" --timeout 8
check "param load took effect" 0 '^1.25$' -- "$HARC" param get walker_can_sim hand_torque_right --timeout 8
sed -i 's/seed: .*/seed: 99/' "$work/sim.yaml"
check "param load of a read-only parameter fails with the reason" 1 'Set parameter seed failed: .*read-only' -- "$HARC" param load walker_can_sim "$work/sim.yaml" --timeout 8
echo "walker_can_sim: [" >"$work/broken.yaml"
check "param load of a malformed file" 2 'broken.yaml' -- "$HARC" param load walker_can_sim "$work/broken.yaml"
check "param load of a file without the node" 1 'has no parameters for demo_talker' -- "$HARC" param load demo_talker "$work/sim.yaml" --timeout 8
kill -INT $robot; wait $robot
# Bash completion: commands, and live topics.
complete_words() {  # complete_words WORD... : what completing the last word offers
  HARC_COMPLETION_WAIT=4 bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(( $# - 1 )); _harc; printf "%s\n" "${COMPREPLY[@]}"' _ \
    "$(dirname "$0")/../../tools/cli/completion/harc.bash" "$@"
}
check "completion: commands" 0 '^service$' -- complete_words "$HARC" ser
check "completion: subcommands" 0 '^dump$' -- complete_words "$HARC" param d
check "completion: live topics" 0 '^/chatter$' -- complete_words "$HARC" topic echo /ch
check "completion: live nodes" 0 '^demo_talker$' -- complete_words "$HARC" param list demo_t

# bag record -> info -> play -> echo
check "bag record" 0 'recorded [0-9]+ messages on 2 topics' -- "$HARC" bag record /chatter /harc/health -o "$work/run.mcap" --duration 4 --chunk-kb 2
check "bag info lists channels and counts" 0 'Topic: /chatter \| Type: std_msgs/msg/String \| Count: [0-9]+' -- "$HARC" bag info "$work/run.mcap"
check "bag info uses the summary" 0 'Index: +summary section' -- "$HARC" bag info "$work/run.mcap"
kill -INT "$talker"; wait "$talker"; talker=""
"$HARC" topic echo /chatter -n 3 --timeout 20 --wait 15 >"$work/echo_play.out" 2>&1 &
echo_pid=$!
sleep 1.5
check "bag play keeps timing and reports the error" 0 'played [0-9]+ messages .* timing error mean' -- "$HARC" bag play "$work/run.mcap" --topics /chatter
wait $echo_pid
check "echo received the played messages" 0 "^data: 'Hello World: [0-9]+'$" -- cat "$work/echo_play.out"
size=$(stat -c %s "$work/run.mcap")
head -c $((size / 2)) "$work/run.mcap" > "$work/cut.mcap"
check "truncated bag: info reads what is intact and says where it stops" 1 'Problem: +truncated at byte' -- "$HARC" bag info "$work/cut.mcap"
check "truncated bag: play plays what is intact, then exits 1" 1 'damaged: .*truncated at byte' -- "$HARC" bag play "$work/cut.mcap" --wait 0.2
echo "not a bag" > "$work/bad.mcap"
check "not a bag" 1 'not an MCAP file' -- "$HARC" bag info "$work/bad.mcap"

echo "cli test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
