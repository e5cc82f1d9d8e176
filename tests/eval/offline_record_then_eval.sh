#!/usr/bin/env bash
# A short simulated log through canyon-offline --record and canyon-eval. What must hold:
#  - canyon-eval's Table 2 (real-time and smoothed FGO) on the recording equals canyon-offline's,
#    used time included; its window sweep over three recordings equals canyon-offline --sweep
#    (used time excepted: those are other runs);
#  - every PNG is made and is a PNG, next to its CSV tables; --json is valid JSON with the table;
#  - missing or malformed inputs and an impossible plot exit non-zero with a message saying what.
# usage: offline_record_then_eval.sh SIMULATE OFFLINE EVAL WORK_DIR
set -euo pipefail
simulate=$1 offline=$2 eval=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
# The lines of a table, from its title to the next blank line.
block() { awk -v t="$2" 'index($0, t) == 1 { on = 1 } on && $0 == "" { exit } on { print }' "$1"; }
# expect_failure CODE PATTERN command...: the command exits with CODE and says PATTERN on stderr.
expect_failure() {
  local code=$1 pattern=$2
  shift 2
  set +e
  "$@" > /dev/null 2> stderr.txt
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || { cat stderr.txt >&2; fail "'$*' exited $rc, expected $code"; }
  grep -qF -- "$pattern" stderr.txt || { cat stderr.txt >&2; fail "'$*' did not say '$pattern'"; }
}

"$simulate" 60 sim.log true_errors.csv
"$offline" sim.log -w 10 --sweep 1,5,batch --record rec --quiet-issues > offline.txt
for w in 1 5 batch; do
  "$offline" sim.log -e fgo-tc -w "$w" --record "sweep_$w" --quiet-issues > /dev/null
done
"$eval" rec --truth sim.log --sweep sweep_1 sweep_5 sweep_batch --plots plots \
  --residual-window 20 --residual-window 40 --true-errors true_errors.csv > eval.txt
cat eval.txt

for title in "Real-time estimates" "Smoothed FGO estimates"; do
  [ "$(block eval.txt "$title" | wc -l)" -eq 9 ] || fail "canyon-eval printed no complete '$title' table"
  diff <(block offline.txt "$title") <(block eval.txt "$title") || fail "'$title' differs from canyon-offline's"
done
for title in "FGO-TC window sweep, real-time" "FGO-TC window sweep, smoothed"; do
  [ "$(block eval.txt "$title" | wc -l)" -eq 9 ] || fail "canyon-eval printed no complete '$title' table"
  diff <(block offline.txt "$title" | grep -v '^used time') <(block eval.txt "$title" | grep -v '^used time') ||
    fail "'$title' differs from canyon-offline --sweep"
done
grep -q "GPS fgo-tc residuals" eval.txt || fail "no GPS residual mixture printed"
grep -q "BeiDou true errors" eval.txt || fail "no BeiDou true-error mixture printed"

for png in trajectory_lc trajectory_tc error_cdf window_sweep residuals_fgo-tc_20s residuals_fgo-tc_40s \
           true_errors_20s true_errors_40s; do
  [ -s "plots/$png.png" ] || fail "plots/$png.png was not written"
  [ "$(head -c 4 "plots/$png.png" | tail -c 3)" = "PNG" ] || fail "plots/$png.png is not a PNG"
done
for csv in enu_tracks errors_2d error_cdf sweep_errors residual_histograms residual_curves residual_mixtures; do
  [ "$(wc -l < "plots/$csv.csv")" -gt 1 ] || fail "plots/$csv.csv is empty"
done

"$eval" rec --truth sim.log --json > eval.json
python3 - eval.json offline.txt <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
labels = [c["label"] for c in report["realtime"]]
assert labels == ["ekf-lc", "ekf-tc", "fgo-lc 10 s", "fgo-tc 10 s"], labels
# The JSON mean is the table's, unrounded.
rows = [l for l in open(sys.argv[2]) if l.startswith("2D mean")]
table = [float(v) for v in rows[0].split()[2::2]]
assert all(abs(c["mean_m"] - t) <= 0.005 + 1e-9 for c, t in zip(report["realtime"], table)), (report, table)
assert len(report["mixtures"]) >= 2
PY

expect_failure 1 "no_such_recording" "$eval" no_such_recording --truth sim.log
expect_failure 1 "no_such.log" "$eval" rec --truth no_such.log
cp -r rec bad
awk -F, 'BEGIN { OFS = "," } NR == 5 { $5 = "abc" } { print }' rec/estimates.csv > bad/estimates.csv
expect_failure 1 "bad/estimates.csv:5: column x:" "$eval" bad --truth sim.log
expect_failure 3 "plot failed" "$eval" rec --truth sim.log --plots plots_bad --plot-scripts "$work/no_scripts"
expect_failure 2 "--residual-window" "$eval" rec --truth sim.log --residual-window -5
expect_failure 2 "recording" "$eval" --truth sim.log
"$eval" --help | grep -q -- "--residual-epoch" || fail "--help does not list --residual-epoch"

# --timing: one row per estimator, as many updates as the estimator processed epochs.
"$offline" sim.log -w 10 --timing --quiet-issues > timing.txt
epochs=$(awk '$1 == "epochs" { print $2; exit }' timing.txt)
for e in ekf-lc ekf-tc fgo-lc fgo-tc; do
  updates=$(block timing.txt "Time per update:" | awk -v e=$e '$1 == e { print $(e ~ /^fgo/ ? 4 : 2) }')
  [ -n "$updates" ] && [ "$updates" -ge "$epochs" ] || fail "--timing: $e has '$updates' updates for $epochs epochs"
done
echo "PASS"
