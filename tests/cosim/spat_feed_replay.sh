#!/usr/bin/env bash
# A dp-mpc run on smoke (medium traffic) whose SPaT messages are written with --spat-record, then the same run
# with --spat-feed of that file instead of the live signal controllers: the same summary (fuel, travel time,
# stops, red-light violations, yellow entries, collisions, infeasible horizons) and the same trace, with no
# signal unknown to the feed (cosim/spat_feed.hpp).
#   spat_feed_replay.sh ECODRIVE CORRIDORS_DIR WORK_DIR
set -u
exe=$1 corridors=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
run=(run --corridor "$corridors/smoke/smoke.sumocfg" --density medium --controller dp-mpc --grid coarse --quiet)
"$exe" "${run[@]}" --out "$work/live" --spat-record "$work/smoke.spat.jsonl" > "$work/live.txt" 2>&1 \
  || { cat "$work/live.txt"; echo "FAIL: the recorded run failed"; exit 1; }
lines=$(wc -l < "$work/smoke.spat.jsonl")
((lines > 10)) || { echo "FAIL: the feed has $lines lines"; exit 1; }
"$exe" "${run[@]}" --out "$work/feed" --spat-feed "$work/smoke.spat.jsonl" > "$work/feed.txt" 2>&1 \
  || { cat "$work/feed.txt"; echo "FAIL: the run on the feed failed"; exit 1; }
if grep -q "SPaT feed" "$work/feed.txt"; then cat "$work/feed.txt"; echo "FAIL: a signal unknown to the feed"; exit 1; fi
python3 - "$work/live/dp-mpc/summary.json" "$work/feed/dp-mpc/summary.json" <<'PY' || exit 1
import json, sys
live, feed = (json.load(open(p)) for p in sys.argv[1:3])
keys = ["complete", "fuel_g", "fuel_corrected_g", "travel_time_s", "stops", "red_light_violations", "yellow_entries",
        "collisions", "infeasible_horizons", "overrides", "soc_end"]
bad = [k for k in keys if live[k] != feed[k]]
for k in keys:
    print(f"  {k:22s} live {live[k]!s:>22s}  feed {feed[k]!s:>22s}")
if not live["complete"] or bad:
    sys.exit(f"FAIL: the summaries differ in {bad}" if bad else "FAIL: the live run is not complete")
PY
# The trace without its solver_ms column (wall-clock time).
cut -d, -f1-16,18- "$work/live/dp-mpc/trace.csv" > "$work/live.trace"
cut -d, -f1-16,18- "$work/feed/dp-mpc/trace.csv" > "$work/feed.trace"
cmp -s "$work/live.trace" "$work/feed.trace" || { echo "FAIL: the traces differ"; diff "$work/live.trace" "$work/feed.trace" | head; exit 1; }
echo "OK: $lines feed lines; the run on the feed has the live run's summary and trace"
