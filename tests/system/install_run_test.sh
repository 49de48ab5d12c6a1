#!/usr/bin/env bash
# The bridge package as a BeagleBone gets it (issue 16 item 5): `cmake --install --component
# bridge` into a scratch prefix, then `harc run can_bridge walker_can_sim` from a directory
# outside the source tree with HARC_COMPONENT_PATH and HARC_DATA_DIR unset: the plugins must
# come from <prefix>/lib/harc, the device file from <prefix>/share/harc, both components come
# up, the bridge configures the simulated drives, and SIGINT stops it within 1 s. Also: the
# bridge component holds no full-profile plugin, no installed file names the source or
# build tree (binaries stripped, as in the Debian packages), and every RPATH/RUNPATH is
# $ORIGIN-relative.
#   install_run_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(readlink -f "$1")
source=$(readlink -f "$2")
work=$(mktemp -d /tmp/harc_install_run.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*"
  [ -f "$work/out.log" ] && { echo "--- harc output"; cat "$work/out.log"; }
  exit 1
}
prefix=$work/usr

cmake --install "$build" --component bridge --prefix "$prefix" --strip >"$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "cmake --install --component bridge failed"; }
for f in bin/harc lib/harc/can_bridge.so lib/harc/walker_can_sim.so lib/libharc_runtime.so \
  share/harc/deploy/walker/walker_can.yaml share/harc/deploy/walker_sim.yaml; do
  [ -f "$prefix/$f" ] || fail "the bridge install lacks $f"
done
for f in lib/harc/walker_arbitration.so lib/harc/skeleton_forecaster.so \
  share/harc/components/skeleton_forecaster/models; do
  [ -e "$prefix/$f" ] && fail "the bridge install holds $f, which belongs to the full package"
done

# No installed file, text or (stripped, as the Debian packages are) binary, names the source or
# build tree.
hits=$(grep -rl -e "$source" -e "$build" "$prefix")
[ -z "$hits" ] || fail "installed files name the source or build tree: $hits"
# Every ELF file's RPATH/RUNPATH is $ORIGIN-relative, and at least harc and the plugins have one.
elves=0
while IFS= read -r -d '' f; do
  head -c 4 "$f" | grep -q $'\x7fELF' || continue
  elves=$((elves + 1))
  paths=$(readelf -d "$f" | sed -n 's/.*(\(RPATH\|RUNPATH\)).*\[\(.*\)\]/\2/p')
  case "$f" in
  */bin/harc | */lib/harc/*.so) [ -n "$paths" ] || fail "$f has no RPATH/RUNPATH" ;;
  esac
  IFS=: read -r -a list <<<"$paths"
  for p in "${list[@]}"; do
    case "$p" in '$ORIGIN'*) ;; *) fail "$f: RPATH entry '$p' is not \$ORIGIN-relative" ;; esac
  done
done < <(find "$prefix" -type f -print0)
[ "$elves" -ge 5 ] || fail "only $elves ELF files installed"

# Run from outside the source tree, with nothing pointing at the build.
mkdir -p "$work/elsewhere"
cd "$work/elsewhere" || fail "cd"
export XDG_RUNTIME_DIR=$work
export HARC_DOMAIN_ID=${HARC_TEST_DOMAIN_ID:-57}
# A private user-space CAN bus: the default port may be in use by another run on this machine.
bus=udp-bus:127.0.0.1:$((28000 + ($$ % 500) * 8))/8
env -u HARC_COMPONENT_PATH -u HARC_DATA_DIR -u LD_LIBRARY_PATH \
  "$prefix/bin/harc" run can_bridge walker_can_sim \
  -p "can_bridge.transport:=$bus" -p "walker_can_sim.transport:=$bus" >"$work/out.log" 2>&1 &
pid=$!
want=("device file $prefix/share/harc/deploy/walker/walker_can.yaml"
      "simulated walker bus on"
      "(node 1) configured and started" "(node 2) configured and started"
      "(node 3) configured and started" "(node 4) configured and started")
for _ in $(seq 1 150); do
  all=1
  for w in "${want[@]}"; do grep -qF "$w" "$work/out.log" || all=0; done
  [ $all -eq 1 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
for w in "${want[@]}"; do grep -qF "$w" "$work/out.log" || { kill -9 $pid 2>/dev/null; fail "no line with '$w'"; }; done
sleep 0.5
kill -0 $pid 2>/dev/null || fail "harc exited before SIGINT"
t0=$(date +%s%N)
kill -INT $pid
wait $pid
rc=$?
ms=$((($(date +%s%N) - t0) / 1000000))
[ $rc -eq 0 ] || fail "harc exited with $rc after SIGINT (expected 0)"
[ $ms -le 1000 ] || fail "harc took $ms ms to stop after SIGINT (limit 1000)"
echo "installed run: both components up, drives configured, stopped in $ms ms after SIGINT"
echo "install run test: OK"
