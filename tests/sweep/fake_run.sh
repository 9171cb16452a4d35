#!/bin/sh
# A stand-in for `ecodrive run` in the sweep's tests (ecodrive sweep --runner-cmd): same command line, same
# output contract (OUT/CONTROLLER/summary.json written by rename, removed first), no SUMO. Numbers are made
# up but deterministic: SoC-corrected fuel 500 + 10 seed + 50 density-index g for baseline, x0.95 for glosa,
# x0.85 for dp-mpc; travel time 600 + seed s (+30 s dp-mpc); stops 3 (1 for dp-mpc).
# Extra options (they reach it through the sweep's pass-through, which this checks as well):
#   --fake-sleep S        take S seconds (so a test can kill the sweep midway)
#   --fake-fail D:S:X     exit 3 with a message on stderr for density D, seed S, controller X
#   --fake-log FILE       append "D S X" to FILE when starting (how often was each run started)
set -eu
[ "${1:-}" = run ] || { echo "fake_run.sh: expected 'run' first, got '${1:-}'" >&2; exit 2; }
shift
corridor= controller= density= seed= out= sleep_s=0 fail= log=
while [ $# -gt 0 ]; do
  case "$1" in
    --corridor) corridor=$2; shift 2 ;;
    --controller) controller=$2; shift 2 ;;
    --density) density=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --fake-sleep) sleep_s=$2; shift 2 ;;
    --fake-fail) fail="$fail $2"; shift 2 ;;
    --fake-log) log=$2; shift 2 ;;
    --grid|--backend) shift 2 ;;
    *) echo "fake_run.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
dir="$out/$controller"
mkdir -p "$dir"
rm -f "$dir/summary.json"
[ -z "$log" ] || echo "$density $seed $controller" >> "$log"
echo "fake run: $controller on $corridor, density $density, seed $seed"
sleep "$sleep_s"
for f in $fail; do
  if [ "$f" = "$density:$seed:$controller" ]; then
    echo "fake_run.sh: failing $density:$seed:$controller on purpose" >&2
    exit 3
  fi
done
case "$density" in none) di=0 ;; light) di=1 ;; medium) di=2 ;; heavy) di=3 ;; *) di=9 ;; esac
case "$controller" in baseline) k=1.0 ;; glosa) k=0.95 ;; dp-mpc) k=0.85 ;; *) k=1.0 ;; esac
awk -v k="$k" -v s="$seed" -v di="$di" -v x="$controller" -v c="$corridor" -v d="$density" 'BEGIN {
  f = (500 + 10 * s + 50 * di) * k
  t = 600 + s + (x == "dp-mpc" ? 30 : 0)
  printf "{\n  \"controller\": \"%s\",\n  \"complete\": true,\n  \"error\": \"\",\n", x
  printf "  \"corridor\": \"%s\",\n  \"density\": \"%s\",\n  \"seed\": %d,\n", c, d, s
  printf "  \"fuel_g\": %.4f,\n  \"fuel_corrected_g\": %.4f,\n  \"travel_time_s\": %.1f,\n", f + 1, f, t
  printf "  \"stops\": %d,\n  \"soc_start\": 0.6,\n  \"soc_end\": 0.59,\n", (x == "dp-mpc" ? 1 : 3)
  printf "  \"red_light_violations\": 0,\n  \"collisions\": 0,\n  \"teleports\": 0,\n  \"overrides\": 2,\n"
  printf "  \"override_causes\": {\"leader\": 2},\n  \"infeasible_horizons\": 0,\n"
  printf "  \"solver_ms_mean\": 1.5,\n  \"solver_ms_var\": 0.25,\n  \"solver_ms_max\": 3e0\n}\n"
}' > "$dir/.summary.json.partial"
mv "$dir/.summary.json.partial" "$dir/summary.json"
