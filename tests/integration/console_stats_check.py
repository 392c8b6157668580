"""The headless console's soak options (bench/soak.py): `--stats-every`
prints one JSON statistics line per period while it runs, and
`--acknowledge-on-sigusr1` takes SIGUSR1 as the operator's acknowledge.
The demo runs (the simulator as the console's child); once an arm is
engaged its simulator is frozen past the robot link's deadline, which must
latch robot_link_lost; SIGUSR1 must then acknowledge it and the arm engage
again. The statistics lines must come about once per period, with every
cycle of the period in them (none lost from the telemetry ring) and
counters that only grow."""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

NAME = "console_stats"
PERIOD = 2.0


def fail(message):
    print(f"{NAME}: FAIL: {message}")
    sys.exit(1)


def child(pid, prefix):
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                with open(f"/proc/{entry}/comm") as f:
                    comm = f.read().strip()
            except (OSError, ValueError, IndexError):
                continue
            if ppid == pid and comm.startswith(prefix):
                return int(entry)
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    parser.add_argument("--domain", type=int, default=93)
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="lapsurgie-console-stats-")
    report = os.path.join(work, "report.json")
    command = [args.console, "--headless", "--demo", "--domain", str(args.domain), "--loop-rate", "500",
               "--stats-every", str(PERIOD), "--acknowledge-on-sigusr1", "--report", report,
               "--journal", os.path.join(work, "journal.jsonl")]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    stats, lines = [], []

    def read_out():
        for line in process.stdout:
            if line.startswith("lapsurgie-console: stats "):
                stats.append((time.monotonic(), json.loads(line.split("stats ", 1)[1])))

    def read_err():
        for line in process.stderr:
            lines.append(line.rstrip())

    threading.Thread(target=read_out, daemon=True).start()
    threading.Thread(target=read_err, daemon=True).start()
    try:
        end = time.monotonic() + 90
        while not any(" engaged:" in l for l in lines) and time.monotonic() < end and process.poll() is None:
            time.sleep(0.1)
        if not any(" engaged:" in l for l in lines):
            fail("no arm engaged within 90 s:\n" + "\n".join(lines[-30:]))
        sim = child(process.pid, "lapsurgie-sim")
        if sim is None:
            fail("the console has no lapsurgie-sim child")
        time.sleep(1.0)
        os.kill(sim, signal.SIGSTOP)
        time.sleep(0.5)  # ten times the link's 50 ms deadline
        os.kill(sim, signal.SIGCONT)
        time.sleep(1.5)
        engaged_before = sum(" engaged:" in l for l in lines)
        process.send_signal(signal.SIGUSR1)
        end = time.monotonic() + 20
        while sum(" engaged:" in l for l in lines) == engaged_before and time.monotonic() < end:
            time.sleep(0.1)
            if time.monotonic() > end - 15 and not any("fault_acknowledged" in l for l in lines):
                process.send_signal(signal.SIGUSR1)  # the picture may have been back late
                time.sleep(1.0)
        end = time.monotonic() + 30
        while len(stats) < 6 and time.monotonic() < end:  # a few periods with the arms engaged again
            time.sleep(0.2)
    finally:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            fail("the console did not stop on SIGINT")
    time.sleep(0.2)
    problems = []
    if process.returncode != 0:
        problems.append(f"exit {process.returncode}")
    if not any("robot_link_lost" in l for l in lines):
        problems.append("freezing the simulator for 0.5 s latched no robot_link_lost")
    if not any("SIGUSR1: acknowledge" in l for l in lines):
        problems.append("SIGUSR1 was not taken as an acknowledge")
    if not any("fault_acknowledged" in l for l in lines):
        problems.append("no fault_acknowledged after SIGUSR1")
    if sum(" engaged:" in l for l in lines) < 2:
        problems.append("the arms did not engage again after the acknowledge")
    if len(stats) < 5:
        problems.append(f"{len(stats)} statistics lines")
    for (t0, a), (t1, b) in zip(stats, stats[1:]):
        if not 0.5 * PERIOD <= t1 - t0 <= 2.5 * PERIOD:
            problems.append(f"lines {a['line']} and {b['line']} {t1 - t0:.2f} s apart, period {PERIOD} s")
        if b["loop"]["cycles"] - a["loop"]["cycles"] != b["loop"]["records"] or b["loop"]["records_lost"]:
            problems.append(f"line {b['line']}: {b['loop']['records']} records for "
                            f"{b['loop']['cycles'] - a['loop']['cycles']} cycles, {b['loop']['records_lost']} lost")
        for key in ("servo_published", "measured_received"):
            if b["dds"][key] < a["dds"][key]:
                problems.append(f"line {b['line']}: dds.{key} went down")
        if b["loop"]["missed_deadlines"] - a["loop"]["missed_deadlines"] != b["loop"]["missed_in_period"]:
            problems.append(f"line {b['line']}: missed_in_period disagrees with the running count")
        if not 0 <= b["loop"]["lateness_p99_s"] <= b["loop"]["lateness_max_s"]:
            problems.append(f"line {b['line']}: lateness p99 {b['loop']['lateness_p99_s']} above its max")
    if stats and "video" not in stats[-1][1]:
        problems.append("no video figures in the statistics line (the demo has video)")
    if stats and max(s["loop"]["published"]["left"] for _, s in stats) == 0:
        problems.append("no period with published commands")
    if problems:
        fail("; ".join(problems) + f"\nlogs: {work}\n" + "\n".join(lines[-40:]))
    last = stats[-1][1]
    print(f"{NAME}: {len(stats)} lines every {PERIOD} s, {last['loop']['cycles']} cycles, "
          f"{last['dds']['servo_published']} servo_cp, video {last['video']['presented']} frames; "
          f"robot_link_lost latched by a 0.5 s freeze and acknowledged by SIGUSR1: PASS")


if __name__ == "__main__":
    main()
