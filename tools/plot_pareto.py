#!/usr/bin/python3
"""SoC-corrected fuel vs travel time from `ecodrive pareto`: dp-mpc over its time weights, eco-approach over its grid.

usage: plot_pareto.py DIR [--out PNG] [--title TITLE]
DIR is the --out folder of `ecodrive pareto` (DIR/results.csv). Drawn: the baseline's point, every complete run of
eco-approach (dots, its tuned point of DIR/pareto.md ringed when it is given) and dp-mpc (dots labelled with gamma,
its front, the points no other of its points beats in both fuel and time, as a line), the baseline's travel time
(dotted) and its +5 % (dashed). Default PNG: DIR/pareto.png.
Needs Debian's python3-matplotlib: run with /usr/bin/python3 (or `ecodrive plot pareto DIR`).
"""
import os

from plot_common import controller_color, fail, plt, results_table, save

REQUIRED = ["controller", "label", "param", "complete", "fuel_corrected_g", "travel_time_s"]


def front(points):
    """The (time, fuel) points no other point beats in both, sorted by time (as pareto.hpp's front)."""
    keep = [p for p in points
            if not any(q[0] <= p[0] and q[1] <= p[1] and (q[0] < p[0] or q[1] < p[1]) for q in points)]
    return sorted(keep)


def main():
    a, path, c = results_table(__doc__.splitlines()[0], REQUIRED)
    rows = [{k: c[k][i] for k in REQUIRED} for i in range(len(c["controller"])) if c["complete"][i] == "true"]
    base = [r for r in rows if r["controller"] == "baseline"]
    if not base:
        fail(f"{path}: no complete baseline run")
    b = base[0]
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ax.axvline(b["travel_time_s"], color="0.5", ls=":", lw=1)
    ax.axvline(1.05 * b["travel_time_s"], color="0.5", ls="--", lw=1, label="baseline travel time +5 %")
    ax.plot([b["travel_time_s"]], [b["fuel_corrected_g"]], "s", ms=9, color=controller_color("baseline", 0),
            label="baseline")
    eco = [r for r in rows if r["controller"] == "eco-approach"]
    if eco:
        ax.plot([r["travel_time_s"] for r in eco], [r["fuel_corrected_g"] for r in eco], ".", ms=5, alpha=0.6,
                color=controller_color("eco-approach", 1), label=f"eco-approach ({len(eco)} grid points)")
        within = [r for r in eco if r["travel_time_s"] <= 1.05 * b["travel_time_s"]]
        if within:
            best = min(within, key=lambda r: r["fuel_corrected_g"])
            ax.plot([best["travel_time_s"]], [best["fuel_corrected_g"]], "o", ms=12, mfc="none",
                    color=controller_color("eco-approach", 1), label="eco-approach tuned (least fuel at <= +5 %)")
    dp = [r for r in rows if r["controller"] == "dp-mpc"]
    if dp:
        col = controller_color("dp-mpc", 2)
        ax.plot([r["travel_time_s"] for r in dp], [r["fuel_corrected_g"] for r in dp], "o", color=col,
                label="dp-mpc (gamma)")
        f = front([(r["travel_time_s"], r["fuel_corrected_g"]) for r in dp])
        ax.plot([p[0] for p in f], [p[1] for p in f], "-", color=col, lw=1.5, label="dp-mpc front")
        for r in dp:
            ax.annotate(r["param"].replace("gamma ", ""), (r["travel_time_s"], r["fuel_corrected_g"]),
                        textcoords="offset points", xytext=(5, 4), fontsize=8, color=col)
    ax.set_xlabel("travel time [s]")
    ax.set_ylabel("SoC-corrected fuel [g]")
    ax.set_title(a.title or os.path.basename(os.path.normpath(a.dir)))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    save(fig, a.out or os.path.join(a.dir, "pareto.png"))


if __name__ == "__main__":
    main()
