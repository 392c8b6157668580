#!/usr/bin/python3
"""C++ `lapsurgie-kin g1 ik` vs a SciPy solver of xr_teleoperate's cost, same targets.

    /usr/bin/python3 bench/compare_g1_ik.py [--kin PATH] [--seed N] [--count N]
                                            [--method SLSQP|L-BFGS-B] [--json OUT]

Per arm, seeded smooth trajectories at 500 Hz (every joint a sinusoid of
0.2-0.7 Hz and up to 15 % of its range, inside the URDF limits less 0.05 rad,
the elbow bent: -0.1-0.9 rad, short of its stretch at ~1.45), each target the reference forward kinematics of the
trajectory (bench/reference/g1_kinematics.py, NumPy, independent of core/).

  SciPy:  scipy.optimize.minimize(method, bounds = URDF limits, exact
          gradient) of 50|dp|^2 + |drot|^2 + 0.02|q|^2 + 0.1|q - q_last|^2
          (xr_teleoperate, teleop/robot_control/robot_arm_ik.py; per arm
          here), warm-started from its previous solution, q_last = that
          solution; timed with perf_counter around minimize.
  C++:    `lapsurgie-kin g1 ik --time`, one line at a time, seed = its
          previous answer, dt = 2 ms (speed limits on); time = "solve_ns"
          (the solve alone, in a process that waits on a pipe between
          lines: colder caches than a control loop's, see bench_g1_ik).

Printed per arm: median and p99 solve time of both and the ratio of medians
(SciPy / C++); the residuals |dp| and angle(R^T R*) of both, computed here
with the reference FK from the returned q (median, p99, max), and the
fraction of targets where the C++ residual is <= SciPy's. Exit status 1 if
a C++ answer is not "ok" or its p99 residuals are worse than SciPy's, 2 if
the tool is missing.
"""
import argparse
import json
import math
import os
import queue
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import minimize

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(HERE, "reference"))
import g1_kinematics as ref  # noqa: E402
from kin_process import KinProcess  # noqa: E402

CYCLE = 0.002
MARGIN = 0.05


def make_trajectory(rng, arm, length):
    lower, upper = arm.lower + MARGIN, arm.upper - MARGIN
    span = upper - lower
    amplitude = 0.15 * span * rng.uniform(size=7)
    centre = lower + amplitude + (span - 2 * amplitude) * (0.25 + 0.5 * rng.uniform(size=7))
    phase = 2 * math.pi * rng.uniform(size=7)
    centre[3], amplitude[3] = 0.4, 0.5
    omega = 2 * math.pi * (0.2 + 0.5 * rng.uniform())
    qs = [centre + amplitude * np.sin(omega * k * CYCLE + phase) for k in range(length + 1)]
    return qs[0], [arm.fk(q) for q in qs[1:]]


def scipy_solve(arm, method, target, q_last):
    bounds = list(zip(arm.lower, arm.upper))
    options = {"maxiter": 50, "ftol": 1e-10} if method == "SLSQP" else {"maxiter": 50}
    start = time.perf_counter()
    out = minimize(lambda q: ref.xr_cost(arm, q, target, q_last), q_last, jac=True, method=method,
                   bounds=bounds, options=options)
    elapsed = time.perf_counter() - start
    return np.clip(out.x, arm.lower, arm.upper), elapsed, out.nit


def pctl(values, q):
    return float(np.percentile(np.asarray(values, dtype=float), q))


def run_arm(side, args, kin_cmd):
    arm = ref.G1Arm(ref.SHIPPED_URDF, side)
    rng = np.random.default_rng([args.seed, 0 if side == "left" else 1])
    trajectories, n = [], 0
    while n < args.count:
        length = min(args.traj_len, args.count - n)
        trajectories.append(make_trajectory(rng, arm, length))
        n += length
    scipy_solve(arm, args.method, trajectories[0][1][0], trajectories[0][0])  # warm SciPy's caches
    sp_t, sp_res, sp_nit, cpp_t, cpp_res, cpp_it, bad = [], [], [], [], [], [], []
    for q0, targets in trajectories:
        q_sp = q0.copy()
        for target in targets:
            q_sp, elapsed, nit = scipy_solve(arm, args.method, target, q_sp)
            sp_t.append(elapsed * 1e6)
            sp_nit.append(nit)
            sp_res.append(ref.pose_error(arm.fk(q_sp), target))
    # The C++ pass on its own, after SciPy's: its answers seed its next lines,
    # and SciPy's work between lines would only evict its caches.
    lines = [[{"arm": side, "target": dict(zip(("p", "q"), ref.matrix_pose(target))), "dt": CYCLE}
              for target in targets] for _, targets in trajectories]
    answers = []
    kin = KinProcess(kin_cmd)
    try:
        for (q0, _), trajectory_lines in zip(trajectories, lines):
            q_cpp = list(q0)
            for line in trajectory_lines:
                line["seed"] = q_cpp
                answer = kin.ask(line)
                if "q" not in answer:
                    raise RuntimeError("no q in %s" % json.dumps(answer))
                answers.append(answer)
                q_cpp = answer["q"]
    except BaseException:
        kin.proc.kill()  # our own child only
        raise
    kin.close()
    all_targets = [target for _, targets in trajectories for target in targets]
    for answer, target in zip(answers, all_targets):
        if answer.get("status") != "ok":
            bad.append(answer)
        cpp_t.append(answer["solve_ns"] * 1e-3)
        cpp_it.append(answer["iterations"])
        cpp_res.append(ref.pose_error(arm.fk(np.array(answer["q"])), target))
    sp_res, cpp_res = np.array(sp_res), np.array(cpp_res)
    fig = {"N": len(sp_t), "not_ok": len(bad), "examples_not_ok": bad[:3],
           "cpp_median_us": pctl(cpp_t, 50), "cpp_p99_us": pctl(cpp_t, 99), "cpp_max_us": max(cpp_t),
           "scipy_median_us": pctl(sp_t, 50), "scipy_p99_us": pctl(sp_t, 99),
           "cpp_iterations_mean": float(np.mean(cpp_it)), "scipy_nit_mean": float(np.mean(sp_nit))}
    fig["ratio_scipy_over_cpp"] = fig["scipy_median_us"] / max(fig["cpp_median_us"], 1e-9)
    for name, res in (("cpp", cpp_res), ("scipy", sp_res)):
        for column, unit in ((0, "pos_m"), (1, "rot_rad")):
            fig["%s_%s_median" % (name, unit)] = pctl(res[:, column], 50)
            fig["%s_%s_p99" % (name, unit)] = pctl(res[:, column], 99)
            fig["%s_%s_max" % (name, unit)] = float(res[:, column].max())
    fig["frac_cpp_le_scipy"] = float(np.mean((cpp_res[:, 0] <= sp_res[:, 0]) & (cpp_res[:, 1] <= sp_res[:, 1])))
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--kin", default=os.path.join(REPO, "build/dev/app/lapsurgie-kin"))
    ap.add_argument("--seed", type=int, default=20250115)
    ap.add_argument("--count", type=int, default=2000, help="targets per arm")
    ap.add_argument("--traj-len", type=int, default=500, help="targets per trajectory (1 s)")
    ap.add_argument("--method", choices=["SLSQP", "L-BFGS-B"], default="SLSQP")
    ap.add_argument("--json", dest="json_out", default=None)
    args = ap.parse_args()
    if not (os.path.isfile(args.kin) and os.access(args.kin, os.X_OK)):
        print("error: lapsurgie-kin not found or not executable: %s" % args.kin, file=sys.stderr)
        return 2
    print("seed %d, %d targets per arm at 500 Hz in trajectories of %d, SciPy %s, %s"
          % (args.seed, args.count, args.traj_len, args.method, ref.SHIPPED_URDF))
    t_start = time.perf_counter()
    results = {}
    for side in ("left", "right"):
        try:
            results[side] = run_arm(side, args, [args.kin, "g1", "ik", "--time"])
        except (RuntimeError, OSError, queue.Empty, json.JSONDecodeError) as e:
            print("error: %s arm: %s" % (side, e), file=sys.stderr)
            return 1

    print("\ntimes in microseconds; ratio = SciPy median / C++ median")
    print("%-6s %5s %8s %8s %8s %10s %10s %8s %8s %8s" % ("arm", "N", "C++ med", "C++ p99", "C++ max",
                                                          "SciPy med", "SciPy p99", "ratio", "C++ it",
                                                          "SciPy it"))
    for side, f in results.items():
        print("%-6s %5d %8.2f %8.2f %8.2f %10.1f %10.1f %8.0f %8.2f %8.2f"
              % (side, f["N"], f["cpp_median_us"], f["cpp_p99_us"], f["cpp_max_us"], f["scipy_median_us"],
                 f["scipy_p99_us"], f["ratio_scipy_over_cpp"], f["cpp_iterations_mean"], f["scipy_nit_mean"]))
    print("\nresiduals (reference FK of the returned q): median / p99 / max")
    failed = False
    for side, f in results.items():
        for name in ("cpp", "scipy"):
            print("%-6s %-6s |dp| %.2e / %.2e / %.2e m   angle %.2e / %.2e / %.2e rad"
                  % (side, "C++" if name == "cpp" else "SciPy",
                     f[name + "_pos_m_median"], f[name + "_pos_m_p99"], f[name + "_pos_m_max"],
                     f[name + "_rot_rad_median"], f[name + "_rot_rad_p99"], f[name + "_rot_rad_max"]))
        print("%-6s C++ residuals <= SciPy's on %.1f %% of the targets" % (side, 100 * f["frac_cpp_le_scipy"]))
        worse = f["cpp_pos_m_p99"] > f["scipy_pos_m_p99"] or f["cpp_rot_rad_p99"] > f["scipy_rot_rad_p99"]
        if f["not_ok"] or worse:
            failed = True
            print("FAIL %s: %d answers not ok (e.g. %s)%s" % (side, f["not_ok"], json.dumps(f["examples_not_ok"][:1]),
                                                           "; C++ p99 residual worse than SciPy's" if worse else ""),
                  file=sys.stderr)
    print("total %.1f s" % (time.perf_counter() - t_start))
    if args.json_out:
        with open(args.json_out, "w", encoding="utf-8") as out:
            json.dump({"seed": args.seed, "method": args.method, "arms": results}, out, indent=2)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
