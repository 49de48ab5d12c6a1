#!/usr/bin/env bash
# Records every topic of the simulated stack (deploy/sim.yaml) with `harc bag record -a` and
# has Foxglove's own decoder chain decode EVERY message of EVERY channel
# (mcap_decode_check.mjs: @mcap/core, @foxglove/rosmsg, @foxglove/rosmsg2-serialization),
# as Foxglove and Lichtblick do when they open the bag; then plays the bag back with
# `harc bag play` onto an empty domain and echoes one topic of it.
#   mcap_sim_decode_test.sh PATH/TO/harc PATH/TO/mcap_decode_check.mjs PATH/TO/deploy/sim.yaml
set -u
HARC=$(readlink -f "$1"); CHECK=$(readlink -f "$2"); SIM=$(readlink -f "$3")
domain=$(( 100 + $$ % 60 ))
export HARC_DOMAIN_ID=$domain
. "$(dirname "$0")/lib.sh"
start_work mcap_sim
trap '[ -n "${KEEP_BAG:-}" ] && cp "$work/sim.mcap" "$KEEP_BAG"; cleanup' EXIT
fail() { echo "FAIL: $*"; [ -f "$work/launch.log" ] && tail -20 "$work/launch.log"; exit 1; }
start_sim_stack "$SIM"
wait_for_sim_stack "$SIM" 60
"$HARC" bag record -a -o "$work/sim.mcap" --duration 4 --wait 2 > "$work/record.log" 2>&1
record_rc=$?
grep -q "^recorded [0-9]* messages on" "$work/record.log" || { cat "$work/record.log"; fail "bag record failed"; }
# Exit 1 with best-effort samples lost in DDS on a loaded machine is not what this test is
# about (decoding is); say it and go on.
[ $record_rc = 0 ] || grep "^recorded" "$work/record.log"
kill -INT $sim_pid; wait $sim_pid; pids=()
node "$CHECK" "$work/sim.mcap" 12 || fail "Foxglove's decoders rejected the recording"

# Play it back onto the (now empty) domain: /walker/wheels/state comes out again.
"$HARC" bag play "$work/sim.mcap" --topics /walker/wheels/state --wait 1 > "$work/play.log" 2>&1 &
play=$!
"$HARC" topic echo /walker/wheels/state -n 1 --wait 5 --timeout 10 > "$work/echo.log" 2>&1
echo_rc=$?
wait $play
[ $echo_rc = 0 ] && grep -q "alpha_right" "$work/echo.log" \
  || { cat "$work/play.log" "$work/echo.log"; fail "bag play of the recording: nothing echoed"; }
echo "mcap sim decode test: OK"
