#!/usr/bin/python3
"""Checks of `ecodrive sweep --engine slurm` on a real one-node Slurm cluster (tools/slurm_local.sh, started
and stopped by the CTest fixture; SLURM_CONF points at it).

usage: check_slurm.py CHECK --ecodrive EXE --fake FAKE_RUN --work DIR
  equal_local     smoke, densities none and medium, baseline and glosa: a local sweep, the same sweep through
                  Slurm, and through --shard 1/2 + --shard 2/2 + --collect give the same results.csv (timing
                  columns aside); every run has its run.json with one config_hash; Slurm really ran the tasks
                  (their Slurm output files); a second submission submits nothing; a run.json of another
                  version in the folder is refused by a resumed sweep and by --collect
  scancel_resume  a sweep of 8 slow fake runs through Slurm; scancel of one running array task: the sweep
                  reports that run (CANCELLED) and exits 1; the same command again runs that run alone and
                  completes the sweep without redoing the finished runs
Only the standard library: runs under any python3.
"""
import argparse
import csv
import glob
import json
import os
import shutil
import subprocess
import sys
import time

# Columns that measure the machine, not the run: they differ between any two runs of the same sweep (and
# the summary's wall_split.* columns).
TIMING_COLUMNS = {"wall_s", "real_time_factor", "solver_ms_mean", "solver_ms_var", "solver_ms_max"}


class CheckFailed(Exception):
    pass


def check(cond, what):
    if not cond:
        raise CheckFailed(what)


def run(cmd, expect_rc=None, timeout=600):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    if expect_rc is not None and p.returncode != expect_rc:
        raise CheckFailed(f"{' '.join(cmd)}: exit {p.returncode}, expected {expect_rc}\n"
                          f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    return p


def results(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    keep = [i for i, c in enumerate(header) if c not in TIMING_COLUMNS and not c.startswith("wall_split.")]
    return [[r[i] for i in keep] for r in rows], header


def sweep(a, out, *extra, exe=None, runs=("none,medium", "1", "baseline,glosa")):
    d, s, x = runs
    return [exe or a.ecodrive, "sweep", "--corridor", "smoke", "--densities", d, "--seeds", s, "--controllers", x,
            "--out", out, *extra]


def check_equal_local(a):
    outs = {k: os.path.join(a.work, k) for k in ("local", "slurm", "shard")}
    run(sweep(a, outs["local"], "--jobs", "2"), expect_rc=0)
    p = run(sweep(a, outs["slurm"], "--engine", "slurm", "--slurm-poll-s", "1", "--slurm-arg=--time=00:10:00"),
            expect_rc=0)
    check("submitted slurm job" in p.stderr, f"no job submitted:\n{p.stderr}")
    run(sweep(a, outs["shard"], "--shard", "1/2", "--jobs", "1"), expect_rc=0)
    run(sweep(a, outs["shard"], "--shard", "2/2", "--jobs", "1"), expect_rc=0)
    check(not os.path.exists(os.path.join(outs["shard"], "results.csv")), "a shard wrote results.csv")
    run([a.ecodrive, "sweep", "--collect", outs["shard"]], expect_rc=0)

    local, header = results(outs["local"])
    check(len(local) == 5, f"local results.csv has {len(local) - 1} runs, expected 4")
    check("config_hash" in header, f"results.csv has no config_hash column: {header}")
    check(all(r[header.index("complete")] == "true" for r in local[1:]), f"local runs not complete: {local}")
    for name in ("slurm", "shard"):
        other, _ = results(outs[name])
        check(other == local, f"results.csv of the {name} sweep differs from the local one (timings aside):\n"
                              f"local: {local}\n{name}: {other}")
    hashes = {r[header.index("config_hash")] for r in local[1:]}
    check(len(hashes) == 1 and "" not in hashes, f"config hashes of one sweep: {hashes}")
    for m in glob.glob(os.path.join(outs["slurm"], "smoke", "*", "seed1", "*", "run.json")):
        with open(m) as f:
            j = json.load(f)
        for key in ("ecodrive_version", "sumo_version", "seed", "options", "inputs", "config_hash"):
            check(key in j, f"{m}: no {key}")
        check(j["options"]["grid"] == "paper" and j["options"]["dd"] == 10.0, f"{m}: defaults missing")
        check(len(j["inputs"]["net"][0]["sha256"]) == 64, f"{m}: no net hash")
    # Slurm ran the four tasks: each wrote its Slurm output file.
    slurm_outs = glob.glob(os.path.join(outs["slurm"], "slurm", "*_*.out"))
    check(len(slurm_outs) == 4, f"Slurm output files {slurm_outs}, expected 4")
    p = run(sweep(a, outs["slurm"], "--engine", "slurm", "--slurm-poll-s", "1"), expect_rc=0)
    check("4 complete, 0 to run" in p.stderr and "submitted" not in p.stderr,
          f"a complete sweep was submitted again:\n{p.stderr}")
    # A run of another configuration in the folder (here: another ecodrive version) is refused, before
    # anything runs and by --collect.
    m = os.path.join(outs["local"], "smoke", "medium", "seed1", "glosa", "run.json")
    with open(m) as f:
        j = json.load(f)
    j["ecodrive_version"] = "v0-other"
    with open(m, "w") as f:
        json.dump(j, f)
    for cmd in (sweep(a, outs["local"], "--jobs", "2"), [a.ecodrive, "sweep", "--collect", outs["local"]]):
        p = run(cmd)
        check(p.returncode != 0 and f"{m} differ in /ecodrive_version" in p.stderr and '"v0-other"' in p.stderr,
              f"{' '.join(cmd)}: a run of another version was not refused:\n{p.stderr}")


def seconds(elapsed):
    """squeue's %M ("M:SS", "H:MM:SS" or "D-H:MM:SS") in seconds."""
    days, _, hms = elapsed.rpartition("-")
    s = 0
    for part in hms.split(":"):
        s = 60 * s + int(part)
    return s + 86400 * int(days or 0)


def running_tasks(job):
    """The job's running array tasks, the one that started last first."""
    p = run(["squeue", "--noheader", "--array", "--jobs=" + job, "--states=RUNNING", "--format=%K %M"])
    tasks = [line.split() for line in p.stdout.splitlines() if line.strip()]
    return [t for t, _ in sorted(tasks, key=lambda t: seconds(t[1]))]


def starts(log_path):
    counts = {}
    with open(log_path) as f:
        for line in f:
            counts[line.strip()] = counts.get(line.strip(), 0) + 1
    return counts


def complete_summaries(out):
    done = {}
    for p in glob.glob(os.path.join(out, "smoke", "*", "seed*", "*", "summary.json")):
        with open(p) as f:
            if json.load(f).get("complete") is True:
                st = os.stat(p)
                done[p] = (st.st_ino, st.st_mtime_ns)
    return done


def check_scancel_resume(a):
    out, log = os.path.join(a.work, "out"), os.path.join(a.work, "starts.log")
    runs = ("none,medium", "1,2", "baseline,glosa")
    cmd = sweep(a, out, "--engine", "slurm", "--slurm-poll-s", "1", "--runner-cmd", a.fake, "--fake-sleep", "6",
                "--fake-log", log, runs=runs)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    job_file = os.path.join(out, "slurm", "job")
    t_end = time.monotonic() + 120
    victim = None
    while victim is None:
        check(time.monotonic() < t_end and p.poll() is None, "no running task to cancel after 2 complete runs")
        time.sleep(0.3)
        if not os.path.exists(job_file) or len(complete_summaries(out)) < 2:
            continue
        with open(job_file) as f:
            job = f.read().strip()
        running = running_tasks(job)
        if running:
            victim = running[0]  # the youngest: it is furthest from finishing before scancel reaches it
    run(["scancel", f"{job}_{victim}"], expect_rc=0)
    _, err = p.communicate(timeout=180)
    listed = run([a.ecodrive, "sweep", *cmd[2:], "--list"], expect_rc=0).stdout.splitlines()
    key = listed[int(victim)].split("\t")[0]
    check(p.returncode == 1, f"sweep exit {p.returncode} after a cancelled task, expected 1\n{err}")
    check(f"{key}: slurm CANCELLED" in err, f"the cancelled run {key} is not reported:\n{err}")
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    check(len(rows) == 8, f"results.csv has {len(rows)} rows, expected 8")
    check(sum(r["complete"] != "true" for r in rows) == 1, f"expected one incomplete run: {rows}")
    done, before = complete_summaries(out), starts(log)
    check(len(done) == 7, f"{len(done)} complete runs after the cancel, expected 7")

    p = run(cmd, expect_rc=0, timeout=180)
    check("7 complete, 1 to run" in p.stderr, f"the resubmission did not run the cancelled run alone:\n{p.stderr}")
    after = complete_summaries(out)
    for path, stamp in done.items():
        check(after.get(path) == stamp, f"finished run {path} was redone by the resubmission")
    n = starts(log)
    d, s, x = key.split("/")[1], key.split("/")[2][len("seed"):], key.split("/")[3]
    for k, c in n.items():
        # The cancelled task may have been stopped before its runner logged a start.
        want = before.get(k, 0) + 1 if k == f"{d} {s} {x}" else before.get(k, 0)
        check(c == want, f"run '{k}' started {c} times in all, expected {want}")
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    check(len(rows) == 8 and all(r["complete"] == "true" for r in rows), f"not all complete after resubmit: {rows}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("check", choices=["equal_local", "scancel_resume"])
    ap.add_argument("--ecodrive", required=True)
    ap.add_argument("--fake", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    if not os.path.exists(os.environ.get("SLURM_CONF", "")):
        print(f"check_slurm.py: SLURM_CONF={os.environ.get('SLURM_CONF')} does not exist: the cluster fixture "
              "(tools/slurm_local.sh start) did not run", file=sys.stderr)
        return 1
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    try:
        {"equal_local": check_equal_local, "scancel_resume": check_scancel_resume}[a.check](a)
    except CheckFailed as e:
        print(f"FAIL {a.check}: {e}", file=sys.stderr)
        return 1
    print(f"OK {a.check}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
