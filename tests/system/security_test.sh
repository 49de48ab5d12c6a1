#!/usr/bin/env bash
# DDS-Security end to end on this machine (loopback, shared memory off so every sample
# crosses the secured UDP path):
#   1. `harc security create-keystore`, `create-enclave /tools`, `policy` of a deployment:
#      each process's enclave may use exactly its components' topics;
#   2. the secured deployment works: the listener hears the talker; a secured tool (/tools)
#      publishes torque that a secured witness (`harc topic echo`) receives;
#   3. a plain participant (no certificates) discovers no endpoint and matches nothing;
#      a plain `harc topic list` lists nothing of the deployment;
#   4. an intruder with a valid identity but no access control matches nothing (the bridge
#      and the witness refuse it); one with valid certificates but permissions without the
#      torque topic cannot create its writer, nor can `harc topic pub` in that enclave;
#      the witness never receives an intruder's sample (seq 777xxx);
#   5. start-up security errors are one line and exit 2 (missing enclave, tampered
#      permissions, expired certificate is covered by security_keystore_test), and a
#      deployment with a broken enclave starts nothing.
#   security_test.sh HARC INTRUDER
set -u
HARC=$(readlink -f "$1")
INTRUDER=$(readlink -f "$2")
domain=$(( 140 + $$ % 80 ))
bus_port=$(( 24000 + ($$ % 500) * 8 ))
. "$(dirname "$0")/lib.sh"
start_work security
export HARC_DOMAIN_ID=$domain
unset HARC_SECURITY_KEYSTORE HARC_SECURITY_ENCLAVE
ks=$work/ks

"$HARC" security create-keystore "$ks" >/dev/null || fail "create-keystore"
"$HARC" security create-enclave "$ks" /tools >/dev/null || fail "create-enclave /tools"
"$HARC" security check "$ks" /tools | grep -q ": ok" || fail "check /tools"

cat > "$work/secure.yaml" <<YAML
name: secure_walker
domain_id: $domain
discovery: {mode: multicast, shared_memory: false}
security: {keystore: ks}
hosts:
  local: {address: 127.0.0.1}
processes:
  - name: talker
    components: [demo_talker]
    args: [-p, "demo_talker.rate_hz:=5"]
  - name: listener
    components: [demo_listener]
  - name: bridge
    components: [walker_can_sim, can_bridge]
    enclave: /friwalk/bbb
    args: [-p, "walker_can_sim.transport:=udp-bus:127.0.0.1:$bus_port/8",
           -p, "can_bridge.transport:=udp-bus:127.0.0.1:$bus_port/8"]
YAML
# The intruder's enclave: permissions from a deployment that only listens to /chatter.
cat > "$work/intruder.yaml" <<YAML
security: {keystore: ks}
hosts: {local: {address: 127.0.0.1}}
processes:
  - {name: intruder, components: [demo_listener]}
YAML
"$HARC" security policy "$work/secure.yaml" >"$work/policy.log" 2>&1 || fail "policy"
"$HARC" security policy "$work/intruder.yaml" >>"$work/policy.log" 2>&1 || fail "policy (intruder)"
perm=$ks/enclaves/friwalk/bbb/permissions.xml
grep -q "<topic>rt/walker/wheels/state</topic>" "$perm" || fail "bridge may not publish its state"
grep -q "<topic>rq/can_bridge/enableRequest</topic>" "$perm" || fail "bridge lacks its enable service"
grep -q "<topic>\*</topic>" "$perm" && fail "the policy left a wildcard in the bridge's permissions"
grep -q "rt/walker/wheels/torque_cmd" "$ks/enclaves/intruder/permissions.xml" &&
  fail "the intruder's policy names the torque topic"
grep -q "rt/chatter" "$ks/enclaves/talker/permissions.xml" || fail "talker may not publish /chatter"
echo "policy: $(tr '\n' ' ' < "$work/policy.log")"

"$HARC" launch "$work/secure.yaml" --all --runtime-dir "$work/rt" >"$work/launch.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 200); do grep -q "\[listener\].*I heard" "$work/launch.log" && break; sleep 0.1; done
grep -q "\[listener\].*I heard" "$work/launch.log" || fail "secured listener heard nothing in 20 s"
echo "secured talker -> listener: $(grep -m1 '\[listener\].*I heard' "$work/launch.log")"

# The witness: a secured subscriber of the torque topic, as the bridge is.
HARC_SECURITY_KEYSTORE=$ks HARC_SECURITY_ENCLAVE=/tools \
  "$HARC" topic echo /walker/wheels/torque_cmd --field seq --timeout 30 --wait 4 >"$work/witness.log" 2>&1 &
witness=$!
pids+=($witness)
sleep 3

plain_list=$("$HARC" topic list --wait 3 2>&1)
echo "$plain_list" | grep -q "chatter\|walker" && fail "an unsecured harc topic list sees: $plain_list"
secure_list=$(HARC_SECURITY_KEYSTORE=$ks HARC_SECURITY_ENCLAVE=/tools "$HARC" topic list --wait 3 2>&1)
echo "$secure_list" | grep -q "/walker/wheels/torque_cmd" || fail "a secured topic list misses torque_cmd: $secure_list"

plain=$("$INTRUDER" "$domain" 4 plain)
echo "plain participant: $plain"
echo "$plain" | grep -q "publications 0 subscriptions 0 matched 0" || fail "plain participant: $plain"
noaccess=$("$INTRUDER" "$domain" 4 noaccess "$ks/enclaves/intruder")
echo "valid identity, no access control: $noaccess"
echo "$noaccess" | grep -q "matched 0 " || fail "intruder without access control matched: $noaccess"
access=$("$INTRUDER" "$domain" 3 access "$ks/enclaves/intruder")
echo "valid certificates, wrong permissions: $access"
echo "$access" | grep -q "writer no" || fail "writer created without permission: $access"
HARC_SECURITY_KEYSTORE=$ks HARC_SECURITY_ENCLAVE=/intruder timeout 10 "$HARC" topic pub \
  /walker/wheels/torque_cmd harc_msgs/msg/SteeringTorque '{seq: 777999}' --once --wait 2 \
  >"$work/pub_intruder.log" 2>&1 && fail "harc topic pub published without permission"
echo "harc topic pub in /intruder: $(tail -1 "$work/pub_intruder.log")"
# Positive control: a permitted publisher reaches the witness.
HARC_SECURITY_KEYSTORE=$ks HARC_SECURITY_ENCLAVE=/tools timeout 15 "$HARC" topic pub \
  /walker/wheels/torque_cmd harc_msgs/msg/SteeringTorque '{seq: 555}' --rate 50 -n 50 --wait 2 \
  >"$work/pub_tools.log" 2>&1 || fail "permitted topic pub failed: $(tail -2 "$work/pub_tools.log")"
for _ in $(seq 1 50); do grep -q "^555" "$work/witness.log" && break; sleep 0.1; done
grep -q "^555" "$work/witness.log" || fail "the witness did not receive the permitted torque"
grep -q "^777" "$work/witness.log" && fail "an intruder's torque reached the witness"
echo "witness: received the permitted torque, no intruder sample"

# A secured agent: a secured launcher (enclave /harc/launch, from the deployment's keystore)
# finds it; an unsecured one does not.
cat > "$work/agents.yaml" <<YAML
name: agents
domain_id: $domain
security: {keystore: ks}
hosts: {x: {address: 10.1.1.1}, y: {address: 10.1.1.2}}
processes:
  - {name: px, host: x, components: [demo_listener]}
  - {name: py, host: y, components: [demo_listener]}
YAML
sed '/^security/d' "$work/agents.yaml" > "$work/agents_plain.yaml"
for h in x y; do
  HARC_SECURITY_KEYSTORE=$ks HARC_SECURITY_ENCLAVE=/harc/agents "$HARC" agent --host $h \
    --runtime-dir "$work/rt_$h" >"$work/agent_$h.log" 2>&1 &
  pids+=($!)
done
out=$("$HARC" launch "$work/agents.yaml" --status --wait 15 2>&1) || fail "secured --status: $out"
echo "$out" | grep -q "^x: agent pid" || fail "the secured launcher does not see agent x: $out"
out=$("$HARC" launch "$work/agents_plain.yaml" --status --wait 2 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "no agent for host" || fail "an unsecured launcher reached a secured agent: $out"
echo "secured agents: seen by the secured launcher, not by a plain one"

# Start-up errors: one line, exit 2.
out=$("$HARC" run demo_talker --keystore "$ks" --enclave /absent --duration 1 2>&1); rc=$?
[ $rc -eq 2 ] && [ "$(echo "$out" | wc -l)" -eq 1 ] || fail "missing enclave: rc $rc: $out"
echo "missing enclave: $out"
cp -r "$ks/enclaves/talker" "$ks/enclaves/tampered"
sed -i 's#rt/chatter#rt/chatte*#' "$ks/enclaves/tampered/permissions.p7s"
out=$("$HARC" run demo_talker --keystore "$ks" --enclave /tampered --duration 1 2>&1); rc=$?
[ $rc -eq 2 ] && [ "$(echo "$out" | wc -l)" -eq 1 ] || fail "tampered permissions: rc $rc: $out"
echo "tampered permissions: $out"
out=$(HARC_SECURITY_ENCLAVE=/tools "$HARC" run demo_talker --duration 1 2>&1); rc=$?
[ $rc -eq 2 ] || fail "enclave without keystore: rc $rc: $out"
sed 's#enclave: /friwalk/bbb#enclave: /friwalk/nuc#' "$work/secure.yaml" > "$work/broken.yaml"
out=$("$HARC" launch "$work/broken.yaml" --all --runtime-dir "$work/rt2" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "launch with a missing enclave: rc $rc: $out"
echo "$out" | grep -q "\[talker\]\|\[listener\]" && fail "launch started processes before failing: $out"
echo "launch with a missing enclave: $out"
echo "security test: OK"
