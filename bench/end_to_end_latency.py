#!/usr/bin/env python3
"""End-to-end latency of the whole control loop on one machine over
loopback DDS: from a master sample being published (the CycloneDDS peer,
playing dVRK's masters at --rate) to the servo_cp it causes being received
by lapsurgie-sim. The headless console runs its loop at the same rate with
--master dvrk. Each servo_cp carries the stamp of the master sample behind
it, so the simulator measures reception − stamp on the system clock for
every new command; the figures come from its report (p50, p99, max over at
least --samples commands of the right arm, which moves). Two runs: the
console's loop phase-aligned to the master stream (the default) and
free-running (--free-running-loop), where a sample waits for its cycle by
whatever phase the two clocks happen to have.

Usage (after `cmake --build build/release`):
  /usr/bin/python3 bench/end_to_end_latency.py --build build/release [--rate 1000] [--samples 10000]
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time


def start(command, log):
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=open(log, "wb"))


def run_once(args, exes, aligned, work):
    sim_exe, console_exe, peer_exe = exes
    # The peer's drive scenario holds still after its stroke; --run-for
    # stretches that hold so that enough commands are measured.
    seconds = args.samples / args.rate + 8.0
    domain = ["--domain", str(args.domain)]
    sim = start([sim_exe, *domain, "--quiet", "--report", f"{work}/sim.json"], f"{work}/sim.log")
    console = start([console_exe, "--headless", *domain, "--master", "dvrk", "--insecure", "--quiet",
                     "--loop-rate", str(args.rate), "--run-for", str(seconds + 5),
                     "--report", f"{work}/console.json"] + ([] if aligned else ["--free-running-loop"]),
                    f"{work}/console.log")
    peer = start([peer_exe, *domain, "--scenario", "drive", "--rate", str(args.rate),
                  "--run-for", str(seconds), "--report", f"{work}/peer.json"], f"{work}/peer.log")
    load_before = os.getloadavg()
    peer.wait()
    console.send_signal(signal.SIGINT)
    console.wait()
    sim.send_signal(signal.SIGINT)
    sim.wait()
    with open(f"{work}/sim.json") as f:
        sim_report = json.load(f)
    with open(f"{work}/console.json") as f:
        console_report = json.load(f)
    latency = sim_report["arms"]["right"]["servo_cp_latency_s"]
    return {
        "loop_phase": "aligned to the master stream" if aligned else "free-running",
        "commands_measured": latency["count"],
        "master_published_to_servo_cp_received_us": {k: round(latency[k] * 1e6, 1) for k in ("p50", "p99", "max")},
        "console_master_stamp_to_publish_us": {
            k: round(console_report["arms"]["right"]["end_to_end_latency_s"][k] * 1e6, 1)
            for k in ("p50", "p99", "max")},
        "console_loop": {"cycles": console_report["loop"]["cycles"],
                         "missed_deadlines": console_report["loop"]["missed_deadlines"],
                         "lateness_p99_us": round(console_report["loop"]["lateness_s"]["p99"] * 1e6, 1),
                         "realtime": console_report["loop"]["realtime"]},
        "load_average_1min": [round(load_before[0], 2), round(os.getloadavg()[0], 2)],
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build/release")
    parser.add_argument("--rate", type=float, default=1000.0, help="master and loop rate, Hz")
    parser.add_argument("--samples", type=int, default=10000)
    parser.add_argument("--domain", type=int, default=90)
    parser.add_argument("--json", help="write the figures here")
    args = parser.parse_args()
    exes = (os.path.join(args.build, "app", "sim", "lapsurgie-sim"),
            os.path.join(args.build, "app", "console", "lapsurgie-console"),
            os.path.join(args.build, "tests", "interop", "lapsurgie-cyclone-peer"))
    for exe in exes:
        if not os.path.exists(exe):
            print(f"end_to_end_latency: {exe} is missing; build the {args.build} tree first")
            return 2
    figures = {"rate_hz": args.rate, "runs": []}
    for aligned in (True, False):
        work = tempfile.mkdtemp(prefix="lapsurgie-e2e-")
        figures["runs"].append(run_once(args, exes, aligned, work))
    print(json.dumps(figures, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
    if any(run["commands_measured"] < args.samples for run in figures["runs"]):
        print(f"end_to_end_latency: fewer than {args.samples} commands measured")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
