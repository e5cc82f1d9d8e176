#!/usr/bin/env bash
# The full loop over DDS: canyon-sim -> canyon-replay -> canyon-server -> canyon-record ->
# canyon-eval (scripts/serve-and-evaluate) gives the same Table 2, real-time and smoothed, as
# canyon-offline on the same log and window (the "used time" rows excepted: the server's time is
# measured in another process), also when the replay is killed mid-stream and resumed
# (canyon-replay --resume): nothing lost, nothing counted twice, and when the log comes through a
# pipe (canyon-replay --live -). Recordings round-trip exactly, so every recorded estimate must
# equal canyon-offline's to the last bit and the server must have taken every sample once.
# usage: dds_loop_equals_offline.sh BUILD_DIR WORK_DIR DOMAIN ($CANYON_EVAL_DOMAIN overrides DOMAIN)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin=$1 work=$2 domain=${CANYON_EVAL_DOMAIN:-$3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
block() { awk -v t="$2" 'index($0, t) == 1 { on = 1 } on && $0 == "" { exit } on { print }' "$1"; }

"$bin/clients/sim/canyon-sim" --scenario "$root/config/scenarios/urban_canyon.yaml" -d 90 -o sim.log 2> sim.err
"$root/scripts/serve-and-evaluate" sim.log loop --domain "$domain" --window 10 --bin "$bin" --kill-replay-after 3
"$bin/clients/offline/canyon-offline" sim.log --config "$root/config/canyon.yaml" -w 10 --record offline \
  --quiet-issues > /dev/null
"$bin/clients/eval/canyon-eval" offline --truth sim.log > offline.txt

# The same log once more, through a pipe into canyon-replay --live.
"$root/scripts/serve-and-evaluate" sim.log live --domain "$domain" --window 10 --bin "$bin" --live

for run in loop live; do
  for title in "Real-time estimates" "Smoothed FGO estimates"; do
    [ "$(block $run/table.txt "$title" | wc -l)" -ge 8 ] || fail "no complete '$title' table from the DDS $run run"
    diff <(block offline.txt "$title" | grep -v '^used time') <(block $run/table.txt "$title" | grep -v '^used time') ||
      fail "'$title' over DDS ($run) differs from canyon-offline's"
  done
done
check=(python3 "$root/docker/recording_check.py")
imu=$(grep -c '^IMU' sim.log) epochs=$(grep -c '^GNSS' sim.log)
for run in loop live; do
  "${check[@]}" same $run/recording demo-car offline realtime final >&2 ||
    fail "the DDS $run recording differs from canyon-offline's"
done
# The resumed replay sends again what the server held unprocessed: refused as duplicates.
"${check[@]}" accepted loop/recording demo-car sim.log $(( 2 * imu / epochs + 4 )) >&2 ||
  fail "the server did not take every sample of the log once across the kill"
"${check[@]}" accepted live/recording demo-car sim.log 0 >&2 || fail "the server did not take every sample of the log once"
for png in trajectory_lc trajectory_tc error_cdf; do
  [ -s "loop/plots/$png.png" ] || fail "loop/plots/$png.png was not written"
done
python3 - loop/recording/recording.sqlite <<'PY' || fail "the SQLite recording holds no estimates"
import sqlite3, sys
sys.exit(0 if sqlite3.connect(sys.argv[1]).execute("select count(*) from estimates").fetchone()[0] > 0 else 1)
PY
echo "PASS: DDS loop equals canyon-offline"
