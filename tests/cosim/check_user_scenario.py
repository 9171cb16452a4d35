#!/usr/bin/env python3
"""A user's SUMO scenario taken as written (tests/data/user_scenario).

The scenario's own additional file holds J's fixed-time program 'user_fixed' (50 s cycle; the network's own
has 60 s); EXTRA (extra.add.xml) is given only on ecodrive's command line, with a vType for the ego, two loops
and SUMO's log of J's states; the step length is set to 1 s by a --sumo-arg (the configuration says 0.1 s).

  run CONTROLLER: one `ecodrive run`, then checks from SUMO's own outputs and the run's files that
    - the scenario's program runs: every state SUMO logged for J (EXTRA's SaveTLSStates) belongs to program
      'user_fixed' and equals that program's state at that time, and so does every state the ego saw
      (signals.csv);
    - EXTRA is loaded with it: its state log and loop output exist, and a loop measured the ego with EXTRA's
      vType length (4.2 m; the demand's cars are 4.5 m);
    - the step is 1 s: summary.json's step_length_s, the trace's and the state log's time steps;
    - the ego departs at the scenario's begin (20 s) without a warm-up option.
  errors: an ego id taken by the demand, and a vType the scenario lacks, fail before SUMO starts, naming the
    option, the value and the file; so do a device and a directory named as the configuration's route file.
"""
import argparse
import csv
import json
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

BEGIN_S = 20.0
EXTRA_LENGTH_M = 4.2


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def prepare(args, name):
    work = Path(args.work) / name
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    for f in Path(args.src).iterdir():
        shutil.copy(f, work)
    shutil.copy(args.net, work / "straight.net.xml")
    return work


def ecodrive(args, work, controller, extra):
    cmd = [args.ecodrive, "run", "--corridor", str(work / "user.sumocfg"), "--controller", controller,
           "--ego-from", "WJ", "--ego-to", "JE", "--out", str(work / "out"), "--quiet"] + extra
    print("$ " + " ".join(cmd))
    return subprocess.run(cmd, cwd=work, capture_output=True, text=True)


def program_state(program, t_s):
    """State of a fixed-time tlLogic element at sim time t_s."""
    phases = [(float(p.get("duration")), p.get("state")) for p in program.findall("phase")]
    cycle = sum(d for d, _ in phases)
    x = (t_s - float(program.get("offset", "0"))) % cycle
    for d, state in phases:
        if x < d - 1e-6:
            return state
        x -= d
    return phases[-1][1]


def check_run(args):
    work = prepare(args, args.controller)
    extra = ["--ego-id", "probe", "--ego-type", "extra_type", "--sumo-arg", "--additional-files=extra.add.xml",
             "--sumo-arg", "--step-length", "--sumo-arg", "1"]
    if args.controller == "dp-mpc":
        extra += ["--grid", "coarse"]
    r = ecodrive(args, work, args.controller, extra)
    if r.returncode != 0:
        fail("ecodrive run exited %d:\n%s%s" % (r.returncode, r.stdout, r.stderr))
    out = work / "out" / args.controller
    s = json.loads((out / "summary.json").read_text())
    if not s["complete"]:
        fail("run incomplete: " + s["error"])
    if s["step_length_s"] != 1.0:
        fail("step_length_s %s, expected 1 (the --sumo-arg)" % s["step_length_s"])
    if s["depart_s"] != BEGIN_S:
        fail("depart_s %s, expected the scenario's begin %s" % (s["depart_s"], BEGIN_S))
    want_type = "extra_type" if args.controller != "dp-mpc" else "ecodrive_extra_type_commanded"
    if s["ego_type"] != want_type:
        fail("ego_type %s, expected %s" % (s["ego_type"], want_type))
    if s["red_light_violations"] != 0 or s["collisions"] != 0:
        fail("red-light violations %d, collisions %d" % (s["red_light_violations"], s["collisions"]))

    with open(out / "trace.csv") as f:
        times = [float(row["time_s"]) for row in csv.DictReader(f)]
    steps = {round(b - a, 6) for a, b in zip(times, times[1:])}
    if len(times) < 10 or steps != {1.0}:
        fail("trace time steps %s over %d rows, expected 1 s" % (sorted(steps), len(times)))

    program = ET.parse(work / "user_programs.add.xml").getroot().find("tlLogic")
    log = ET.parse(work / "extra_tls.out.xml").getroot().findall("tlsState")
    if len(log) < 10:
        fail("EXTRA's state log of J has %d entries" % len(log))
    for e in log:
        t = float(e.get("time"))
        if e.get("programID") != "user_fixed" or e.get("state") != program_state(program, t):
            fail("J at t=%s: program %s state %s, expected user_fixed %s" %
                 (t, e.get("programID"), e.get("state"), program_state(program, t)))
    log_steps = {round(float(b.get("time")) - float(a.get("time")), 6) for a, b in zip(log, log[1:])}
    if log_steps != {1.0}:
        fail("SUMO's state log steps %s, expected 1 s" % sorted(log_steps))

    with open(out / "signals.csv") as f:
        seen = list(csv.DictReader(f))
    if not seen:
        fail("signals.csv: the ego saw no signal")
    # The arterial's link 1 (links: 0 cross street, 1..2 arterial). The ego's reading (getNextTLS before a
    # step) shows a switch one step after SUMO's log does, so each interval is compared one step earlier.
    for row in seen:
        t0, t1 = float(row["t_start_s"]), float(row["t_end_s"])
        states = {program_state(program, t0 - 1.0 + k)[1] for k in range(int(round(t1 - t0)))}
        if states != {row["state"]}:
            fail("the ego saw J %s over [%s, %s), the scenario's program shows %s" % (row["state"], t0, t1, states))

    loops = ET.parse(work / "extra_loops.out.xml").getroot().findall("interval")
    lengths = [float(i.get("length")) for i in loops if int(i.get("nVehContrib")) > 0]
    if not lengths or any(abs(L - EXTRA_LENGTH_M) > 1e-6 for L in lengths):
        fail("EXTRA's loops measured lengths %s, expected the ego's %.1f m (EXTRA's vType)" % (lengths, EXTRA_LENGTH_M))
    print("ok: %s: %d states of 'user_fixed' logged at 1 s, %d seen by the ego, loop length %.1f m, step %s s, "
          "departed at %s s, travel time %.1f s" %
          (args.controller, len(log), len(seen), lengths[0], s["step_length_s"], s["depart_s"], s["travel_time_s"]))


def expect_error(args, name, extra, text):
    work = prepare(args, name)
    r = ecodrive(args, work, "baseline", extra)
    if r.returncode == 0 or text not in r.stderr:
        fail("expected a failure naming '%s', got exit %d:\n%s" % (text, r.returncode, r.stderr))
    s = json.loads((work / "out" / "baseline" / "summary.json").read_text())
    if s["complete"] or s["sim_end_s"] != 0:
        fail("%s: the run should stop before SUMO starts (sim_end_s %s)" % (name, s["sim_end_s"]))
    print("ok: " + r.stderr.strip().splitlines()[0])


def expect_refused_file(args, name, route_files, text):
    """The configuration's route-files names something that is not a file: refused before anything is read
    from it (a device used to be read without end while the run's manifest hashed it)."""
    work = prepare(args, name)
    cfg = work / "user.sumocfg"
    cfg.write_text(cfg.read_text().replace('"user.rou.xml"', '"%s"' % route_files))
    r = ecodrive(args, work, "baseline", ["--ego-id", "probe"])
    if r.returncode != 1 or text not in r.stderr:
        fail("route-files %s: expected exit 1 naming '%s', got exit %d:\n%s" %
             (route_files, text, r.returncode, r.stderr))
    print("ok: " + r.stderr.strip().splitlines()[0])


def check_errors(args):
    expect_error(args, "ego_id_taken", [], "--ego-id ego: ")
    expect_error(args, "ego_type_missing", ["--ego-id", "probe", "--ego-type", "truck"], "--ego-type truck: no vType")
    expect_refused_file(args, "route_files_device", "/dev/zero", "/dev/zero: not a regular file")
    expect_refused_file(args, "route_files_directory", ".", ": is a directory")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", choices=["run", "errors"])
    p.add_argument("--ecodrive", required=True)
    p.add_argument("--src", required=True, help="tests/data/user_scenario")
    p.add_argument("--net", required=True, help="the built straight.net.xml")
    p.add_argument("--work", required=True)
    p.add_argument("--controller", default="baseline")
    args = p.parse_args()
    check_run(args) if args.what == "run" else check_errors(args)


if __name__ == "__main__":
    main()
