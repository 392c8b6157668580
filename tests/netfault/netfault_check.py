#!/usr/bin/env python3
"""A bad network between the console and the robot (README.md here).

Each scenario builds the three namespaces (netfault_topology.py), starts
lapsurgie-sim in the robot's (measured state, endoscope video to the
console's address) and the headless console in the console's (a master
script that moves both arms and acknowledges at known times, a recording of
every cycle), engages, impairs the link for a while, clears it, lets the
script acknowledge, and judges what the run left (netfault_evidence.py).
Exit 77 (CTest SKIP) when not root or namespaces cannot be made."""
import argparse
import json
import math
import os
import random
import shutil
import signal
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import netfault_evidence as ev  # noqa: E402
import netfault_topology as nt  # noqa: E402

NAME = "netfault"
SKIP = 77
IMPAIR_AT = 5.0        # script time the impairment starts (both arms engaged by then)
FIRST_ACK_AFTER = 3.0  # s after the link is clean again: the operator's first acknowledge
VIDEO_PORT = 5700
MAX_CUT_DELAY = 2.0    # s the cut may wait for both arms to be engaged
STARTUP_ACKS = [2.0, 3.0, 4.0]  # recover from a picture that stalled while the machine was busy starting

# name: (impairment, seconds, summary)
SCENARIOS = {
    "loss5": ({"loss": 0.05}, 8.0, "5 % loss"),
    "delay20": ({"delay_ms": 20.0, "jitter_ms": 10.0}, 8.0, "20 ± 10 ms delay"),
    "reorder": ({"reorder": 0.25, "reorder_gap_ms": 10.0}, 8.0, "25 % reordered (held 10 ms)"),
    "partition2": ({"partition": True}, 2.0, "2 s partition"),
    "delay100": ({"delay_ms": 100.0}, 30.0, "30 s at 100 ms delay"),
}
# Acknowledges while the impairment lasts (s after it began): the onset of a
# 100 ms delay is a 100 ms gap (a link loss); the operator then resumes and
# works through the rest of the stretch at that delay.
ACK_DURING = {
    "delay100": [3.0, 5.0],
}


def write_script(path, duration, run_for, during=()):
    """Operator present; both masters circle slowly (master 20 mm radius at
    0.2 Hz: the tips ~5 mm/s); acknowledge at 2, 3 and 4 s (a start on a busy
    machine), during the impairment where asked, and 3, 5 and 7 s after it."""
    lines = [{"t": 0.0, "operator_present": True}]
    rest = {"left": (0.10, 0.0, 0.0), "right": (-0.10, 0.0, 0.0)}
    t = 0.0
    while t <= run_for + 1e-9:
        phase = 2.0 * math.pi * 0.2 * max(0.0, t - 1.0)
        for arm, (x, y, z) in rest.items():
            dx, dy = 0.02 * (math.cos(phase) - 1.0), 0.02 * math.sin(phase)
            line = {"t": round(t, 4), "arm": arm, "pose": {"p": [round(x + dx, 9), round(y + dy, 9), z],
                                                          "q": [0.0, 0.0, 0.0, 1.0]}}
            if t == 0.0:
                line["gripper"] = 0.0
            lines.append(line)
        t = round(t + 0.01, 6)
    clean = IMPAIR_AT + duration
    acks = STARTUP_ACKS + [IMPAIR_AT + d for d in during]
    acks += [clean + FIRST_ACK_AFTER, clean + FIRST_ACK_AFTER + 2.0, clean + FIRST_ACK_AFTER + 4.0]
    lines += [{"t": a, "acknowledge": True} for a in acks]
    lines.sort(key=lambda line: line["t"])
    with open(path, "w") as out:
        for line in lines:
            out.write(json.dumps(line, separators=(",", ":")) + "\n")
    return acks


def write_config(template, path, console_ip):
    """The shipped configuration with the endoscope received on the console
    namespace's own address (camera.json's size and rate)."""
    with open(template) as f:
        config = json.load(f)
    with open(os.path.join(HERE, "camera.json")) as f:
        camera = json.load(f)
    config["video"].update({"enabled": True, "source": "rtp_h264", "address": console_ip, "port": VIDEO_PORT,
                            "eye_width": camera["eye_size_px"][0], "eye_height": camera["eye_size_px"][1],
                            "fps": camera["fps"]})
    with open(path, "w") as f:
        json.dump(config, f, indent=1)


def log_events(log_path):
    """The console's event lines so far, as report-like events."""
    found = []
    with open(log_path, errors="replace") as f:
        for line in f:
            words = line.split()
            if len(words) > 4 and words[0] == "lapsurgie-console:" and words[2] == "s" and words[3] in ev.ARMS:
                found.append({"arm": words[3], "name": words[4].rstrip(":")})
    return found


def wait_loop_start(log_path, process, timeout):
    """Wall time of the console's first event line (arm_ready, in the loop's
    first cycles): the script's time 0, near enough. Not wall − the line's
    loop time: a recording console prints the monotonic clock (hours since
    boot), and a cut planned at "loop time 5 s" then came at once, before
    the video had streamed (seen in CI: no stall reported in the partition)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and process.poll() is None:
        with open(log_path, errors="replace") as f:
            for line in f:
                words = line.split()
                if len(words) > 2 and words[0] == "lapsurgie-console:" and words[2] == "s":
                    try:
                        float(words[1])
                        return time.time()
                    except ValueError:
                        pass
        time.sleep(0.01)
    return None


def measure_bridge(topology, workdir, label, count=100):
    """UDP echo console → robot, probes at 100 Hz: RTT and loss of the path
    (the bridge's own cost when no impairment is set; the impairment's
    effect when one is)."""
    server = topology.spawn(topology.robot_ns, f"echo-{label}", [sys.executable, os.path.join(HERE, "udp_echo.py"),
                                                                "serve", topology.robot_ip])
    time.sleep(0.3)
    out = topology.ns(topology.console_ns, [sys.executable, os.path.join(HERE, "udp_echo.py"), "probe",
                                            topology.robot_ip, str(count)]).stdout
    nt.kill_group(server)
    return json.loads(out)


def run_scenario(args, name, index, seed):
    impairment, duration, summary = SCENARIOS[name]
    workdir = tempfile.mkdtemp(prefix=f"lapsurgie-netfault-{name}-")
    domain = args.domain_base + index
    subnet = f"10.{80 + index}.{os.getpid() % 250}"
    topology = nt.Topology(subnet, args.bridge, seed, workdir, force_bridge=args.force_bridge)
    run_for = IMPAIR_AT + duration + FIRST_ACK_AFTER + 6.0
    script = os.path.join(workdir, "master.jsonl")
    acks = write_script(script, duration, run_for, ACK_DURING.get(name, ()))
    row = {"scenario": name, "impairment": summary, "problems": [], "workdir": workdir}
    try:
        topology.open()
        row["method"] = topology.method
        row["method_why"] = topology.why
        row["path_clean"] = measure_bridge(topology, workdir, "clean")
        sim = topology.spawn(topology.robot_ns, "sim", [
            args.sim, "--domain", str(domain), "--report", os.path.join(workdir, "sim.json"),
            "--video-port", str(VIDEO_PORT), "--video-host", topology.console_ip,
            "--camera", os.path.join(HERE, "camera.json")])
        bag = os.path.join(workdir, "bag")
        config = os.path.join(workdir, "console-config.json")
        write_config(args.config, config, topology.console_ip)
        console = topology.spawn(topology.console_ns, "console", [
            args.console, "--headless", "--domain", str(domain), "--master", "script:" + script,
            "--calibration-dir", args.calibration_dir, "--config", config, "--video", "config", "--run-for", str(run_for),
            "--report", os.path.join(workdir, "console.json"), "--record", bag,
            "--journal", os.path.join(workdir, "journal.jsonl")])
        loop_start = wait_loop_start(os.path.join(workdir, "console.stderr"), console, 30.0)
        if loop_start is None:
            raise RuntimeError("the console printed no event line (never saw the robot?)")
        time.sleep(max(0.0, loop_start + IMPAIR_AT - time.time()))
        # A loaded machine may have stalled the picture at the start (a
        # video_lost the script acknowledges at 2-4 s): cut only once both
        # arms are engaged, waiting at most MAX_CUT_DELAY.
        waited = time.monotonic()
        while not all(ev.engaged_now(log_events(os.path.join(workdir, "console.stderr")), arm) for arm in ev.ARMS):
            if time.monotonic() - waited > MAX_CUT_DELAY or console.poll() is not None:
                break
            time.sleep(0.01)
        start_wall = time.time()
        topology.impair(**impairment)
        if not impairment.get("partition"):
            row["path_impaired"] = measure_bridge(topology, workdir, "impaired", 50)
        time.sleep(max(0.0, start_wall + duration - time.time()))
        topology.impair()
        end_wall = time.time()
        row["bridge"] = topology.stats()
        code = console.wait(timeout=run_for + 60.0)
        if code != 0:
            raise RuntimeError(f"the console exited {code}")
        if nt.stop_group(sim, 20.0) != 0:
            raise RuntimeError("the simulator did not stop cleanly")
        judge(row, name, workdir, bag, start_wall, end_wall, acks)
    except Exception as error:  # a broken run is a failed scenario, with its logs
        row["problems"].append(f"run failed: {error}")
    finally:
        topology.close()
        left = topology.leftovers()
        if left:
            row["problems"].append(f"namespaces left behind: {left}")
    if row["problems"]:
        for label in ("console", "sim", "bridge"):
            path = os.path.join(workdir, f"{label}.stderr")
            if os.path.exists(path):
                with open(path, errors="replace") as f:
                    print(f"--- {name}: {label} stderr (last lines) ---\n" + "".join(f.readlines()[-25:]))
    elif not args.keep:
        shutil.rmtree(workdir, ignore_errors=True)
    return row


def judge(row, name, workdir, bag, start_wall, end_wall, acks):
    with open(os.path.join(workdir, "console.json")) as f:
        report = json.load(f)
    with open(os.path.join(workdir, "sim.json")) as f:
        sim_report = json.load(f)
    topics = ev.read_bag(bag)
    offset = ev.wall_to_loop(topics)
    start, end = start_wall - offset, end_wall - offset
    row["impaired_loop_s"] = [round(start, 3), round(end, 3)]
    problems = row["problems"]
    events = report["events"]
    before = [e for e in events if e["t"] < start]
    engaged_at_cut = {arm: ev.engaged_now(before, arm) for arm in ev.ARMS}
    if not all(engaged_at_cut.values()):
        row["retryable"] = True
        last = [(e["arm"], e["name"], round(e["t"], 3)) for e in before if e["name"] != "engage_waiting"][-4:]
        problems.append(f"not both arms engaged when the impairment began: {engaged_at_cut}; last events {last}")

    # No commanded step beyond the limit, on every command the loop published.
    steps = ev.worst_steps(topics)
    row["worst_step"] = {arm: {"mm": round(s["step_m"] * 1000, 3), "of_limit": round(s["ratio"], 3),
                               "published": s["published"]} for arm, s in steps.items()}
    for arm, s in steps.items():
        if s["violations"]:
            problems.append(f"{arm}: {len(s['violations'])} steps beyond the limit: {s['violations'][:3]}")
        if s["published"] == 0:
            problems.append(f"{arm}: no command published (the step check saw nothing)")

    # Latched faults need the operator's acknowledge before an arm engages.
    problems += ev.acknowledge_problems(report)
    faults = [e for e in events if e["name"] in ev.LATCHING and e["t"] >= start]
    row["console"] = {"faults": sorted({(e["name"], round(e["t"] - start, 3)) for e in faults
                                        if e["t"] <= end + FIRST_ACK_AFTER}, key=lambda x: x[1])[:6],
                      "events": sorted({e["name"] for e in events if start <= e["t"] <= end + FIRST_ACK_AFTER})}
    if faults:
        acknowledged = [e for e in events if e["name"] == "fault_acknowledged" and e["t"] > faults[0]["t"]]
        if not acknowledged:
            problems.append(f"{faults[0]['name']} latched and was never acknowledged")
        else:
            row["console"]["acknowledged_s"] = round(acknowledged[0]["t"] - start, 3)
            if acknowledged[0]["t"] < min(acks) - 0.1:
                problems.append(f"a fault was acknowledged at {acknowledged[0]['t']:.3f} s, before the script's "
                                f"first acknowledge at {min(acks)} s")
            again = [e for e in events if e["name"] == "engaged" and e["t"] >= acknowledged[0]["t"]]
            row["console"]["re_engaged_s"] = round(again[0]["t"] - start, 3) if again else None
            for arm in ev.ARMS:
                if not any(e["arm"] == arm for e in again):
                    problems.append(f"{arm} did not engage again after the acknowledge")
    row["detect"] = ev.detection(report, topics, start, end, offset)
    # The video source's events have a clock of their own: its first
    # "streaming" is the first decoded frame in the recording.
    video_events = (report.get("video") or {}).get("events", [])
    first = [e["t"] for e in video_events if e.get("kind") == "streaming"]
    decoded = topics["/lapsurgie/console/video_frame"]
    video_offset = (ev.ns_of(decoded[0][1]["header"]["stamp"]) * 1e-9 - first[0]) if first and decoded else None
    stalls = [] if video_offset is None else [
        e["t"] + video_offset - start_wall for e in video_events
        if e.get("kind") == "stalled" and 0.0 <= e["t"] + video_offset - start_wall <= end_wall - start_wall + 1.0]
    row["detect_video_stall_s"] = round(stalls[0], 3) if stalls else None
    row["video_stalls_in_window"] = len(stalls)

    # The robot: held on its own timeout, never sent away from where it held.
    holds = ev.robot_holds(os.path.join(workdir, "sim.stderr"), report, start, end)
    resumes = ev.resume_offsets(sim_report)
    latency = {a: sim_report["arms"][a]["servo_cp_latency_s"] for a in ev.ARMS}
    row["robot"] = {"holds": holds, "max_resume_offset_mm": {a: round(v * 1000, 3) for a, v in resumes.items()},
                    "servo_cp_latency_ms": {a: [round(latency[a].get(k, 0.0) * 1000, 1) for k in ("p50", "max")]
                                            for a in ev.ARMS},
                    "commands_received": {a: sim_report["arms"][a]["commands_received"] for a in ev.ARMS}}
    for arm, offset_m in resumes.items():
        if offset_m > ev.NO_JUMP_M:
            problems.append(f"{arm}: the robot was sent {offset_m * 1000:.2f} mm from where it held (a jump)")

    # The picture: stalls reported, no old frame presented as live.
    row["video"] = ev.video_summary(topics, report, (start_wall, end_wall))
    if row["video"]["frames"] == 0:
        problems.append("no video frame was decoded: the video path was not exercised")
    if name == "partition2":
        for arm in ev.ARMS:
            if arm not in row["detect"]:
                problems.append(f"{arm}: no robot_link_lost during the partition")
            elif row["detect"][arm]["t"] > end:
                problems.append(f"{arm}: robot_link_lost only after the partition ended")
            if not holds.get(arm, {}).get("holds_in_window"):
                problems.append(f"{arm}: the robot never held during the partition")
        if not stalls:
            problems.append(f"the video path reported no stall during the partition: {video_events}")
        if row["video"]["presented_in_partition"]:
            problems.append(f"{row['video']['presented_in_partition']} frames presented during the partition")
        if row["video"]["rendered_before_presented_after"]:
            problems.append(f"{row['video']['rendered_before_presented_after']} frames rendered before the "
                            "partition were presented after it")


def table(rows):
    out = ["| impairment | what the console did | what the robot did | worst step | time to detect |",
           "| --- | --- | --- | --- | --- |"]
    for row in rows:
        c = row.get("console", {})
        if c.get("faults"):
            names = sorted({n for n, _ in c["faults"]}, key=lambda n: min(t for m, t in c["faults"] if m == n))
            console = ("latched " + ", ".join(f"{n} (+{min(t for m, t in c['faults'] if m == n) * 1000:.0f} ms)"
                                              for n in names)
                       + f"; re-engaged only after the acknowledge (+{c.get('acknowledged_s', 0):.1f} s)")
        else:
            console = "stayed engaged, no fault"
        video = row.get("video", {})
        console += (f"; video stalls reported: {row.get('video_stalls_in_window', 0)}, oldest frame shown "
                    f"{(video.get('max_age_window_s') or 0) * 1000:.0f} ms")
        robot = row.get("robot", {})
        holds = robot.get("holds", {})
        held = [h for h in holds.values() if h["holds_in_window"]]
        if held:
            first = min(h["first_hold_after_start_s"] for h in held)
            robot_text = f"held (+{first * 1000:.0f} ms)"
        else:
            robot_text = "never held"
        lat = robot.get("servo_cp_latency_ms", {}).get("left", [0, 0])
        robot_text += (f"; resumed ≤ {max(robot.get('max_resume_offset_mm', {0: 0}).values()):.2f} mm from its pose; "
                       f"servo_cp latency p50 {lat[0]} ms, max {lat[1]} ms")
        steps = row.get("worst_step", {})
        worst = max(steps.values(), key=lambda s: s["of_limit"]) if steps else None
        step_text = f"{worst['mm']:.3f} mm ({worst['of_limit'] * 100:.0f} % of the limit)" if worst else "n/a"
        detect = row.get("detect", {})
        parts = []
        if detect:
            d = max(detect.values(), key=lambda d: d["after_start_s"])
            parts.append(f"link lost +{d['after_start_s'] * 1000:.0f} ms (the console: no measured state "
                         f"for {d['console_says_ms']} ms; {(d['after_last_sample_s'] or 0) * 1000:.0f} ms after "
                         f"the recording's last measured_cp)")
        if row.get("detect_video_stall_s") is not None:
            parts.append(f"video stall +{row['detect_video_stall_s'] * 1000:.0f} ms")
        detect_text = "; ".join(parts) if parts else "nothing to detect"
        verdict = "" if not row["problems"] else " **FAIL**"
        out.append(f"| {row['impairment']}{verdict} | {console} | {robot_text} | {step_text} | {detect_text} |")
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--bridge", required=True, help="netfault_bridge")
    parser.add_argument("--calibration-dir", required=True)
    parser.add_argument("--config", default=os.path.join(HERE, "..", "..", "resources", "config",
                                                         "console-default.json"), help="the configuration to start from")
    parser.add_argument("--domain-base", type=int, default=80, help="scenario i uses domain base + i (80-84)")
    parser.add_argument("--scenario", action="append", choices=sorted(SCENARIOS), help="default: all")
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--results", help="write the rows as JSON here")
    parser.add_argument("--force-bridge", action="store_true", help="the userspace bridge even with netem")
    parser.add_argument("--keep", action="store_true", help="keep every run's folder")
    args = parser.parse_args()
    why = nt.can_make_namespaces()
    if why:
        print(f"{NAME}: SKIP: {why}")
        sys.exit(SKIP)
    # A CTest timeout sends SIGTERM: unwind through every finally (cleanup).
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    stale = nt.remove_stale()
    if stale:
        print(f"{NAME}: removed namespaces a killed run left: {stale}")
    seed = args.seed if args.seed is not None else random.SystemRandom().randrange(1 << 31)
    print(f"{NAME}: seed {seed}")
    names = args.scenario or list(SCENARIOS)
    rows = []
    for name in names:
        index = list(SCENARIOS).index(name)
        began = time.monotonic()
        row = run_scenario(args, name, index, seed + index)
        if row["problems"] and row.get("retryable"):
            print(f"{NAME}: {name}: {row['problems'][0]}: the machine was too busy at the start; repeating once")
            row = run_scenario(args, name, index, seed + index + 100)
            row["repeated"] = True
        row["run_s"] = round(time.monotonic() - began, 1)
        rows.append(row)
        status = "FAIL: " + "; ".join(row["problems"]) if row["problems"] else "ok"
        print(f"{NAME}: {name} ({row['run_s']} s, {row.get('method')}): {status}")
        print(json.dumps({k: v for k, v in row.items() if k != "problems"}, indent=None))
    print(table(rows))
    if args.results:
        os.makedirs(os.path.dirname(os.path.abspath(args.results)), exist_ok=True)
        with open(args.results, "w") as f:
            json.dump(rows, f, indent=1)
    if any(row["problems"] for row in rows):
        print(f"{NAME}: FAIL")
        sys.exit(1)
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
