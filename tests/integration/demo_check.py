"""`lapsurgie-console --demo`, headless and with a window (offscreen): the
console starts lapsurgie-sim itself on a private DDS domain, the scripted
peg transfer engages both arms, clutches and moves them, and when the
console exits the simulator is gone too. The window run also reports the
GUI thread's CPU share."""
import argparse
import os
import subprocess
import sys
import tempfile
import time

from dds_processes import events, fail

NAME = "demo"


def simulators_of(console_pid):
    """lapsurgie-sim (and lapsurgie-g1-bridge) processes whose parent is the console."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            with open(f"/proc/{entry}/comm") as f:
                comm = f.read().strip()
        except OSError:
            continue
        # comm is cut at 15 characters: lapsurgie-g1-bridge shows as lapsurgie-g1-br.
        if comm.startswith(("lapsurgie-sim", "lapsurgie-g1-br")) and int(fields[1]) == console_pid:
            found.append(int(entry))
    return found


def alive(pid):
    """Running (not gone, not a zombie waiting for a reaper)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def simulator_outlives_a_killed_console(console, env, robot=()):
    """SIGKILL the console: the kernel's parent-death signal stops its
    simulator (and its G1 bridge, which releases the arms first)."""
    process = subprocess.Popen([console, "--demo", "--headless", "--quiet", *robot], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, env=env, text=True)
    line = process.stderr.readline()
    while line and "lapsurgie-sim (pid" not in line:
        line = process.stderr.readline()
    if not line:
        process.kill()
        fail(NAME, "the headless demo never said which simulator it started")
    children = {"lapsurgie-sim": int(line.split("lapsurgie-sim (pid", 1)[1].split(")", 1)[0])}
    if "lapsurgie-g1-bridge (pid" in line:
        children["lapsurgie-g1-bridge"] = int(line.split("lapsurgie-g1-bridge (pid", 1)[1].split(")", 1)[0])
    process.kill()
    process.wait()
    end = time.monotonic() + 20.0
    while any(alive(pid) for pid in children.values()) and time.monotonic() < end:
        time.sleep(0.05)
    for name, pid in children.items():
        if alive(pid):
            os.kill(pid, 9)
            fail(NAME, f"{name} {pid} kept running after its console was killed")
    print(f"{NAME}: the console was killed and its children stopped too: {children}")


def run(console, extra, seconds, env):
    workdir = tempfile.mkdtemp(prefix="lapsurgie-demo-")
    report = os.path.join(workdir, "report.json")
    command = [console, "--demo", "--report", report, *extra]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, text=True)
    try:
        out, err = process.communicate(timeout=seconds + 60)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        fail(NAME, f"{' '.join(command)} did not end\n{err[-3000:]}")
    if process.returncode != 0:
        fail(NAME, f"{' '.join(command)} exited {process.returncode}\n{err[-3000:]}")
    if "lapsurgie-sim (pid" not in err:
        fail(NAME, f"the console did not say which simulator it started\n{err[-2000:]}")
    if simulators_of(process.pid):
        fail(NAME, "a lapsurgie-sim or lapsurgie-g1-bridge started by the console is still running")
    import json
    with open(report) as f:
        return json.load(f), err


MAX_ATTEMPTS = 3


def problems(report, label):
    """What the run failed to show, empty when it showed everything."""
    found = []
    for arm in ("left", "right"):
        observed = report["arms"][arm]
        visited = observed["states_visited"]
        for state in ("ready", "engaged", "clutched"):
            # An arm whose calibration arrives while its engage request waits goes
            # disabled → ready → engaged in one cycle: ready is seen as its event.
            passed_through = state == "ready" and events(report, "arm_ready", arm)
            if state not in visited and not passed_through:
                found.append(f"{label}: {arm} never {state}: visited {visited}")
        if observed["published_commands"] < 500:
            found.append(f"{label}: {arm} published only {observed['published_commands']} commands")
        if not events(report, "clutch_pressed", arm) or not events(report, "clutch_released", arm):
            found.append(f"{label}: {arm}: no clutch press and release")
    if report["dds"]["domain"] < 100:
        found.append(f"{label}: the demo ran on domain {report['dds']['domain']}, not a private one (>= 100)")
    if ROBOT == "g1":
        found += g1_problems(report, label)
    return found


def g1_problems(report, label):
    """With --robot g1 the arms moved through lapsurgie-g1-bridge and the
    simulated G1's joints: the bridge reported itself active, holding for no
    fault, and the console tracked its wrist commands through the joints."""
    found = []
    bridge = report.get("robot_bridge")
    if not bridge:
        return [f"{label}: no robot_bridge block: the bridge never reported"]
    if bridge["phase"] not in ("active", "releasing", "released"):
        found.append(f"{label}: the bridge's last phase was {bridge['phase']}")
    if bridge["lowstate_rejected"]:
        found.append(f"{label}: the bridge refused {bridge['lowstate_rejected']} rt/lowstate samples")
    for arm in ("left", "right"):
        cause = bridge["arms"][arm]["hold_cause"]
        if cause not in ("none", "no_command", "stale_command", "not_active"):
            found.append(f"{label}: the bridge's {arm} arm held for {cause}: {bridge['arms'][arm]['message']}")
        tracking = report["arms"][arm]["tracking_error"]  # the joints lag (20 ms): a few mm at the fastest
        if tracking["position_mean_m"] > 0.002 or tracking["position_max_m"] > 0.015:
            found.append(f"{label}: the {arm} wrist tracked its commands through the G1 within "
                         f"{tracking['position_mean_m'] * 1e3:.1f} mm (mean) / {tracking['position_max_m'] * 1e3:.1f} mm")
    return found


def run_checked(console, extra, seconds, env, label):
    """The demo run and its report checked (checked_runs)."""
    return checked_runs(lambda: run(console, extra, seconds, env)[0], label)


def checked_runs(run_once, label):
    """run_once() runs a demo and returns its report. A run whose master
    stream went stale (this VM stalls every thread for 15-27 ms now and then)
    disengages the arms, and the demo re-engages them a moment later; if that
    made it miss the clutch window the run is repeated and said so. A stall
    long enough to miss the robot link's deadline latches a fault that only
    an operator's acknowledgement clears, so the demo stays in it: that run
    is repeated too. A failure without a stall fails at once."""
    for attempt in range(1, MAX_ATTEMPTS + 1):
        report = run_once()
        found = problems(report, label)
        if not found:
            check(report, label)
            return report
        stalls = sorted(events(report, "master_stale") + events(report, "robot_link_lost"), key=lambda e: e["t"])
        if not stalls or attempt == MAX_ATTEMPTS:
            fail(NAME, "FAIL: " + "; ".join(found) + f"\nevents: {report['events'][:20]}")
        print(f"{NAME}: attempt {attempt}: {found[0]}, after {len(stalls)} {'/'.join(sorted({e['name'] for e in stalls}))} "
              f"events (first at {stalls[0]['t']:.2f} s): a machine stall, repeating the run")
    return None


def check_video(report, label):
    """The simulator's rendered endoscope reached the console: frames
    decoded (headless) or on screen (window), each carrying its render stamp,
    so glass-to-glass latency was measured on every one."""
    video = report.get("video")
    if not video:
        fail(NAME, f"{label}: the report has no video section")
    if video["presented"] < 20:
        fail(NAME, f"{label}: only {video['presented']} video frames presented: {video}")
    if video["unstamped"] != 0:
        fail(NAME, f"{label}: {video['unstamped']} frames without a readable stamp strip")
    g2g = video["glass_to_glass"]
    if g2g["count"] != video["presented"] or not g2g["p50_ms"] > 0.0:
        fail(NAME, f"{label}: glass-to-glass not measured on every frame: {g2g}, presented {video['presented']}")
    kinds = [e["kind"] for e in video["events"]]
    if "streaming" not in kinds:
        fail(NAME, f"{label}: the video source never reported streaming: {kinds}")
    print(f"{NAME}: {label}: video {video['presented']} frames ({video['presented_at']}), dropped "
          f"{video['dropped']}, glass-to-glass p50 {g2g['p50_ms']:.1f} ms p99 {g2g['p99_ms']:.1f} ms")


def check_calibration(report, label):
    """The demo calibrated both RCMs itself from the simulator's calibration
    camera (the RCM wizard's session) before anything engaged, and the ports
    it found are the trainer box's within 1 mm."""
    calibration = report.get("calibration")
    if not calibration:
        fail(NAME, f"{label}: the report has no calibration section")
    outcome = calibration.get("demo_rcm", "")
    if not outcome.startswith("RCM calibrated from "):
        fail(NAME, f"{label}: the demo did not calibrate its RCMs: {outcome!r}")
    nominal = {"left": (0.35, 0.06, -0.10), "right": (0.35, -0.06, -0.10)}  # resources/trainer/trainer-box.json
    for arm, port in nominal.items():
        entry = calibration[arm]
        if not entry["valid"]:
            fail(NAME, f"{label}: {arm} has no valid RCM calibration at exit: {entry}")
        error_mm = 1000.0 * sum((a - b) ** 2 for a, b in zip(entry["rcm_m"], port)) ** 0.5
        if error_mm > 1.0:
            fail(NAME, f"{label}: {arm} RCM {entry['rcm_m']} is {error_mm:.2f} mm from the trainer box's port")
        print(f"{NAME}: {label}: {arm} RCM calibrated {error_mm:.2f} mm from the simulator's port")
    print(f"{NAME}: {label}: {outcome}")


def check(report, label):
    check_calibration(report, label)
    check_video(report, label)
    print(f"{NAME}: {label}: states {report['arms']['left']['states_visited']}, "
          f"{report['arms']['left']['published_commands']} + {report['arms']['right']['published_commands']} "
          f"commands, max |theta| {max(report['arms'][a]['max_abs_theta_rad'] for a in ('left', 'right')):.3f} rad")


ROBOT = "sim"


def main():
    global ROBOT
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    parser.add_argument("--robot", choices=("sim", "g1"), default="sim",
                        help="g1: the console drives lapsurgie-sim as a G1 through lapsurgie-g1-bridge")
    # The script's first clutch ends at 11.2 s; the arms engage once the demo has calibrated its RCMs (a few s).
    parser.add_argument("--seconds", type=float, default=16.0)
    args = parser.parse_args()
    ROBOT = args.robot
    robot = ["--robot", "g1"] if ROBOT == "g1" else []
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", XDG_CONFIG_HOME=tempfile.mkdtemp(prefix="lapsurgie-xdg-"))

    run_checked(args.console, ["--headless", "--run-for", str(args.seconds), "--quiet", *robot], args.seconds, env,
                "headless")
    # The window run also opens the RCM wizard (once the demo calibrated itself): the
    # simulator's calibration camera must reach it through the console's own wiring.
    window = run_checked(args.console, ["--quit-after", str(args.seconds), "--calibrate", "rcm", *robot], args.seconds,
                         env, "window")
    wizard = window["calibration"].get("wizard", {})
    if wizard.get("kind") != "rcm" or wizard.get("frames_received", 0) < 3:
        fail(NAME, f"window: the RCM wizard got no calibration-camera frames: {wizard}")
    print(f"{NAME}: window: the RCM wizard received {wizard['frames_received']} calibration-camera frames")
    gui = window.get("gui")
    if not gui or not (0.0 < gui["thread_cpu_share_of_core"] < 1.5) or gui["wall_s"] < args.seconds * 0.9:
        fail(NAME, f"window: the report has no plausible GUI CPU figures: {gui}")
    print(f"{NAME}: window: GUI thread {100 * gui['thread_cpu_share_of_core']:.1f} % of a core "
          f"over {gui['wall_s']:.1f} s (offscreen)")

    simulator_outlives_a_killed_console(args.console, env, robot)
    if ROBOT == "g1":
        print(f"{NAME}: PASS")
        return

    # Without --demo and without a user configuration: no session, and it says what is missing.
    xdg = env["XDG_CONFIG_HOME"]
    plain = subprocess.run([args.console, "--quit-after", "1"], capture_output=True, text=True, env=env, timeout=60)
    expected = os.path.join(xdg, "lapsurgie-console", "console.json")
    if plain.returncode != 0 or "No console configuration at " + expected not in plain.stderr:
        fail(NAME, f"without a configuration: exit {plain.returncode}, stderr:\n{plain.stderr[-2000:]}")
    print(f"{NAME}: without a configuration the console names {expected}")
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    sys.exit(main())
