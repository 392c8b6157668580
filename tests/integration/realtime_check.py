"""The console says when its teleoperation loop is not real-time: run as a
user who may not have SCHED_FIFO (an rtprio limit of 0 and, for root, no
CAP_SYS_NICE), the headless console warns at start and its report says
realtime false; where this machine grants SCHED_FIFO, a plain run has it and
does not warn. The embedded demo master drives it; no simulator is needed."""
import argparse
import os
import subprocess
import sys

import dds_processes as dp

NAME = "realtime"
WARNING = "teleoperation loop runs without real-time scheduling"


def machine_grants_fifo():
    return subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0


def refused_fifo_wrapper():
    wrapper = ["prlimit", "--rtprio=0:0"]
    if os.geteuid() == 0:  # root has CAP_SYS_NICE, which overrides the limit
        wrapper += ["setpriv", "--bounding-set", "-sys_nice", "--inh-caps", "-sys_nice"]
    usable = subprocess.run(wrapper + ["true"], capture_output=True, text=True)
    if usable.returncode != 0:
        dp.fail(NAME, f"{' '.join(wrapper)} does not run here: {usable.stderr.strip()}")
    if subprocess.run(wrapper + ["chrt", "-f", "1", "true"], capture_output=True).returncode == 0:
        dp.fail(NAME, f"SCHED_FIFO is still granted under {' '.join(wrapper)}")
    return wrapper


def run_console(harness, label, wrapper):
    console = harness.console("demo", label=label, run_for=2, wrapper=wrapper)
    code = console.wait(timeout=60)
    if code != 0:
        harness.dump_logs()
        dp.fail(NAME, f"{label}: the console exited {code}")
    return console.log(), console.read_report()["loop"]["realtime"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    parser.add_argument("--calibration-dir", required=True)
    parser.add_argument("--domain", type=int, required=True)
    args = parser.parse_args()
    harness = dp.Harness(NAME, args)
    try:
        log, realtime = run_console(harness, "refused", refused_fifo_wrapper())
        if realtime or WARNING not in log:
            dp.fail(NAME, f"without SCHED_FIFO: report realtime {realtime}, warning "
                          f"{'given' if WARNING in log else 'missing'}:\n{log}")
        warning = next(line for line in log.splitlines() if WARNING in line)
        print(f"{NAME}: without SCHED_FIFO the console says: {warning}")
        if machine_grants_fifo():
            log, realtime = run_console(harness, "granted", ())
            if not realtime or WARNING in log:
                dp.fail(NAME, f"with SCHED_FIFO: report realtime {realtime}, warning "
                              f"{'given' if WARNING in log else 'missing'}:\n{log}")
            print(f"{NAME}: with SCHED_FIFO the loop is real-time and there is no warning")
        else:
            print(f"{NAME}: this machine does not grant SCHED_FIFO: the real-time run is not checked here")
    finally:
        harness.cleanup()
    print(f"{NAME}: PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
