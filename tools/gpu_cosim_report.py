#!/usr/bin/env python3
"""The report of tools/gpu_cosim.sh: reads WORK/<run>/<backend>/{wall_s, CONTROLLER/summary.json} and writes
a table of every run and where its wall time went, the backends' summaries side by side per run (same fuel to 0.1 g, SoC-corrected fuel,
travel time, stops and violations, or what differs, with the first differing trace row of dp-mpc), and all
summaries as one JSON.

  gpu_cosim_report.py WORK RUNS BACKENDS TABLE_OUT DIFF_OUT JSON_OUT
  (RUNS: "urban:none mixed:none", BACKENDS: "cuda cpu-parallel")
"""
import json
import pathlib
import sys

CONTROLLERS = ("baseline", "glosa", "dp-mpc")
# Compared between backends: (key, format). Fuel to 0.1 g; the counts exactly.
SAME_KEYS = (("complete", "{}"), ("fuel_g", "{:.1f}"), ("fuel_corrected_g", "{:.1f}"), ("travel_time_s", "{:.1f}"),
             ("stops", "{}"), ("red_light_violations", "{}"), ("collisions", "{}"), ("teleports", "{}"))


def load(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as e:
        return {"complete": False, "error": f"{path}: {e}"}


def fmt(v, spec="{:.3g}"):
    return "-" if v is None else spec.format(v)


def table_rows(work, runs, backends):
    rows = ["run             backend       controller  done  fuel_g  corr_g  travel_s  stops  red/col/tel  solves"
            "  ms_mean  ms_var   ms_max   wall_s  rtf    compare_wall_s"]
    for run in runs:
        for b in backends:
            d = work / run.replace(":", "-") / b
            wall = (d / "wall_s").read_text().strip() if (d / "wall_s").exists() else "-"
            for c in CONTROLLERS:
                s = load(d / c / "summary.json")
                viol = f"{s.get('red_light_violations', '-')}/{s.get('collisions', '-')}/{s.get('teleports', '-')}"
                rows.append(
                    f"{run:15s} {b:13s} {c:11s} {str(s.get('complete', False))[0]:4s}  {fmt(s.get('fuel_g'), '{:6.1f}')}"
                    f"  {fmt(s.get('fuel_corrected_g'), '{:6.1f}')}  {fmt(s.get('travel_time_s'), '{:8.1f}')}"
                    f"  {fmt(s.get('stops'), '{:5d}')}  {viol:11s}  {fmt(s.get('solves'), '{:6d}')}"
                    f"  {fmt(s.get('solver_ms_mean'), '{:7.3f}')}  {fmt(s.get('solver_ms_var'), '{:7.3f}')}"
                    f"  {fmt(s.get('solver_ms_max'), '{:7.3f}')}  {fmt(s.get('wall_s'), '{:7.2f}')}"
                    f"  {fmt(s.get('real_time_factor'), '{:6.1f}')} {wall}")
                if s.get("error"):
                    rows.append(f"    error: {s['error']}")
    return rows


# The run summary's wall_split, in this order: where each run's wall time went.
SPLIT_KEYS = (("setup_s", "setup"), ("sumo_s", "sumo"), ("forecast_s", "forecast"), ("horizon_solves_s", "solves"),
              ("corridor_dp_s", "corridor"), ("drive_other_s", "other"))


def split_rows(work, runs, backends):
    rows = ["", "wall time split [s] (setup: SUMO's start, warm-up, set-up; then the drive: SUMO's calls, the SPaT",
            "forecast, the horizon solves, the corridor DP, the rest of the controller, plant and trace)",
            "run             backend       controller   wall_s  " + "  ".join(f"{label:>9s}" for _, label in SPLIT_KEYS)]
    for run in runs:
        for b in backends:
            for c in CONTROLLERS:
                s = load(work / run.replace(":", "-") / b / c / "summary.json")
                w = dict(s.get("wall_split") or {})
                # the controller's own work beyond its solves belongs to the rest
                if w:
                    w["drive_other_s"] = w.get("drive_other_s", 0.0) + w.get("controller_s", 0.0) - \
                        w.get("horizon_solves_s", 0.0) - w.get("corridor_dp_s", 0.0)
                rows.append(f"{run:15s} {b:13s} {c:11s}  {fmt(s.get('wall_s'), '{:7.2f}'):>7s}  "
                            + "  ".join(f"{fmt(w.get(k), '{:9.2f}'):>9s}" for k, _ in SPLIT_KEYS))
    return rows


def first_trace_difference(a, b):
    try:
        with open(a) as fa, open(b) as fb:
            header = fa.readline()
            fb.readline()
            for n, (la, lb) in enumerate(zip(fa, fb), start=2):
                if la != lb:
                    return f"first differing trace row (line {n}):\n      {header.strip()}\n      {la.strip()}\n      {lb.strip()}"
        return "traces identical over their common length"
    except OSError as e:
        return f"traces not compared: {e}"


def diff_rows(work, runs, backends):
    rows, all_same = [], True
    ref = backends[0]
    for run in runs:
        for other in backends[1:]:
            for c in CONTROLLERS:
                da, db = (work / run.replace(":", "-") / b / c for b in (ref, other))
                sa, sb = load(da / "summary.json"), load(db / "summary.json")
                diffs = [f"{k} {f.format(sa.get(k))} vs {f.format(sb.get(k))}" for k, f in SAME_KEYS
                         if f.format(sa.get(k)) != f.format(sb.get(k))]
                same = not diffs and sa.get("complete")
                all_same &= bool(same)
                verdict = "same summary" if same else ("differ: " + "; ".join(diffs) if diffs else "incomplete")
                rows.append(f"{run} {c}: {ref} vs {other}: {verdict}")
                if diffs and c == "dp-mpc":
                    rows.append("    " + first_trace_difference(da / "trace.csv", db / "trace.csv"))
    return rows, all_same


def main():
    work, runs, backends = pathlib.Path(sys.argv[1]), sys.argv[2].split(), sys.argv[3].split()
    table_out, diff_out, json_out = (pathlib.Path(p) for p in sys.argv[4:7])
    table_out.write_text("\n".join(table_rows(work, runs, backends) + split_rows(work, runs, backends)) + "\n")
    rows, all_same = diff_rows(work, runs, backends)
    rows.append(f"backends agree on every run: {'yes' if all_same else 'NO'}")
    diff_out.write_text("\n".join(rows) + "\n")
    every = {f"{run}/{b}/{c}": load(work / run.replace(":", "-") / b / c / "summary.json")
             for run in runs for b in backends for c in CONTROLLERS}
    json_out.write_text(json.dumps(every, indent=1) + "\n")
    return 0 if all_same else 1


if __name__ == "__main__":
    sys.exit(main())
