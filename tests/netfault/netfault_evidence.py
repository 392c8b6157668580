"""What one scenario's run left behind, read and judged: the console's
recording (every cycle's telemetry, journal, measured_cp, decoded frames),
the console's and the simulator's reports. Rules from docs/teleop.md."""
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
import rosbag2_reader  # noqa: E402

ARMS = ("left", "right")
# docs/teleop.md "The last stage: the wrist step limit" (defaults, not in the
# shipped configuration): 1 m/s and 10 rad/s times the time since the last.
STEP_SPEED_M_S = 1.0
STEP_ANGULAR_RAD_S = 10.0
STEP_SLACK = 1e-9  # rounding of the stored doubles
# Fault-table rows that latch (docs/teleop.md "Fault table").
LATCHING = {"master_invalid_sample", "master_gripper_out_of_range", "master_jump", "robot_link_lost", "video_lost",
            "tracking_error", "internal_error", "master_second_writer"}
# Events after which an arm is no longer engaged (docs/teleop.md "Arm states").
DISENGAGING = LATCHING | {"disengaged", "master_stale", "operator_left", "robot_fault", "robot_disabled",
                          "robot_not_ready", "engage_refused"}
NO_JUMP_M = 0.001  # a first command after a hold this close to where the arm stood


def engaged_now(events, arm):
    """Whether the arm's last state-changing event is `engaged`."""
    state = False
    for event in events:
        if event["arm"] != arm:
            continue
        if event["name"] == "engaged":
            state = True
        elif event["name"] in DISENGAGING:
            state = False
    return state


def ns_of(stamp):
    return stamp["sec"] * 1_000_000_000 + stamp["nanosec"]


def angle_between(a, b):
    dot = abs(sum(a[k] * b[k] for k in "xyzw"))
    return 2.0 * math.acos(min(1.0, dot))


def read_bag(directory):
    bag = rosbag2_reader.open_bag(directory)
    wanted = {"/lapsurgie/console/telemetry", "/lapsurgie/console/journal", "/lapsurgie/console/video_frame",
              "/lapsurgie/left/measured_cp", "/lapsurgie/right/measured_cp"}
    topics = {name: [] for name in wanted}
    for topic, _type, timestamp_ns, message in bag.messages():
        if topic in wanted:
            topics[topic].append((timestamp_ns, message))
    return topics


def wall_to_loop(topics):
    """The report's event time (0 at the first cycle) = wall − offset. Each
    cycle's telemetry carries its loop time t (steady clock) and, as header
    stamp, the same instant on the system clock (docs/recording.md)."""
    cycles = [m for _t, m in topics["/lapsurgie/console/telemetry"]]
    if not cycles or cycles[0]["cycle"] != 0:
        raise RuntimeError("the recording does not start at cycle 0")
    origin = cycles[0]["t"]
    offsets = sorted(ns_of(m["header"]["stamp"]) * 1e-9 - m["t"] for m in cycles[::50])
    return offsets[len(offsets) // 2] + origin


def worst_steps(topics):
    """Per arm, over consecutive published commands: the largest step (m, rad)
    and the largest ratio of step to the limit for the time between them."""
    result = {}
    cycles = [m for _t, m in topics["/lapsurgie/console/telemetry"]]
    for index, arm in enumerate(ARMS):
        previous = None
        worst = {"step_m": 0.0, "step_rad": 0.0, "ratio": 0.0, "published": 0, "violations": []}
        for cycle in cycles:
            telemetry = cycle["arms"][index]
            if not telemetry["published"]:
                continue
            worst["published"] += 1
            pose = telemetry["command_wrist"]
            if previous is not None:
                dt = cycle["t"] - previous[0]
                p, q = pose["position"], previous[1]["position"]
                step = math.dist((p["x"], p["y"], p["z"]), (q["x"], q["y"], q["z"]))
                turn = angle_between(pose["orientation"], previous[1]["orientation"])
                ratio = max(step / (STEP_SPEED_M_S * dt), turn / (STEP_ANGULAR_RAD_S * dt)) if dt > 0 else math.inf
                worst["step_m"] = max(worst["step_m"], step)
                worst["step_rad"] = max(worst["step_rad"], turn)
                worst["ratio"] = max(worst["ratio"], ratio)
                if step > STEP_SPEED_M_S * dt + STEP_SLACK or turn > STEP_ANGULAR_RAD_S * dt + STEP_SLACK:
                    worst["violations"].append(f"t {cycle['t']:.3f} s: {step * 1000:.3f} mm, {turn:.4f} rad "
                                               f"in {dt * 1000:.1f} ms")
            previous = (cycle["t"], pose)
        result[arm] = worst
    return result


def acknowledge_problems(report):
    """A latched fault must be acknowledged before its arm engages again."""
    found = []
    for arm in ARMS:
        latched = None
        for event in report["events"]:
            if event["arm"] not in (arm, "both", ""):
                continue
            if event["name"] in LATCHING and latched is None:
                latched = event
            elif event["name"] == "fault_acknowledged" and event["arm"] == arm:
                latched = None
            elif event["name"] == "engaged" and event["arm"] == arm and latched is not None:
                found.append(f"{arm} engaged at {event['t']:.3f} s after {latched['name']} at "
                             f"{latched['t']:.3f} s without an acknowledge")
    return found


OLD_FRAME_S = 1.0  # reported: frames this old presented around the impairment (a figure, not a check)


def video_summary(topics, report, window):
    """The age of every decoded frame (decode − render, both on this
    machine's system clock): overall, and from 1 s before the impairment to
    3 s after it (the start of a run has its own transient: frames queued
    while the decoder starts); frames presented during a cut (after the
    first 0.3 s, what was in flight) and frames rendered before it but
    presented after it."""
    frames = [m for _t, m in topics["/lapsurgie/console/video_frame"]]
    start, end = (int(w * 1e9) for w in window)
    stamped = [(ns_of(m["header"]["stamp"]), m["stamp_capture_ns"]) for m in frames if m["stamp_valid"]]
    ages = [(shown - rendered) * 1e-9 for shown, rendered in stamped]
    near = [(shown - rendered) * 1e-9 for shown, rendered in stamped
            if start - 1_000_000_000 <= shown <= end + 3_000_000_000]
    video = report.get("video") or {}
    return {"frames": len(frames), "stamped": len(stamped),
            "max_age_s": round(max(ages), 3) if ages else None,
            "max_age_window_s": round(max(near), 3) if near else None,
            "older_than_1s_window": sum(1 for age in near if age > OLD_FRAME_S),
            "presented_in_partition": sum(1 for m in frames
                                          if start + 300_000_000 < ns_of(m["header"]["stamp"]) < end),
            "rendered_before_presented_after": sum(1 for shown, rendered in stamped
                                                   if rendered < start and shown > end),
            "dropped": video.get("dropped"), "received": video.get("received")}


def detection(report, topics, start_loop, end_loop, offset):
    """robot_link_lost per arm in [start, end + 1 s]: its loop time, the time
    since the impairment began and since the last measured_cp received."""
    found = {}
    for arm in ARMS:
        lost = [e for e in report["events"] if e["name"] == "robot_link_lost" and e["arm"] == arm
                and start_loop <= e["t"] <= end_loop + 1.0]
        if not lost:
            continue
        t = lost[0]["t"]
        received = [ts * 1e-9 - offset for ts, _m in topics[f"/lapsurgie/{arm}/measured_cp"]]
        before = [r for r in received if r <= t]
        said = re.search(r"no measured state for ([0-9.]+) ms", lost[0]["message"])
        found[arm] = {"t": t, "after_start_s": t - start_loop,
                      "after_last_sample_s": (t - before[-1]) if before else None,
                      "console_says_ms": float(said.group(1)) if said else None}
    return found


def resume_offsets(sim_report):
    return {arm: sim_report["arms"][arm]["max_resume_offset_m"] for arm in ARMS}


def hold_episodes(sim_report):
    return {arm: sim_report["arms"][arm]["hold_episodes"] for arm in ARMS}


def sim_lines(stderr_path):
    """(sim t, kind, arm, text) of the simulator's event lines."""
    out = []
    with open(stderr_path, errors="replace") as f:
        for line in f:
            if not line.startswith("lapsurgie-sim: ["):
                continue
            head, _, rest = line[len("lapsurgie-sim: ["):].partition(" s] ")
            kind, _, text = rest.partition(": ")
            arm = text.split()[0] if text.split() and text.split()[0] in ARMS else ""
            try:
                out.append((float(head), kind, arm, text.strip()))
            except ValueError:
                pass
    return out


def robot_holds(stderr_path, report, start, end):
    """The simulator's holds (command_timeout) and resumes on the console's
    clock: the simulator's first `following` is the console's first
    `engaged` (plus a link's latency, ~1 ms here)."""
    lines = sim_lines(stderr_path)
    found = {}
    for arm in ARMS:
        following = [t for t, kind, a, _ in lines if kind == "following" and a == arm]
        engaged = [e["t"] for e in report["events"] if e["name"] == "engaged" and e["arm"] == arm]
        if not following or not engaged:
            continue
        shift = following[0] - engaged[0]
        holds = [t - shift for t, kind, a, _ in lines if kind == "command_timeout" and a == arm]
        inside = [t for t in holds if start <= t <= end + 1.0]
        found[arm] = {"holds_in_window": len(inside),
                      "first_hold_after_start_s": (inside[0] - start) if inside else None}
    return found
