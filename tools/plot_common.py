"""Shared reading for the ecodrive plot scripts (plot_compare.py, plot_time_distance.py, plot_sweep.py).

A compare folder DIR holds one subfolder per controller with the outputs of `ecodrive run --out DIR`:
  DIR/<controller>/trace.csv     per step; read by column name (order does not matter)
  DIR/<controller>/summary.json  the run's summary (optional here: titles and legends)
  DIR/<controller>/signals.csv   signal_id,position_m,t_start_s,t_end_s,state: the states SUMO showed at the
                                 ego's link of every signal on its route (optional, see read_signals)
  DIR/<controller>/stop_signs.csv  stop_id,position_m (optional)
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (pyenv's python3 does not see it).
"""
import csv
import json
import math
import argparse
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")  # no display on CI or the cluster
    import matplotlib.pyplot as plt  # noqa: F401 (the scripts import plt from here, after the backend is set)
except ImportError as e:
    sys.exit(f"{os.path.basename(sys.argv[0])}: {e}: install Debian's python3-matplotlib "
             "(sudo apt-get install python3-matplotlib, or tools/setup.sh) and run with /usr/bin/python3")

# Plots list the controllers in this order, then any other, alphabetically; one colour each in every plot.
CONTROLLER_ORDER = ["baseline", "glosa", "eco-approach", "dp-mpc"]
CONTROLLER_COLORS = {"baseline": "C0", "glosa": "C2", "eco-approach": "C1", "dp-mpc": "C3"}
DENSITY_ORDER = ["none", "light", "medium", "heavy"]
KMH_PER_MPS = 3.6

# SUMO link states (one character): red, red-yellow, yellow; everything else (G, g, s, o, O, -) lets the car go
# or is no signal.
RED_STATES = set("rRu")
YELLOW_STATES = set("yY")


def fail(msg):
    sys.exit(f"{os.path.basename(sys.argv[0])}: {msg}")


def warn(msg):
    print(f"{os.path.basename(sys.argv[0])}: warning: {msg}", file=sys.stderr)


def controller_color(name, index):
    return CONTROLLER_COLORS.get(name, f"C{(index + 4) % 10}")


def line_width(index, count):
    """Wider lines first: a controller that drives exactly like another (glosa with no signal in range, say)
    must not hide it."""
    return 1.0 + 1.2 * (count - 1 - index) / max(1, count - 1)


# Two egos closer than this share of the route at the same time draw one curve on a plot of the route (a pixel
# is about 0.15 % of it): the later one is drawn dashed over the other when they do so for ON_PATH_SHARE of its steps.
ON_PATH_ROUTE_SHARE = 0.002
ON_PATH_SHARE = 0.5


def path_share(tx, ty):
    """The share of x's steps at which y, at the same SUMO time, was within ON_PATH_ROUTE_SHARE of the route."""
    near_m = ON_PATH_ROUTE_SHARE * (max(tx["distance_m"]) - min(tx["distance_m"]))
    y_at = {round(t, 2): d for t, d in zip(ty["time_s"], ty["distance_m"])}
    near = sum(1 for t, d in zip(tx["time_s"], tx["distance_m"])
               if round(t, 2) in y_at and abs(y_at[round(t, 2)] - d) <= near_m)
    return near / len(tx["time_s"])


def on_path_of(controllers, traces, x):
    """(the first controller before x whose curve x's lies on, share of x's steps), or (None, 0): glosa with no
    signal in range drives as the baseline."""
    for y in controllers[:controllers.index(x)]:
        share = path_share(traces[x], traces[y])
        if share >= ON_PATH_SHARE:
            return y, share
    return None, 0.0


def overlap_report(controllers, traces):
    """'curves on another: glosa on baseline 97 %' (drawn dashed over it), or 'curves on another: none'."""
    pairs = []
    for x in controllers:
        y, share = on_path_of(controllers, traces, x)
        if y:
            pairs.append(f"{x} on {y} {100.0 * share:.0f} %")
    return f"curves on another: {', '.join(pairs) or 'none'}"


def curve_style(controllers, traces, x):
    """(color, line width, line style, legend suffix) of controller x's curves. A curve that lies on an earlier
    one is drawn dashed over it, so that both colours show, and its legend entry says so."""
    i = controllers.index(x)
    y, share = on_path_of(controllers, traces, x)
    if not y:
        return controller_color(x, i), line_width(i, len(controllers)), "-", ""
    return (controller_color(x, i), line_width(i, len(controllers)), (0, (4, 4)),
            f" (dashed: on {y}'s path {100.0 * share:.0f} % of the time)")


def order_controllers(names):
    known = [c for c in CONTROLLER_ORDER if c in names]
    return known + sorted(n for n in names if n not in CONTROLLER_ORDER)


def order_densities(names):
    known = [d for d in DENSITY_ORDER if d in names]
    return known + [n for n in names if n not in DENSITY_ORDER]


def read_csv(path, required, numeric=()):
    """Rows of a CSV file as a dict of columns, selected by header name.

    required: columns that must be there; numeric: those of them (and of the optional ones present) parsed as
    floats, an empty cell giving NaN. Exits with the file, line and column on any problem.
    """
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            missing = [c for c in required if c not in header]
            if missing:
                fail(f"{path}: column(s) {', '.join(missing)} missing (header: {','.join(header)})")
            cols = {c: [] for c in header}
            for line, row in enumerate(reader, start=2):
                for c in header:
                    v = row.get(c)
                    if c in numeric:
                        try:
                            cols[c].append(float(v) if v not in (None, "") else math.nan)
                        except ValueError:
                            fail(f"{path}:{line}: column {c} = '{v}': expected a number")
                    else:
                        cols[c].append(v if v is not None else "")
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return cols


def find_controllers(folder):
    """Controller subfolders of a compare folder that hold a trace.csv, in plotting order."""
    if not os.path.isdir(folder):
        fail(f"{folder}: not a folder")
    names = [n for n in os.listdir(folder) if os.path.isfile(os.path.join(folder, n, "trace.csv"))]
    if not names:
        fail(f"{folder}: no <controller>/trace.csv inside (expected the --out folder of `ecodrive compare` or run)")
    return order_controllers(names)


TRACE_REQUIRED = ["time_s", "distance_m", "speed_mps", "soc"]
TRACE_NUMERIC = ["time_s", "distance_m", "speed_mps", "soc", "fuel_cum_g", "fuel_rate_gps", "signal_dist_m"]


def read_trace(folder, controller):
    path = os.path.join(folder, controller, "trace.csv")
    t = read_csv(path, TRACE_REQUIRED, TRACE_NUMERIC)
    if not t["time_s"]:
        fail(f"{path}: no rows")
    if "fuel_cum_g" not in t:
        if "fuel_rate_gps" not in t:
            fail(f"{path}: neither fuel_cum_g nor fuel_rate_gps: no fuel to plot")
        # Integrate the rate over the steps (rectangle rule, as the run accumulates it).
        cum, total, prev = [], 0.0, t["time_s"][0]
        for ti, r in zip(t["time_s"], t["fuel_rate_gps"]):
            total += (0.0 if math.isnan(r) else r) * (ti - prev)
            prev = ti
            cum.append(total)
        t["fuel_cum_g"] = cum
    t["path"] = path
    return t


def read_summary(folder, controller):
    path = os.path.join(folder, controller, "summary.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        warn(f"{path}: {e} (ignored)")
        return None


def signals_from_trace(trace):
    """Signal positions and the states of the next signal ahead, from trace.csv alone.

    Position: distance_m + signal_dist_m (median over the rows); intervals: runs of rows with the same signal
    ahead and the same state. Only covers the time a signal was the next one ahead.
    """
    if "signal_id" not in trace or "signal_dist_m" not in trace:
        return {}, []
    positions, intervals = {}, []
    current = None  # [id, state, t_start, t_last]
    times = trace["time_s"]
    dt = (times[-1] - times[0]) / max(1, len(times) - 1)
    for i, sid in enumerate(trace["signal_id"]):
        d = trace["signal_dist_m"][i]
        state = (trace.get("signal_state") or [""] * len(times))[i][:1]
        if sid and not math.isnan(d):
            positions.setdefault(sid, []).append(trace["distance_m"][i] + d)
        key = (sid, state)
        if current and (current[0], current[1]) == key:
            current[3] = times[i]
            continue
        if current and current[0]:
            intervals.append((current[0], current[2], current[3] + dt, current[1]))
        current = [sid, state, times[i], times[i]]
    if current and current[0]:
        intervals.append((current[0], current[2], current[3] + dt, current[1]))
    pos = {s: sorted(v)[len(v) // 2] for s, v in positions.items()}
    return pos, [(s, pos[s], a, b, st) for s, a, b, st in intervals if s in pos]


def read_signals(folder, controller, trace):
    """(positions {signal_id: m}, intervals [(signal_id, position_m, t_start_s, t_end_s, state)], from_file)."""
    path = os.path.join(folder, controller, "signals.csv")
    if not os.path.isfile(path):
        pos, intervals = signals_from_trace(trace)
        return pos, intervals, False
    c = read_csv(path, ["signal_id", "position_m", "t_start_s", "t_end_s", "state"],
                 ["position_m", "t_start_s", "t_end_s"])
    pos, intervals = {}, []
    for s, p, a, b, st in zip(c["signal_id"], c["position_m"], c["t_start_s"], c["t_end_s"], c["state"]):
        pos[s] = p
        intervals.append((s, p, a, b, st[:1]))
    return pos, intervals, True


def read_stop_signs(folder, controller):
    """[(stop_id, position_m)] from stop_signs.csv, or None when the run did not write one."""
    path = os.path.join(folder, controller, "stop_signs.csv")
    if not os.path.isfile(path):
        return None
    c = read_csv(path, ["stop_id", "position_m"], ["position_m"])
    return list(zip(c["stop_id"], c["position_m"]))


def route_features(folder, controllers, traces):
    """Signal positions and stop signs of the route, from the first controller that wrote them to files."""
    signals, stops, from_file = {}, None, False
    for x in controllers:
        pos, _, ff = read_signals(folder, x, traces[x])
        if ff and not from_file:
            signals, from_file = pos, True
        elif not from_file:
            for s, p in pos.items():
                signals.setdefault(s, p)
        if stops is None:
            stops = read_stop_signs(folder, x)
    if not from_file and signals:
        warn(f"{folder}: no <controller>/signals.csv: signal positions taken from trace.csv (distance_m + "
             "signal_dist_m)")
    if stops is None:
        warn(f"{folder}: no <controller>/stop_signs.csv: stop signs not marked")
        stops = []
    return signals, stops


def load_compare(description):
    """Command line (a compare folder, --out, --title) and the folder's runs: (args, controllers, traces, signals,
    stops), shared by the plots of one compare."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("dir")
    ap.add_argument("--out", default="")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    controllers = find_controllers(a.dir)
    traces = {x: read_trace(a.dir, x) for x in controllers}
    signals, stops = route_features(a.dir, controllers, traces)
    return a, controllers, traces, signals, stops


def describe_run(folder, controllers):
    """'smoke, density medium, seed 2' from the summaries, else the folder's name."""
    for x in controllers:
        s = read_summary(folder, x)
        if s and "corridor" in s:
            parts = [str(s["corridor"])]
            if "density" in s:
                parts.append(f"density {s['density']}")
            if "seed" in s:
                parts.append(f"seed {s['seed']}")
            if s.get("strict"):
                parts.append("strict")
            return ", ".join(parts)
    return os.path.basename(os.path.abspath(folder))


def legend_report(fig, legend, axes):
    """'legend: N entries, clear of the plots' (or 'over a plot', or 'cut by the figure's edge'), measured on the
    laid-out figure: a legend that lies over an axes can hide a curve, one wider than the figure loses its
    entries' ends."""
    fig.canvas.draw()
    box = legend.get_window_extent()
    frame = fig.bbox
    if box.x0 < frame.x0 or box.x1 > frame.x1 or box.y0 < frame.y0 or box.y1 > frame.y1:
        where = "cut by the figure's edge"
    elif any(box.overlaps(ax.get_window_extent()) for ax in axes):
        where = "over a plot"
    else:
        where = "clear of the plots"
    return f"legend: {len(legend.get_texts())} entries, {where}"


def save(fig, out):
    """Writes the PNG through a temporary name, so a failed plot never leaves half a file behind."""
    tmp = out + ".partial.png"
    try:
        fig.savefig(tmp, dpi=110, format="png")
        os.replace(tmp, out)
    except OSError as e:
        fail(f"{out}: {e.strerror}")
    print(f"wrote {out}")


def results_table(description, required):
    """A results-table plot's command line (DIR, --out, --title) and DIR/results.csv: (args, path, columns),
    the SoC-corrected fuel and the travel time parsed as numbers."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("dir")
    ap.add_argument("--out", default="")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    path = os.path.join(a.dir, "results.csv")
    return a, path, read_csv(path, required, ["fuel_corrected_g", "travel_time_s"])
