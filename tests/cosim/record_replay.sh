#!/usr/bin/env bash
# A dp-mpc run on smoke recorded with --record-mpc, replayed by `ecodrive mpc-replay` on cpu-parallel: every
# command the same, the corridor-DP solves among them with a trip-time budget (mpc/mpc_record.hpp, format 5).
#   record_replay.sh ECODRIVE CORRIDORS_DIR WORK_DIR
set -u
exe=$1 corridors=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$exe" run --corridor "$corridors/smoke/smoke.sumocfg" --controller dp-mpc --grid coarse --backend cpu-parallel \
  --warmup-s 0 --corridor-dp on --trip-time-budget 40 --record-mpc "$work/smoke.mpc" --cache-dir "$work/cache" --quiet > "$work/run.txt" 2>&1 \
  || { cat "$work/run.txt"; echo "FAIL: the recorded run failed"; exit 1; }
grep -q '^corridor ' "$work/smoke.mpc" || { echo "FAIL: no corridor line in the record"; exit 1; }
# The trip-time budget reaches the record as the corridor solves' deadline (departure + 40 s).
awk '/^corridor /{ if ($4 > 1e29) bad = 1; n++ } END { exit !(n > 0 && !bad) }' "$work/smoke.mpc" \
  || { echo "FAIL: a corridor line without the trip's deadline"; exit 1; }
out=$("$exe" mpc-replay --record "$work/smoke.mpc" --backend cpu-parallel --cache-dir "$work/cache" 2>&1) \
  || { echo "$out"; echo "FAIL: mpc-replay failed"; exit 1; }
echo "$out"
line=$(grep -o 'commands identical to the record: [0-9]* of [0-9]*' <<< "$out") || { echo "FAIL: no comparison line"; exit 1; }
read -r same total < <(sed -E 's/.*: ([0-9]+) of ([0-9]+)/\1 \2/' <<< "$line")
((total > 10 && same == total)) || { echo "FAIL: $same of $total commands identical"; exit 1; }
grep -qE 'corridor DP: [1-9][0-9]* solves' <<< "$out" || { echo "FAIL: the replay solved no corridor DP"; exit 1; }
echo "OK: $same of $total commands identical, corridor DP replayed"
