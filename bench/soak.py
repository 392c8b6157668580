#!/usr/bin/python3
"""Soak: the whole console system for a long run, with faults injected on a
schedule and the machine's own timer floor measured beside it.

Phases (one after the other, so that one real-time loop runs at a time):
  1. headless: `lapsurgie-console --headless --demo` (it starts lapsurgie-sim,
     and lapsurgie-g1-bridge with --robot g1, as its children; the demo's
     video; the demo's peg transfer with clutching) for most of --minutes,
     printing its statistics every --period s (--stats-every) while the
     soak freezes the simulator (and the bridge) on a schedule and plays the
     operator's acknowledge afterwards (--acknowledge-on-sigusr1);
  2. window: the same demo in the console's window under Xvfb (xvfb-run)
     for --window-minutes, no faults, sampled from /proc and its report.
Each phase has its own `cyclictest` at the loop's policy, priority and
period. Every --period s: loop lateness p99/max and missed deadlines (the
console's and cyclictest's), RSS, fds and threads of every process, DDS
sample counts, video fps and drops. At the end: a JSON of every sample,
a PNG of the series and a table of the goals (bench/README.md "Soak").

Usage: /usr/bin/python3 bench/soak.py --build build/release [--minutes 10]
Exit status: 0 every goal met, 1 a goal missed, 2 could not run.
"""
import argparse
import json
import os
import sys
import tempfile
import time

import soak_faults
import soak_report
from soak_cyclictest import granted
from soak_run import Phase, run_phase

NAME = "soak"
LOOP_PRIORITY = 80  # SCHED_FIFO, core/include/lapsurgie/teleop/realtime.hpp kLoopPriority


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build/dev", help="the build tree (its app/console/lapsurgie-console)")
    parser.add_argument("--minutes", type=float, default=10.0, help="whole soak (both phases)")
    parser.add_argument("--window-minutes", type=float, default=None,
                        help="of which the window under Xvfb (default: a fifth, at most 10; 0: none)")
    parser.add_argument("--robot", choices=("sim", "g1"), default="sim",
                        help="the demo's patient side (g1: the simulated G1 through lapsurgie-g1-bridge)")
    parser.add_argument("--domain", type=int, default=90, help="DDS domain of the headless phase; the window's is +1")
    parser.add_argument("--rate", type=float, default=500.0, help="loop rate, Hz (cyclictest's period follows)")
    parser.add_argument("--period", type=float, default=10.0, help="sampling period, s")
    parser.add_argument("--priority", type=int, default=LOOP_PRIORITY, help="cyclictest's SCHED_FIFO priority")
    parser.add_argument("--fault-every", type=float, default=60.0, help="s between injected faults")
    parser.add_argument("--out", help="directory for logs, JSON and PNG (default: a new one in /tmp)")
    args = parser.parse_args()
    if args.window_minutes is None:
        args.window_minutes = min(10.0, args.minutes / 5.0)
    if not (args.minutes > 0 and 0 <= args.window_minutes < args.minutes and args.period >= 1):
        parser.error("--minutes > 0, 0 ≤ --window-minutes < --minutes, --period ≥ 1")
    return args


def journal_of(report):
    return report.replace(".json", "-journal.jsonl")


def console_command(exe, args, domain, headless, seconds, report):
    words = [exe, "--demo", "--domain", str(domain), "--loop-rate", str(args.rate), "--report", report,
             "--journal", journal_of(report)]
    if args.robot == "g1":
        words += ["--robot", "g1"]
    if headless:
        return [exe, "--headless", *words[1:], "--stats-every", str(args.period), "--acknowledge-on-sigusr1"]
    # The window quits by itself a little after the soak stops sampling it.
    return ["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", *words, "--quit-after", str(seconds + 5)]


def read_report(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def main():
    args = parse_arguments()
    exe = os.path.abspath(os.path.join(args.build, "app", "console", "lapsurgie-console"))
    if not os.access(exe, os.X_OK):
        print(f"{NAME}: {exe} is not built")
        return 2
    work = args.out or tempfile.mkdtemp(prefix="lapsurgie-soak-")
    os.makedirs(work, exist_ok=True)
    origin = time.monotonic()
    wall_origin = time.time()  # the journals' wall_ns onto the soak's clock
    clock = lambda: time.monotonic() - origin  # noqa: E731 (the soak's clock, s)
    headless_s = 60.0 * (args.minutes - args.window_minutes)
    window_s = 60.0 * args.window_minutes
    plan = soak_faults.schedule(headless_s, every_s=args.fault_every, g1=args.robot == "g1")
    print(f"{NAME}: {args.minutes:g} min ({headless_s:.0f} s headless, {window_s:.0f} s window under Xvfb), "
          f"robot {args.robot}, loop {args.rate:g} Hz, domains {args.domain}/{args.domain + 1}, "
          f"{os.cpu_count()} CPUs, SCHED_FIFO {'granted' if granted() else 'REFUSED'}, load {os.getloadavg()[0]:.2f}; "
          f"{len(plan)} faults planned; logs in {work}")
    log = []
    injector = soak_faults.Injector(clock, log)

    def on_sample(row):
        print(soak_report.sample_line(row), flush=True)

    phases = {}
    report_h = os.path.join(work, "headless-report.json")
    headless = Phase("headless", console_command(exe, args, args.domain, True, headless_s, report_h), clock, work,
                     args)
    code, histogram = run_phase(headless, headless_s, plan, injector, clock, work, args, on_sample)
    phases["headless"] = {"exit": code, "cyclictest": histogram, "report": read_report(report_h),
                          "samples": headless.samples, "start_s": headless.start_s,
                          "events": soak_faults.journal_faults(journal_of(report_h), wall_origin),
                          "printed_events": headless.events, "acknowledged_t_s": headless.acknowledgements}
    if window_s > 0:
        report_w = os.path.join(work, "window-report.json")
        window = Phase("window", console_command(exe, args, args.domain + 1, False, window_s, report_w), clock,
                       work, args, window=True)
        code, histogram = run_phase(window, window_s, [], injector, clock, work, args, on_sample)
        phases["window"] = {"exit": code, "cyclictest": histogram, "report": read_report(report_w),
                            "samples": window.samples, "start_s": window.start_s,
                            "events": soak_faults.journal_faults(journal_of(report_w), wall_origin)}

    result = soak_report.evaluate(phases, injector.injected, args)
    document = {"arguments": vars(args), "work": work, "faults_injected": log, "phases": phases, "result": result}
    with open(os.path.join(work, "soak.json"), "w") as f:
        json.dump(document, f, indent=1)
    soak_report.plot(phases, injector.injected, os.path.join(work, "soak.png"), args, result)
    soak_report.print_summary(result, phases, log)
    print(f"{NAME}: JSON {os.path.join(work, 'soak.json')}, plot {os.path.join(work, 'soak.png')}")
    return 0 if result["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
