#!/usr/bin/env bash
# Records live topics with `harc bag record` and has @mcap/core (Node) read the file:
# channel names, schema names/encodings and per-channel counts must agree with `harc bag info`.
#   mcap_record_crosscheck.sh PATH/TO/harc PATH/TO/mcap_crosscheck.mjs
set -u
HARC=$(readlink -f "$1"); CHECK=$2
export HARC_DOMAIN_ID=$(( 60 + $$ % 30 ))
work=$(mktemp -d /tmp/harc_mcap_rec.XXXXXX)
trap 'kill -INT $demo 2>/dev/null; wait $demo 2>/dev/null; rm -rf "$work"' EXIT
"$HARC" run demo_talker --process demo -p demo_talker.rate_hz:=100 >"$work/demo.log" 2>&1 &
demo=$!
sleep 1
"$HARC" bag record -a -o "$work/live.mcap" --duration 3 --chunk-kb 8 || { echo "record failed"; exit 1; }
"$HARC" bag info "$work/live.mcap" --json > "$work/info.json" || { echo "bag info failed"; cat "$work/info.json"; exit 1; }
# Expectations from harc's own reading; @mcap/core must see the same.
python3 - "$work/info.json" "$work/expected.json" <<'PY'
import json, sys
info = json.load(open(sys.argv[1]))
chans = {c["topic"]: {"schema": c["type"], "schema_encoding": "ros2msg", "message_encoding": "cdr",
                      "count": c["messages"]} for c in info["channels"]}
assert "/chatter" in chans and chans["/chatter"]["count"] > 100, chans
chans["/chatter"]["schema_contains"] = "string data"
json.dump({"channels": chans}, open(sys.argv[2], "w"))
PY
[ $? -eq 0 ] || { echo "unexpected bag content"; cat "$work/info.json"; exit 1; }
node "$CHECK" "$work/live.mcap" "$work/expected.json"
