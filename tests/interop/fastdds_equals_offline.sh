#!/usr/bin/env bash
# Fast DDS talks to canyon: canyon-fastdds-peer (Fast DDS 2.9, fastddsgen's types, XCDR1) streams
# a 60 s simulated drive through canyon-xcdr1-bridge into canyon-server (Cyclone DDS, XCDR2),
# flow-controlled by EpochAck, and reads Estimate, SmoothedWindow and Residuals. What it received
# must equal canyon-offline's recording of the same log to the last bit (compare_with_offline.py).
# Everything stays on 127.0.0.1: config/cyclonedds-loopback.xml and config/fastdds-loopback.xml.
# usage: fastdds_equals_offline.sh BUILD_DIR PEER WORK_DIR DOMAIN ($CANYON_INTEROP_DOMAIN overrides DOMAIN)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin=$1 peer=$2 work=$3 domain=${CANYON_INTEROP_DOMAIN:-$4}
rm -rf "$work"
mkdir -p "$work/peer"
cd "$work"
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml"
export FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds-loopback.xml"
server_pid="" bridge_pid=""
trap 'for pid in $server_pid $bridge_pid; do kill "$pid" 2> /dev/null || true; done' EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in server.log bridge.log peer.log; do [ -s "$f" ] && { echo "--- $f (last lines)" >&2; tail -n 15 "$f" >&2; }; done
  exit 1
}

"$bin/clients/sim/canyon-sim" --scenario "$root/config/scenarios/urban_canyon.yaml" -d 60 -o sim.log 2> sim.err
"$bin/clients/offline/canyon-offline" sim.log --config "$root/config/canyon.yaml" -w 10 --record offline \
  --quiet-issues > /dev/null

"$bin/server/canyon-server" --domain "$domain" --estimator-config "$root/config/canyon.yaml" --window 10 \
  > server.log 2>&1 &
server_pid=$!
"$bin/clients/xcdr1-bridge/canyon-xcdr1-bridge" --domain "$domain" > bridge.log 2>&1 &
bridge_pid=$!
# Bounded below the ctest timeout, so that a run that hangs still prints the three logs.
timeout 80 "$peer" "$root/config/fastdds-loopback.xml" "$domain" sim.log demo-car peer > peer.log 2>&1 ||
  fail "canyon-fastdds-peer failed (exit $?)"
kill -TERM "$server_pid"
wait "$server_pid" || fail "canyon-server did not stop cleanly"
server_pid=""
kill -TERM "$bridge_pid"
wait "$bridge_pid" || fail "canyon-xcdr1-bridge did not stop cleanly"
bridge_pid=""
cat peer.log
python3 "$root/tests/interop/compare_with_offline.py" peer offline || fail "what Fast DDS received differs from canyon-offline's"
echo "PASS: Fast DDS peer equals canyon-offline"
