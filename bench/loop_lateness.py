#!/usr/bin/python3
"""What an external reliable reader costs the console's real-time loop.

The console's RELIABLE writers (servo_cp, jaw/servo_jp, tool/setpoint_cp,
console/state) have internal locks that are not priority-inheriting: with a
reliable reader attached, Fast DDS's own threads (acknowledgements,
heartbeats, repairs) take those locks too. The loop thread (SCHED_FIFO where
granted) therefore no longer calls DDS write(): it copies each cycle's
commands into a lock-free latest-value slot and wakes the session's
publisher thread (SCHED_FIFO 60), which alone writes them
(devices/src/session/command_publisher.hpp). This measures whether a reader
still reaches the loop: its lateness at 1 kHz with and without such a reader: `lapsurgie-cyclone-peer --echo`, a CycloneDDS participant with
a RELIABLE / VOLATILE / KEEP_LAST 10 reader on every topic the console
publishes, as `ros2 topic echo` on rmw_cyclonedds would be. A third
configuration, the same readers BEST_EFFORT (`--echo-best-effort`), has the
same sends to a second DDS implementation over UDP but no reliable protocol:
it tells the cost of the sends from the cost of the protocol and its locks.

Each run: lapsurgie-sim (the patient side), [the echo reader], then
lapsurgie-console --headless playing a generated master script (both arms
engaged, tracing slow circles, the jaws opening and closing) at --loop-rate,
on a private DDS domain, for --seconds. The figures are the console report's
loop statistics over the whole run (1 µs bins): lateness (cycle start −
deadline) p50 / p99 / p99.9 / max, compute (cycle start → end: the cycle
and the hand-over to the publisher thread, no DDS write) and missed
deadlines; with the report's dds.publisher hand-over counts (frames
published and overwritten). The configurations take
turns (alone, reliable, best effort, alone, ...) so that a change of the
machine's load spreads over all of them. Nothing is asserted about timing: the exit status is 1 only if a
run did not happen as planned (an arm not engaged, the reader not matched on
every topic, no samples received).

Usage (after building lapsurgie-sim, lapsurgie-console, lapsurgie-cyclone-peer):
  /usr/bin/python3 bench/loop_lateness.py --build build/dev [--seconds 30] [--runs 3]
"""
import argparse
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

NAME = "loop_lateness"
BUDGET_US = 200.0  # the goal: lateness p99.9 at 1 kHz with a reliable reader attached


def fail(message):
    print(f"{NAME}: FAIL: {message}")
    sys.exit(1)


def master_script(path, seconds):
    """Both arms engaged for `seconds`: operator present, 1 cm circles (5 s
    period) in master space, the gripper opening and closing (4 s period);
    lines every 10 ms, the scripted master streams in between."""
    with open(path, "w") as f:
        f.write(json.dumps({"t": 0.0, "operator_present": True}) + "\n")
        for k in range(int(seconds * 100) + 1):
            t = k * 0.01
            # 0.5 s still first, so that the arms engage on a resting master.
            phase = 2.0 * math.pi * max(0.0, t - 0.5) / 5.0
            gripper = 0.3 + 0.3 * math.sin(2.0 * math.pi * max(0.0, t - 0.5) / 4.0)
            for arm, x0, sign in (("left", 0.1, 1.0), ("right", -0.1, -1.0)):
                p = [x0 + 0.01 * (math.cos(phase) - 1.0), sign * 0.01 * math.sin(phase), 0.0]
                f.write(json.dumps({"t": round(t, 3), "arm": arm,
                                    "pose": {"p": [round(c, 9) for c in p], "q": [0.0, 0.0, 0.0, 1.0]},
                                    "gripper": round(gripper, 6)}) + "\n")


def start(command, log):
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=open(log, "wb"))


def stop(process, timeout=30.0):
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
    try:
        return process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
        return None


def read_json(path, what):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as error:
        fail(f"{what}: no report {path}: {error}")


def us(seconds):
    return None if seconds is None else round(seconds * 1e6, 1)


def check_echo(report):
    """Every console topic matched; every stream the console wrote got through."""
    problems = []
    for topic in report["topics"]:
        if topic["max_matched_writers"] < 1:
            problems.append(f"{topic['topic']} never matched a writer")
        elif not topic["topic"].endswith("/robot/request") and topic["received"] == 0:
            problems.append(f"{topic['topic']} received nothing")
    if problems:
        fail("the echo reader: " + "; ".join(problems))
    received = {t["topic"].split("/", 2)[-1]: t["received"] for t in report["topics"]}
    return received


READERS = {"alone": None, "reliable": ["--echo"], "best_effort": ["--echo-best-effort"]}


def run_once(args, exes, config, index, work):
    sim_exe, console_exe, peer_exe = exes
    tag = f"{index:02d}-{config}"
    with_reader = READERS[config] is not None
    domain = ["--domain", str(args.domain)]
    logs = {name: os.path.join(work, f"{tag}-{name}.log") for name in ("sim", "echo", "console")}
    reports = {name: os.path.join(work, f"{tag}-{name}.json") for name in ("sim", "echo", "console")}
    sim = start([sim_exe, *domain, "--quiet", "--rate", str(args.sim_rate), "--report", reports["sim"]],
                logs["sim"])
    echo = None
    if with_reader:
        echo = start([peer_exe, *domain, *READERS[config], "--report", reports["echo"]], logs["echo"])
    load_before = os.getloadavg()[0]
    console = start([console_exe, "--headless", *domain, "--master", "script:" + args.script_path,
                     "--loop-rate", str(args.rate), "--run-for", str(args.seconds), "--quiet",
                     "--video", "none", "--calibration-dir", args.calibration_dir,
                     "--report", reports["console"]], logs["console"])
    try:
        code = console.wait(timeout=args.seconds + 60)
    except subprocess.TimeoutExpired:
        console.kill()
        code = "killed after a time-out"
    load_after = os.getloadavg()[0]
    if echo is not None:
        stop(echo)
    stop(sim)
    if code != 0:
        with open(logs["console"], errors="replace") as f:
            fail(f"run {tag}: the console exited {code}:\n{f.read()[-3000:]}")
    report = read_json(reports["console"], "the console")
    for arm in ("left", "right"):
        if "engaged" not in report["arms"][arm]["states_visited"] or report["arms"][arm]["published_commands"] < 1000:
            fail(f"run {tag}: the {arm} arm did not teleoperate: {report['arms'][arm]['states_visited']}, "
                 f"{report['arms'][arm]['published_commands']} commands; logs in {work}")
    loop = report["loop"]
    result = {
        "run": tag,
        "config": config,
        "realtime": loop["realtime"],
        "cycles": loop["cycles"],
        "missed_deadlines": loop["missed_deadlines"],
        "lateness_us": {k: us(loop["lateness_s"].get(k)) for k in ("p50", "p99", "p99_9", "max")},
        "compute_us": {k: us(loop["compute_s"].get(k)) for k in ("p50", "p99", "p99_9", "max")},
        "servo_published": report["dds"]["servo_published"],
        "frames_overwritten": report["dds"].get("publisher", {}).get("frames_overwritten"),
        "publisher_realtime": report["dds"].get("publisher", {}).get("realtime"),
        # A machine stall long enough for master_stale / robot_link_lost shows
        # here; a latched fault stops the publishing for the rest of the run.
        "stalls": sum(1 for e in report["events"] if e["name"] in ("master_stale", "robot_link_lost")),
        "latched": sorted({e["name"] for e in report["events"] if e["latches"]}),
        "load_average_1min": [round(load_before, 2), round(load_after, 2)],
    }
    if with_reader:
        result["echo_received"] = check_echo(read_json(reports["echo"], "the echo reader"))
    return result


def fmt(value):
    return "  n/a" if value is None else f"{value:7.1f}"


def print_run(r):
    late, comp = r["lateness_us"], r["compute_us"]
    print(f"{NAME}: {r['run']:>14}: lateness p50 {fmt(late['p50'])} p99 {fmt(late['p99'])} "
          f"p99.9 {fmt(late['p99_9'])} max {fmt(late['max'])} µs | compute p99 {fmt(comp['p99'])} "
          f"p99.9 {fmt(comp['p99_9'])} max {fmt(comp['max'])} µs | {r['cycles']} cycles, "
          f"{r['missed_deadlines']} missed, realtime {r['realtime']}, load {r['load_average_1min']}, "
          f"{r['servo_published']} servo_cp, {r['frames_overwritten']} frames overwritten "
          f"(publisher realtime {r['publisher_realtime']}), {r['stalls']} stall events"
          + (f", LATCHED {', '.join(r['latched'])}" if r["latched"] else ""))


def summary(runs):
    """Per configuration: the median over runs of each run's percentile, and the worst run."""
    out = {}
    for key in ("lateness_us", "compute_us"):
        out[key] = {}
        for k in ("p50", "p99", "p99_9", "max"):
            values = [r[key][k] for r in runs if r[key][k] is not None]
            out[key][k] = {"median_of_runs": round(statistics.median(values), 1) if values else None,
                           "worst_run": max(values) if values else None}
    out["missed_deadlines"] = sum(r["missed_deadlines"] for r in runs)
    out["frames_overwritten"] = sum(r["frames_overwritten"] or 0 for r in runs)
    out["cycles"] = sum(r["cycles"] for r in runs)
    out["realtime"] = all(r["realtime"] for r in runs)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build/dev")
    parser.add_argument("--seconds", type=float, default=30.0, help="console run time per run")
    parser.add_argument("--runs", type=int, default=3, help="runs per configuration")
    parser.add_argument("--rate", type=float, default=1000.0, help="console loop rate, Hz")
    parser.add_argument("--sim-rate", type=float, default=500.0, help="the simulator's measured-state rate, Hz")
    parser.add_argument("--domain", type=int, default=91)
    parser.add_argument("--configs", default="alone,reliable,best_effort",
                        help="comma-separated, of " + ", ".join(READERS))
    parser.add_argument("--calibration-dir", help="a valid rcm.json (default: BUILD/test-artifacts/calibration, "
                                                  "made by ctest -R calibration_fixture)")
    parser.add_argument("--json", help="write every figure here")
    args = parser.parse_args()
    exes = (os.path.join(args.build, "app", "sim", "lapsurgie-sim"),
            os.path.join(args.build, "app", "console", "lapsurgie-console"),
            os.path.join(args.build, "tests", "interop", "lapsurgie-cyclone-peer"))
    for exe in exes:
        if not os.access(exe, os.X_OK):
            fail(f"{exe} is not built")
    args.calibration_dir = args.calibration_dir or os.path.join(args.build, "test-artifacts", "calibration")
    if not os.path.exists(os.path.join(args.calibration_dir, "rcm.json")):
        fail(f"no rcm.json in {args.calibration_dir}: run `ctest -R calibration_fixture` or pass --calibration-dir")
    if not (args.seconds >= 5.0 and args.runs >= 1 and 0 <= args.domain <= 232):
        fail("--seconds must be ≥ 5, --runs ≥ 1, --domain 0-232")
    configs = args.configs.split(",")
    if not configs or any(c not in READERS for c in configs):
        fail(f"--configs: each of {', '.join(READERS)}")

    work = tempfile.mkdtemp(prefix="lapsurgie-loop-lateness-")
    args.script_path = os.path.join(work, "master.jsonl")
    master_script(args.script_path, args.seconds + 5.0)
    fifo = subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0
    print(f"{NAME}: {args.runs} × {args.seconds:.0f} s per configuration at {args.rate:.0f} Hz, domain "
          f"{args.domain}, {os.cpu_count()} CPUs, SCHED_FIFO {'granted' if fifo else 'refused'} here; "
          f"logs and reports in {work}")
    runs = []
    for index in range(len(configs) * args.runs):
        result = run_once(args, exes, configs[index % len(configs)], index=index, work=work)
        print_run(result)
        runs.append(result)
    figures = {"rate_hz": args.rate, "seconds_per_run": args.seconds, "budget_lateness_p99_9_us": BUDGET_US,
               "configs": {c: summary([r for r in runs if r["config"] == c]) for c in configs},
               "runs": runs}
    for label in configs:
        s = figures["configs"][label]
        late, comp = s["lateness_us"], s["compute_us"]
        print(f"{NAME}: {label:>11} (median of runs / worst run): lateness p50 {late['p50']['median_of_runs']} / "
              f"{late['p50']['worst_run']}, p99 {late['p99']['median_of_runs']} / {late['p99']['worst_run']}, "
              f"p99.9 {late['p99_9']['median_of_runs']} / {late['p99_9']['worst_run']}, "
              f"max {late['max']['median_of_runs']} / {late['max']['worst_run']} µs; compute p99.9 "
              f"{comp['p99_9']['median_of_runs']} / {comp['p99_9']['worst_run']} µs; "
              f"{s['missed_deadlines']} missed of {s['cycles']}; {s['frames_overwritten']} frames overwritten; "
              f"realtime {s['realtime']}")
    worst = figures["configs"].get("reliable", {}).get("lateness_us", {}).get("p99_9", {}).get("worst_run")
    if worst is not None:
        verdict = "within" if worst <= BUDGET_US else "OVER"
        print(f"{NAME}: with the reliable reader, worst lateness p99.9 {worst} µs: {verdict} the "
              f"{BUDGET_US:.0f} µs budget")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
