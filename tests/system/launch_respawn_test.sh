#!/usr/bin/env bash
# `harc launch` supervision: a process that crashes is restarted with backoff and given up
# after its limit, output lines carry the process name, and SIGINT stops the rest in
# reverse start order.
#   launch_respawn_test.sh PATH/TO/harc
set -u
HARC=$(readlink -f "$1")
work=$(mktemp -d /tmp/harc_launch.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; echo "--- launch output"; cat "$work/out.log"; exit 1; }
# A runtime directory of this test's own (the default one in /tmp may have been made by
# another harc with other permissions, which launch refuses).
export XDG_RUNTIME_DIR=$work

cat > "$work/respawn.yaml" <<'YAML'
name: respawn_test
hosts:
  local: {address: 127.0.0.1}
processes:
  - name: first
    command: [/bin/sh, -c, "trap 'echo first stopping; exit 0' INT; echo first up; while :; do sleep 0.05; done"]
  - name: crasher
    command: [/bin/sh, -c, "echo crashing now; exit 7"]
    respawn: {policy: on_failure, max_restarts: 2, backoff_ms: 100, backoff_max_ms: 400}
    depends_on: [first]
  - name: last
    command: [/bin/sh, -c, "trap 'echo last stopping; exit 0' INT; echo last up; while :; do sleep 0.05; done"]
    depends_on: [crasher]
YAML

"$HARC" launch "$work/respawn.yaml" >"$work/out.log" 2>&1 &
pid=$!
for _ in $(seq 1 100); do
  grep -q "crasher: giving up" "$work/out.log" && grep -q "\[last\] last up" "$work/out.log" && break
  sleep 0.1
done
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 0 ] || fail "launch exited with $rc after SIGINT (expected 0)"
[ "$(grep -c '^\[crasher\] crashing now$' "$work/out.log")" -eq 3 ] || fail "expected 3 runs of crasher (1 + 2 restarts)"
grep -q "crasher exited with code 7" "$work/out.log" || fail "exit code not reported"
grep -q "crasher: restart 1/2 in 100 ms" "$work/out.log" || fail "first backoff not 100 ms"
grep -q "crasher: restart 2/2 in 200 ms" "$work/out.log" || fail "second backoff not doubled"
grep -q "crasher: giving up after 2 restarts" "$work/out.log" || fail "did not give up after the limit"
order=$(grep -o "\(first\|last\): stopping" "$work/out.log" | tr '\n' ' ')
[ "$order" = "last: stopping first: stopping " ] || fail "stop order was '$order' (expected last, then first)"
grep -q "^\[last\] last stopping$" "$work/out.log" || fail "last did not get SIGINT"
grep -q "^\[first\] first stopping$" "$work/out.log" || fail "first did not get SIGINT"
# A malformed file: file:line:col and the expected shape, exit 2.
printf 'hosts:\n  local: {address: 127.0.0.1}\nprocesses:\n  - name: p\n    components: x\n    respawn: {policy: sometimes}\n' > "$work/bad.yaml"
err=$("$HARC" launch "$work/bad.yaml" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad file: exit $rc"
echo "$err" | grep -q "bad.yaml:6:23: process 'p' respawn: policy 'sometimes' is not one of never, on_failure, always" || fail "bad file message: $err"
echo "launch respawn test: OK"
