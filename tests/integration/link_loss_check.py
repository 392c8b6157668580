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

A run that fails after a machine stall (a console saw its master stream go
stale, or the simulator's loop stopped longer than its command timeout) is
repeated, up to three times, and says so.
"""
import argparse
import time

import dds_processes as dp

NAME = "link_loss_check"
NO_JUMP_M = 0.001  # a command never further than this from the arm's pose
MAX_ATTEMPTS = 3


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


def problems(sim_report, console2_report):
    """What went wrong: an arm that never held after the console died or that
    the new console never engaged, or a first command after a hold further
    than NO_JUMP_M from where the arm stood (a jump)."""
    found = []
    for arm in ("left", "right"):
        if sim_report["arms"][arm]["hold_episodes"] < 1:
            found.append(f"the simulator's {arm} arm never held after the console died")
        visited = console2_report["arms"][arm]["states_visited"]
        if "engaged" not in visited:
            found.append(f"the new console never engaged the {arm} arm: {visited}")
        offset = sim_report["arms"][arm]["max_resume_offset_m"]
        print(f"{NAME}: {arm}: first command after a hold at most {offset * 1000:.3f} mm from the arm")
        if offset > NO_JUMP_M:
            resumes = ", ".join(f"{r['offset_m'] * 1000:.2f} mm at {r['t_s']:.3f} s"
                                for r in sim_report["arms"][arm]["first_resumes"])
            found.append(f"the {arm} arm was commanded {offset * 1000:.2f} mm away (a jump); "
                         f"its resumes: {resumes}")
    return found


def run_scenario(args):
    """Both link losses; returns the restarted simulator's report, the second
    console's report, whether a console saw a machine stall and the folder
    with the logs and reports (kept for a failure's diagnosis)."""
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
        stalled = ("master_stale" in console1.log() or "master_stale" in console2.log()
                   or dp.sim_stalled(sim_report))
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, str(error))
    harness.cleanup()
    return sim_report, console2_report, stalled, harness.workdir


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True, help="a valid rcm.json (integration.calibration_fixture)")
    parser.add_argument("--peer", default="")
    parser.add_argument("--script", required=True, help="tests/fixtures/master/move_then_acknowledge.jsonl")
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    for attempt in range(1, MAX_ATTEMPTS + 1):
        sim_report, console2_report, stalled, workdir = run_scenario(args)
        found = problems(sim_report, console2_report)
        if not found:
            print(f"{NAME}: restarted simulator, engaged after an acknowledge and by a new console: no jump")
            print(f"{NAME}: PASS")
            return
        # A machine stall (this VM stops threads for 20-330 ms now and then)
        # also delays the streams between the processes: the simulator may
        # hold mid-motion and take the next command as a resume, or a new
        # console may not get going within its 8 s. That is not what this
        # test is about; repeat it, and say so.
        loop = sim_report["loop"]
        context = (f"simulator loop: {loop['missed_deadlines']} missed deadlines, longest cycle "
                   f"{loop['compute_s']['max'] * 1000:.0f} ms; logs and reports in {workdir}")
        if not stalled or attempt == MAX_ATTEMPTS:
            dp.fail(NAME, "; ".join(found) + f" ({context}"
                    + (", after a machine stall on every attempt)" if stalled else ")"))
        print(f"{NAME}: attempt {attempt}: {found[0]} ({context}), after a machine stall (master_stale in a "
              f"console's log or a simulator cycle beyond its command timeout): repeating the run")


if __name__ == "__main__":
    main()
