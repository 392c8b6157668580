#!/usr/bin/python3
"""Wire compatibility of lapsurgie-cyclone-peer (Cyclone DDS 0.10, idlc types
under ROS 2 names) with the console's Fast DDS 2.9 types (fastddsgen
-typeros2), both directions, on loopback: every scenario of the peer runs
against lapsurgie-fastdds-counterpart and both reports are checked.

usage: cyclone_vs_fastdds.py --peer EXE --counterpart EXE --domain N --work-dir DIR
"""
import argparse
import json
import math
import os
import signal
import subprocess
import sys

POSE = "geometry_msgs::msg::dds_::PoseStamped_"
JOINT = "sensor_msgs::msg::dds_::JointState_"
JOY = "sensor_msgs::msg::dds_::Joy_"
STATE = "lapsurgie_msgs::msg::dds_::ConsoleState_"
MASTER_TOPICS = {
    "rt/MTML/measured_cp": POSE, "rt/MTMR/measured_cp": POSE,
    "rt/MTML/gripper/measured_js": JOINT, "rt/MTMR/gripper/measured_js": JOINT,
    "rt/console/clutch": JOY, "rt/console/operator_present": JOY, "rt/console/camera": JOY,
}
RATE = 500.0
# The peer's scripted masters (peer_scenario.c) and the counterpart's mapping.
MTML_P = [-0.03, 0.01, -0.02]
MTMR_P = [0.03, 0.01, -0.02]
MOVE_X = 0.040
SCALE = 0.2

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def near(a, b, tol):
    return a is not None and b is not None and abs(a - b) <= tol


def run_pair(args, name, peer_args, counterpart_args=()):
    """Starts the counterpart, runs the peer to its end, stops the counterpart."""
    out = os.path.join(args.work_dir, name)
    os.makedirs(out, exist_ok=True)
    peer_report = os.path.join(out, "peer.json")
    fd_report = os.path.join(out, "counterpart.json")
    for f in (peer_report, fd_report):
        if os.path.exists(f):
            os.remove(f)
    counterpart = subprocess.Popen(
        [args.counterpart, "--domain", str(args.domain), "--loopback", "--run-for", "120",
         "--report", fd_report, *counterpart_args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        peer = subprocess.run(
            [args.peer, "--domain", str(args.domain), "--loopback", "--report", peer_report,
             *peer_args], capture_output=True, text=True, timeout=90)
    finally:
        counterpart.send_signal(signal.SIGINT)
        try:
            fd_out, fd_err = counterpart.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            counterpart.kill()
            fd_out, fd_err = counterpart.communicate()
    check(counterpart.returncode == 0, f"{name}: counterpart exit {counterpart.returncode}: {fd_err}")
    check(peer.returncode == 0, f"{name}: peer exit {peer.returncode}: {peer.stderr}")
    with open(peer_report) as f:
        p = json.load(f)
    with open(fd_report) as f:
        c = json.load(f)
    return p, c, peer


def check_cyclone_to_fastdds(name, p, c):
    """Fast DDS received the peer's master samples, intact."""
    got = c["received"]
    for topic, type_name in MASTER_TOPICS.items():
        r = got.get(topic)
        if not check(r is not None, f"{name}: counterpart has no {topic}"):
            continue
        sent = p["sent"][topic]["samples"]
        check(r["writer_type_names"] == [type_name],
              f"{name}: {topic} writer type {r['writer_type_names']} != {type_name}")
        check(r["encapsulations"] == [1], f"{name}: {topic} encapsulations {r['encapsulations']} (want XCDR1 CDR_LE = 1)")
        check(sent > 0 and r["received"] >= 0.95 * sent, f"{name}: {topic} received {r['received']} of {sent}")
    for arm, base in (("MTML", MTML_P), ("MTMR", MTMR_P)):
        r = got[f"rt/{arm}/measured_cp"]
        check(r["frame_ids"] == [f"{arm}_base"], f"{name}: {arm} frame_ids {r['frame_ids']}")
        check(all(near(r["position_min"][i], base[i], 1e-9) for i in range(3)),
              f"{name}: {arm} position_min {r['position_min']}")
        top = [base[0] + (MOVE_X if arm == "MTMR" else 0.0), base[1], base[2]]
        check(all(near(r["position_max"][i], top[i], 1e-6) for i in range(3)),
              f"{name}: {arm} position_max {r['position_max']} != {top}")
        g = got[f"rt/{arm}/gripper/measured_js"]
        check(g["names"] == ["gripper"] and g["positions_seen"] == [0.3],
              f"{name}: {arm} gripper {g['names']} {g['positions_seen']}")
    check(got["rt/console/operator_present"]["buttons_changes"] == [1], f"{name}: operator_present changes")
    check(got["rt/console/clutch"]["buttons_changes"] == [0, 1, 0], f"{name}: clutch changes")
    check(got["rt/console/camera"]["buttons_changes"] == [0], f"{name}: camera changes")
    for topic in ("rt/console/clutch", "rt/console/operator_present", "rt/console/camera"):
        check(got[topic]["max_gap_s"] < 0.3, f"{name}: {topic} not at 10 Hz (gap {got[topic]['max_gap_s']})")

    mtml, mtmr = got["rt/MTML/measured_cp"], got["rt/MTMR/measured_cp"]
    bad_q = name == "bad_quaternion"
    check(mtml["non_unit_quaternions"] == (1 if bad_q else 0), f"{name}: MTML non-unit count {mtml['non_unit_quaternions']}")
    if bad_q:
        check(mtml["non_unit_quaternion_values"] == [[0, 0, 0, 2]],
              f"{name}: MTML raw quaternion {mtml['non_unit_quaternion_values']}")
    check(mtmr["non_unit_quaternions"] == 0, f"{name}: MTMR non-unit count")
    check(mtmr["non_finite"] == (1 if name == "nan" else 0), f"{name}: MTMR non-finite {mtmr['non_finite']}")
    check(mtml["non_finite"] == 0, f"{name}: MTML non-finite")
    if name == "stale":
        check(0.45 <= mtml["max_gap_s"] <= 0.9, f"{name}: MTML gap {mtml['max_gap_s']} (want 0.5 s)")
        missing = p["sent"]["rt/MTMR/measured_cp"]["samples"] - p["sent"]["rt/MTML/measured_cp"]["samples"]
        check(abs(missing - 0.5 * RATE) <= 2, f"{name}: MTML samples not sent {missing}")
    check(mtmr["max_gap_s"] < 0.3, f"{name}: MTMR gap {mtmr['max_gap_s']}")
    remote = c["remote_readers"]
    for arm in ("left", "right"):
        for leaf in ("servo_cp", "tool/setpoint_cp"):
            t = f"rt/lapsurgie/{arm}/{leaf}"
            check(remote.get(t) == [POSE], f"{name}: peer reader of {t} announced {remote.get(t)}")
    check(remote.get("rt/lapsurgie/console/state") == [STATE], f"{name}: peer state reader type")


def check_fastdds_to_cyclone(name, p, c):
    """The peer received Fast DDS's commands under ROS 2 names, with its own stamps."""
    check("Cyclone DDS 0.10.2" in p["peer"] and p["dds"]["version"] == "0.10.2", f"{name}: version {p['peer']}")
    check(p["match"]["console_matched"], f"{name}: the counterpart did not match")
    for topic, s in p["sent"].items():
        check(s["type_name_ok"] and s["reader_type_names"] == [MASTER_TOPICS[topic]],
              f"{name}: {topic} readers {s['reader_type_names']}")
    right = p["arms"]["right"]
    servo, setpoint = right["servo_cp"], right["tool_setpoint_cp"]
    published = c["published"]["servo_cp"]
    check(servo["type_name_ok"] and servo["writer_type_names"] == [POSE], f"{name}: servo_cp writer type {servo['writer_type_names']}")
    check(published > 0 and servo["received"] >= 0.95 * published, f"{name}: servo_cp {servo['received']} of {published}")
    check(servo["frame_ids"] == ["base"], f"{name}: servo_cp frame_ids {servo['frame_ids']}")
    check(servo["stamp_matched"] == servo["received"], f"{name}: stamps matched {servo['stamp_matched']} of {servo['received']}")
    bad = 1 if name == "nan" else 0
    check(servo["valid_pose"] == servo["received"] - bad, f"{name}: valid servo poses {servo['valid_pose']} of {servo['received']}")
    lat = servo["latency_s"]
    check(lat is not None and 0 <= lat["p50"] < 0.05 and lat["max"] < 1.0, f"{name}: latency {lat}")
    check(setpoint["type_name_ok"] and setpoint["frame_ids"] == ["base"], f"{name}: setpoint {setpoint['writer_type_names']}")
    check(near(setpoint["max_displacement_m"], SCALE * MOVE_X, 2e-4), f"{name}: setpoint displacement {setpoint['max_displacement_m']}")
    if setpoint["first_position"] and setpoint["last_position"]:
        dx = setpoint["last_position"][0] - setpoint["first_position"][0]
        check(near(dx, SCALE * MOVE_X, 2e-4), f"{name}: clutched return moved the target (dx {dx})")
    check(p["arms"]["left"]["servo_cp"]["received"] == 0, f"{name}: left servo_cp from nowhere")
    st = p["console_state"]
    check(st["type_name_ok"] and st["received"] > 0, f"{name}: console state {st['received']} {st['writer_type_names']}")
    check({"engaged", "clutched"} <= set(st["arm_states_seen"]), f"{name}: arm states {st['arm_states_seen']}")
    events = [e["event"] for e in p["scenario"]["events"]]
    want = {"drive": [], "stale": ["mtml_stopped", "mtml_resumed"],
            "bad_quaternion": ["mtml_bad_quaternion_sample"], "nan": ["mtmr_nan_sample"]}[name]
    for e in ["operator_present_pressed", "move_start", "clutch_pressed", "clutch_released", "scenario_end", *want]:
        check(e in events, f"{name}: event {e} missing from {events}")


def check_usage(args):
    r = subprocess.run([args.peer, "--version"], capture_output=True, text=True)
    check(r.returncode == 0 and "Cyclone DDS 0.10.2" in r.stdout, f"--version: {r.returncode} {r.stdout!r}")
    for bad in (["--rate", "5"], ["--scenario", "nope"], ["--domain", "x"], ["--bogus"], ["--prefix", "x/"]):
        r = subprocess.run([args.peer, *bad], capture_output=True, text=True)
        check(r.returncode == 2 and r.stdout == "", f"{bad}: exit {r.returncode} (want 2)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peer", required=True)
    ap.add_argument("--counterpart", required=True)
    ap.add_argument("--domain", type=int, default=201)
    ap.add_argument("--work-dir", required=True)
    args = ap.parse_args()
    os.makedirs(args.work_dir, exist_ok=True)

    check_usage(args)
    for name in ("drive", "stale", "bad_quaternion", "nan"):
        p, c, peer = run_pair(args, name, ["--scenario", name, "--rate", str(RATE), "--wait-match", "15"])
        check(peer.stdout == "" and peer.stderr == "", f"{name}: peer printed {peer.stdout!r} {peer.stderr!r}")
        check_cyclone_to_fastdds(name, p, c)
        check_fastdds_to_cyclone(name, p, c)
        s = p["arms"]["right"]["servo_cp"]
        print(f"{name}: Fast DDS got {c['received']['rt/MTMR/measured_cp']['received']} MTMR samples, "
              f"Cyclone got {s['received']} servo_cp ({s['stamp_matched']} own stamps), "
              f"latency p50 {s['latency_s']['p50'] * 1e3 if s['latency_s'] else math.nan:.3f} ms")

    # ROS 2 writers offer no deadline: a reader that requests one never matches them.
    p, c, _ = run_pair(args, "deadline_probe", ["--run-for", "0.5", "--wait-match", "3"],
                       ["--reader-deadline-ms", "20"])
    check(not p["match"]["console_matched"], "deadline_probe: a Deadline reader matched ROS 2 style writers")
    check(c["received"]["rt/MTMR/measured_cp"]["received"] == 0, "deadline_probe: samples through a deadline mismatch")
    print("deadline_probe: a reader with a 20 ms Deadline QoS does not match the dVRK-style writers (as DDS requires)")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
