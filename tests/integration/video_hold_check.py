#!/usr/bin/env python3
"""The surgeon cannot see → nothing engages, with real processes.

1. Video on, no frames: the headless console receives on a UDP port nobody
   streams to, and plays a master script that asks to engage. No arm may
   engage; the supervisor says why, naming the missing picture; the report
   says the video is supervised.
2. Video on, frames: lapsurgie-sim streams to that port (it streams only
   when asked, --video-port); each decoded frame is the console's heartbeat,
   so the same script engages both arms.
3. --video none: the console says at start that the video is not
   supervised, and so does its report.
Waits poll the console's log; nothing here asserts timing."""
import argparse
import socket

import dds_processes as dp

NAME = "video_hold_check"


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def names_the_picture(message):
    return "video" in message or "picture" in message


def run(args, label, run_for, extra, sim_extra=None):
    harness = dp.Harness(f"{NAME}-{label}", args)
    try:
        sim = harness.sim(extra=sim_extra or ())
        console = harness.console("script:" + args.script, label=label, run_for=run_for, extra=extra)
        if console.wait(timeout=90) != 0:
            raise RuntimeError(f"the console failed:\n{console.log()}")
        sim.stop()
        return console.read_report(), console.log()
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, f"{label}: {error}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer", default="")
    parser.add_argument("--script", required=True, help="tests/fixtures/master/drive.jsonl")
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()

    # 1. Video on, nobody streams.
    port = free_port()
    report, _ = run(args, "no-frames", 8.0, ["--video", f"rtp:{port}"])
    supervision = report.get("video_supervision", {})
    if supervision.get("enabled") is not True or supervision.get("hold_after_ms") != 250:
        dp.fail(NAME, f"no frames: the report's video_supervision is {supervision}")
    engaged = dp.events(report, "engaged")
    if engaged:
        dp.fail(NAME, f"an arm engaged without a picture: {engaged}")
    waiting = [e for e in report["events"]
               if e["name"] in ("engage_waiting", "engage_expired", "engage_refused")]
    if not waiting:
        dp.fail(NAME, f"the script asked to engage but no refusal was said: {[e['name'] for e in report['events']]}")
    if not all(names_the_picture(e["message"]) for e in waiting):
        dp.fail(NAME, f"an engage refusal does not name the missing picture: {waiting}")
    print(f"{NAME}: no frames: nothing engaged; {waiting[0]['message']}")

    # 2. The simulator streams: decoded frames are the heartbeat.
    port = free_port()
    report, _ = run(args, "frames", 10.0, ["--video", f"rtp:{port}"], ["--video-port", str(port)])
    for arm in ("left", "right"):
        if not dp.events(report, "engaged", arm):
            dp.fail(NAME, f"frames: the {arm} arm never engaged while the picture streamed: "
                          f"{[(e['name'], e['message']) for e in report['events']][:20]}")
    print(f"{NAME}: frames: both arms engaged; video {report.get('video', {}).get('presented')} frames decoded")

    # 3. No video at all: said at start and in the report.
    report, log = run(args, "none", 1.0, ["--video", "none"])
    supervision = report.get("video_supervision", {})
    if supervision.get("enabled") is not False or not supervision.get("why"):
        dp.fail(NAME, f"--video none: the report's video_supervision is {supervision}")
    if "video supervision is off" not in log:
        dp.fail(NAME, f"--video none: the console did not say at start that video is not supervised:\n{log}")
    print(f"{NAME}: --video none: {supervision['why']}")
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
