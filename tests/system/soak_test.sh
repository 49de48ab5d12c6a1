#!/usr/bin/env bash
# A soak of deploy/sim.yaml (issue 16 item 4 e): the whole simulated stack, `harc launch
# --all`, in a network namespace of its own (its fixed ports and domain cannot meet anyone
# else's), for SECONDS (CI: 30; the 10-minute soak: 600). Resident memory of every process
# at the start (after a warm-up) and at the end, and the checks: no respawn, no process
# ended, no sample reported lost (the runtime counts dds.samples_lost in /harc/health and
# `harc node list --json` carries it), each process's growth bounded (end <= start x 1.5 + 16 MB).
#   soak_test.sh HARC [SECONDS]     (run from the source tree: parameter paths)
set -u
HARC=$(readlink -f "$1")
seconds=${2:-30}
warmup=10
ns=harc_soak_$$
domain=$(( 180 + $$ % 40 ))
. "$(dirname "$0")/lib.sh"
start_work soak
fail() { echo "FAIL: $*"; tail -30 "$work/launch.log"; exit 1; }
require_netns "$ns"
ip -n "$ns" link set lo multicast on up
ip -n "$ns" route add 224.0.0.0/4 dev lo
sed "s/^domain_id: .*/domain_id: $domain/; s#params/#$PWD/deploy/params/#" deploy/sim.yaml > "$work/sim.yaml"
ip netns exec "$ns" "$HARC" launch "$work/sim.yaml" --all --runtime-dir "$work/rt" >"$work/launch.log" 2>&1 &
launcher=$!
pids+=("$launcher")
sleep $warmup
rss() { awk '/^VmRSS/ { print $2 }' "/proc/$1/status" 2>/dev/null; }
declare -A start name
for pid in $(pgrep -P "$launcher"); do
  n=$(tr '\0' ' ' < "/proc/$pid/cmdline" | sed -n 's/.*--process \([^ ]*\).*/\1/p')
  [ -n "$n" ] || continue
  name[$pid]=$n; start[$pid]=$(rss "$pid")
done
[ "${#name[@]}" -ge 5 ] || fail "only ${#name[@]} processes running after ${warmup} s"
sleep $(( seconds - warmup > 0 ? seconds - warmup : 1 ))
printf "%-12s %10s %10s\n" process "start KiB" "end KiB"
bad=""
for pid in "${!name[@]}"; do
  end=$(rss "$pid")
  [ -n "$end" ] || { bad="$bad ${name[$pid]}(ended)"; continue; }
  printf "%-12s %10s %10s\n" "${name[$pid]}" "${start[$pid]}" "$end"
  [ "$end" -le $(( start[$pid] * 3 / 2 + 16384 )) ] || bad="$bad ${name[$pid]}(grew)"
done
nodes=$(ip netns exec "$ns" env HARC_DOMAIN_ID=$domain "$HARC" node list --json --wait 3 2>&1)
echo "$nodes" | grep -q '"/can_bridge"' || fail "harc node list does not see the stack: $(echo "$nodes" | head -c 300)"
lost=$(echo "$nodes" | grep -o '"dds.samples_lost"[^}]*' | head -3)
grep -q "restart\|giving up" "$work/launch.log" && fail "a process was respawned: $(grep -m1 'restart\|giving up' "$work/launch.log")"
[ -z "$bad" ] || fail "processes:$bad"
[ -z "$lost" ] || fail "samples lost: $lost"
echo "soak test: OK (${seconds} s, ${#name[@]} processes, no respawn, no lost samples)"
