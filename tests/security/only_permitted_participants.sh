#!/usr/bin/env bash
# canyon-server under the DDS Security profile takes samples and control requests from a permitted
# client only. The server runs with the "server" identity of scripts/make-security; then
#   - the permitted client ("client") replays a drive as car-ok and sets its window: both take effect;
#   - an open participant (no security, the loopback config), a participant of another CA with its
#     own grants (a rogue PKI), and an identity the CA signed but the permissions do not name each
#     replay a drive as their own vehicle and try to set car-ok's window: no effect (no estimates,
#     no session for their vehicle, car-ok's window unchanged).
# A recorder with the client identity watches it all. Without the profile the server says it is open.
# usage: only_permitted_participants.sh BUILD_DIR WORK_DIR DOMAIN ($CANYON_EVAL_DOMAIN + 2 overrides DOMAIN)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin=$1 work=$2 domain=$3
[ -n "${CANYON_EVAL_DOMAIN:-}" ] && domain=$((CANYON_EVAL_DOMAIN + 2))
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*" >&2; for f in server.log record.log; do [ -f $f ] && sed 's/^/  /' $f >&2; done; exit 1; }
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

"$root/scripts/make-security" pki --unlisted intruder 2> make-security.log || fail "make-security: $(cat make-security.log)"
"$root/scripts/make-security" rogue-pki --client rogue 2>> make-security.log || fail "make-security: $(cat make-security.log)"
secure_uri="file://$root/config/cyclonedds-secure.xml"
open_uri="file://$root/config/cyclonedds-loopback.xml"
# Each participant's environment: its identity under the security profile, or the open profile.
secured_as() { identity_env=(env "CYCLONEDDS_URI=$secure_uri" "CANYON_SECURITY_DIR=$work/$1" "CANYON_SECURITY_IDENTITY=$2"); }
secured_as pki server; server_env=("${identity_env[@]}")
secured_as pki client; client_env=("${identity_env[@]}")
secured_as rogue-pki rogue; rogue_env=("${identity_env[@]}")
secured_as pki intruder; unlisted_env=("${identity_env[@]}")
open_env=(env "CYCLONEDDS_URI=$open_uri")

"$bin/clients/sim/canyon-sim" --scenario "$root/config/scenarios/urban_canyon.yaml" -d 20 -o sim.log 2> sim.err
replay=("$bin/clients/replay/canyon-replay" sim.log --domain "$domain" -q)
ctl=("$bin/clients/ctl/canyon-ctl" --domain "$domain")
window_of() {  # window_of VEHICLE: car-ok's fgo-tc window as the permitted client reads it
  "${client_env[@]}" "${ctl[@]}" --vehicle "$1" --estimator fgo-tc --timeout 10 get-window --json |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["replies"][0]["window_s"])'
}

"${server_env[@]}" "$bin/server/canyon-server" --domain "$domain" --window 10 > server.log 2>&1 & server=$!; pids+=($server)
"${client_env[@]}" "$bin/clients/record/canyon-record" -o recording --domain "$domain" --duration 240 \
  > record.log 2>&1 & recorder=$!; pids+=($recorder)
grep -q . <(timeout 30 bash -c "until grep -q 'DDS: secured by DDS Security' server.log; do sleep 0.1; done; echo ok") ||
  fail "the server did not say it runs secured"

# The permitted client: its samples and its window change take effect.
"${client_env[@]}" "${replay[@]}" --vehicle car-ok > replay-ok.log 2>&1 || fail "the permitted replay failed: $(cat replay-ok.log)"
"${client_env[@]}" "${ctl[@]}" --vehicle car-ok --estimator fgo-tc --timeout 10 set-window 5 > set-ok.log 2>&1 ||
  fail "the permitted window change failed: $(cat set-ok.log)"
[ "$(window_of car-ok)" = 5 ] || fail "the permitted client's window change did not take effect"

# Each unpermitted participant: a drive of its own and a window change for car-ok, to no effect.
intruders=(open-participant rogue-pki unlisted-identity)
attempt() {
  local who=$1; shift
  local rc=0
  "$@" "${replay[@]}" --vehicle "car-$who" --match-timeout 5 --ack-timeout 5 > "replay-$who.log" 2>&1 || rc=$?
  [ $rc -ne 0 ] || fail "$who: the replay was acknowledged by the secured server"
  rc=0
  "$@" "${ctl[@]}" --vehicle car-ok --estimator fgo-tc --timeout 3 set-window 3 > "set-$who.log" 2>&1 || rc=$?
  [ $rc -ne 0 ] || fail "$who: the window change was answered by the secured server"
  echo "$who: replay and control refused"
}
attempt open-participant "${open_env[@]}"
attempt rogue-pki "${rogue_env[@]}"
attempt unlisted-identity "${unlisted_env[@]}"

[ "$(window_of car-ok)" = 5 ] || fail "an unpermitted participant changed car-ok's window"
"${client_env[@]}" "${ctl[@]}" --timeout 10 status --json > status.json || fail "the permitted client got no status"
python3 - status.json "${intruders[@]}" <<'PY' || fail "the server serves a vehicle of an unpermitted participant"
import json, sys
vehicles = {s["vehicle"] for s in json.load(open(sys.argv[1]))["statuses"]}
assert "car-ok" in vehicles, vehicles
assert not any("car-" + who in vehicles for who in sys.argv[2:]), vehicles
PY
kill -INT "$server"; wait "$server" || fail "the secured server did not stop cleanly"
kill -INT "$recorder"; wait "$recorder" || true
python3 - recording/estimates.csv "${intruders[@]}" <<'PY' || fail "the recording does not hold car-ok's estimates only"
import csv, sys
vehicles = {}
for row in csv.DictReader(open(sys.argv[1])):
    vehicles[row["vehicle_id"]] = vehicles.get(row["vehicle_id"], 0) + 1
assert vehicles.get("car-ok", 0) > 0, vehicles
assert not any("car-" + who in vehicles for who in sys.argv[2:]), vehicles
print("estimates per vehicle:", vehicles)
PY

# Without the profile the server says it is open.
"${open_env[@]}" "$bin/server/canyon-server" --domain "$domain" > open-server.log 2>&1 & opened=$!; pids+=($opened)
grep -q . <(timeout 20 bash -c "until grep -q 'DDS: open' open-server.log; do sleep 0.1; done; echo ok") ||
  fail "the server without the profile did not say it runs open: $(cat open-server.log)"
kill -INT "$opened"; wait "$opened" || true
echo "PASS: the permitted client's drive and window change took effect; ${intruders[*]} had none"
