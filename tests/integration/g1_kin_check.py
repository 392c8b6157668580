#!/usr/bin/python3
"""Checks `lapsurgie-kin g1 fk|ik` against the independent NumPy G1 kinematics.

    /usr/bin/python3 tests/integration/g1_kin_check.py --kin PATH [--urdf FILE] [--seed N]

fk: a few hundred seeded q per arm (inside the URDF limits, random waist)
against bench/reference/g1_kinematics.py to 1e-9 (m; rad through the angle
of R_cpp^T R_ref).  ik: FK(q) targets solved from a nearby seed round-trip
to 0.1 mm / 0.05 deg with status ok, the answer inside the limits less the
0.05 rad margin; with "dt" no joint outruns min(URDF velocity, 6 rad/s)·dt.
Bad lines answer "invalid" with an error and processing goes on; "id" is
echoed; --urdf of a missing file exits 1.  Exit status 0 = all passed.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "bench", "reference"))
import g1_kinematics as ref  # noqa: E402

FK_TOL = 1e-9
IK_POS_TOL = 1e-4
IK_ROT_TOL = 0.05 * math.pi / 180
MARGIN = 0.05        # lapsurgie-kin's IK margin (IkOptions default)
MAX_SPEED = 6.0      # rad/s, likewise
DT = 0.002
STRETCHED_ELBOW = 1.45  # rad: the G1's elbow is straight (the arm singular) about here


def run(kin, args, lines):
    p = subprocess.run([kin] + args, input="".join(json.dumps(l) + "\n" for l in lines),
                       capture_output=True, text=True, timeout=120)
    outs = [json.loads(raw) for raw in p.stdout.splitlines()]
    return p.returncode, outs, p.stderr


class Checks:
    def __init__(self):
        self.failures, self.count = [], 0

    def check(self, ok, what):
        self.count += 1
        if not ok and len(self.failures) < 20:
            self.failures.append(what)
        return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--kin", required=True)
    ap.add_argument("--urdf", default=ref.SHIPPED_URDF)
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--count", type=int, default=300, help="q per arm and mode")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    print("seed %d" % args.seed)
    chk = Checks()
    arms = {side: ref.G1Arm(args.urdf, side) for side in ("left", "right")}

    # fk against the reference
    lines, expected = [], []
    for side, arm in arms.items():
        for i in range(args.count):
            q = rng.uniform(arm.lower, arm.upper)
            waist = rng.uniform(-0.4, 0.4, size=3) if i % 2 else np.zeros(3)
            line = {"id": len(lines), "arm": side, "q": list(q)}
            if i % 2:
                line["waist"] = list(waist)
            lines.append(line)
            expected.append(arm.fk(q, waist))
    rc, outs, err = run(args.kin, ["g1", "fk", "--urdf", args.urdf], lines)
    chk.check(rc == 0 and len(outs) == len(lines), "fk: exit %d, %d outputs: %s" % (rc, len(outs), err[-300:]))
    worst = 0.0
    for line, out, T in zip(lines, outs, expected):
        if not chk.check(out.get("status") == "ok" and out.get("id") == line["id"], "fk: %s" % json.dumps(out)):
            continue
        got = ref.pose_matrix(out["wrist"]["p"], out["wrist"]["q"])
        dp, dr = ref.pose_error(got, T)
        worst = max(worst, dp, dr)
        chk.check(dp <= FK_TOL and dr <= FK_TOL, "fk: %s -> %s (dp %.2e, angle %.2e)" % (line, out, dp, dr))
        chk.check(out.get("within_limits") is True, "fk: within_limits %s" % out)
    print("fk: %d poses, worst difference to the reference %.2e" % (len(lines), worst))

    # ik round trips from a nearby seed, with and without dt
    lines, truths = [], []
    for side, arm in arms.items():
        lower, upper = arm.lower + MARGIN, arm.upper - MARGIN
        for i in range(args.count):
            q = rng.uniform(lower, upper)
            while abs(q[3] - STRETCHED_ELBOW) < 0.1:  # away from the arm's stretch singularity
                q = rng.uniform(lower, upper)
            seed = np.clip(q + rng.normal(scale=0.002 if i % 2 else 0.03, size=7), lower, upper)
            p, quat = ref.matrix_pose(arm.fk(q))
            line = {"id": "ik%d" % len(lines), "arm": side, "target": {"p": p, "q": quat}, "seed": list(seed)}
            if i % 2:
                line["dt"] = DT
            lines.append(line)
            truths.append(arm.fk(q))
    rc, outs, err = run(args.kin, ["g1", "ik", "--time"], lines)
    chk.check(rc == 0 and len(outs) == len(lines), "ik: exit %d, %d outputs: %s" % (rc, len(outs), err[-300:]))
    worst_p = worst_r = 0.0
    for line, out, T in zip(lines, outs, truths):
        arm = arms[line["arm"]]
        if not chk.check(out.get("id") == line["id"] and "q" in out and "solve_ns" in out, "ik: %s" % out):
            continue
        q = np.array(out["q"])
        chk.check(bool(np.all(q >= arm.lower + MARGIN - 1e-12) and np.all(q <= arm.upper - MARGIN + 1e-12)),
                  "ik: outside the limits with margin: %s" % out)
        if "dt" in line:
            step = np.abs(q - np.array(line["seed"]))
            chk.check(bool(np.all(step <= np.minimum(arm.velocity, MAX_SPEED) * DT * (1 + 1e-9))),
                      "ik: faster than the speed limit: %s" % out)
            if out.get("speed_limited"):
                continue  # the target is reached over the next cycles
        dp, dr = ref.pose_error(arm.fk(q), T)
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
        chk.check(out.get("status") == "ok" and dp <= IK_POS_TOL and dr <= IK_ROT_TOL,
                  "ik: %s -> %s (dp %.2e, angle %.2e)" % (line, out, dp, dr))
        chk.check(abs(out["pos_err"] - dp) < 1e-9 and abs(out["rot_err"] - dr) < 1e-9,
                  "ik: reported residuals differ from the reference's: %s" % out)
    print("ik: %d targets, worst residual %.2e m / %.2e rad" % (len(lines), worst_p, worst_r))

    # invalid lines, then a good one: processing goes on
    bad = ['not json', '[1]', '{"id":1}', '{"id":2,"arm":"middle","q":[0,0,0,0,0,0,0]}',
           '{"id":3,"arm":"left","q":[0,0,0]}', '{"id":4,"arm":"left","q":[0,0,0,0,0,0,"x"]}',
           '{"id":5,"arm":"left","q":[0,0,0,0,0,0,0],"waist":[0]}']
    p = subprocess.run([args.kin, "g1", "fk"], input="\n".join(bad + ['{"id":6,"arm":"right","q":[0,0,0,0,0,0,0]}']) + "\n",
                       capture_output=True, text=True, timeout=60)
    outs = [json.loads(raw) for raw in p.stdout.splitlines()]
    chk.check(len(outs) == len(bad) + 1, "invalid fk lines: %d outputs" % len(outs))
    for out in outs[:-1]:
        chk.check(out.get("status") == "invalid" and out.get("error"), "invalid fk line: %s" % out)
    chk.check(outs and outs[-1].get("status") == "ok" and outs[-1].get("id") == 6, "fk after invalid lines: %s" % outs[-1:])
    bad_ik = ['{"arm":"left"}', '{"arm":"left","target":{"p":[0,0,0],"q":[0,0,0,0]}}',
              '{"arm":"left","target":{"p":[0.2,0.15,0.1],"q":[0,0,0,1]},"dt":0}',
              '{"arm":"left","target":{"p":[0.2,0.15,0.1],"q":[0,0,0,1]},"seed":[1,2]}']
    rc, outs, _ = run(args.kin, ["g1", "ik"], [json.loads(x) for x in bad_ik])
    chk.check(len(outs) == len(bad_ik) and all(o.get("status") == "invalid" and o.get("error") for o in outs),
              "invalid ik lines: %s" % outs)
    p = subprocess.run([args.kin, "g1", "fk", "--urdf", "/nonexistent/g1.urdf"], input="", capture_output=True,
                       text=True, timeout=60)
    chk.check(p.returncode == 1 and "/nonexistent/g1.urdf" in p.stderr, "missing --urdf: %d %s" % (p.returncode, p.stderr))

    print("%d checks, %d failed" % (chk.count, len(chk.failures)))
    for failure in chk.failures:
        print("FAIL", failure)
    return 1 if chk.failures else 0


if __name__ == "__main__":
    sys.exit(main())
