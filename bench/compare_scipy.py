#!/usr/bin/python3
"""C++ `lapsurgie-kin ik` vs the paper's SciPy solver, same seeded targets.

    /usr/bin/python3 bench/compare_scipy.py [--kin PATH] [--seed N] [--count N]
                                            [--profile FILE] [--json OUT] [--check-optimum]

Two cases, each a set of short smooth trajectories of handle poses mapped
through the reference forward map to tip targets (port at the origin):
  in-limit: closed-form |theta1|, |theta2| <= 40 deg      -> C++ must say "ok"
  limited:  closed-form |theta2| in [46, 60] deg, |theta1| <= 40 deg
                                                           -> C++ must say "limited"
(The cos(b) > 0 branch of the closed form never gives |theta1| > 45 deg for
k = 2, so only theta2 can carry a closed-form value beyond the limit.)

Each solve is warm-started like a control loop: SciPy from its own solution
of the previous target, C++ with "seed" = its previous "handle" output.
Times: C++ `solve_ns` (inside the process), SciPy perf_counter around
least_squares.  Costs ½|r|² are computed for both with the Python residual.

--check-optimum: exit 1 if any C++ "limited" answer's cost is above SciPy's
on the same target by more than OPTIMUM_ABS + OPTIMUM_REL * SciPy's cost,
and print how many were checked, below, equal (within that) and above.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(HERE, "reference"))
sys.path.insert(0, HERE)
import lapsurgie_ref as ref  # noqa: E402
from scipy_baseline import ScipySolver  # noqa: E402
from kin_process import KinProcess  # noqa: E402

DEG = math.pi / 180.0
COST_SLACK = 1e-12
# --check-optimum tolerance on (C++ cost - SciPy cost).  Relative 1e-9:
# in the same minimum, the C++ cost can be above SciPy's only by how far the
# C++ solver stops short of that minimum, about 1e-10 of the cost (its stop:
# a cost change below 1e-10 of the start cost; SciPy's TRF stops at
# ftol = 1e-8, so it is the one that is usually above), and 1e-9 is ten times
# that; an answer in a worse basin, or an unconverged one, is off by orders
# of magnitude more.  Absolute 1e-12: for costs near zero, where a
# relative tolerance means nothing (in-limit answers: 1e-31 vs 1e-20); it is
# a residual of 1.4e-6 (1.4 um at w_t = 10/m, 1.4 urad), far below anything
# the instrument resolves.
OPTIMUM_ABS = 1e-12
OPTIMUM_REL = 1e-9

# Per-step increments of the configuration (one step = one 500 Hz-1 kHz
# cycle).  With the handle 0.17-0.30 m from the port they move the handle by
# roughly 0.3-0.6 mm and 0.3-0.6 deg per step (measured and printed): a fast
# surgical hand motion (~0.5 m/s at 1 kHz), i.e. a pessimistic warm start.
STEP = {"tilt": 0.08 * DEG, "l0": 0.15e-3, "psi": 0.25 * DEG, "th": 0.25 * DEG}

CASES = {
    # name: (|theta1| band, |theta2| band) in degrees, expected C++ status
    "in-limit": (((0.0, 40.0), (0.0, 40.0)), "ok"),
    "limited": (((0.0, 40.0), (46.0, 60.0)), "limited"),
}


def shaft_frame(a, b):
    """Smooth S0 for tilts a, b: x axis = Rx(a) Ry(b) (-e_z), into the body."""
    return ref.rx(a) @ ref.ry(b + math.pi / 2)


def make_trajectories(rng, prof, rcm, case, count, length):
    """Smooth random walks in (tilt a, tilt b, l0, psi, theta1, theta2)."""
    (b1, b2), _ = CASES[case]
    lo = np.array([-30 * DEG, -30 * DEG, 0.22, -math.pi, b1[0] * DEG, b2[0] * DEG])
    hi = np.array([30 * DEG, 30 * DEG, 0.35, math.pi, b1[1] * DEG, b2[1] * DEG])
    scale = np.array([STEP["tilt"], STEP["tilt"], STEP["l0"], STEP["psi"], STEP["th"], STEP["th"]])
    trajs, n = [], 0
    while n < count:
        m = min(length, count - n)
        c = rng.uniform(lo, hi)
        sign = rng.choice([-1.0, 1.0], size=2)   # theta bands are on |theta|
        v = rng.normal(size=6)
        v /= np.linalg.norm(v)
        traj = []
        for _ in range(m):
            th1, th2 = sign[0] * c[4], sign[1] * c[5]
            S0 = shaft_frame(c[0], c[1])
            h = ref.handle_from_config(prof, rcm, S0[:, 0], S0, c[3], th1, th2, c[2])
            fk = ref.forward(prof, h, rcm)
            assert fk.status == "ok"
            traj.append((h, fk.tip))
            v = v + 0.2 * rng.normal(size=6)     # slowly turning velocity: smooth path
            v /= np.linalg.norm(v)
            c = c + v * scale * math.sqrt(6.0)
            for i in range(6):                   # reflect at the band edges
                if i != 3 and (c[i] < lo[i] or c[i] > hi[i]):
                    c[i] = 2 * (lo[i] if c[i] < lo[i] else hi[i]) - c[i]
                    v[i] = -v[i]
        trajs.append(traj)
        n += m
    return trajs


def ik_line(rcm, tip, seed):
    obj = {"rcm": [float(x) for x in rcm], "tip": tip.to_json()}
    if seed is not None:
        obj["seed"] = seed
    return obj


def run_scipy(prof, solver, rcm, trajs, case, rng):
    out = []
    for traj in trajs:
        prev = None
        for _, tip in traj:
            if prev is None:
                cf = ref.inverse_closed_form(prof, tip, rcm, clip=True)
                start = cf.handle
                if case == "in-limit":   # slightly off the exact answer
                    start = ref.Pose(start.p + rng.normal(scale=0.3e-3, size=3),
                                     start.R @ ref.so3_exp(rng.normal(scale=0.3 * DEG, size=3)))
            else:
                start = prev
            h, c, nfev, dt = solver.solve(tip, rcm, start)
            out.append({"handle": h, "cost": c, "nfev": nfev, "t": dt})
            prev = h
    return out


def run_cpp(cmd, prof, rcm, trajs, batch_seeds):
    """Interactive (seed = previous C++ handle) or, with batch_seeds, one pipe."""
    flat = [tip for traj in trajs for _, tip in traj]
    firsts = set(np.cumsum([0] + [len(t) for t in trajs[:-1]]).tolist())
    if batch_seeds is not None:
        lines = [ik_line(rcm, tip, None if i in firsts else batch_seeds[i - 1].to_json())
                 for i, tip in enumerate(flat)]
        p = subprocess.run(cmd, input="".join(json.dumps(o) + "\n" for o in lines),
                           capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            raise RuntimeError("lapsurgie-kin exited with %d: %s" % (p.returncode, p.stderr[-500:]))
        answers = [json.loads(x) for x in p.stdout.splitlines()]
        if len(answers) != len(lines):
            raise RuntimeError("%d input lines, %d output lines" % (len(lines), len(answers)))
        return lines, answers
    kin = KinProcess(cmd)
    lines, answers, seed = [], [], None
    try:
        for i, tip in enumerate(flat):
            obj = ik_line(rcm, tip, None if i in firsts else seed)
            a = kin.ask(obj)
            lines.append(obj)
            answers.append(a)
            seed = a.get("handle")
    except BaseException:
        kin.proc.kill()   # our own child only
        raise
    kin.close()
    return lines, answers


def pctl(x, q):
    return float(np.percentile(np.asarray(x, dtype=float), q))


def evaluate(prof, rcm, trajs, expected, sp, lines, answers):
    tips = [tip for traj in trajs for _, tip in traj]
    bad, cpp_cost, cpp_t, iters = [], [], [], []
    optimum = {"checked": 0, "below": 0, "equal": 0, "above": 0, "worst_rel": None, "examples": []}
    for i, (tip, a) in enumerate(zip(tips, answers)):
        try:
            if a.get("status") != expected:
                raise ValueError("status %r (error %r)" % (a.get("status"), a.get("error")))
            h = ref.Pose.from_json(a["handle"])
            cpp_cost.append(ref.cost(prof, h, rcm, tip))
            if a["status"] == "limited":
                count_optimum(optimum, cpp_cost[-1], sp[i]["cost"], i, lines[i])
            cpp_t.append(float(a["solve_ns"]) * 1e-3)
            iters.append(float(a.get("iterations", float("nan"))))
        except (KeyError, ValueError, TypeError) as e:
            bad.append((i, str(e), lines[i], a))
    sp_cost = [r["cost"] for r in sp]
    sp_t = [r["t"] * 1e6 for r in sp]
    fig = {"N": len(tips), "bad": len(bad), "optimum": optimum,
           "scipy_median_us": pctl(sp_t, 50), "scipy_p99_us": pctl(sp_t, 99),
           "scipy_cost_median": pctl(sp_cost, 50), "scipy_cost_max": max(sp_cost),
           "scipy_nfev_median": pctl([r["nfev"] for r in sp], 50)}
    if not bad:
        fig.update({"cpp_median_us": pctl(cpp_t, 50), "cpp_p99_us": pctl(cpp_t, 99),
                    "cpp_cost_median": pctl(cpp_cost, 50), "cpp_cost_max": max(cpp_cost),
                    "cpp_iterations_median": pctl(iters, 50),
                    "frac_cpp_le_scipy": float(np.mean([c <= s + COST_SLACK
                                                        for c, s in zip(cpp_cost, sp_cost)]))})
        fig["ratio_scipy_over_cpp"] = fig["scipy_median_us"] / max(fig["cpp_median_us"], 1e-9)
        worst = int(np.argmax(np.array(cpp_cost) - np.array(sp_cost)))
        fig["worst_cost_excess"] = {"index": worst, "cpp": cpp_cost[worst],
                                    "scipy": sp_cost[worst], "input": lines[worst]}
    return fig, bad


def count_optimum(optimum, cpp, scipy, index, line):
    """Sorts one limited answer into below / equal / above SciPy's cost (see OPTIMUM_*)."""
    slack = OPTIMUM_ABS + OPTIMUM_REL * abs(scipy)
    optimum["checked"] += 1
    if cpp > scipy + slack:
        optimum["above"] += 1
        if len(optimum["examples"]) < 5:
            optimum["examples"].append({"index": index, "cpp": cpp, "scipy": scipy, "input": line})
    elif cpp < scipy - slack:
        optimum["below"] += 1
    else:
        optimum["equal"] += 1
    rel = (cpp - scipy) / max(abs(scipy), OPTIMUM_ABS)
    if optimum["worst_rel"] is None or rel > optimum["worst_rel"]:
        optimum["worst_rel"] = rel


def step_sizes(trajs):
    dp, da = [], []
    for traj in trajs:
        for (h0, _), (h1, _) in zip(traj, traj[1:]):
            dp.append(np.linalg.norm(h1.p - h0.p) * 1e3)
            da.append(ref.rotation_angle(h0.R, h1.R) / DEG)
    return (pctl(dp, 50), pctl(da, 50)) if dp else (0.0, 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--kin", default=os.path.join(REPO, "build/dev/app/lapsurgie-kin"))
    ap.add_argument("--profile", default=None, help="instrument profile JSON "
                    "(default: resources/instruments/artisential-fenestrated.json if present)")
    ap.add_argument("--seed", type=int, default=20240601)
    ap.add_argument("--count", type=int, default=2000, help="targets per case")
    ap.add_argument("--traj-len", type=int, default=25, help="targets per trajectory")
    ap.add_argument("--batch", action="store_true",
                    help="one pipe per case; C++ seed = previous SciPy solution")
    ap.add_argument("--json", dest="json_out", default=None)
    ap.add_argument("--check-optimum", action="store_true",
                    help="exit 1 if a C++ limited answer's cost is above SciPy's by more than "
                    "%g + %g x SciPy's cost" % (OPTIMUM_ABS, OPTIMUM_REL))
    args = ap.parse_args()

    if args.profile is None:
        shipped = os.path.join(REPO, "resources/instruments/artisential-fenestrated.json")
        args.profile = shipped if os.path.exists(shipped) else None
    prof = ref.load_profile(args.profile)
    if not (os.path.isfile(args.kin) and os.access(args.kin, os.X_OK)):
        print("error: lapsurgie-kin not found or not executable: %s" % args.kin, file=sys.stderr)
        return 2
    cmd = [args.kin, "ik", "--time"] + (["--profile", args.profile] if args.profile else [])
    print("seed %d, %d targets per case in trajectories of %d, profile %s, C++ seeding: %s"
          % (args.seed, args.count, args.traj_len, args.profile or "(built-in defaults)",
             "previous SciPy solution (--batch)" if args.batch else "previous C++ answer"))

    rcm = np.zeros(3)
    solver = ScipySolver(prof)
    results, failures = {}, []
    t_start = time.perf_counter()
    for ci, (case, (_, expected)) in enumerate(CASES.items()):
        rng = np.random.default_rng([args.seed, ci])
        trajs = make_trajectories(rng, prof, rcm, case, args.count, args.traj_len)
        for traj in trajs:   # the targets must really be of the case (reference closed form)
            for _, tip in traj:
                assert ref.inverse_closed_form(prof, tip, rcm).status == expected
        solver.solve(trajs[0][0][1], rcm, trajs[0][0][0])   # warm SciPy's import caches
        sp = run_scipy(prof, solver, rcm, trajs, case, rng)
        seeds = [r["handle"] for r in sp] if args.batch else None
        try:
            lines, answers = run_cpp(cmd, prof, rcm, trajs, seeds)
        except (RuntimeError, OSError, subprocess.TimeoutExpired, json.JSONDecodeError) as e:
            print("error: %s: %s" % (case, e), file=sys.stderr)
            return 1
        fig, bad = evaluate(prof, rcm, trajs, expected, sp, lines, answers)
        fig["handle_step_median_mm"], fig["handle_step_median_deg"] = step_sizes(trajs)
        results[case] = fig
        failures += [(case,) + b for b in bad]

    hdr = ("case", "N", "C++ med", "C++ p99", "SciPy med", "SciPy p99", "ratio",
           "C++ cost med/max", "SciPy cost med/max", "C++<=SciPy")
    print("\ntimes in microseconds; ratio = SciPy median / C++ median; cost = ½|r|²")
    print("%-9s %5s %8s %8s %9s %9s %7s  %-19s %-19s %s" % hdr)
    for case, f in results.items():
        if "cpp_median_us" in f:
            print("%-9s %5d %8.2f %8.2f %9.1f %9.1f %7.3g  %.2e/%.2e   %.2e/%.2e   %.3f"
                  % (case, f["N"], f["cpp_median_us"], f["cpp_p99_us"], f["scipy_median_us"],
                     f["scipy_p99_us"], f["ratio_scipy_over_cpp"], f["cpp_cost_median"],
                     f["cpp_cost_max"], f["scipy_cost_median"], f["scipy_cost_max"],
                     f["frac_cpp_le_scipy"]))
        else:
            print("%-9s %5d %8s %8s %9.1f %9.1f %7s  %-19s %.2e/%.2e   -"
                  % (case, f["N"], "-", "-", f["scipy_median_us"], f["scipy_p99_us"], "-", "-",
                     f["scipy_cost_median"], f["scipy_cost_max"]))
    for case, f in results.items():
        print("%s: handle step median %.2f mm / %.2f deg; SciPy nfev median %.0f; C++ "
              "iterations median %s" % (case, f["handle_step_median_mm"], f["handle_step_median_deg"],
                                        f["scipy_nfev_median"], f.get("cpp_iterations_median", "-")))
        if f.get("frac_cpp_le_scipy", 1.0) < 1.0:
            w = f["worst_cost_excess"]
            print("  largest C++ cost excess: target %d, C++ %.6e vs SciPy %.6e, input %s"
                  % (w["index"], w["cpp"], w["scipy"], json.dumps(w["input"])))
    print("total %.1f s" % (time.perf_counter() - t_start))
    above = 0
    if args.check_optimum:
        print("\noptimum check (C++ limited answers vs SciPy TRF, tolerance %g + %g x SciPy cost):"
              % (OPTIMUM_ABS, OPTIMUM_REL))
        for case, f in results.items():
            o = f["optimum"]
            if not o["checked"]:
                print("  %-9s no limited answers" % case)
                continue
            print("  %-9s checked %d: below SciPy %d, equal %d, above %d; largest (C++ - SciPy) / "
                  "SciPy %.3g" % (case, o["checked"], o["below"], o["equal"], o["above"],
                                  o["worst_rel"]))
            for e in o["examples"]:
                print("    above: target %d, C++ %.12e vs SciPy %.12e, input %s"
                      % (e["index"], e["cpp"], e["scipy"], json.dumps(e["input"])))
            above += o["above"]
    if args.json_out:
        with open(args.json_out, "w", encoding="utf-8") as f:
            json.dump({"seed": args.seed, "profile": args.profile, "batch": args.batch,
                       "cases": results}, f, indent=2)
    if failures:
        print("\nFAIL: %d C++ answers with an unexpected status or fields, e.g.:" % len(failures),
              file=sys.stderr)
        for case, i, msg, line, a in failures[:5]:
            print("  [%s #%d] %s\n    in:  %s\n    out: %s" % (case, i, msg, json.dumps(line),
                                                         json.dumps(a)), file=sys.stderr)
        return 1
    if above:
        print("\nFAIL: %d C++ limited answers above SciPy's cost beyond the tolerance" % above,
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
