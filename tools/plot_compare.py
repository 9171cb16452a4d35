#!/usr/bin/python3
"""Speed, SoC and cumulative fuel vs distance for the controllers of one compare folder.

usage: plot_compare.py DIR [--out PNG] [--title TITLE]
DIR holds <controller>/trace.csv (the --out folder of `ecodrive compare`, or a sweep's OUT/<corridor>/<density>/
seed<S>); signals (dashed) and stop signs (dotted) are marked at their stop lines. Default PNG: DIR/compare.png.
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (or `ecodrive plot compare DIR`).
"""
import math
import os

from plot_common import (line_width, KMH_PER_MPS, controller_color, describe_run, load_compare, plt, read_summary,
                         save)


def legend_label(name, trace, summary):
    if summary and summary.get("complete"):
        return (f"{name}: {summary['fuel_corrected_g']:.1f} g corrected ({summary['fuel_g']:.1f} g), "
                f"{summary['travel_time_s']:.1f} s, {summary['stops']} stops")
    fuel = trace["fuel_cum_g"][-1]
    return f"{name}: {fuel:.1f} g, {trace['time_s'][-1] - trace['time_s'][0]:.1f} s" + (
        "" if summary is None else " (incomplete)")


def main():
    a, controllers, traces, signals, stops = load_compare(__doc__.splitlines()[0])

    fig, ax = plt.subplots(3, 1, figsize=(12, 9), sharex=True)
    for i, x in enumerate(controllers):
        t = traces[x]
        color, lw = controller_color(x, i), line_width(i, len(controllers))
        label = legend_label(x, t, read_summary(a.dir, x))
        ax[0].plot(t["distance_m"], [v * KMH_PER_MPS for v in t["speed_mps"]], color=color, lw=lw, label=label)
        ax[1].plot(t["distance_m"], [100.0 * s for s in t["soc"]], color=color, lw=lw)
        ax[2].plot(t["distance_m"], t["fuel_cum_g"], color=color, lw=lw)
    for s, p in sorted(signals.items(), key=lambda kv: kv[1]):
        for x in ax:
            x.axvline(p, color="0.45", ls="--", lw=0.7)
        ax[0].annotate(s, (p, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -2), textcoords="offset points",
                       fontsize=7, color="0.3", va="top", rotation=90)
    for s, p in stops:
        for x in ax:
            x.axvline(p, color="C1", ls=":", lw=1.2)
        ax[0].annotate(s, (p, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -2), textcoords="offset points",
                       fontsize=7, color="C1", va="top", rotation=90)
    ax[0].set_ylabel("speed [km/h]")
    ax[0].legend(loc="best", fontsize=8)
    ax[1].set_ylabel("SoC [%]")
    ax[2].set_ylabel("cumulative fuel [g]")
    ax[2].set_xlabel("distance along the ego route [m]")
    for x in ax:
        x.grid(alpha=0.3)
    lo = min(min(v for v in t["distance_m"] if not math.isnan(v)) for t in traces.values())
    hi = max(max(v for v in t["distance_m"] if not math.isnan(v)) for t in traces.values())
    ax[2].set_xlim(lo, hi)
    fig.suptitle(a.title or f"ecodrive compare: {describe_run(a.dir, controllers)}")
    fig.tight_layout()
    save(fig, a.out or os.path.join(a.dir, "compare.png"))


if __name__ == "__main__":
    main()
