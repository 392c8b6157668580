#!/usr/bin/env python3
"""The simulated task's events end to end (docs/study.md "Task events on
DDS"): the headless console plays the demo's peg transfer on lapsurgie-sim
until a ring is placed; every event the simulator prints as a `task:` line
must be published on the task topic and counted in its report's "task"
section, and the protocol's first transfer must show in them (touch, grasp,
handoff, placed, in that order).

    sim_task_events_check.py --sim SIM --console CONSOLE --calibration-dir DIR --domain N
"""
import argparse
import re
import sys
import time

import dds_processes as dp

NAME = "sim_task_events_check"
# "lapsurgie-sim: [  19.148 s] task: grasp left ring 0 peg 0: left tool grasped …"
KINDS = ("touch", "grasp", "release", "placed", "dropped", "handoff", "error")
ERRORS = ("failed_pickup", "stretch_pegs", "stretch_handoff", "drop", "collision", "straw")
LINE = re.compile(r"^lapsurgie-sim: \[\s*([-0-9.]+) s\] task: (" + "|".join(KINDS) + r")(?: (" + "|".join(ERRORS) +
                  r"))?(?: (left|right))?(?: ring (\d+))?(?: peg (\d+))?(?:: (.*))?$")


def task_lines(log):
    events = []
    for line in log.splitlines():
        if " task: " not in line:
            continue
        match = LINE.match(line)
        if not match:
            dp.fail(NAME, f"unreadable task line: {line!r}")
        t, kind, error, arm, ring, peg, _ = match.groups()
        if (kind == "error") != (error is not None):
            dp.fail(NAME, f"an error type exactly on errors: {line!r}")
        events.append({"t": float(t), "kind": kind, "error": error, "arm": arm,
                       "ring": int(ring) if ring else -1, "peg": int(peg) if peg else -1})
    return events


MAX_ATTEMPTS = 3
STALL = "robot_link_lost"  # a stall beyond the link's deadline latches a fault the demo never acknowledges


def run_once(args, attempt):
    """(report, task events) of a run that placed a ring; else why not, if
    a machine stall explains it (the caller repeats). Fails otherwise."""
    h = dp.Harness(f"{NAME}-{attempt}", args)
    try:
        # Not --quiet: the task lines are what this checks.
        sim = h._start("sim", [args.sim, "--domain", str(args.domain)])
        console = h.console("demo")
        end = time.monotonic() + 150.0
        while time.monotonic() < end and "task: placed" not in sim.log() and STALL not in console.log():
            if sim.process.poll() is not None or console.process.poll() is not None:
                break
            time.sleep(0.1)
        placed = "task: placed" in sim.log()
        stalled = STALL in console.log()
        console.stop()
        code = sim.stop()
        if not placed:
            if stalled:
                return "the console lost the robot link before a ring was placed"
            h.dump_logs()
            dp.fail(NAME, "no ring was placed within 150 s of the demo, without a machine stall")
        if code != 0:
            h.dump_logs()
            dp.fail(NAME, f"lapsurgie-sim exited {code}")
        return sim.read_report(), task_lines(sim.log())
    finally:
        h.cleanup()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--console", required=True)
    ap.add_argument("--calibration-dir", required=True)
    ap.add_argument("--domain", type=int, required=True)
    args = ap.parse_args()
    for attempt in range(1, MAX_ATTEMPTS + 1):
        outcome = run_once(args, attempt)
        if isinstance(outcome, tuple):
            report, events = outcome
            break
        if attempt == MAX_ATTEMPTS:
            dp.fail(NAME, outcome)
        print(f"{NAME}: attempt {attempt}: {outcome}: a machine stall, repeating the run")

    problems = []
    task = report.get("task")
    if not isinstance(task, dict):
        dp.fail(NAME, f"report has no task section: {task!r}")
    if list(task["events"]) != list(KINDS) or list(task["errors"]) != list(ERRORS):
        problems.append(f"task keys {list(task['events'])} / {list(task['errors'])}")
    for kind in KINDS:
        printed = sum(1 for e in events if e["kind"] == kind)
        if task["events"][kind] != printed:
            problems.append(f"{kind}: report counts {task['events'][kind]}, {printed} lines printed")
    for error in ERRORS:
        printed = sum(1 for e in events if e["error"] == error)
        if task["errors"][error] != printed:
            problems.append(f"error {error}: report counts {task['errors'][error]}, {printed} lines printed")
    published = report["link"]["task_events_published"]
    if published != len(events) or report["link"]["task_events_failed"] != 0:
        problems.append(f"{len(events)} task lines but {published} published, "
                        f"{report['link']['task_events_failed']} failed")
    if len(task["rings"]) < 1 or any(set(r) != {"peg", "held_by"} for r in task["rings"]):
        problems.append(f"rings {task['rings']}")
    # The protocol's first transfer: touched, grasped, handed off, placed, in that order.
    order = [e["kind"] for e in events]
    try:
        first = [order.index("touch")]
        for kind in ("grasp", "handoff", "placed"):
            first.append(order.index(kind, first[-1]))
    except ValueError:
        problems.append(f"no touch → grasp → handoff → placed in {order}")
    moves = [e["kind"] for e in events if e["kind"] != "error"]
    if moves and moves[0] != "touch":
        problems.append(f"the first event other than an error is {moves[0]}, not touch (the trial timer's start)")
    if any(b["t"] < a["t"] for a, b in zip(events, events[1:])):
        problems.append("task events printed out of time order")
    for p in problems:
        print(f"{NAME}: {p}")
    if problems:
        print(f"{NAME}: FAIL; task events: {events}")
        return 1
    print(f"{NAME}: {len(events)} task events printed, published and counted; kinds {task['events']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
