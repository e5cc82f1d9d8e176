#!/usr/bin/env bash
# canyon-server with a journal survives kill -9 mid-stream: restarted on the same journal it
# rebuilds the vehicle, canyon-replay --resume continues after the newest epoch it holds, and the
# recording (one canyon-record across both servers) holds every real-time and final row of
# canyon-offline's run on the same log exactly once and equal to the last bit. A clean stop then
# empties the journal (the drive ended: nothing to rebuild). The Status counters continue from the
# journal: the last status counts every sample of the log once.
# usage: server_crash_equals_offline.sh BUILD_DIR WORK_DIR DOMAIN ($CANYON_EVAL_DOMAIN + 1 overrides DOMAIN)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin=$1 work=$2 domain=$3
[ -n "${CANYON_EVAL_DOMAIN:-}" ] && domain=$((CANYON_EVAL_DOMAIN + 1))
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*" >&2; for f in server1.log server2.log record.log; do [ -f $f ] && sed 's/^/  /' $f >&2; done; exit 1; }
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

"$bin/clients/sim/canyon-sim" --scenario "$root/config/scenarios/urban_canyon.yaml" -d 120 -o sim.log 2> sim.err
server=("$bin/server/canyon-server" --domain "$domain" --window 10 --journal journal.db)
check=(python3 "$root/docker/recording_check.py")

"${server[@]}" > server1.log 2>&1 & server1=$!; pids+=($server1)
"$bin/clients/record/canyon-record" -o recording --domain "$domain" --vehicle car-crash --duration 300 \
  > record.log 2>&1 & recorder=$!; pids+=($recorder)
# Paced, so that the kill lands mid-stream: at 10x the log takes 12 s.
"$bin/clients/replay/canyon-replay" sim.log --vehicle car-crash --domain "$domain" --rate 10 -q \
  > replay1.log 2>&1 & replay=$!; pids+=($replay)
for _ in $(seq 1 300); do
  [ "$("${check[@]}" count recording car-crash fgo-tc 2>/dev/null | grep -o '^[0-9]*' || echo 0)" -ge 30 ] && break
  sleep 0.1
done
kill -9 "$server1"
wait "$server1" 2>/dev/null || true
kill "$replay" 2>/dev/null || true
wait "$replay" 2>/dev/null || true
before=$("${check[@]}" count recording car-crash fgo-tc | grep -o '^[0-9]*')
epochs=$(grep -c '^GNSS' sim.log)
[ "$before" -lt "$epochs" ] || fail "the server was killed only after the whole log ($before of $epochs epochs)"

"${server[@]}" > server2.log 2>&1 & server2=$!; pids+=($server2)
grep -q . <(timeout 20 bash -c "until grep -q 'rebuilt from' server2.log; do sleep 0.1; done; echo ok") ||
  fail "the restarted server did not rebuild car-crash from its journal"
"$bin/clients/replay/canyon-replay" sim.log --vehicle car-crash --domain "$domain" --resume -q > replay2.log 2>&1 ||
  fail "the resumed replay failed: $(cat replay2.log)"
resent=$(grep -o '[0-9]* pseudorange epochs' replay2.log | grep -o '^[0-9]*')
[ "$resent" -lt "$epochs" ] && [ "$resent" -le $((epochs - before + 2)) ] ||
  fail "the resumed replay sent $resent of $epochs epochs: it did not continue after the epochs the server held"
for _ in $(seq 1 300); do
  [ "$("${check[@]}" count recording car-crash fgo-tc | grep -o '^[0-9]*')" -ge "$epochs" ] && break
  sleep 0.1
done
kill -INT "$server2"; wait "$server2" || fail "the restarted server did not stop cleanly"
kill -INT "$recorder"; wait "$recorder" || true
grep -q " 0 estimates missed" record.log || fail "the recorder counted lost estimates: $(grep 'stopped' record.log)"

"$bin/clients/offline/canyon-offline" sim.log -w 10 --record offline --quiet-issues > /dev/null
"${check[@]}" same recording car-crash offline realtime final >&2 ||
  fail "the recording across the crash differs from canyon-offline's"
"${check[@]}" epochs recording car-crash offline realtime final >&2 ||
  fail "an epoch is missing or recorded twice across the crash"
# The Status counters continue across the restart: the last status counts every sample of the log
# as taken once (received minus refused duplicates: the resumed replay sends again the IMU since the
# newest epoch the server held and that epoch's successor, at most two epochs' worth).
resent_at_most=$(( 2 * $(grep -c '^IMU' sim.log) / epochs + 4 ))
"${check[@]}" accepted recording car-crash sim.log "$resent_at_most" >&2 ||
  fail "the Status counters after the restart do not count every sample of the log once"
python3 - journal.db <<'PY' || fail "the journal still holds rows after the clean stop"
import sqlite3, sys
sys.exit(0 if sqlite3.connect(sys.argv[1]).execute("select count(*) from journal").fetchone()[0] == 0 else 1)
PY
echo "PASS: killed at $before of $epochs epochs; $resent resent; $(grep -o 'rebuilt from [0-9]* journal entries' server2.log); recording equals canyon-offline's"
