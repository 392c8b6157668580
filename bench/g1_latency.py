#!/usr/bin/env python3
"""Latency through lapsurgie-g1-bridge on one machine over loopback DDS
(docs/g1.md): the CycloneDDS peer plays dVRK's masters at --rate, the
headless console (--master dvrk) turns them into servo_cp, the bridge into
rt/arm_sdk, and lapsurgie-sim --robot g1 plays the G1. The bridge measures

  servo_cp received -> rt/arm_sdk written      (its own clock, per command)
  master sample stamp -> rt/arm_sdk written   (system clock: end to end)

for every command that realises a new master sample; the figures come from
its report (p50, p99, max), with the console's master -> servo_cp figures
beside them. Not a test: `bash packaging/dev.sh bench` runs it on a release
build, and bench/README.md says how to read it.

Usage: /usr/bin/python3 bench/g1_latency.py --build build/release [--rate 500] [--seconds 30]
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile


def start(command, log):
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=open(log, "wb"))


def calibrate(sim, calib, work):
    """An rcm.json for the console, as a technician's check makes it (README, Calibration)."""
    views = os.path.join(work, "views")
    subprocess.run([sim, "--write-calibration-views", views, "--quiet"], check=True, capture_output=True)
    directory = os.path.join(work, "calibration")
    os.makedirs(directory)
    rcm = os.path.join(views, "rcm")
    subprocess.run([calib, "rcm", "--images", rcm, "--intrinsics", os.path.join(rcm, "camera.json"),
                    "--camera-pose", os.path.join(rcm, "camera-pose.json"),
                    "--out", os.path.join(directory, "rcm.json")], check=True, capture_output=True)
    return directory


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build/release")
    parser.add_argument("--rate", type=float, default=500.0, help="master and console loop rate, Hz")
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--domain", type=int, default=92, help="the console's; the G1's is the next one")
    parser.add_argument("--json", help="write the figures here")
    args = parser.parse_args()
    app = os.path.join(args.build, "app")
    sim, console, bridge, calib = (os.path.join(app, "sim", "lapsurgie-sim"),
                                   os.path.join(app, "console", "lapsurgie-console"),
                                   os.path.join(app, "g1_bridge", "lapsurgie-g1-bridge"),
                                   os.path.join(app, "calib", "lapsurgie-calib"))
    peer = os.path.join(args.build, "tests", "interop", "lapsurgie-cyclone-peer")
    for exe in (sim, console, bridge, calib, peer):
        if not os.path.exists(exe):
            print(f"g1_latency: {exe} is missing; build the {args.build} tree first")
            return 2
    work = tempfile.mkdtemp(prefix="lapsurgie-g1-latency-")
    calibration = calibrate(sim, calib, work)
    domain, robot = str(args.domain), str(args.domain + 1)
    processes = [
        start([sim, "--robot", "g1", "--domain", domain, "--robot-domain", robot, "--quiet",
               "--report", f"{work}/sim.json"], f"{work}/sim.log"),
        start([bridge, "--console-domain", domain, "--robot-domain", robot, "--quiet",
               "--report", f"{work}/bridge.json"], f"{work}/bridge.log"),
        start([console, "--headless", "--domain", domain, "--master", "dvrk", "--insecure", "--quiet", "--calibration-dir",
               calibration, "--loop-rate", str(args.rate), "--run-for", str(args.seconds + 6),
               "--report", f"{work}/console.json"], f"{work}/console.log"),
    ]
    # The peer's drive scenario strokes the right master, then holds it still;
    # --run-for stretches the hold so that enough commands are measured.
    master = start([peer, "--domain", domain, "--scenario", "drive", "--rate", str(args.rate),
                    "--run-for", str(args.seconds), "--report", f"{work}/peer.json"], f"{work}/peer.log")
    master.wait()
    for process in reversed(processes):  # console, bridge (release ramp), simulator
        process.send_signal(signal.SIGINT)
        process.wait(timeout=60)
    with open(f"{work}/bridge.json") as f:
        report = json.load(f)
    with open(f"{work}/console.json") as f:
        console_report = json.load(f)
    latency = report["latency"]
    arms = report["arms"]
    figures = {
        "rate_hz": args.rate,
        "servo_cp_received_to_arm_sdk_ms": latency["servo_cp_to_arm_sdk_ms"],
        "master_stamp_to_arm_sdk_ms": latency["stamp_to_arm_sdk_ms"],
        "console_master_stamp_to_servo_cp_publish_us": {
            k: round(console_report["arms"]["right"]["end_to_end_latency_s"][k] * 1e6, 1) for k in ("p50", "p99", "max")},
        "bridge_ik_solve_us": {arm: arms[arm]["ik_solve_us"] for arm in arms},
        "bridge_follow_cycles": {arm: arms[arm]["follow_cycles"] for arm in arms},
        "bridge_holds": {arm: arms[arm]["holds"] for arm in arms},
        "bridge_loop": report["loop"],
        "work": work,
    }
    print(json.dumps(figures, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
    if latency["stamp_to_arm_sdk_ms"]["count"] < args.rate * args.seconds * 0.3:
        print("g1_latency: too few commands measured: did the console engage? logs in " + work)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
