#!/usr/bin/env bash
# `harc launch` and `harc bag` against hostile input, on loopback (issue 12). Prints one
# ok/FAIL line per check; exit 1 if any failed.
#   tools_test.sh PATH/TO/harc PATH/TO/make_hostile_bag
set -u
HARC=$(readlink -f "$1")
MAKE_BAG=$(readlink -f "$2")
export HARC_DOMAIN_ID=$(( 100 + $$ % 50 ))
work=$(mktemp -d /tmp/harc_hostile_tools.XXXXXX)
passed=0; failed=0
launcher=""
cleanup() {
  [ -n "$launcher" ] && kill -KILL "$launcher" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

ok() { passed=$((passed + 1)); echo "ok   $1"; }
fail() { failed=$((failed + 1)); echo "FAIL $1"; shift; for l in "$@"; do echo "     | $l"; done; }
check() {   # check NAME EXPECTED_RC PATTERN -- command...
  local name=$1 want_rc=$2 pattern=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" = "$want_rc" ] && echo "$out" | grep -Eq -- "$pattern"; then
    ok "$name"
  else
    fail "$name (rc $rc, wanted $want_rc; pattern '$pattern')" "$(echo "$out" | tail -c 1500)"
  fi
}
now() { date +%s%N; }

# --- a child that floods its output: Ctrl-C still stops everything within 1 s --------------
cat >"$work/flood.yaml" <<'YAML'
name: flood
hosts: {here: {address: 127.0.0.1}}
processes:
  - {name: yes, command: [yes]}
  - {name: zeros, command: [cat, /dev/zero]}
YAML
mkdir -m 700 "$work/rt"
"$HARC" launch "$work/flood.yaml" --runtime-dir "$work/rt" >"$work/flood.out" 2>"$work/flood.err" &
launcher=$!
sleep 2
pids=$(sed -n 's/.* started (pid \([0-9]*\)).*/\1/p' "$work/flood.err")
rss_kb=$(awk '/^VmRSS/ {print $2}' "/proc/$launcher/status" 2>/dev/null)
t0=$(now)
kill -INT "$launcher"
for _ in $(seq 1 300); do kill -0 "$launcher" 2>/dev/null || break; sleep 0.01; done
t1=$(now)
stop_ms=$(( (t1 - t0) / 1000000 ))
if kill -0 "$launcher" 2>/dev/null; then
  fail "launch stops on SIGINT while children flood" "still running 3 s after SIGINT"
  kill -KILL "$launcher"
elif [ "$stop_ms" -le 1000 ]; then
  ok "launch stops on SIGINT while children flood (${stop_ms} ms)"
else
  fail "launch stops on SIGINT within 1 s while children flood" "took ${stop_ms} ms"
fi
wait "$launcher" 2>/dev/null; launcher=""
left=""
for p in $pids; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
[ "$(echo $pids | wc -w)" = 2 ] && [ -z "$left" ] && ok "no child left running" ||
  fail "no child left running" "pids: $pids; still running:$left"
lines=$(wc -l <"$work/flood.out")
# 2 children x (burst 1000 + 200/s x ~2 s) plus notes: a few thousand, not millions.
[ "$lines" -lt 5000 ] && grep -q "output lines suppressed" "$work/flood.out" &&
  ok "flood output is rate-limited with a suppressed count ($lines lines)" ||
  fail "flood output is rate-limited with a suppressed count" "$lines lines"
grep -aq "^\[zeros\] .*\[line cut at 65536 bytes\]$" "$work/flood.out" &&
  ok "a line without end is cut and says so" || fail "a line without end is cut and says so"
[ -n "$rss_kb" ] && [ "$rss_kb" -lt 65536 ] && ok "launcher RSS under flood ${rss_kb} kB < 64 MB" ||
  fail "launcher RSS under flood < 64 MB" "VmRSS ${rss_kb:-?} kB"

# --- the runtime directory: private, owner-checked, symlinks never followed -----------------
cat >"$work/one.yaml" <<'YAML'
name: one
hosts: {here: {address: 127.0.0.1}}
processes:
  - {name: t, command: ["true"]}
YAML
echo precious >"$work/victim"
mkdir -m 700 "$work/rt2"
ln -s "$work/victim" "$work/rt2/one-here.xml"
check "launch with a planted profile symlink runs" 0 "t exited with code 0" -- \
  "$HARC" launch "$work/one.yaml" --runtime-dir "$work/rt2"
[ "$(cat "$work/victim")" = precious ] && [ -f "$work/rt2/one-here.xml" ] &&
  [ ! -L "$work/rt2/one-here.xml" ] && grep -q "<dds" "$work/rt2/one-here.xml" &&
  ok "the symlink's target is unchanged; the profile replaced the link" ||
  fail "the symlink's target is unchanged; the profile replaced the link" "$(ls -l "$work/rt2")" "$(cat "$work/victim")"
mkdir -m 700 "$work/elsewhere"
ln -s "$work/elsewhere" "$work/rt3"
check "a runtime directory that is a symlink is refused" 1 "is a symbolic link; refusing" -- \
  "$HARC" launch "$work/one.yaml" --runtime-dir "$work/rt3"
[ -z "$(ls -A "$work/elsewhere")" ] && ok "nothing written through the refused symlink" ||
  fail "nothing written through the refused symlink" "$(ls -A "$work/elsewhere")"
mkdir -m 777 "$work/open" && chmod 777 "$work/open"
check "a runtime directory others can write is refused" 1 "has mode 0777; it must be private" -- \
  "$HARC" launch "$work/one.yaml" --runtime-dir "$work/open"
mkdir -m 700 "$work/xdg"
check "the default runtime directory is under XDG_RUNTIME_DIR" 0 "profile $work/xdg/harc-launch/one-here.xml" -- \
  env XDG_RUNTIME_DIR="$work/xdg" "$HARC" launch "$work/one.yaml"
[ "$(stat -c %a "$work/xdg/harc-launch")" = 700 ] && ok "and it is created with mode 0700" ||
  fail "and it is created with mode 0700" "$(stat -c %a "$work/xdg/harc-launch")"

# --- a 60 000-long depends_on chain --------------------------------------------------------
awk 'BEGIN { print "hosts: {here: {address: 127.0.0.1}}"; print "processes:";
             for (i = 0; i < 60000; i++)
               printf "  - {name: p%d, command: [\"true\"]%s}\n", i, i ? ", depends_on: [p" i - 1 "]" : "" }' \
  >"$work/chain.yaml"
check "--dry-run of a 60 000-long chain completes" 0 "60000\. p59999:" -- \
  timeout 60 "$HARC" launch "$work/chain.yaml" --dry-run
sed 's/^  - {name: p0, command: \["true"\]}$/  - {name: p0, command: ["true"], depends_on: [p59999]}/' \
  "$work/chain.yaml" >"$work/cycle.yaml"
check "a 60 000-long cycle is still reported" 2 "dependency cycle: p0 -> p59999 -> .*more\) -> .* -> p0$" -- \
  timeout 60 "$HARC" launch "$work/cycle.yaml" --dry-run

# --- bags with corrupt timestamps and a damaged message ------------------------------------
for kind in clean jump56 max badmsg; do "$MAKE_BAG" "$work/$kind.mcap" "$kind" 100 || exit 1; done
play() {  # play NAME RC PATTERN MAX_S BAG [ARGS...]: also bounds the wall time
  local name=$1 rc=$2 pattern=$3 max_s=$4 bag=$5; shift 5
  local t0 t1
  t0=$(now)
  check "$name" "$rc" "$pattern" -- timeout 30 "$HARC" bag play "$work/$bag" --wait 0 "$@"
  t1=$(now)
  [ $(( (t1 - t0) / 1000000 )) -le $((max_s * 1000)) ] && ok "  ... within $max_s s" ||
    fail "  ... within $max_s s" "took $(( (t1 - t0) / 1000000 )) ms"
}
play "play a clean bag" 0 "played 100 messages" 10 clean.mcap
play "play a bag with a log time pushed by 2^56 ns" 0 \
  "log times: 1 gaps longer than 0.5 s shortened to it, 1 jumps back" 10 jump56.mcap --max-gap 0.5
play "play a bag whose last log time is 2^64-1" 0 "played 100 messages" 10 max.mcap --max-gap 0.5
play "a damaged message is skipped, the rest played, exit 1" 1 \
  "played 99 messages.*" 10 badmsg.mcap
check "the damage is reported" 1 "damaged: bad record \(opcode 0x05\) inside the chunk at byte [0-9]+: message at byte [0-9]+ names unknown channel 999; skipped it" -- \
  timeout 30 "$HARC" bag play "$work/badmsg.mcap" --wait 0
# --loop in constant memory: the timing statistics used to keep every sample (~0.7 MB/s
# here). 1000 messages, 10 us apart at --rate 100: as fast as playback goes.
"$MAKE_BAG" "$work/loop.mcap" clean 1000 || exit 1
"$HARC" bag play "$work/loop.mcap" --loop --rate 100 --wait 0 >/dev/null 2>&1 &
player=$!
sleep 2; rss1=$(awk '/^VmRSS/ {print $2}' "/proc/$player/status" 2>/dev/null)
sleep 3; rss2=$(awk '/^VmRSS/ {print $2}' "/proc/$player/status" 2>/dev/null)
kill -INT "$player"; wait "$player" 2>/dev/null
if [ -n "$rss1" ] && [ -n "$rss2" ] && [ $((rss2 - rss1)) -lt 1024 ]; then
  ok "play --loop: RSS ${rss1} -> ${rss2} kB over 3 s (< 1 MB growth)"
else
  fail "play --loop: RSS grows less than 1 MB over 3 s" "${rss1:-?} -> ${rss2:-?} kB"
fi
mkfifo "$work/fifo"
check "bag info on a FIFO is refused at once" 1 "not a regular file" -- timeout 5 "$HARC" bag info "$work/fifo"
echo keep >"$work/existing.mcap"
check "bag record refuses an existing output" 2 "already exists; pass --overwrite" -- \
  timeout 10 "$HARC" bag record -a -o "$work/existing.mcap" --duration 1
[ "$(cat "$work/existing.mcap")" = keep ] && ok "and leaves it alone" || fail "and leaves it alone"

echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
