#!/usr/bin/env bash
# The walker deployment in two processes as on the robot (deploy/walker_sim.yaml, --all):
# the NUC process's goal sequencer sends a goal the BeagleBone process's simulated user walks
# to, asks the bridge in the other process to enable the drives, the arbitration hears the
# bridge's wheel state and plans its reference; then SIGINT stops everything with status 0.
#   walker_sim_launch_test.sh PATH/TO/harc   (run from the source tree's root)
set -u
HARC=$(readlink -f "$1")
work=$(mktemp -d /tmp/harc_walker_launch.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; echo "--- launch output"; cat "$work/out.log"; exit 1; }
export XDG_RUNTIME_DIR=$work
"$HARC" launch deploy/walker_sim.yaml --all >"$work/out.log" 2>&1 &
pid=$!
want=("\[walker\].*first wheel state from the bridge"
      "\[walker\].*asked /can_bridge/enable"
      "\[walker\].*reference to (35, 12)"
      "\[walker_sim\].*walks to (35, 12)")
for _ in $(seq 1 600); do
  all=1
  for w in "${want[@]}"; do grep -q "$w" "$work/out.log" || all=0; done
  [ $all -eq 1 ] && break
  sleep 0.1
done
sleep 2  # the walk goes on: guidance under way for a moment
kill -INT $pid
wait $pid
rc=$?
for w in "${want[@]}"; do grep -q "$w" "$work/out.log" || fail "no line matching '$w'"; done
[ $rc -eq 0 ] || fail "launch exited with $rc after SIGINT (expected 0)"
grep -q "giving up" "$work/out.log" && fail "a process was given up"
echo "walker sim launch test: OK"
