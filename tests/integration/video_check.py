"""The endoscope stream across a patient-side crash, with real processes:
lapsurgie-sim renders and streams RTP/H.264, the headless console receives
it (--video rtp:PORT). The simulator is killed (SIGKILL): the console
reports the stream stalled; a new simulator starts: the console reports it
streaming again and its frames (numbered from 0 again) are received, stamped
and measured. Waits poll the console's log; nothing here asserts timing."""
import argparse
import socket
import sys
import time

import dds_processes as dp

NAME = "video"


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer")
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    port = free_port()
    # The source's own event lines: "(video stalled)" also appears inside a
    # supervisor message (an engage that expired without a picture).
    stalled, streaming = "lapsurgie-console: video stalled:", "lapsurgie-console: video streaming:"
    harness = dp.Harness(NAME, args)
    try:
        console = harness.console("demo", run_for=60, extra=["--no-auto-engage", "--video", f"rtp:{port}"])
        first = harness.sim("sim-first", extra=["--video-port", str(port)])
        if not dp.wait_for_log(console, streaming, timeout=40):
            harness.dump_logs()
            dp.fail(NAME, "the console never reported the simulator's stream streaming")
        print(f"{NAME}: the console receives the simulator's stream on UDP {port}")
        first.kill()
        if not dp.wait_for_log(console, stalled, timeout=20):
            harness.dump_logs()
            dp.fail(NAME, "the console did not report the stream stalled after the simulator was killed")
        print(f"{NAME}: simulator killed: the console reported the stream stalled")
        streaming_before = console.log().count(streaming)
        second = harness.sim("sim-second", extra=["--video-port", str(port)])
        deadline = time.monotonic() + 40
        while (console.log().count(streaming) <= streaming_before and console.process.poll() is None
               and time.monotonic() < deadline):
            time.sleep(0.05)
        if console.log().count(streaming) <= streaming_before:
            harness.dump_logs()
            dp.fail(NAME, "the console did not report the stream streaming again after a new simulator started")
        print(f"{NAME}: a new simulator started: the console reported the stream streaming again")
        time.sleep(2.0)  # let the new stream run: its frames must be received and measured too
        console.stop()
        second.stop()
        report = console.read_report()
    finally:
        harness.cleanup()
    video = report.get("video")
    if not video:
        dp.fail(NAME, "the console's report has no video section")
    kinds = [e["kind"] for e in video["events"]]
    try:
        recovered = kinds.index("streaming", kinds.index("stalled"))
    except ValueError:
        dp.fail(NAME, f"the report's video events lack stalled then streaming: {kinds}")
    if video["received"] < 20:
        dp.fail(NAME, f"only {video['received']} frames received over two streams: {video}")
    if video["unstamped"] != 0 or video["glass_to_glass"]["count"] != video["presented"]:
        dp.fail(NAME, f"frames without a stamp or a latency: {video}")
    # A restarted sender numbers its frames from 0 again: that is not a gap.
    if video["dropped"] > video["received"]:
        dp.fail(NAME, f"dropped {video['dropped']} > received {video['received']}: the restart counted as a gap")
    print(f"{NAME}: events {kinds[:recovered + 1]}; {video['received']} frames received, {video['dropped']} "
          f"dropped, glass-to-glass p50 {video['glass_to_glass']['p50_ms']:.1f} ms")
    print(f"{NAME}: PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
