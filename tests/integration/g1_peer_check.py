"""lapsurgie-g1-bridge between an independent G1 peer (lapsurgie-g1-peer:
Eclipse Cyclone DDS in C, its own CRC, playing the robot on one domain and
the console on another) with a mount and a base_T_pelvis of the test's own
given through the bridge's configuration. Every rt/arm_sdk sample the peer
received is checked against the contract (docs/g1.md), with the test's own
NumPy kinematics of the URDF (bench/reference/g1_kinematics.py):

- a valid CRC on every sample; a takeover that commands the measured q while
  the weight ramps up (no motion); joints inside the URDF limits; no step
  faster than the configured joint speed;
- while following, the commanded joints' forward kinematics reach the
  servo_cp targets within 2 mm / 1 deg;
- holds (weight 1, q unchanged) through a stale servo_cp, an rt/lowstate
  silence, bad CRCs and a target out of reach, with FAULT where a fault
  holds; resuming from where the arm is;
- the release at the end: weight 1 -> 0 over >= 2 s at the held q.
"""
import argparse
import json
import math
import os
import sys
import tempfile

import numpy as np
from scipy.spatial.transform import Rotation

from dds_processes import Harness, fail, wait_for_log
from g1_peer_script import INITIAL_Q, MOUNTS, BASE_T_PELVIS, SCRIPT, WINDOWS, pose_matrix, write_lines

NAME = "g1_peer"
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "bench", "reference"))
from g1_kinematics import G1Arm  # noqa: E402

ARM_MOTORS = {"left": range(15, 22), "right": range(22, 29)}
FLOAT_EPS = 2e-6  # rad: a q through float32 and back


def load_samples(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


class Checks:
    def __init__(self, samples, arms, config):
        self.arm_sdk = [s for s in samples if s["topic"] == "arm_sdk"]
        self.servo = {a: [s for s in samples if s["topic"] == "servo_cp" and s["arm"] == a] for a in arms}
        self.states = [s for s in samples if s["topic"] == "operating_state"]
        self.measured = {a: [s for s in samples if s["topic"] == "measured_cp" and s["arm"] == a] for a in arms}
        self.joints = {a: [s for s in samples if s["topic"] == "measured_js" and s["arm"] == a] for a in arms}
        self.arms = arms
        self.config = config
        self.problems = []
        self.figures = {}

    def problem(self, text):
        self.problems.append(text)

    def q(self, sample, arm):
        return np.array([sample["q"][m] for m in ARM_MOTORS[arm]])

    def in_window(self, begin, end):
        return [s for s in self.arm_sdk if begin <= s["t"] <= end]

    def crc_and_limits(self):
        if len(self.arm_sdk) < 2000:
            self.problem(f"only {len(self.arm_sdk)} rt/arm_sdk samples")
        bad = [s for s in self.arm_sdk if not s["crc_ok"]]
        if bad:
            self.problem(f"{len(bad)} rt/arm_sdk samples with a bad CRC (first at {bad[0]['t']:.3f} s)")
        worst = 0.0
        for s in self.arm_sdk:
            for arm in self.arms:
                q = self.q(s, arm)
                over = np.maximum(self.arms[arm].lower - q, q - self.arms[arm].upper).max()
                worst = max(worst, over)
        if worst > FLOAT_EPS:
            self.problem(f"a commanded joint {worst:.6f} rad outside its URDF limit")
        self.figures["arm_sdk_samples"] = len(self.arm_sdk)

    def no_jumps(self):
        limit = self.config["max_joint_speed_deg_s"] * math.pi / 180 / self.config["rate_hz"]
        worst = 0.0
        for a, b in zip(self.arm_sdk, self.arm_sdk[1:]):
            for arm in self.arms:
                worst = max(worst, np.abs(self.q(b, arm) - self.q(a, arm)).max())
        self.figures["max_joint_step_rad"] = worst
        if worst > limit + FLOAT_EPS:
            self.problem(f"a joint stepped {worst:.5f} rad in one command (limit {limit:.5f})")

    def takeover(self):
        first_full = next((s for s in self.arm_sdk if s["weight"] >= 1.0), None)
        ramp = [s for s in self.arm_sdk if s["weight"] < 1.0 and (first_full is None or s["t"] < first_full["t"])]
        if not ramp or ramp[0]["weight"] > 0.01:
            self.problem(RAMP_START)
            return
        weights = [s["weight"] for s in ramp]
        if any(b < a for a, b in zip(weights, weights[1:])):
            self.problem("the weight went down during the takeover")
        if first_full is None:
            self.problem("the weight never reached 1")
            return
        duration = first_full["t"] - ramp[0]["t"]
        self.figures["takeover_s"] = duration
        if duration < 1.9:
            self.problem(f"the takeover ramp took {duration:.2f} s (configured 2 s)")
        worst = 0.0
        for s in [s for s in self.arm_sdk if s["t"] <= first_full["t"]]:
            for m in range(12, 29):
                worst = max(worst, abs(s["q"][m] - INITIAL_Q[m]))
                worst = max(worst, abs(s["measured"][m - 12] - INITIAL_Q[m]))
        self.figures["takeover_motion_rad"] = worst
        if worst > FLOAT_EPS:
            self.problem(f"the takeover moved (or commanded) a joint {worst:.2e} rad from the measured q")

    def target_at(self, arm, t):
        records = [s for s in self.servo[arm] if s["t"] <= t]
        if not records:
            return None
        return pose_matrix(records[-1]["p"], records[-1]["q"])

    def wrist_ee(self, arm, q):
        return BASE_T_PELVIS @ self.arms[arm].fk(q) @ MOUNTS[arm]

    def following(self, begin, end):
        worst_p = worst_r = 0.0
        n = 0
        for s in self.in_window(begin, end):
            for arm in self.arms:
                target = self.target_at(arm, s["t"])
                reached = self.wrist_ee(arm, self.q(s, arm))
                dp = np.linalg.norm(reached[:3, 3] - target[:3, 3])
                dr = np.linalg.norm(Rotation.from_matrix(reached[:3, :3] @ target[:3, :3].T).as_rotvec())
                worst_p, worst_r, n = max(worst_p, dp), max(worst_r, dr), n + 1
        self.figures["following_max_mm"] = worst_p * 1e3
        self.figures["following_max_deg"] = math.degrees(worst_r)
        if n < 1000:
            self.problem(f"only {n} arm samples while following")
        if worst_p > 0.002 or worst_r > math.radians(1.0):
            self.problem(f"commanded joints reach the servo_cp targets only within {worst_p * 1e3:.2f} mm / "
                         f"{math.degrees(worst_r):.2f} deg (limit 2 mm / 1 deg)")

    def held(self, label, begin, end, arms, weight_one=True):
        samples = self.in_window(begin, end)
        if len(samples) < 0.8 * (end - begin) * self.config["rate_hz"]:
            self.problem(f"{label}: only {len(samples)} rt/arm_sdk samples while holding: holds keep sending")
            return
        for arm in arms:
            first = self.q(samples[0], arm)
            moved = max(np.abs(self.q(s, arm) - first).max() for s in samples)
            if moved > 0.0:
                self.problem(f"{label}: the {arm} arm's command moved {moved:.2e} rad while it should hold")
        if weight_one and any(s["weight"] != 1.0 for s in samples):
            self.problem(f"{label}: the weight left 1 during a hold")

    def state_seen(self, label, begin, end, wanted):
        seen = {s["state"] for s in self.states if begin <= s["t"] <= end}
        if wanted not in seen:
            self.problem(f"{label}: operating_state {wanted} not seen between {begin} and {end} s (saw {sorted(seen)})")

    def state_absent(self, label, begin, end, unwanted):
        if any(s["state"] == unwanted for s in self.states if begin <= s["t"] <= end):
            self.problem(f"{label}: operating_state {unwanted} between {begin} and {end} s")

    def no_measured(self, label, begin, end):
        for arm in self.arms:
            got = [s for s in self.measured[arm] if begin <= s["t"] <= end]
            if got:
                self.problem(f"{label}: {len(got)} measured_cp of the {arm} arm from a robot the bridge cannot see")

    def far_from_target(self, label, t, arm, at_least):
        s = min(self.arm_sdk, key=lambda s: abs(s["t"] - t))
        gap = np.linalg.norm(self.wrist_ee(arm, self.q(s, arm))[:3, 3] - self.target_at(arm, t)[:3, 3])
        self.figures[f"{label}_gap_mm"] = gap * 1e3
        if gap < at_least:
            self.problem(f"{label}: the {arm} arm is {gap * 1e3:.1f} mm from a target it cannot reach: it did not hold")

    def measured_js_names(self):
        for arm, joints in self.joints.items():
            if not joints:
                self.problem(f"no measured_js of the {arm} arm")
            elif joints[-1]["name"] != self.arms[arm].joint_names:
                self.problem(f"measured_js names {joints[-1]['name']}, not the URDF's {self.arms[arm].joint_names}")

    def release(self):
        tail = [s for s in self.arm_sdk if s["t"] > WINDOWS["release_after"]]
        falling = [s for s in tail if s["weight"] < 1.0]
        if not falling or falling[-1]["weight"] > 1e-6:
            self.problem("no release ramp down to weight 0 at the end")
            return
        duration = falling[-1]["t"] - falling[0]["t"]
        self.figures["release_s"] = duration
        if duration < 1.95:
            self.problem(f"the release took {duration:.2f} s: never under 2 s")
        weights = [s["weight"] for s in falling]
        if any(b > a for a, b in zip(weights, weights[1:])):
            self.problem("the weight went up during the release")
        self.held("release", falling[0]["t"], falling[-1]["t"], ["left", "right"], weight_one=False)


RAMP_START = "the first rt/arm_sdk samples do not start the weight near 0"
MAX_ATTEMPTS = 3


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bridge", required=True)
    parser.add_argument("--g1-peer", required=True)
    parser.add_argument("--urdf", required=True)
    parser.add_argument("--domain", type=int, required=True, help="console domain; the robot's is domain + 1")
    args = parser.parse_args()
    # The bridge takes over as soon as the peer's rt/lowstate arrives; the
    # peer's own rt/arm_sdk reader may match the bridge's writer a little
    # later (Fast DDS ↔ CycloneDDS discovery on loopback, seen once in CI),
    # and then its first samples are already part-way up the ramp. Only that
    # is repeated; any other problem fails at once.
    for attempt in range(1, MAX_ATTEMPTS + 1):
        problems = run_once(args, last=attempt == MAX_ATTEMPTS)
        if not problems:
            print(f"{NAME}: PASS")
            return
        print(f"{NAME}: attempt {attempt}: the peer matched the bridge after its takeover began: repeating the run")


def run_once(args, last):
    harness = Harness(NAME, args)
    work = harness.workdir
    config = {"rate_hz": 500, "max_joint_speed_deg_s": 240, "loopback_only": True,
              "base_T_pelvis": {"p": list(BASE_T_PELVIS[:3, 3]), "q": list(Rotation.from_matrix(BASE_T_PELVIS[:3, :3]).as_quat())},
              "mount": {arm: {"p": list(T[:3, 3]), "q": list(Rotation.from_matrix(T[:3, :3]).as_quat())}
                        for arm, T in MOUNTS.items()}}
    config_path = os.path.join(work, "bridge.json")
    with open(config_path, "w") as f:
        json.dump(config, f)
    script = os.path.join(work, "script.jsonl")
    write_lines(script, SCRIPT)
    samples_path = os.path.join(work, "samples.jsonl")
    robot_domain = args.domain + 1
    # The bridge first: the peer's time starts once the bridge listens.
    bridge = harness._start("bridge", [args.bridge, "--config", config_path, "--console-domain", str(args.domain),
                                       "--robot-domain", str(robot_domain), "--run-for", str(WINDOWS["bridge_run_for"])])
    if not wait_for_log(bridge, "waiting for rt/lowstate"):
        harness.dump_logs()
        fail(NAME, "the bridge did not start")
    peer = harness._start("peer", [args.g1_peer, "--robot-domain", str(robot_domain), "--console-domain",
                                   str(args.domain), "--script", script, "--samples", samples_path, "--loopback"])
    try:
        if bridge.wait(timeout=90) != 0:
            harness.dump_logs()
            fail(NAME, "the bridge failed")
        if peer.wait(timeout=60) != 0:
            harness.dump_logs()
            fail(NAME, "the peer failed")
    finally:
        harness.cleanup()
    report = bridge.read_report()
    peer_report = peer.read_report()
    if peer_report.get("errors"):
        fail(NAME, f"the peer could not run its script: {peer_report['errors']}")
    arms = {side: G1Arm(args.urdf, side) for side in ("left", "right")}
    c = Checks(load_samples(samples_path), arms, config)
    w = WINDOWS
    c.crc_and_limits()
    c.no_jumps()
    c.takeover()
    c.following(*w["follow"])
    c.held("stale servo_cp", *w["stale"], ["left"])
    c.state_absent("stale servo_cp", *w["stale"], "FAULT")
    c.held("rt/lowstate silence", *w["silence"], ["left", "right"])
    c.state_seen("rt/lowstate silence", *w["silence"], "FAULT")
    c.no_measured("rt/lowstate silence", w["silence"][0] + 0.05, w["silence"][1])
    c.held("bad CRC", *w["bad_crc"], ["left", "right"])
    c.state_seen("bad CRC", *w["bad_crc"], "FAULT")
    c.state_seen("out of reach", *w["reach_fault"], "FAULT")
    c.far_from_target("out of reach", w["reach_end"], "left", 0.02)
    c.following(*w["resume"])
    c.state_seen("resumed", *w["resume"], "ENABLED")
    c.measured_js_names()
    c.release()
    holds = report["arms"]["left"]["holds"]
    for cause in ("stale_command", "lowstate_stale", "lowstate_invalid"):
        if cause not in holds:
            c.problem(f"the bridge's report has no {cause} hold of the left arm: {holds}")
    if not ({"ik_limited", "ik_unreachable", "target_jump"} & set(holds)):
        c.problem(f"the bridge's report has no out-of-reach hold of the left arm: {holds}")
    if report["lowstate"]["crc_failures"] < 50:
        c.problem(f"the bridge counted {report['lowstate']['crc_failures']} CRC failures")
    print(f"{NAME}: " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in c.figures.items()))
    print(f"{NAME}: bridge holds (left) {holds}; latency servo_cp -> arm_sdk "
          f"{report['latency']['servo_cp_to_arm_sdk_ms']}")
    if c.problems == [RAMP_START] and not last:
        return c.problems
    if c.problems:
        harness.dump_logs()
        fail(NAME, "\n  ".join([""] + c.problems) + f"\n(samples: {samples_path})")
    return []


if __name__ == "__main__":
    main()
