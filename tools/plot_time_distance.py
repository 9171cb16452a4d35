#!/usr/bin/python3
"""Time-distance diagram: each signal's red (and yellow) intervals as bars at its position, each controller's
trajectory over them, stop signs as dotted lines.

usage: plot_time_distance.py DIR [--out PNG] [--title TITLE]
DIR holds <controller>/trace.csv and, from the run, <controller>/signals.csv (the states SUMO showed; without
it only the states of the next signal ahead, from trace.csv, are drawn). Where controllers saw different
timings at a signal (actuated programs respond to traffic and to the ego), each one's bars are drawn side by
side, edged in its colour. Default PNG: DIR/time_distance.png.
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (or `ecodrive plot time-distance DIR`).
"""
import os

from plot_common import (line_width, RED_STATES, YELLOW_STATES, controller_color, describe_run, load_compare, plt,
                         read_signals, save, warn)

BAR_COLORS = {"red": "#d62728", "yellow": "#ffbf00"}


def colored_intervals(intervals, t_lo, t_hi):
    """{signal_id: [(t0, t1, 'red'|'yellow')]} clipped to [t_lo, t_hi], green dropped."""
    out = {}
    for s, _, a, b, st in intervals:
        kind = "red" if st in RED_STATES else "yellow" if st in YELLOW_STATES else None
        a, b = max(a, t_lo), min(b, t_hi)
        if kind and b > a:
            out.setdefault(s, []).append((round(a, 1), round(b, 1), kind))
    return out


def merge(bar_sets):
    """The union of several {signal_id: [(t0, t1, kind)]}, overlapping bars of one kind joined."""
    out = {}
    for bars in bar_sets:
        for s, v in bars.items():
            out.setdefault(s, []).extend(v)
    for s, v in out.items():
        joined = []
        for kind in ("red", "yellow"):
            for t0, t1, _ in sorted(b for b in v if b[2] == kind):
                if joined and joined[-1][2] == kind and t0 <= joined[-1][1] + 0.15:  # one step apart: one bar
                    joined[-1] = (joined[-1][0], max(joined[-1][1], t1), kind)
                else:
                    joined.append((t0, t1, kind))
        out[s] = joined
    return out


def main():
    a, controllers, traces, signals, stops = load_compare(__doc__.splitlines()[0])
    t_lo = min(t["time_s"][0] for t in traces.values())
    t_hi = max(t["time_s"][-1] for t in traces.values())
    d_lo = min(min(t["distance_m"]) for t in traces.values())
    d_hi = max(max(t["distance_m"]) for t in traces.values())
    bar_h = 0.008 * (d_hi - d_lo)  # bar thickness: readable at any route length

    per_controller = {}
    any_file = False
    for x in controllers:
        _, intervals, from_file = read_signals(a.dir, x, traces[x])
        any_file = any_file or from_file
        per_controller[x] = colored_intervals(intervals, t_lo, t_hi)
    if not any_file:
        warn(f"{a.dir}: no <controller>/signals.csv: bars show each signal only while it was the next one ahead")
        # Each trace saw a signal only on its own approach: together they show more of the one timing.
        union = merge([per_controller[x] for x in controllers])
        per_controller = {x: union for x in controllers}

    fig, ax = plt.subplots(figsize=(13, 8))
    for s, p in signals.items():
        lists = [per_controller[x].get(s, []) for x in controllers]
        same = all(sorted(v) == sorted(lists[0]) for v in lists)
        drawn = [(None, lists[0])] if same else list(zip(controllers, lists))
        for k, (x, bars) in enumerate(drawn):
            y = p + (k - (len(drawn) - 1) / 2.0) * bar_h * 1.2
            for t0, t1, kind in bars:
                edge = controller_color(x, controllers.index(x)) if x else "none"
                ax.broken_barh([(t0, t1 - t0)], (y - bar_h / 2, bar_h), facecolors=BAR_COLORS[kind], edgecolors=edge,
                               lw=0.6)
        ax.annotate(s, (1.0, p), xycoords=("axes fraction", "data"), xytext=(3, 0), textcoords="offset points",
                    fontsize=7, va="center", color="0.3")
    for s, p in stops:
        ax.axhline(p, color="C1", ls=":", lw=1.2)
        ax.annotate(s, (1.0, p), xycoords=("axes fraction", "data"), xytext=(3, 0), textcoords="offset points",
                    fontsize=7, va="center", color="C1")
    for i, x in enumerate(controllers):
        t = traces[x]
        ax.plot(t["time_s"], t["distance_m"], color=controller_color(x, i), lw=line_width(i, len(controllers)),
                label=x)
    ax.plot([], [], color=BAR_COLORS["red"], lw=6, label="red")
    ax.plot([], [], color=BAR_COLORS["yellow"], lw=6, label="yellow")
    ax.set_xlim(t_lo, t_hi)
    ax.set_ylim(d_lo, d_hi + 2 * bar_h)
    ax.set_xlabel("SUMO time [s]")
    ax.set_ylabel("distance along the ego route [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(a.title or f"ecodrive time-distance: {describe_run(a.dir, controllers)}")
    fig.tight_layout()
    save(fig, a.out or os.path.join(a.dir, "time_distance.png"))


if __name__ == "__main__":
    main()
