#!/usr/bin/python3
"""Saving vs traffic density from a sweep, with its spread over seeds; and travel time vs baseline.

usage: plot_sweep.py DIR [--out PNG] [--title TITLE]
DIR is the --out folder of `ecodrive sweep` (DIR/results.csv). The saving of a run is 100 (1 - F / F_baseline),
F the SoC-corrected fuel, against the baseline run of the same corridor, density and seed (as in table.md).
Drawn per controller: the mean (line), +-1 sample std (band), min-max (whiskers) and each seed (dots).
One column of panels per corridor. Default PNG: DIR/sweep.png.
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (or `ecodrive plot sweep DIR`).
"""
import math
import os

from plot_common import controller_color, fail, order_controllers, order_densities, plt, results_table, save

REQUIRED = ["corridor", "density", "seed", "controller", "complete", "fuel_corrected_g", "travel_time_s"]


def paired(rows):
    """{corridor: {controller: {density: [(saving %, travel time change %)]}}}, one entry per seed."""
    base = {}
    for r in rows:
        if r["controller"] == "baseline":
            base[(r["corridor"], r["density"], r["seed"])] = r
    out = {}
    for r in rows:
        b = base.get((r["corridor"], r["density"], r["seed"]))
        if r["controller"] == "baseline" or b is None:
            continue
        if not b["fuel_corrected_g"] > 0:
            fail(f"results.csv: baseline {r['corridor']}/{r['density']}/seed{r['seed']}: fuel_corrected_g = "
                 f"{b['fuel_corrected_g']}: expected > 0")
        saving = 100.0 * (1.0 - r["fuel_corrected_g"] / b["fuel_corrected_g"])
        dtime = 100.0 * (r["travel_time_s"] / b["travel_time_s"] - 1.0)
        out.setdefault(r["corridor"], {}).setdefault(r["controller"], {}).setdefault(r["density"], []).append(
            (saving, dtime))
    return out


def stats(xs):
    n = len(xs)
    mean = sum(xs) / n
    std = math.sqrt(sum((x - mean) ** 2 for x in xs) / (n - 1)) if n > 1 else 0.0
    return mean, std, min(xs), max(xs)


def main():
    a, path, c = results_table(__doc__.splitlines()[0], REQUIRED)
    n = len(c["corridor"])
    rows = [{k: c[k][i] for k in REQUIRED} for i in range(n) if c["complete"][i] == "true"]
    if not rows:
        fail(f"{path}: no complete runs")
    data = paired(rows)
    if not data:
        fail(f"{path}: no run pairs with a complete baseline run of the same corridor, density and seed "
             "(sweep with --controllers baseline,...)")
    densities = order_densities(list(dict.fromkeys(r["density"] for r in rows)))
    corridors = list(dict.fromkeys(r["corridor"] for r in rows if r["corridor"] in data))
    seeds = len(set(r["seed"] for r in rows))

    fig, axes = plt.subplots(2, len(corridors), figsize=(max(8.5, 6.5 * len(corridors)), 8.5), sharex=True, squeeze=False)
    xs = list(range(len(densities)))
    for j, corridor in enumerate(corridors):
        controllers = order_controllers(list(data[corridor]))
        for panel, (k, label) in enumerate([(0, "SoC-corrected fuel saving vs baseline [%]"),
                                            (1, "travel time vs baseline [%]")]):
            ax = axes[panel][j]
            for i, x in enumerate(controllers):
                color = controller_color(x, i)
                offset = (i - (len(controllers) - 1) / 2.0) * 0.06  # keep whiskers of controllers apart
                px, mean, lo_b, hi_b, yerr_lo, yerr_hi = [], [], [], [], [], []
                for di, d in enumerate(densities):
                    vals = [p[k] for p in data[corridor][x].get(d, [])]
                    if not vals:
                        continue
                    m, s, mn, mx = stats(vals)
                    px.append(di + offset)
                    mean.append(m)
                    lo_b.append(m - s)
                    hi_b.append(m + s)
                    yerr_lo.append(max(0.0, m - mn))  # rounding: equal values give -1e-16
                    yerr_hi.append(max(0.0, mx - m))
                    ax.scatter([di + offset] * len(vals), vals, color=color, s=10, alpha=0.35, lw=0)
                if not px:
                    continue
                ax.fill_between(px, lo_b, hi_b, color=color, alpha=0.15, lw=0)
                ax.errorbar(px, mean, yerr=[yerr_lo, yerr_hi], color=color, marker="o", ms=5, capsize=4, lw=1.5,
                            label=x if panel == 0 else None)
            ax.axhline(0.0, color="0.4", lw=0.8)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if panel == 0:
                ax.set_title(corridor)
                ax.legend(fontsize=8)
        axes[1][j].set_xticks(xs)
        axes[1][j].set_xticklabels(densities)
        axes[1][j].set_xlabel("background traffic density")
    fig.suptitle(a.title or f"ecodrive sweep: saving vs density, {seeds} seeds\n"
                 "mean (line), ±1 sample std (band), min–max (whiskers), each seed (dots)", fontsize=11)
    fig.tight_layout()
    save(fig, a.out or os.path.join(a.dir, "sweep.png"))


if __name__ == "__main__":
    main()
