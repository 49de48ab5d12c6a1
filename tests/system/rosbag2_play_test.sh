#!/usr/bin/env bash
# `harc bag play` reads bags in rosbag2's form (rosbag2_sample_writer.cpp: ros2msg and ros2idl
# schemas, rosbag2's channel metadata and no harc keys, zstd chunks without CRCs): info lists
# the types, play publishes them under their DDS names, and echo decodes what it hears.
# The uncompressed one is also read by Foxglove's chain (mcap_decode_check.mjs: @mcap/core has
# no zstd without a plug-in), which checks harc's writer made a bag others read too.
#   rosbag2_play_test.sh PATH/TO/harc PATH/TO/rosbag2_sample_writer PATH/TO/mcap_decode_check.mjs
set -u
HARC=$(readlink -f "$1"); WRITER=$(readlink -f "$2"); DECODE=$(readlink -f "$3")
export HARC_DOMAIN_ID=$(( 160 + $$ % 40 ))
work=$(mktemp -d /tmp/harc_rosbag2_play.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
for compression in zstd none; do
  bag="$work/rosbag2_$compression.mcap"
  "$WRITER" "$bag" $compression || fail "writer"
  if [ $compression = none ]; then
    node "$DECODE" "$bag" 2 || fail "Foxglove's decoders on the rosbag2-form bag"
  fi
  "$HARC" bag info "$bag" > "$work/info.txt" 2>&1 || { cat "$work/info.txt"; fail "bag info ($compression)"; }
  grep -q "Topic: /chatter | Type: std_msgs/msg/String | Count: 50" "$work/info.txt" \
    && grep -q "Topic: /point | Type: geometry_msgs/msg/Point | Count: 50" "$work/info.txt" \
    || { cat "$work/info.txt"; fail "bag info ($compression): topics"; }
  "$HARC" topic echo /chatter -n 3 --wait 10 --timeout 15 > "$work/chatter.txt" 2>&1 &
  e1=$!
  "$HARC" topic echo /point -n 3 --wait 10 --timeout 15 > "$work/point.txt" 2>&1 &
  e2=$!
  sleep 1
  "$HARC" bag play "$bag" --wait 2 > "$work/play.txt" 2>&1 || { cat "$work/play.txt"; fail "bag play ($compression)"; }
  wait $e1 || { cat "$work/chatter.txt"; fail "echo /chatter ($compression)"; }
  wait $e2 || { cat "$work/point.txt"; fail "echo /point ($compression)"; }
  grep -q "played 100 messages" "$work/play.txt" || { cat "$work/play.txt"; fail "play count ($compression)"; }
  grep -q "rosbag2 says" "$work/chatter.txt" || { cat "$work/chatter.txt"; fail "/chatter content ($compression)"; }
  grep -q "z: 42" "$work/point.txt" || { cat "$work/point.txt"; fail "/point content ($compression)"; }
  echo "ok: rosbag2-form bag ($compression chunks) played and echoed"
done
echo "rosbag2 play test: OK"
