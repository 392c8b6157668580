#!/usr/bin/python3
"""Self-test of lapsurgie-g1-peer: two instances on loopback. A plays the G1
(robot domain) and the console (console domain) from a script; B runs with
--echo-arm-sdk, a trivial bridge that holds the first measured q + 0.2 rad
on rt/arm_sdk with the weight ramping 0 -> 1 and one sample in 50 with a
wrong CRC (and q 0.5 rad further, so applying it would show), and echoes
servo_cp back as measured_cp. A's samples and both reports are checked: the
CRC (recomputed here in Python over the C layout packed with explicit
padding), bad CRCs ignored, the weight ramp, the measured q following, the
console half (anchor, move_by, servo stop), lowstate bad CRC / loss,
mode_machine and the usage errors. The Python CRC is first checked against
the project's checked-in vectors (--crc-vectors).

usage: g1_peer_selftest.py --peer EXE --robot-domain R --console-domain C --work-dir DIR
                           [--crc-vectors tests/fixtures/g1/crc_vectors.json]
"""
import argparse
import json
import math
import os
import signal
import struct
import subprocess
import sys

OFFSET = 0.2       # B's --echo-offset
BAD_EXTRA = 0.5    # q added to B's bad-CRC samples (g1_echo.c)
BAD_EVERY = 50
UPPER = range(12, 29)
INITIAL_Q = [0.0] * 12 + [0.01, 0.02, 0.03] + [0.1 * k for k in range(1, 8)] + \
    [-0.1 * k for k in range(1, 8)] + [0.0] * 6
LEFT_P = [0.3, 0.2, 0.1]
RIGHT_P = [0.3, -0.2, 0.1]
SCRIPT = [
    {"initial_q": INITIAL_Q},
    {"t": 0.1, "arm": "right", "anchor": "measured"},  # nothing measured yet: an error
    {"t": 0.3, "arm": "left", "pose": {"p": LEFT_P, "q": [0, 0, 0, 1]}},
    {"t": 0.3, "arm": "right", "pose": {"p": RIGHT_P, "q": [0, 0, 0, 1]}},
    {"t": 1.0, "arm": "left", "anchor": "measured"},
    {"t": 1.0, "arm": "left", "move_by": {"p": [0.02, 0, 0], "rpy": [0, 0, 0.1]}, "duration": 0.8},
    {"t": 1.5, "arm": "right", "servo": "stop"},
    {"t": 2.0, "arm": "right", "servo": "start"},
    {"t": 2.2, "lowstate": "bad_crc"},
    {"t": 2.4, "lowstate": "good_crc"},
    {"t": 2.6, "lowstate": "stop"},
    {"t": 2.9, "lowstate": "start"},
    {"t": 3.4, "mode_machine": 4},
    {"t": 4.0, "end": True},
]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def crc32_core(words):
    """Unitree's bit loop (docs/g1.md), written again here."""
    c = 0xFFFFFFFF
    for w in words:
        for b in range(31, -1, -1):
            c = ((c << 1) ^ 0x04C11DB7) & 0xFFFFFFFF if c & 0x80000000 else (c << 1) & 0xFFFFFFFF
            if (w >> b) & 1:
                c ^= 0x04C11DB7
    return c


def lowcmd_crc(s, motor_reserve=(0,) * 35, reserve=(0, 0, 0, 0)):
    """LowCmd_ as the C struct: 2 bytes of padding after mode_machine, 3 after each mode.
    The samples do not carry the reserve words; B leaves them zero."""
    data = struct.pack("<BB2x", s["mode_pr"], s["mode_machine"])
    for i in range(35):
        data += struct.pack("<B3x5fI", s["mode"][i], s["q"][i], s["dq"][i], s["tau"][i],
                            s["kp"][i], s["kd"][i], motor_reserve[i])
    data += struct.pack("<4I", *reserve)
    assert len(data) == 1000
    return crc32_core(struct.unpack("<250I", data))


def check_own_crc(path):
    """This file's CRC against the checked-in vectors (tests/fixtures/g1)."""
    with open(path) as f:
        vectors = json.load(f)
    for v in vectors["crc32_core"]:
        check(crc32_core(v["words"]) == v["crc"], f"crc32_core vector {v['words'][:3]}")
    for v in vectors["low_cmd"]:
        m = v["msg"]
        flat = {k: [c[k] for c in m["motor_cmd"]] for k in ("mode", "q", "dq", "tau", "kp", "kd")}
        flat.update(mode_pr=m["mode_pr"], mode_machine=m["mode_machine"])
        got = lowcmd_crc(flat, [c["reserve"] for c in m["motor_cmd"]], m["reserve"])
        check(got == v["crc"], f"LowCmd_ vector {v['name']}: {got} != {v['crc']}")


def write_script(path, lines):
    with open(path, "w") as f:
        for line in lines:
            f.write(json.dumps(line) + "\n")


def check_usage(args):
    peer, work = args.peer, args.work_dir
    r = subprocess.run([peer, "--version"], capture_output=True, text=True, timeout=10)
    check(r.returncode == 0 and r.stdout.startswith("lapsurgie-g1-peer "), f"--version: {r.stdout!r}")
    doms = ["--robot-domain", str(args.robot_domain), "--console-domain", str(args.console_domain)]
    cases = [
        ([], "required"),
        (["--robot-domain", "3", "--console-domain", "3"], "must differ"),
        (doms + ["--rate", "0"], "--rate"),
        (doms + ["--bogus"], "unknown option"),
    ]
    bad_lines = {
        "unknown_key": ([{"t": 0.0, "arm": "left", "pose": {"p": [0, 0, 0], "q": [0, 0, 0, 1]}},
                         {"t": 0.5, "lowstate": "stop"},
                         {"t": 1.0, "arm": "left", "servo": "stop", "speed": 2}],
                        ":3: unknown key \"speed\""),
        "unsorted": ([{"t": 1.0, "end": True}, {"t": 0.5, "lowstate": "stop"}], ":2: \"t\""),
        "bad_quaternion": ([{"t": 0.0, "arm": "left", "pose": {"p": [0, 0, 0], "q": [0, 0, 0, 2]}}],
                           ":1: \"pose\".q is not a unit quaternion"),
        "short_initial_q": ([{"initial_q": [0.0] * 34}], ":1: \"initial_q\" must be an array of 35"),
        "two_actions": ([{"t": 0.0, "lowstate": "stop", "end": True}], ":1:"),
    }
    for name, (lines, needle) in bad_lines.items():
        path = os.path.join(work, f"bad_{name}.jsonl")
        write_script(path, lines)
        cases.append((doms + ["--script", path], path + needle))
    path = os.path.join(work, "bad_echo.jsonl")
    write_script(path, [{"t": 0.0, "arm": "left", "pose": {"p": [0, 0, 0], "q": [0, 0, 0, 1]}}])
    cases.append((doms + ["--echo-arm-sdk", "--script", path], path + ":1: only \"end\""))
    for argv, needle in cases:
        r = subprocess.run([peer, *argv], capture_output=True, text=True, timeout=10)
        check(r.returncode == 2 and needle in r.stderr,
              f"usage {argv}: exit {r.returncode}, expected 2 with {needle!r}: {r.stderr.strip()[:300]}")


def run_pair(args):
    work = args.work_dir
    script = os.path.join(work, "a_script.jsonl")
    write_script(script, SCRIPT)
    a_samples, a_report, b_report = (os.path.join(work, n) for n in
                                     ("a_samples.jsonl", "a_report.json", "b_report.json"))
    common = ["--robot-domain", str(args.robot_domain), "--console-domain", str(args.console_domain),
              "--loopback"]
    b = subprocess.Popen([args.peer, *common, "--echo-arm-sdk", "--echo-offset", str(OFFSET),
                          "--echo-ramp", "1.0", "--echo-bad-every", str(BAD_EVERY),
                          "--duration", "30", "--report", b_report],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        a = subprocess.run([args.peer, *common, "--script", script, "--samples", a_samples,
                            "--report", a_report], capture_output=True, text=True, timeout=30)
    finally:
        b.send_signal(signal.SIGTERM)
        try:
            _, b_err = b.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            b.kill()
            _, b_err = b.communicate()
    check(a.returncode == 0, f"A exit {a.returncode}: {a.stderr}")
    check(b.returncode == 0, f"B (SIGTERM) exit {b.returncode}: {b_err}")
    with open(a_report) as f:
        ra = json.load(f)
    with open(b_report) as f:
        rb = json.load(f)
    with open(a_samples) as f:
        samples = [json.loads(line) for line in f]
    return ra, rb, samples


def check_reports(ra, rb, by_topic):
    check(ra["sizes"] == {"LowCmd_": 1004, "LowState_": 2092}, f"sizes {ra['sizes']}")
    check(ra["types"]["arm_sdk"] == "unitree_hg::msg::dds_::LowCmd_" and
          ra["types"]["lowstate"] == "unitree_hg::msg::dds_::LowState_", f"types {ra['types']}")
    for r, who in ((ra, "A"), (rb, "B")):
        for topic, e in r["endpoints"].items():
            check(e["max_matched"] >= 1 and e["type_name_ok"], f"{who} {topic}: {e}")
    n = ra["counts"]
    check(n["arm_sdk_received"] == len(by_topic["arm_sdk"]), "every arm_sdk sample recorded")
    check(n["arm_sdk_crc_ok"] + n["arm_sdk_crc_bad"] == n["arm_sdk_received"], "crc ok + bad")
    check(n["operating_state_received"] == len(by_topic["operating_state"]), "every operating_state recorded")
    check(ra["errors"] == [{"line": 2, "t": ra["errors"][0]["t"],
                            "error": "anchor: no measured_cp received for right yet"}]
          if ra["errors"] else False, f"errors {ra['errors']}")
    check(n["script_lines_executed"] == len(SCRIPT) - 1, "every script line executed")
    check(ra["last"]["tick"] == n["lowstate_published"], "tick counts the lowstate samples")
    # 0.2 s of bad CRC and 0.3 s of silence, at 500 Hz.
    check(90 <= n["lowstate_bad_crc_published"] <= 110, f"bad lowstate {n['lowstate_bad_crc_published']}")
    gap = n["cycles"] - n["lowstate_published"]
    check(140 <= gap <= 160, f"lowstate stopped for {gap} cycles")
    m = rb["counts"]
    check(m["lowstate_crc_bad"] >= 0.9 * n["lowstate_bad_crc_published"] and
          m["lowstate_crc_bad"] <= n["lowstate_bad_crc_published"],
          f"B saw {m['lowstate_crc_bad']} bad lowstate of {n['lowstate_bad_crc_published']}")
    check(m["lowstate_received"] >= 0.9 * n["lowstate_published"], "B received the lowstate")
    for arm in ("left", "right"):
        check(n["measured_cp_received"][arm] >= 0.8 * m["measured_cp_published"][arm] > 0,
              f"{arm} measured_cp {n['measured_cp_received'][arm]} of {m['measured_cp_published'][arm]}")


def check_arm_sdk(sdk, script_t):
    bad = [s for s in sdk if not s["crc_ok"]]
    good = [s for s in sdk if s["crc_ok"]]
    check(len(bad) >= 1 and abs(len(bad) - len(sdk) / BAD_EVERY) <= 3,
          f"{len(bad)} bad CRCs in {len(sdk)} samples (1 in {BAD_EVERY})")
    check(all(s["crc"] == s["crc_expected"] ^ 1 and not s["applied"] for s in bad),
          "each bad sample is B's crc ^ 1, ignored")
    check(all(s["crc"] == s["crc_expected"] and s["applied"] for s in good), "good samples applied")
    step = max(1, len(sdk) // 60)
    for s in sdk[::step] + bad[:3]:
        check(lowcmd_crc(s) == s["crc_expected"], f"Python CRC of the sample at t={s['t']:.3f}")
    weights = [s["weight"] for s in good]
    check(weights[0] < 0.5 and weights[-1] == 1.0, f"weight ramps 0 -> 1 ({weights[0]} .. {weights[-1]})")
    check(all(b >= a for a, b in zip(weights, weights[1:])), "weight never decreases")
    # The bad samples command q + 0.5: measured must never go past the good target.
    tol = 1e-5
    for s in sdk:
        for k, i in enumerate(UPPER):
            lo, hi = INITIAL_Q[i] - tol, INITIAL_Q[i] + OFFSET * max(0.0, min(1.0, s["weight"])) + tol
            if not s["crc_ok"]:
                hi = INITIAL_Q[i] + OFFSET + tol
            if not check(lo <= s["measured"][k] <= hi,
                         f"motor {i} at t={s['t']:.3f}: measured {s['measured'][k]} not in [{lo}, {hi}]"):
                return
    full = [s for s in good if s["weight"] == 1.0]
    settled = [s for s in full if s["t"] > full[0]["t"] + 0.3] if full else []
    check(len(settled) > 100, "samples after the weight reached 1")
    worst = max((abs(s["measured"][k] - INITIAL_Q[i] - OFFSET) for s in settled
                 for k, i in enumerate(UPPER)), default=1.0)
    check(worst < 1e-4, f"measured follows the commanded q (worst {worst:.2e} rad)")
    before = {s["mode_machine"] for s in sdk if s["t"] < script_t[13]}
    after = {s["mode_machine"] for s in sdk if s["t"] > script_t[13] + 0.1}
    check(before == {5} and after == {4}, f"mode_machine echoed: {before} then {after}")


def check_console(by_topic, script_t):
    cp = {arm: [s for s in by_topic["servo_cp"] if s["arm"] == arm] for arm in ("left", "right")}
    mcp = {arm: [s for s in by_topic["measured_cp"] if s["arm"] == arm] for arm in ("left", "right")}
    t_anchor = script_t[5]
    last_measured = [s for s in mcp["left"] if s["t"] < t_anchor][-1]
    first_after = [s for s in cp["left"] if s["t"] > t_anchor][0]
    check(first_after["p"] == last_measured["p"] and first_after["q"] == last_measured["q"],
          "anchor: target := the last measured_cp")
    end = [s for s in cp["left"] if s["t"] > script_t[6] + 0.9]
    z = math.sin(0.05)
    check(end and all(abs(a - b) < 1e-9 for a, b in zip(end[0]["p"], [0.32, 0.2, 0.1])) and
          abs(end[0]["q"][2] - z) < 1e-9 and abs(end[0]["q"][3] - math.cos(0.05)) < 1e-9,
          f"move_by reaches p + (0.02, 0, 0), yaw + 0.1: {end[0] if end else None}")
    xs = [s["p"][0] for s in cp["left"] if script_t[6] <= s["t"]]
    check(all(b >= a - 1e-12 for a, b in zip(xs, xs[1:])), "move_by is monotonic")
    t_stop, t_start = script_t[7], script_t[8]
    check(not [s for s in cp["right"] if t_stop < s["t"] < t_start], "servo stop: no right servo_cp")
    check([s for s in cp["right"] if s["t"] > t_start], "servo start: right servo_cp again")
    for arm in ("left", "right"):
        ts = [s["t"] for s in cp[arm]]
        gaps = [b - a for a, b in zip(ts, ts[1:])]
        check(sum(1 for g in gaps if g < 0.0099) <= 3, f"{arm} servo_cp samples decimated to 100 Hz")
        js = [s for s in by_topic["measured_js"] if s["arm"] == arm]
        check(js and all(b["t"] - a["t"] >= 0.0199 for a, b in zip(js, js[1:])),
              f"{arm} measured_js decimated to 50 Hz")
        check(js and js[0]["name"][0] == f"{arm}_shoulder_pitch_joint" and len(js[0]["position"]) == 7,
              f"{arm} measured_js names")
    check(by_topic["operating_state"] and
          all(s["state"] == "ENABLED" and s["is_homed"] for s in by_topic["operating_state"]),
          "operating_state ENABLED, homed")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peer", required=True)
    ap.add_argument("--robot-domain", type=int, default=205)
    ap.add_argument("--console-domain", type=int, default=206)
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--crc-vectors", help="tests/fixtures/g1/crc_vectors.json")
    args = ap.parse_args()
    os.makedirs(args.work_dir, exist_ok=True)
    if args.crc_vectors:
        check_own_crc(args.crc_vectors)
    check_usage(args)
    ra, rb, samples = run_pair(args)
    by_topic = {}
    for s in samples:
        by_topic.setdefault(s["topic"], []).append(s)
    for topic in ("arm_sdk", "servo_cp", "measured_cp", "measured_js", "operating_state", "script"):
        check(by_topic.get(topic), f"samples of {topic}")
    if failures:
        return 1
    script_t = {s["line_number"]: s["t"] for s in by_topic["script"]}
    check_reports(ra, rb, by_topic)
    check_arm_sdk(by_topic["arm_sdk"], script_t)
    check_console(by_topic, script_t)
    n = ra["counts"]
    print(f"A: {n['cycles']} cycles, arm_sdk {n['arm_sdk_received']} (crc ok {n['arm_sdk_crc_ok']}, "
          f"bad {n['arm_sdk_crc_bad']}), servo_cp {n['servo_cp_published']}, "
          f"measured_cp {n['measured_cp_received']}, samples {len(samples)}")
    print("OK" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
