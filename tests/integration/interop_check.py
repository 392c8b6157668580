#!/usr/bin/env python3
"""An independent DDS implementation drives the console: the CycloneDDS
peer (tests/interop, built by Debian's idlc from the same IDL) publishes
dVRK-style master topics, the headless console (--master dvrk) drives
lapsurgie-sim, and the peer reads rt/lapsurgie/<arm>/servo_cp back:
ROS 2 type names, frame "base", valid poses, each command carrying the
stamp of the peer's own sample, and the tip setpoint moving by the scale ×
the master's stroke (the clutched return does not move it)."""
import argparse
import json

import dds_processes as dp

NAME = "interop_check"
STROKE_M = 0.040  # the peer's drive scenario: MTMR +40 mm along master x


MAX_ATTEMPTS = 3


def run_once(args):
    """The simulator, the console (--master dvrk --auto-engage) and the peer's drive; their reports."""
    harness = dp.Harness(NAME, args)
    try:
        sim = harness.sim()
        # --auto-engage: the peer plays dVRK's arms and pedals, not its teleop enable.
        console = harness.console("dvrk", run_for=14, extra=["--auto-engage"])
        peer = harness.peer("drive", run_for=8)
        if peer.wait(timeout=60) != 0:
            raise RuntimeError("the peer failed:\n" + peer.log())
        console.stop()
        sim.stop()
        return peer.read_report(), console.read_report()
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, str(error))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer", required=True)
    parser.add_argument("--config", required=True)
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    with open(args.config) as f:
        scale = json.load(f)["scale"]
    # --auto-engage asks once per arm and never again: a machine
    # stall that makes the master stale disengages for good. Such a run is
    # repeated and said so; one without a stall counts as it is.
    for attempt in range(1, MAX_ATTEMPTS + 1):
        report, console_report = run_once(args)
        stalls = dp.events(console_report, "master_stale") + dp.events(console_report, "engage_expired")
        if not stalls or min(report["arms"][a]["servo_cp"]["received"] for a in ("left", "right")) >= 500:
            break
        print(f"{NAME}: attempt {attempt}: {[(e['name'], e['arm'], round(e['t'], 3)) for e in stalls][:4]}: "
              "the machine stalled, repeating the run")
    else:
        dp.fail(NAME, f"every one of {MAX_ATTEMPTS} runs stalled: this machine is too busy")

    if not report["match"]["console_matched"]:
        dp.fail(NAME, "the console's readers and writers never matched the CycloneDDS peer")
    for topic, sent in report["sent"].items():
        if not sent["type_name_ok"]:
            dp.fail(NAME, f"the console's reader of {topic} has type names {sent['reader_type_names']}")
    for arm in ("left", "right"):
        servo = report["arms"][arm]["servo_cp"]
        print(f"{NAME}: {arm} servo_cp: {servo['received']} received, type names {servo['writer_type_names']}, "
              f"frames {servo['frame_ids']}, {servo['stamp_matched']} with the peer's own stamps")
        if servo["received"] < 500:
            dp.fail(NAME, f"only {servo['received']} {arm} servo_cp received")
        if not servo["type_name_ok"] or servo["writer_type_names"] != ["geometry_msgs::msg::dds_::PoseStamped_"]:
            dp.fail(NAME, f"{arm} servo_cp type names {servo['writer_type_names']}")
        if servo["frame_ids"] != ["base"]:
            dp.fail(NAME, f"{arm} servo_cp frame ids {servo['frame_ids']}")
        if servo["valid_pose"] != servo["received"] or servo["stamp_matched"] != servo["received"]:
            dp.fail(NAME, f"{arm}: every command must be a valid pose realising one of the peer's samples: {servo}")
    moved = report["arms"]["right"]["tool_setpoint_cp"]["max_displacement_m"]
    expected = scale * STROKE_M
    print(f"{NAME}: right tip setpoint moved at most {moved * 1000:.2f} mm, expected {expected * 1000:.2f} mm")
    if abs(moved - expected) > 0.0005:
        dp.fail(NAME, "the tip setpoint did not follow the scaled master stroke")
    if report["arms"]["left"]["tool_setpoint_cp"]["max_displacement_m"] > 0.0005:
        dp.fail(NAME, "the left tip moved although MTML stood still")
    state = report["console_state"]
    if not state["type_name_ok"] or not {"engaged", "clutched"} <= set(state["arm_states_seen"]):
        dp.fail(NAME, f"console state: {state}")
    if console_report["master_samples"] < 1000:
        dp.fail(NAME, f"the console took only {console_report['master_samples']} master samples")

    # Without --auto-engage a dVRK console engages only when asked
    # (/console/teleop/enable, which this peer never sends): the same drive
    # with the operator present moves nothing.
    harness = dp.Harness(NAME + "-no-request", args)
    try:
        sim = harness.sim()
        console = harness.console("dvrk", run_for=10)
        peer = harness.peer("drive", run_for=6)
        if peer.wait(timeout=60) != 0:
            raise RuntimeError("the peer failed:\n" + peer.log())
        console.stop()
        sim.stop()
        unasked = console.read_report()
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, str(error))
    if unasked["master_samples"] < 500:
        dp.fail(NAME, f"without --auto-engage the console took only {unasked['master_samples']} master samples")
    if dp.events(unasked, "engaged"):
        dp.fail(NAME, f"a dVRK console engaged without a request: {dp.events(unasked, 'engaged')}")
    print(f"{NAME}: without --auto-engage or a teleop enable: nothing engaged")
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
