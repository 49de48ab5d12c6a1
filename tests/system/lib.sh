# The set-up the system tests share (sourced, not run). A test sources it after `set -u`
# and its arguments, then calls start_work:
#   . "$(dirname "$0")/lib.sh"
#   start_work NAME        $work = a fresh /tmp/harc_NAME.XXXXXX; `trap cleanup EXIT`
# and puts what it starts in the background into pids, the namespaces it makes into
# namespaces. On exit, cleanup:
#   1. sends SIGINT to every pid in pids; with stop_grace_s set, SIGKILL that many seconds
#      later (for processes that ignore SIGINT: a namespace's launcher must not outlive it);
#      waits for each;
#   2. kills what still runs in each namespace in namespaces and deletes it;
#   3. removes $work.
# A test with more to do on exit sets its own trap and calls cleanup last.
# fail MESSAGE prints "FAIL: MESSAGE" and the last fail_tail lines of each $work/*.log (lines
# matching fail_skip left out), and exits 1; a test that reports otherwise defines its own.
# The functions that run harc use $HARC (the binary) and $domain (the test's DDS domain).

pids=()
namespaces=()
stop_grace_s=
fail_tail=25
fail_skip=

start_work() {  # NAME
  work=$(mktemp -d "/tmp/harc_$1.XXXXXX")
  trap cleanup EXIT
}

cleanup() {
  local p ns
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  if [ -n "$stop_grace_s" ]; then
    sleep "$stop_grace_s"
    for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  fi
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  for ns in "${namespaces[@]}"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
  done
  rm -rf "$work"
}

dump_logs() {  # LINES: the last LINES lines of each $work/*.log, under a "--- FILE" line
  local f
  for f in "$work"/*.log; do
    echo "--- $f"
    if [ -n "$fail_skip" ]; then grep -v "$fail_skip" "$f" | tail -"$1"; else tail -"$1" "$f"; fi
  done
}

fail() {
  echo "FAIL: $*"
  dump_logs "$fail_tail"
  exit 1
}

# --- network namespaces as hosts -------------------------------------------------------------

require_netns() {  # NS: creates the first namespace, or exits 77 (ctest: skipped) saying why
  if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
    echo "SKIP: network namespaces need root and iproute2 (ip netns)"
    exit 77
  fi
  if ! ip netns add "$1" 2>"$work/netns.err"; then
    echo "SKIP: ip netns is not permitted here: $(cat "$work/netns.err")"
    exit 77
  fi
  namespaces+=("$1")
}

add_netns() {  # NS
  ip netns add "$1" || fail "ip netns add $1"
  namespaces+=("$1")
}

# veth_pair NS_A DEV_A ADDR_A NS_B DEV_B ADDR_B: one link between two namespaces, a /24
# address at each end, multicast off (discovery must work from the deployment's unicast
# peers alone), lo up in both.
veth_pair() {
  ip link add "$2" type veth peer name "$5" || fail "veth pair"
  ip link set "$2" netns "$1" && ip link set "$5" netns "$4" || fail "move veth"
  veth_end_up "$1" "$2" "$3"
  veth_end_up "$4" "$5" "$6"
}

veth_end_up() {  # NS DEV ADDR
  ip -n "$1" addr add "$3/24" dev "$2" || fail "address on $2"
  ip -n "$1" link set "$2" multicast off up || fail "link up $2"
  ip -n "$1" link set lo up || fail "lo up"
}

# --- the simulated stack (deploy/sim.yaml) ---------------------------------------------------

# start_sim_stack SIM: `harc launch --all` of a copy of SIM on $domain, output in
# $work/launch.log; its pid is sim_pid and joins pids.
start_sim_stack() {
  sed "s/^domain_id: .*/domain_id: $domain/" "$1" >"$work/sim.yaml"
  # Parameter files are named relative to the deployment file: the copy sees the originals.
  ln -s "$(dirname "$1")/params" "$work/params"
  "$HARC" launch "$work/sim.yaml" --all --runtime-dir "$work/launch" >"$work/launch.log" 2>&1 &
  sim_pid=$!
  pids+=("$sim_pid")
}

# wait_for_sim_stack SIM SECONDS: up means every component of SIM reports health and the UR
# bridge (the last process to come up) streams /ur/joint_states; fail otherwise.
wait_for_sim_stack() {
  local components up=0
  components=$(grep -oE 'components: \[[^]]*\]' "$1" | tr ',' '\n' | grep -c .)
  for _ in $(seq "$2"); do
    if "$HARC" topic info /harc/health --wait 1 2>/dev/null | grep -q "^Publisher count: $components$"; then
      up=1
      break
    fi
  done
  [ $up = 1 ] || fail "the $components components of the simulated stack did not all come up in $2 s"
  "$HARC" topic echo /ur/joint_states -n 1 --wait 5 --timeout 20 >/dev/null 2>&1 ||
    fail "the simulated stack did not start streaming /ur/joint_states"
}
