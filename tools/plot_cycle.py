#!/usr/bin/python3
"""Plot an `ecodrive cycle` trace: speed (target and driven), SoC and cumulative fuel vs time.

usage: plot_cycle.py TRACE_CSV OUT_PNG [--title TITLE]
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (pyenv's python3 does not see it).
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # no display on CI or the cluster
import matplotlib.pyplot as plt  # noqa: E402

KMH_PER_MPS = 3.6


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    cols = {}
    for key in ("time_s", "target_mps", "speed_mps", "soc", "fuel_cum_g", "gear"):
        try:
            cols[key] = [float(r[key]) for r in rows]
        except (KeyError, ValueError) as e:
            sys.exit(f"{path}: column {key}: {e}")
    return cols


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trace")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    c = read_trace(a.trace)
    t = c["time_s"]
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    ax[0].plot(t, [v * KMH_PER_MPS for v in c["target_mps"]], color="0.6", lw=2.0, label="cycle")
    ax[0].plot(t, [v * KMH_PER_MPS for v in c["speed_mps"]], color="C0", lw=0.8, label="driven")
    ax[0].set_ylabel("speed [km/h]")
    ax[0].legend(loc="upper right")
    ax[1].plot(t, c["soc"], color="C2")
    ax[1].set_ylabel("SoC [-]")
    ax[2].plot(t, c["fuel_cum_g"], color="C3")
    ax[2].set_ylabel("cumulative fuel [g]")
    ax[2].set_xlabel("time [s]")
    for x in ax:
        x.grid(alpha=0.3)
    fig.suptitle(f"ecodrive cycle {a.title}: {c['fuel_cum_g'][-1]:.1f} g fuel")
    fig.tight_layout()
    # savefig infers the format from the name; the caller writes to a temporary name first.
    fig.savefig(a.out, dpi=110, format="png")


if __name__ == "__main__":
    main()
