"""The whole chain with real processes over real Fast DDS (docs/g1.md):
the headless console (the demo's peg transfer) → lapsurgie-g1-bridge →
lapsurgie-sim --robot g1, the console and the bridge on one domain, the G1
on the next. The console is killed mid-motion and a new one started: the
bridge holds (stale servo_cp, weight 1) and follows the new console from
where the arms are. Checked:

- the bridge took the arms over, followed both arms, held only for causes
  that are not faults (no command, stale command), never stepped a joint
  faster than its limit, saw no bad CRC;
- the simulated G1 took every rt/arm_sdk sample (valid CRCs), its
  instruments never bound in their ports, its arms moved;
- both consoles engaged both arms, and tracked the wrist commands through
  the G1's joints within a few millimetres.
"""
import argparse
import math
import time

import dds_processes as dp

NAME = "g1_chain"
MAX_ATTEMPTS = 3
FAULT_HOLDS = {"invalid_command", "target_jump", "ik_limited", "ik_unreachable", "joint_at_limit",
               "lowstate_stale", "lowstate_invalid"}


def engaged(console):
    log = console.log()
    return all(f" {arm:<5} engaged:" in log for arm in ("left", "right"))


def wait_for(predicate, process, timeout=40.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        if process.process.poll() is not None:
            return predicate()
        time.sleep(0.05)
    return False


def run_chain(args):
    harness = dp.Harness(NAME, args)
    robot_domain = args.domain + 1
    try:
        sim = harness.sim("sim", extra=["--robot", "g1", "--robot-domain", str(robot_domain)])
        bridge = harness._start("bridge", [args.bridge, "--console-domain", str(args.domain),
                                           "--robot-domain", str(robot_domain)])
        if not dp.wait_for_log(bridge, "phase_active", timeout=40):
            raise RuntimeError("the bridge never took the arms over")
        console1 = harness.console("demo", label="console1", run_for=60)
        if not wait_for(lambda: engaged(console1), console1):
            raise RuntimeError("the first console never engaged both arms")
        # Sequencing, not an assertion: killed in the first move, tips at full
        # speed about 10 mm from where they engaged. The new console's script
        # starts over from there; killed later (plunged, 20 mm over) the repeated
        # transfer reaches the edge of the G1 arms' reach (ik_limited, seen in a run).
        time.sleep(1.5)
        console1.kill()  # a crash, mid-motion
        if not dp.wait_for_log(bridge, "hold_stale_command", timeout=10):
            raise RuntimeError("the bridge did not hold when the console died")
        time.sleep(1.0)  # sequencing, as link_loss: the dead console's DDS resources go first
        console2 = harness.console("demo", label="console2", run_for=12)
        if console2.wait(timeout=90) != 0:
            raise RuntimeError("the second console failed:\n" + console2.log()[-3000:])
        if bridge.stop(timeout=30) != 0:
            raise RuntimeError("the bridge did not stop cleanly:\n" + bridge.log()[-3000:])
        if sim.stop() != 0:
            raise RuntimeError("the simulator did not stop cleanly:\n" + sim.log()[-3000:])
        reports = bridge.read_report(), sim.read_report(), console2.read_report()
        # A new console that never found the robot (Fast DDS discovery after a
        # participant on this host was SIGKILLed, seen once in CI) is retried too,
        # as is one whose measured state paused past the link deadline (50 ms,
        # robot_link_lost: a fault that waits for an acknowledge the script
        # never gives, seen once in CI 90 ms after the second console engaged).
        logs = console1.log() + console2.log()
        stalled = "master_stale" in logs or "robot_link_lost" in logs or "engaged:" not in console2.log()
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, str(error))
    harness.cleanup()
    return reports, stalled, harness


def problems(bridge, sim, console):
    found = []
    if bridge["takeover"]["done_s"] is None:
        found.append("the bridge never finished its takeover")
    if bridge["release"]["done_s"] is None or bridge["final_phase"] != "released":
        found.append(f"the bridge did not release at its shutdown (phase {bridge['final_phase']})")
    if bridge["lowstate"]["rejected"] != 0:
        found.append(f"the bridge refused {bridge['lowstate']['rejected']} rt/lowstate: "
                     f"{bridge['lowstate']['last_problem']}")
    speed = bridge_speed_limit(bridge)
    g1 = sim["g1"]
    if g1["arm_sdk_crc_failed"] or g1["arm_sdk_refused"]:
        found.append(f"the G1 ignored rt/arm_sdk samples: {g1['last_refusal']}")
    if g1["arm_sdk_taken"] < 5000:
        found.append(f"the G1 took only {g1['arm_sdk_taken']} rt/arm_sdk samples")
    for arm in ("left", "right"):
        b = bridge["arms"][arm]
        faults = FAULT_HOLDS & set(b["holds"])
        if faults:
            found.append(f"the bridge's {arm} arm held for a fault: {b['holds']}")
        if "stale_command" not in b["holds"]:
            found.append(f"the bridge's {arm} arm never held when the console died: {b['holds']}")
        if b["follow_cycles"] < 3000:
            found.append(f"the bridge's {arm} arm followed only {b['follow_cycles']} cycles")
        if b["max_joint_step_rad"] > speed + 1e-6:
            found.append(f"the {arm} arm stepped {b['max_joint_step_rad']:.5f} rad in a cycle (limit {speed:.5f})")
        if g1["arms"][arm]["steps_refused"]:
            found.append(f"the {arm} instrument bound in its port {g1['arms'][arm]['steps_refused']} times")
        c = console["arms"][arm]
        if "engaged" not in c["states_visited"]:
            found.append(f"the new console never engaged the {arm} arm: {c['states_visited']}")
        # The joints lag their commands (the simulated PD, 20 ms): at the demo's
        # fastest the wrist is a few mm behind, on average a fraction of one.
        tracking = c["tracking_error"]
        mean, peak = tracking["position_mean_m"], tracking["position_max_m"]
        print(f"{NAME}: {arm}: {b['follow_cycles']} cycles followed, holds {b['holds']}, IK solve "
              f"p99 {b['ik_solve_us']['p99']:.0f} us, tracking through the G1 mean {mean * 1e3:.2f} mm, "
              f"max {peak * 1e3:.2f} mm")
        if mean > 0.002 or peak > 0.015:
            found.append(f"the {arm} wrist tracked its commands within {mean * 1e3:.2f} mm (mean) / "
                         f"{peak * 1e3:.2f} mm (max) only (limits 2 / 15 mm)")
    return found


def bridge_speed_limit(bridge):
    """rad per cycle: the shipped max_joint_speed_deg_s (240) at the report's rate."""
    return math.radians(240.0) / bridge["rate_hz"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--bridge", required=True)
    parser.add_argument("--calibration-dir", required=True)
    parser.add_argument("--peer", default="")
    parser.add_argument("--domain", type=int, required=True, help="the console's; the G1's is the next one")
    args = parser.parse_args()
    for attempt in range(1, MAX_ATTEMPTS + 1):
        (bridge, sim, console), stalled, harness = run_chain(args)
        found = problems(bridge, sim, console)
        latency = bridge["latency"]
        print(f"{NAME}: servo_cp -> rt/arm_sdk p50 {latency['servo_cp_to_arm_sdk_ms']['p50']:.2f} ms p99 "
              f"{latency['servo_cp_to_arm_sdk_ms']['p99']:.2f} ms; master stamp -> rt/arm_sdk p99 "
              f"{latency['stamp_to_arm_sdk_ms']['p99']:.2f} ms")
        if not found:
            print(f"{NAME}: PASS")
            return
        if not stalled or attempt == MAX_ATTEMPTS:
            dp.fail(NAME, "; ".join(found) + f" (logs and reports in {harness.workdir})")
        # A machine stall (this VM stops threads for tens of ms now and then)
        # makes a console fault on a stale master; not what this test is about.
        print(f"{NAME}: attempt {attempt}: {found[0]}, after a machine stall (master_stale, robot_link_lost) or a new console "
              f"that never found the robot: repeating the run")


if __name__ == "__main__":
    main()
