#!/usr/bin/env python3
"""Stale and bad master samples arriving over DDS behave as teleop.md says.
An independent CycloneDDS peer plays dVRK's masters; the headless console
(--master dvrk) drives lapsurgie-sim. Scenarios (the peer's):

  stale          MTML pauses 0.5 s → left disengages (master_stale, no fault)
                 and stays disengaged when samples resume: a stale master
                 is never re-engaged without a new request; right untouched
  bad_quaternion one MTML sample with q = (0,0,0,2) → left faults, latched
                 (master_invalid_sample); right untouched
  nan            one MTMR sample with a NaN position → right faults, latched
"""
import argparse

import dds_processes as dp

NAME = "master_faults_check"

EXPECTED = {
    # scenario: (arm hit, event, latches)
    "stale": ("left", "master_stale", False),
    "bad_quaternion": ("left", "master_invalid_sample", True),
    "nan": ("right", "master_invalid_sample", True),
}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer", required=True)
    parser.add_argument("--scenario", required=True, choices=sorted(EXPECTED))
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    name = f"{NAME}[{args.scenario}]"
    harness = dp.Harness(f"{NAME}-{args.scenario}", args)
    try:
        sim = harness.sim()
        # --auto-engage: one engage request per arm, as a person would make
        # at the start (a dVRK console otherwise waits for /console/teleop/enable).
        console = harness.console("dvrk", run_for=14, extra=["--auto-engage"])
        peer = harness.peer(args.scenario, run_for=7)
        if peer.wait(timeout=60) != 0:
            raise RuntimeError("the peer failed:\n" + peer.log())
        if console.wait(timeout=60) != 0:
            raise RuntimeError("the console failed:\n" + console.log())
        sim.stop()
        report = console.read_report()
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(name, str(error))

    hit, event_name, latches = EXPECTED[args.scenario]
    other = "right" if hit == "left" else "left"
    hit_events = dp.events(report, event_name, hit)
    if not hit_events:
        dp.fail(name, f"no {event_name} event on the {hit} arm; events: {[e['name'] for e in report['events']]}")
    if any(e["latches"] != latches for e in hit_events):
        dp.fail(name, f"{event_name} should {'latch' if latches else 'not latch'}: {hit_events}")
    print(f"{name}: {hit} {event_name}: {hit_events[0]['message']}")
    visited = report["arms"][hit]["states_visited"]
    hit_t = hit_events[0]["t"]
    engaged_after = [e for e in dp.events(report, "engaged", hit) if e["t"] > hit_t]
    if latches:
        if "fault" not in visited:
            dp.fail(name, f"the {hit} arm never entered fault: {visited}")
        if engaged_after:
            dp.fail(name, f"the {hit} arm engaged again without an acknowledge: {engaged_after}")
    else:
        if "fault" in visited:
            dp.fail(name, f"a stale master must disengage, not fault: {visited}")
        if engaged_after:
            dp.fail(name, f"the {hit} arm engaged again after a stale master without a new request: {engaged_after}")
    if "fault" in report["arms"][other]["states_visited"] or not dp.events(report, "engaged", other):
        dp.fail(name, f"the {other} arm must engage and never fault: {report['arms'][other]['states_visited']}")
    print(f"{name}: PASS")


if __name__ == "__main__":
    main()
