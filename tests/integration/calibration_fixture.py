"""The calibration the console tests run with, made the way a technician's
automated check would: lapsurgie-sim renders its calibration camera's view
of the trainer board (--write-calibration-views), lapsurgie-calib solves the
RCMs from those images, and the result must match the simulator's truth
within 1 mm before the console tests may use it (CTest fixture
"calibration": the console tests pass --calibration-dir to the console)."""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

NAME = "calibration_fixture"


def fail(message):
    print(f"{NAME}: FAIL: {message}")
    sys.exit(1)


def run(command):
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        fail(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr[-3000:]}")
    return result


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--calib", required=True)
    parser.add_argument("--out", required=True, help="the calibration directory the console tests use")
    args = parser.parse_args()

    views = tempfile.mkdtemp(prefix="lapsurgie-calibration-views-")
    try:
        run([args.sim, "--write-calibration-views", views])
        rcm_views = os.path.join(views, "rcm")
        os.makedirs(args.out, exist_ok=True)
        rcm_file = os.path.join(args.out, "rcm.json")
        run([args.calib, "rcm", "--images", rcm_views, "--intrinsics", os.path.join(rcm_views, "camera.json"),
             "--camera-pose", os.path.join(rcm_views, "camera-pose.json"), "--out", rcm_file])
        with open(os.path.join(rcm_views, "truth.json")) as f:
            truth = json.load(f)
        with open(rcm_file) as f:
            result = json.load(f)
        # truth.json names the ports in m; the calibration file in mm (resources/calibration/README.md).
        for arm in ("left", "right"):
            expected = [1000.0 * v for v in truth["ports"][arm]]
            got = result["rcm_mm"][arm]
            error = math.dist(expected, got)
            print(f"{NAME}: {arm} port {got} mm, truth {expected} mm, error {error:.3f} mm")
            if error > 1.0:
                fail(f"{arm} port {error:.3f} mm from the simulator's truth (limit 1 mm)")
    finally:
        shutil.rmtree(views, ignore_errors=True)
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
