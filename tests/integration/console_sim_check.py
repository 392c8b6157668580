#!/usr/bin/env python3
"""Console ↔ simulator over real Fast DDS: lapsurgie-sim is the patient side,
the headless console plays a master script (engage, move, clutch, release,
open the jaw). The simulated tips must follow the masters' scaled motion in
the view frame, hold through the clutch, and the console must report its
tracking error."""
import argparse
import json
import math
import subprocess

import dds_processes as dp

NAME = "console_sim_check"


def quat_to_matrix(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def matvec(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def norm(v):
    return math.sqrt(sum(c * c for c in v))


MAX_ATTEMPTS = 3


def run_once(args):
    """The simulator and the headless console with the script; their reports."""
    harness = dp.Harness(NAME, args)
    try:
        sim = harness.sim()
        console = harness.console("script:" + args.script, run_for=11.0)
        if console.wait(timeout=60) != 0:
            dp.fail(NAME, "the console failed:\n" + console.log())
        if sim.stop() != 0:
            dp.fail(NAME, "the simulator did not stop cleanly:\n" + sim.log())
        return console.read_report(), sim.read_report()
    except Exception as error:  # a crash or time-out: show what the programs said
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, str(error))


def tip_misses(config, sim_report):
    """Where the tips ended against neutral + scale · base_R_cam · view_R_master · Δmaster
    (the clutch stroke brings the masters back without moving the tips)."""
    scale = config["scale"]
    base_R_cam = quat_to_matrix(config["base_T_cam"]["q"])
    view_R_master = quat_to_matrix(config["view_R_master"])
    master_strokes = {"right": [0.050, 0.0, 0.0], "left": [0.0, 0.030, 0.0]}
    misses = []
    for arm, stroke in master_strokes.items():
        expected_move = [scale * c for c in matvec(base_R_cam, matvec(view_R_master, stroke))]
        neutral = config["arms"][arm]["neutral_tip"]["p"]
        final = sim_report["arms"][arm]["final_tip"]["p"]
        moved = [final[i] - neutral[i] for i in range(3)]
        error = norm([moved[i] - expected_move[i] for i in range(3)])
        print(f"{NAME}: {arm} tip moved {[round(c * 1000, 2) for c in moved]} mm, "
              f"expected {[round(c * 1000, 2) for c in expected_move]} mm (error {error * 1000:.3f} mm)")
        if error > 0.0005:
            misses.append(f"the {arm} tip did not follow the scaled master motion (error {error * 1000:.2f} mm)")
    return misses


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer", default="")
    parser.add_argument("--script", required=True, help="tests/fixtures/master/drive.jsonl")
    parser.add_argument("--config", required=True, help="the shipped console configuration")
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    with open(args.config) as f:
        config = json.load(f)

    # Refusals first: a bad master or option never starts a loop.
    for extra, code, text in ((["--master", "script:/nonexistent.jsonl"], 1, "/nonexistent.jsonl"),
                              (["--master", "mouse"], 1, "must be 'dvrk', 'script:FILE'"),
                              (["--domain", "300"], 2, "--domain"),
                              # A dVRK master (the default) over plain DDS, not asked for knowingly.
                              ([], 1, "refusing to start a dVRK master over plain DDS"),
                              (["--security", "/nonexistent", "--insecure"], 2, "give one of them"),
                              (["--security", "/nonexistent"], 1, "/nonexistent"),
                              (["--run-for", "-1"], 2, "--run-for")):
        refused = subprocess.run([args.console, "--headless", *extra], capture_output=True, timeout=30)
        if refused.returncode != code or text not in refused.stderr.decode():
            dp.fail(NAME, f"{extra}: exit {refused.returncode}, stderr {refused.stderr.decode()!r}")
    # A report that cannot be written whole (a device, a link) is refused at
    # start, before a session whose report would be lost.
    for program, extra in ((args.console, ["--headless", "--run-for", "0.1"]),
                           (args.sim, ["--run-for", "0.1", "--domain", str(args.domain)])):
        refused = subprocess.run([program, *extra, "--report", "/dev/full"], capture_output=True, timeout=30)
        message = refused.stderr.decode()
        if refused.returncode == 0 or "--report" not in message or "/dev/full" not in message:
            dp.fail(NAME, f"{program} --report /dev/full: exit {refused.returncode}, stderr {message!r}")

    # The tips' end positions are exact unless the master stream went stale
    # during a stroke: a stalled machine (this VM pauses every thread now and
    # then) disengages an arm for a moment and the master motion meanwhile is
    # not the tip's. Such a run is repeated and said so; a miss without a
    # stall fails at once.
    for attempt in range(1, MAX_ATTEMPTS + 1):
        console_report, sim_report = run_once(args)
        misses = tip_misses(config, sim_report)
        stalls = dp.events(console_report, "master_stale")
        if not misses:
            break
        if not stalls:  # no stall to blame: the mapping is wrong
            dp.fail(NAME, misses[0])
        print(f"{NAME}: attempt {attempt}: {misses[0]}, after a machine stall (master_stale at "
              f"{[round(e['t'], 3) for e in stalls][:4]}): repeating the run")
    else:
        dp.fail(NAME, f"every one of {MAX_ATTEMPTS} runs stalled during a stroke: this machine is too busy")

    # The console went through the whole sequence on both arms.
    for arm in ("left", "right"):
        visited = console_report["arms"][arm]["states_visited"]
        # An arm whose measured state arrived before the loop's first cycle
        # starts ready: disabled is seen only when the link came up later (CI
        # saw both orders).
        if visited[:1] == ["disabled"]:
            visited = visited[1:]
        if visited[:3] != ["ready", "engaged", "clutched"]:
            dp.fail(NAME, f"{arm} states visited {console_report['arms'][arm]['states_visited']}, "
                          f"expected (disabled,) ready, engaged, clutched")
        for name in ("engaged", "clutch_pressed", "clutch_released"):
            if not dp.events(console_report, name, arm):
                dp.fail(NAME, f"no '{name}' event for the {arm} arm")
        if dp.events(console_report, arm=arm) and any(e["latches"] for e in dp.events(console_report, arm=arm)):
            dp.fail(NAME, f"a fault latched on the {arm} arm: {dp.events(console_report, arm=arm)}")
        tracking = console_report["arms"][arm]["tracking_error"]
        if tracking["samples"] < 1000 or not 0.0 < tracking["position_max_m"] < 0.005:
            dp.fail(NAME, f"{arm} tracking error not reported sensibly: {tracking}")
        commands = sim_report["arms"][arm]
        if commands["commands_received"] < 1000 or commands["commands_refused"] != 0:
            dp.fail(NAME, f"the simulator's {arm} arm received {commands['commands_received']} commands, "
                          f"refused {commands['commands_refused']}")

    jaw = sim_report["arms"]["right"]["final_jaw_rad"]
    if abs(jaw - 0.6) > 0.01:
        dp.fail(NAME, f"right jaw {jaw:.3f} rad, expected 0.6 rad from the master gripper")
    measured_jaw = console_report["arms"]["right"]["measured_jaw_rad"]
    if abs(measured_jaw - 0.6) > 0.01 or console_report["dds"]["joint_states_received"] < 1000:
        dp.fail(NAME, f"the console did not read the robot's jaw/measured_js back: {measured_jaw:.3f} rad, "
                      f"{console_report['dds']['joint_states_received']} joint states")
    e2e = console_report["arms"]["right"]["end_to_end_latency_s"]
    print(f"{NAME}: console loop {console_report['loop']['cycles']} cycles, "
          f"{console_report['loop']['missed_deadlines']} missed; master→publish p50 {e2e['p50'] * 1e6:.0f} µs; "
          f"sim servo_cp latency p50 {sim_report['arms']['right']['servo_cp_latency_s']['p50'] * 1e6:.0f} µs")
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
