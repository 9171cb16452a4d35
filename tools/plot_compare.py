#!/usr/bin/python3
"""Speed, SoC and cumulative fuel vs distance for the controllers of one compare folder.

usage: plot_compare.py DIR [--out PNG] [--title TITLE]
DIR holds <controller>/trace.csv (the --out folder of `ecodrive compare`, or a sweep's OUT/<corridor>/<density>/
seed<S>); signals (dashed) and stop signs (dotted) are marked at their stop lines. SoC is the fraction of the
capacity, as in the summary table of `ecodrive compare`. The legend lies above the plots, over no curve.
Default PNG: DIR/compare.png. Prints the legend's entries and the SoC axis's range.
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (or `ecodrive plot compare DIR`).
"""
import math
import os

from plot_common import (KMH_PER_MPS, curve_style, describe_run, legend_report, load_compare, plt, read_summary, save,
                         overlap_report)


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
    for x in controllers:
        t = traces[x]
        color, lw, ls, same = curve_style(controllers, traces, x)
        label = legend_label(x, t, read_summary(a.dir, x)) + same
        ax[0].plot(t["distance_m"], [v * KMH_PER_MPS for v in t["speed_mps"]], color=color, lw=lw, ls=ls,
                   label=label)
        ax[1].plot(t["distance_m"], t["soc"], color=color, lw=lw, ls=ls)
        ax[2].plot(t["distance_m"], t["fuel_cum_g"], color=color, lw=lw, ls=ls)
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
    if signals:
        ax[0].plot([], [], color="0.45", ls="--", lw=0.7, label="signal (stop line)")
    if stops:
        ax[0].plot([], [], color="C1", ls=":", lw=1.2, label="stop sign")
    ax[0].set_ylabel("speed [km/h]")
    # Above the plots, so that it covers no curve.
    legend = ax[0].legend(loc="lower center", bbox_to_anchor=(0.5, 1.01), ncol=2, fontsize=8, frameon=False)
    ax[1].set_ylabel("SoC [-]")
    ax[2].set_ylabel("cumulative fuel [g]")
    ax[2].set_xlabel("distance along the ego route [m]")
    for x in ax:
        x.grid(alpha=0.3)
    lo = min(min(v for v in t["distance_m"] if not math.isnan(v)) for t in traces.values())
    hi = max(max(v for v in t["distance_m"] if not math.isnan(v)) for t in traces.values())
    ax[2].set_xlim(lo, hi)
    fig.suptitle(a.title or f"ecodrive compare: {describe_run(a.dir, controllers)}")
    fig.tight_layout()
    soc_lo, soc_hi = ax[1].get_ylim()
    print(f"compare: {legend_report(fig, legend, ax)}; {overlap_report(controllers, traces)}; SoC axis {soc_lo:.4f} to "
          f"{soc_hi:.4f}")
    save(fig, a.out or os.path.join(a.dir, "compare.png"))


if __name__ == "__main__":
    main()
