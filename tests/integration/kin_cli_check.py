#!/usr/bin/python3
"""Checks `lapsurgie-kin fk|ik` against the independent Python reference.

    /usr/bin/python3 tests/integration/kin_cli_check.py --kin PATH [--profile FILE] [--seed N]

One process per mode gets all lines at once.  Tolerances are kinematics.md's
1e-9 (metres, radians); rotations compare through the angle of R_cppᵀ R_ref,
so the quaternion sign does not matter.  Exit status 0 = all checks passed.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np
from scipy.spatial.transform import Rotation

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "bench", "reference"))
sys.path.insert(0, os.path.join(REPO, "bench"))
import lapsurgie_ref as ref  # noqa: E402

TOL = 1e-9
COST_SLACK = 1e-12
DEG = math.pi / 180.0
# Soft limits let the optimum overshoot theta_max: with w_a = 10 /rad and
# closed-form theta2 up to 60 deg the SciPy optimum reaches ~45.45 deg.
LIMIT_SLACK = 0.5 * DEG


class Checks:
    """Failure bookkeeping by class, in the order the classes were first seen."""

    def __init__(self):
        self.counts, self.fails = {}, {}

    def check(self, cls, ok, line, out, msg=""):
        self.counts[cls] = self.counts.get(cls, 0) + 1
        if not ok:
            self.fails.setdefault(cls, []).append((msg, line, out))
        return ok


def run_kin(kin, mode, profile, lines, chk):
    cmd = [kin, mode] + (["--profile", profile] if profile else [])
    p = subprocess.run(cmd, input="".join(l + "\n" for l in lines), capture_output=True,
                       text=True, timeout=120)
    outs = []
    for raw in p.stdout.splitlines():
        try:
            outs.append(json.loads(raw))
        except json.JSONDecodeError:
            outs.append({"_unparsable": raw})
    chk.check("%s: exit status 0" % mode, p.returncode == 0, " ".join(cmd),
              p.stderr[-300:], "exit status %d" % p.returncode)
    chk.check("%s: one output line per input line" % mode, len(outs) == len(lines), "",
              "", "%d inputs, %d outputs" % (len(lines), len(outs)))
    outs += [{}] * (len(lines) - len(outs))
    return outs[:len(lines)]


def out_pose(out, key):
    """Parse an output pose strictly (unit quaternion to 1e-9)."""
    return ref.Pose.from_json(out[key], unit_tol=TOL)


def pose_err(a, b):
    return max(float(np.linalg.norm(a.p - b.p)), ref.rotation_angle(a.R, b.R))


def random_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def config_handle(prof, rng, rcm, th_bands, l0_range=(0.1, 0.38)):
    """Handle pose with chosen |theta1|, |theta2| bands (degrees), any shaft."""
    s = random_unit(rng)
    S0 = ref.frame_with_x_axis(s) @ ref.rx(rng.uniform(-math.pi, math.pi))
    th = [rng.choice([-1, 1]) * rng.uniform(*b) * DEG for b in th_bands]
    return ref.handle_from_config(prof, rcm, s, S0, rng.uniform(-math.pi, math.pi),
                                  th[0], th[1], rng.uniform(*l0_range))


def generic_handle(rng, rcm, dist=(0.15, 0.35)):
    """Any position near the port and any orientation (angles unrestricted)."""
    R = Rotation.from_rotvec(random_unit(rng) * rng.uniform(0, math.pi)).as_matrix()
    return ref.Pose(rcm + rng.uniform(*dist) * random_unit(rng), R)


def dumps(obj):
    return json.dumps(obj)


# ----------------------------------------------------------------------- fk
def check_fk(args, prof, rng, chk):
    cases = []   # (line, expected status, reference FkResult or None, handle)
    while len(cases) < 520:
        rcm = rng.uniform(-0.2, 0.2, 3)
        if len(cases) % 2:
            h = config_handle(prof, rng, rcm, [(0, 60), (0, 80)])
        else:
            h = generic_handle(rng, rcm)
        fk = ref.forward(prof, h, rcm)
        if fk.status != "ok":
            continue
        if len(cases) % 3 == 0:  # give some as the robot wrist pose
            obj = {"rcm": list(rcm), "ee": ref.ee_from_handle(prof, h).to_json()}
        else:
            obj = {"rcm": list(rcm), "handle": h.to_json()}
        cases.append((dumps(obj), "ok", fk, h))
    for _ in range(20):      # shaft too short: handle too far from the port
        rcm = rng.uniform(-0.2, 0.2, 3)
        h = generic_handle(rng, rcm, (0.5, 0.8))
        fk = ref.forward(prof, h, rcm)
        assert fk.status == "unreachable"
        cases.append((dumps({"rcm": list(rcm), "handle": h.to_json()}), "unreachable", None, h))
    rcm = [0.0, 0.0, 0.0]
    bad = [
        '{"rcm":[0,0,0],"handle":{"p":[0,0,0.3],"q":[0,0,0,0]}}',
        '{"rcm":[0,0,0],"handle":{"p":[0,0,0.3],"q":[0,0,0,2]}}',
        '{"rcm":[0,0,0],"handle":{"p":["NaN",0,0.3],"q":[0,0,0,1]}}',
        '{"rcm":[0,0,0],"handle":{"p":[NaN,0,0.3],"q":[0,0,0,1]}}',
        '{"rcm":[0,0,0]}',
        'this is not json',
    ]
    cases += [(b, "invalid", None, None) for b in bad]
    # handle z axis pointing straight at the port: |q| = 0 ("error if |q| ~ 0")
    R = ref.rx(math.pi)  # z axis -> -z, handle above the port
    deg = dumps({"rcm": rcm, "handle": ref.Pose(np.array([0, 0, 0.25]), R).to_json()})
    cases.append((deg, "invalid|unreachable", None, None))
    order = rng.permutation(len(cases))
    cases = [cases[i] for i in order]
    outs = run_kin(args.kin, "fk", args.profile, [c[0] for c in cases], chk)
    for (line, want, fk, h), out in zip(cases, outs):
        st = out.get("status")
        if not chk.check("fk: status %s" % want, st in want.split("|"), line, out,
                         "status %r" % st):
            continue
        if want != "ok":
            if want.startswith("invalid") and st == "invalid":
                chk.check("fk: invalid has an error text", bool(out.get("error")), line, out)
            continue
        try:
            e = max(pose_err(out_pose(out, "tip"), fk.tip),
                    pose_err(out_pose(out, "handle"), h),
                    pose_err(out_pose(out, "ee"), ref.ee_from_handle(prof, h)))
            e_ang = max(abs(out["theta1"] - fk.theta1), abs(out["theta2"] - fk.theta2),
                        abs(out["insertion"] - fk.insertion))
            msg = "pose err %.3g, angle/insertion err %.3g (ref theta1 %.12g theta2 %.12g " \
                  "insertion %.12g)" % (e, e_ang, fk.theta1, fk.theta2, fk.insertion)
            chk.check("fk: tip/ee/handle, theta1, theta2, insertion to 1e-9",
                      e <= TOL and e_ang <= TOL, line, out, msg)
            if "within_limits" in out:
                chk.check("fk: within_limits", out["within_limits"] == fk.within_limits, line,
                          out, "ref %s" % fk.within_limits)
        except (KeyError, ValueError, TypeError) as ex:
            chk.check("fk: tip/ee/handle, theta1, theta2, insertion to 1e-9", False, line, out,
                      "bad output: %s" % ex)


# ----------------------------------------------------------------------- ik
def ik_obj(rcm, tip, seed=None):
    obj = {"rcm": [float(x) for x in rcm], "tip": tip.to_json()}
    if seed is not None:
        obj["seed"] = seed.to_json()
    return obj


def check_ik(args, prof, rng, chk):
    cases = []   # (line, kind, data)
    prev_handle = None
    while sum(c[1] == "ok" for c in cases) < 520:
        rcm = rng.uniform(-0.2, 0.2, 3)
        h = config_handle(prof, rng, rcm, [(0, 40), (0, 40)])
        tip = ref.forward(prof, h, rcm).tip
        cf = ref.inverse_closed_form(prof, tip, rcm)
        assert cf.status == "ok" and pose_err(cf.handle, h) < 1e-12
        r = rng.uniform()
        seed = None   # in the limits the answer is the closed form, whatever the seed
        if r < 0.3:
            seed = ref.Pose(h.p + rng.normal(scale=1e-3, size=3),
                            h.R @ ref.so3_exp(rng.normal(scale=1 * DEG, size=3)))
        elif r < 0.4 and prev_handle is not None:
            seed = prev_handle
        prev_handle = h
        cases.append((dumps(ik_obj(rcm, tip, seed)), "ok", (rcm, tip, cf)))
    while sum(c[1] == "limited" for c in cases) < 100:
        rcm = rng.uniform(-0.2, 0.2, 3)
        h = config_handle(prof, rng, rcm, [(0, 40), (46, 60)], (0.15, 0.35))
        tip = ref.forward(prof, h, rcm).tip
        clipped = ref.inverse_closed_form(prof, tip, rcm, clip=True)
        assert clipped.status == "limited"
        best = None
        if args.check_optimum:   # the paper's solver from the same feasible start
            from scipy_baseline import ScipySolver
            best = ScipySolver(prof).solve(tip, rcm, clipped.handle)[1]
        cases.append((dumps(ik_obj(rcm, tip)), "limited",
                       (rcm, tip, (ref.cost(prof, clipped.handle, rcm, tip), best))))
    for ins in (prof.l1, prof.l1 + 0.05, 0.6, prof.l1 - 0.5 * prof.l12):
        # |x_tt - x_rcm| >= l1, or l0 = l1 - insertion < l12 (so l0 cos(theta1) <= l12)
        rcm = rng.uniform(-0.2, 0.2, 3)
        tip = ref.Pose(rcm + ins * random_unit(rng), ref.so3_exp(random_unit(rng)))
        cases.append((dumps(ik_obj(rcm, tip)), "unreachable", None))
    ok_tip = json.loads(cases[0][0])["tip"]
    bad = [
        '{"rcm":[0,0,0],"tip":{"p":["NaN",0,-0.1],"q":[0,0,0,1]}}',
        '{"rcm":[0,0,0],"tip":{"p":[NaN,0,-0.1],"q":[0,0,0,1]}}',
        '{"rcm":[0,"NaN",0],"tip":%s}' % dumps(ok_tip),
        '{"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,0]}}',
        '{"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,2]}}',
        '{"rcm":[0,0,0]}',
        'not json {',
        '{"rcm":[0.01,0.02,0.03],"tip":{"p":[0.01,0.02,0.03],"q":[0,0,0,1]}}',  # tip at port
    ]
    cases += [(b, "invalid", None) for b in bad]
    order = rng.permutation(len(cases))
    cases = [cases[i] for i in order]
    outs = run_kin(args.kin, "ik", args.profile, [c[0] for c in cases], chk)
    for (line, kind, data), out in zip(cases, outs):
        st = out.get("status")
        if not chk.check("ik: %s targets -> status %s" % (kind, kind), st == kind, line, out,
                         "status %r" % st):
            continue
        if kind == "invalid":
            chk.check("ik: invalid has an error text", bool(out.get("error")), line, out)
        elif kind in ("ok", "limited"):
            try:
                check_ik_answer(prof, chk, line, out, kind, data)
            except (KeyError, ValueError, TypeError) as ex:
                chk.check("ik: %s output well-formed" % kind, False, line, out, str(ex))


def check_ik_answer(prof, chk, line, out, kind, data):
    rcm, tip, extra = data
    h = out_pose(out, "handle")
    ee = out_pose(out, "ee")
    fk = ref.forward(prof, h, rcm)
    chk.check("ik: %s ee = handle · Trans(t_offset)" % kind,
              pose_err(ee, ref.ee_from_handle(prof, h)) <= TOL, line, out)
    # what the tool reports must be the forward map of what it returns
    rep = max(abs(out["theta1"] - fk.theta1), abs(out["theta2"] - fk.theta2),
              abs(out["insertion"] - fk.insertion),
              abs(out["pos_err"] - float(np.linalg.norm(fk.tip.p - tip.p))),
              abs(out["rot_err"] - ref.rotation_angle(fk.tip.R, tip.R)))
    chk.check("ik: %s theta1/theta2/insertion/pos_err/rot_err = F(handle)" % kind,
              fk.status == "ok" and rep <= TOL, line, out,
              "F(handle) status %s, largest difference %.3g" % (fk.status, rep))
    chk.check("ik: %s iterations is a count >= 0" % kind,
              isinstance(out["iterations"], int) and out["iterations"] >= 0, line, out)
    if "limit_active" in out:
        chk.check("ik: limit_active", out["limit_active"] is (kind == "limited"), line, out)
    if kind == "ok":
        cf = extra
        e = max(pose_err(h, cf.handle), pose_err(ee, ref.ee_from_handle(prof, cf.handle)))
        chk.check("ik: ok handle/ee = reference closed form to 1e-9", e <= TOL, line, out,
                  "err %.3g; ref handle %s" % (e, dumps(cf.handle.to_json())))
        e2 = pose_err(fk.tip, tip)
        chk.check("ik: ok F(handle) reproduces the target to 1e-9", e2 <= TOL, line, out,
                  "err %.3g" % e2)
    else:
        big = max(abs(fk.theta1), abs(fk.theta2))
        chk.check("ik: limited |theta| <= theta_max + 0.5 deg", big <= prof.theta_max + LIMIT_SLACK,
                  line, out, "max |theta| %.4f deg" % (big / DEG))
        c = ref.cost(prof, h, rcm, tip)
        clipped_cost, scipy_cost = extra
        chk.check("ik: limited cost <= clipped closed-form cost + 1e-12",
                  c <= clipped_cost + COST_SLACK, line, out,
                  "cost %.6e vs clipped %.6e" % (c, clipped_cost))
        if scipy_cost is not None:   # argmin: no worse than SciPy (default tolerances)
            chk.check("ik: limited cost <= SciPy-from-clipped cost (1+1e-6) + 1e-12",
                      c <= scipy_cost * (1 + 1e-6) + COST_SLACK, line, out,
                      "cost %.6e vs SciPy %.6e" % (c, scipy_cost))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--kin", default=os.path.join(REPO, "build/dev/app/lapsurgie-kin"))
    ap.add_argument("--profile", default=None)
    ap.add_argument("--seed", type=int, default=7310)
    ap.add_argument("--check-optimum", action="store_true",
                    help="also require limited answers to be no worse than SciPy's "
                         "least_squares from the clipped closed form (~1 s more)")
    args = ap.parse_args()
    if not (os.path.isfile(args.kin) and os.access(args.kin, os.X_OK)):
        print("FAIL: lapsurgie-kin not found or not executable: %s" % args.kin)
        return 2
    prof = ref.load_profile(args.profile)
    print("kin_cli_check: seed %d, profile %s, kin %s"
          % (args.seed, args.profile or "(tool default; reference defaults)", args.kin))
    chk = Checks()
    rng = np.random.default_rng(args.seed)
    try:
        check_fk(args, prof, rng, chk)
        check_ik(args, prof, rng, chk)
    except subprocess.TimeoutExpired as e:
        print("FAIL: lapsurgie-kin timed out: %s" % e)
        return 1
    for cls, n in chk.counts.items():
        nf = len(chk.fails.get(cls, []))
        print("  %-62s %s" % (cls, "ok (%d)" % n if not nf else "FAILED %d of %d" % (nf, n)))
    if chk.fails:
        cls, ex = next(iter(chk.fails.items()))
        print("\nFAIL: %s -- %d case(s); first %d:" % (cls, len(ex), min(5, len(ex))))
        for msg, line, out in ex[:5]:
            print("  %s\n    in:  %s\n    out: %s" % (msg, line[:400], dumps(out)[:400]))
        print("(re-run with --seed %d to reproduce)" % args.seed)
        return 1
    print("kin_cli_check: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
