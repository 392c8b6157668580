#!/usr/bin/env python3
"""Link loss between the console and the patient side, with real processes
on real Fast DDS:

1. kill the simulator (SIGKILL) → the console disengages and faults with
   robot_link_lost; restart it → the console stays in fault (no automatic
   re-engagement) until the operator acknowledges (the script does at 9 s),
   then engages again at the measured pose: the restarted simulator is never
   commanded away from where it stands (no jump);
2. kill the console → the simulator holds within its command timeout and
   says so; start a new console → it engages anew, again without a jump.
"""
import argparse
import time

import dds_processes as dp

NAME = "link_loss_check"
NO_JUMP_M = 0.001  # a command never further than this from the arm's pose


def engaged_lines(console, arm):
    return console.log().count(f" {arm:<5} engaged:")


def wait_engaged(console, count, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if all(engaged_lines(console, arm) >= count for arm in ("left", "right")):
            return True
        if console.process.poll() is not None:
            break
        time.sleep(0.02)
    return False


def check_no_jump(sim_report, label):
    for arm in ("left", "right"):
        offset = sim_report["arms"][arm]["max_resume_offset_m"]
        print(f"{NAME}: {label}: {arm}: first command after a hold at most {offset * 1000:.3f} mm from the arm")
        if offset > NO_JUMP_M:
            dp.fail(NAME, f"{label}: the {arm} arm was commanded {offset * 1000:.2f} mm away (a jump)")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer", default="")
    parser.add_argument("--script", required=True, help="tests/fixtures/master/move_then_acknowledge.jsonl")
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    harness = dp.Harness(NAME, args)
    try:
        # ---- 1. the simulator dies ------------------------------------------------
        sim1 = harness.sim("sim1")
        console1 = harness.console("script:" + args.script, label="console1", run_for=60)
        if not wait_engaged(console1, 1):
            raise RuntimeError("the console never engaged both arms")
        # Sequencing, not an assertion: the script moves the masters 1–2 s
        # after the console started; the simulator dies after that.
        time.sleep(3.0)
        sim1.kill()
        if not dp.wait_for_log(console1, "robot_link_lost", timeout=10):
            raise RuntimeError("no robot_link_lost after the simulator was killed")
        log = console1.log()
        for arm in ("left", "right"):
            if f" {arm:<5} robot_link_lost:" not in log:
                raise RuntimeError(f"the {arm} arm did not report robot_link_lost")
        sim2 = harness.sim("sim2")
        # The script acknowledges at 9 s; until then the arms stay in fault.
        if not dp.wait_for_log(console1, "fault_acknowledged", timeout=30):
            raise RuntimeError("the script's acknowledge was not taken")
        log = console1.log()
        in_fault = log[log.index("robot_link_lost"):log.index("fault_acknowledged")]
        if " engaged:" in in_fault:
            raise RuntimeError("an arm engaged again before the fault was acknowledged:\n" + in_fault)
        if not wait_engaged(console1, 2):
            raise RuntimeError("the console did not engage again after the acknowledge")

        # ---- 2. the console dies --------------------------------------------------
        console1.kill()
        time.sleep(0.5)  # let the simulator's command timeout pass (not an assertion)
        # Long enough for a slow start (sanitizer builds, a loaded machine).
        console2 = harness.console("script:" + args.script, label="console2", run_for=8)
        if console2.wait(timeout=60) != 0:
            raise RuntimeError("the second console failed:\n" + console2.log())
        if sim2.stop() != 0:
            raise RuntimeError("the simulator did not stop cleanly:\n" + sim2.log())
        sim_report = sim2.read_report()
        console2_report = console2.read_report()
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, str(error))

    for arm in ("left", "right"):
        holds = sim_report["arms"][arm]["hold_episodes"]
        if holds < 1:
            dp.fail(NAME, f"the simulator's {arm} arm never held after the console died")
        visited = console2_report["arms"][arm]["states_visited"]
        if "engaged" not in visited:
            harness.dump_logs()
            dp.fail(NAME, f"the new console never engaged the {arm} arm: {visited}")
    check_no_jump(sim_report, "restarted simulator, engaged after an acknowledge and by a new console")
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
