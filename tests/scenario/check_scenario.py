#!/usr/bin/python3
"""CTest scenario checks (label scenario): real co-simulations through `ecodrive run`, judged by summary.json.

usage:
  check_scenario.py run --ecodrive EXE --work DIR --corridor C --density D --controller X [--seed N] [--strict]
                        [--ini INI] [--soc-end-within D] [-- more `ecodrive run` options]
      runs `EXE run ... --out DIR/C/D` and asserts from DIR/C/D/X/summary.json: exit 0, complete, zero
      collisions, zero teleports, zero red-light violations (with --strict: SUMO's checks are off for the
      commanded ego, so the controller alone must stop at red), SoC within [battery.soc_min, battery.soc_max]
      of INI all along (soc_min, soc_max, soc_in_window; soc_start and soc_end when the run writes only those)
      and, with --soc-end-within D, soc_end within D (absolute) of soc_start.
  check_scenario.py saving --dir DIR/C/D [--controller dp-mpc] [--baseline baseline]
      asserts that both runs are complete and the controller's SoC-corrected fuel (fuel_corrected_g) is below
      the baseline's.
  check_scenario.py objective --dir DIR/C/D [--controller oracle] [--reference dp-mpc] [--gamma G]
      asserts that both runs are complete and the controller's cost of the DP's objective, gamma x SoC-corrected
      fuel + (1 - gamma) x travel time (g and s, as the stage cost weighs them), is at most the reference's.
Every failed assertion is listed, not only the first. Only the standard library: runs under any python3.
"""
import argparse
import configparser
import json
import os
import subprocess
import sys


def load_summary(path, problems):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        problems.append(f"{path}: {e.strerror}")
    except ValueError as e:
        problems.append(f"{path}: not JSON: {e}")
    return None


def key(summary, name, path, problems):
    if name not in summary:
        problems.append(f"{path}: key \"{name}\" missing")
        return None
    return summary[name]


def soc_window(ini):
    """(soc_min, soc_max) of [battery] in the vehicle INI."""
    cp = configparser.ConfigParser(inline_comment_prefixes=("#", ";"))
    try:
        with open(ini) as f:
            cp.read_file(f)
        return float(cp["battery"]["soc_min"]), float(cp["battery"]["soc_max"])
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"check_scenario: {ini}: [battery] soc_min/soc_max: {e}")


def check_run(a, extra):
    out = os.path.join(a.work, a.corridor, a.density + (f".{a.tag}" if a.tag else ""))
    os.makedirs(out, exist_ok=True)
    cmd = [a.ecodrive, "run", "--corridor", a.corridor, "--controller", a.controller, "--density", a.density,
           "--seed", str(a.seed), "--out", out, "--quiet", "--cache-dir", os.path.join(out, "cache-" + a.controller)]
    if a.strict:
        cmd.append("--strict")
    cmd += extra
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout, end="")
    problems = []
    if p.returncode != 0:
        problems.append(f"ecodrive run: exit {p.returncode}, expected 0")
    path = os.path.join(out, a.controller, "summary.json")
    s = load_summary(path, problems)
    if s is not None:
        if key(s, "complete", path, problems) is not True:
            problems.append(f"{path}: complete = {s.get('complete')}, expected true (error: {s.get('error', '')})")
        if s.get("controller", a.controller) != a.controller:
            problems.append(f"{path}: controller = {s.get('controller')}, expected {a.controller}")
        for name in ("collisions", "teleports", "red_light_violations"):
            v = key(s, name, path, problems)
            if v is not None and v != 0:
                problems.append(f"{path}: {name} = {v}, expected 0")
        if a.strict and s.get("strict") is False:
            problems.append(f"{path}: strict = false, expected true (the run ignored --strict)")
        lo, hi = soc_window(a.ini)
        if "soc_in_window" in s and s["soc_in_window"] is not True:
            problems.append(f"{path}: soc_in_window = {s['soc_in_window']}, expected true")
        names = [n for n in ("soc_min", "soc_max") if n in s] or ["soc_start", "soc_end"]
        for name in names:
            v = key(s, name, path, problems)
            if v is not None and not lo - 1e-6 <= v <= hi + 1e-6:
                problems.append(f"{path}: {name} = {v}, expected within the SoC window [{lo}, {hi}] of {a.ini}")
        if a.soc_end_within is not None:
            start, end = key(s, "soc_start", path, problems), key(s, "soc_end", path, problems)
            if start is not None and end is not None and not abs(end - start) <= a.soc_end_within:
                problems.append(f"{path}: soc_end = {end}, expected within {a.soc_end_within} of soc_start = {start}")
    return problems


def complete_summaries(a, controllers, problems):
    """Each controller's summary.json in a.dir, every one of them complete."""
    paths = {x: os.path.join(a.dir, x, "summary.json") for x in controllers}
    s = {x: load_summary(p, problems) for x, p in paths.items()}
    for x, p in paths.items():
        if s[x] is not None and s[x].get("complete") is not True:
            problems.append(f"{p}: complete = {s[x].get('complete')}, expected true")
    return paths, s


def check_saving(a):
    problems = []
    paths, s = complete_summaries(a, (a.baseline, a.controller), problems)
    if problems:
        return problems
    fuel = {x: key(s[x], "fuel_corrected_g", p, problems) for x, p in paths.items()}
    if problems:
        return problems
    saving = 100.0 * (1.0 - fuel[a.controller] / fuel[a.baseline])
    print(f"{a.dir}: {a.controller} {fuel[a.controller]:.2f} g, {a.baseline} {fuel[a.baseline]:.2f} g "
          f"SoC-corrected: saving {saving:.1f} %")
    if not fuel[a.controller] < fuel[a.baseline]:
        problems.append(f"{paths[a.controller]}: fuel_corrected_g = {fuel[a.controller]}, expected < "
                        f"{fuel[a.baseline]} ({a.baseline}, {paths[a.baseline]})")
    return problems


def check_objective(a):
    problems = []
    paths, s = complete_summaries(a, (a.reference, a.controller), problems)
    if problems:
        return problems
    cost = {}
    for x, p in paths.items():
        fuel, time = key(s[x], "fuel_corrected_g", p, problems), key(s[x], "travel_time_s", p, problems)
        if fuel is not None and time is not None:
            cost[x] = a.gamma * fuel + (1.0 - a.gamma) * time
    if problems:
        return problems
    print(f"{a.dir}: cost at gamma {a.gamma}: {a.controller} {cost[a.controller]:.3f}, "
          f"{a.reference} {cost[a.reference]:.3f}")
    if not cost[a.controller] <= cost[a.reference]:
        problems.append(f"{paths[a.controller]}: cost {cost[a.controller]:.3f}, expected <= {cost[a.reference]:.3f} "
                        f"({a.reference}, {paths[a.reference]})")
    return problems


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="check", required=True)
    r = sub.add_parser("run")
    r.add_argument("--ecodrive", required=True)
    r.add_argument("--work", required=True)
    r.add_argument("--corridor", required=True)
    r.add_argument("--density", required=True)
    r.add_argument("--controller", required=True)
    r.add_argument("--seed", type=int, default=42)
    r.add_argument("--strict", action="store_true")
    r.add_argument("--tag", default="", help="the run goes to WORK/CORRIDOR/DENSITY.TAG/CONTROLLER")
    r.add_argument("--soc-end-within", type=float, default=None)
    r.add_argument("--ini", default=os.path.join(os.path.dirname(__file__), "..", "..", "config", "vehicle.ini"))
    v = sub.add_parser("saving")
    v.add_argument("--dir", required=True)
    v.add_argument("--controller", default="dp-mpc")
    v.add_argument("--baseline", default="baseline")
    o = sub.add_parser("objective")
    o.add_argument("--dir", required=True)
    o.add_argument("--controller", default="oracle")
    o.add_argument("--reference", default="dp-mpc")
    o.add_argument("--gamma", type=float, default=0.8)
    a = ap.parse_args(argv)
    checks = {"run": lambda: check_run(a, extra), "saving": lambda: check_saving(a),
              "objective": lambda: check_objective(a)}
    problems = checks[a.check]()
    for p in problems:
        print(f"FAIL: {p}")
    if problems:
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
