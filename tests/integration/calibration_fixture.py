"""The calibration the console tests run with, made the way a technician's
automated check would: lapsurgie-sim renders its calibration camera's view
of the trainer board (--write-calibration-views), lapsurgie-calib solves the
RCMs from those images, and the result must match the simulator's truth
within 1 mm before the console tests may use it (CTest fixture
"calibration": the console tests pass --calibration-dir to the console).
The simulator's other views go through the whole chain too: the endoscope's
intrinsics from the ChArUco target on the right wrist (focal length within
0.5 %), then the endoscope registration with those intrinsics (within 0.5°
and 2 mm of the simulator's base_T_cam); those files stay out of the
console tests' directory."""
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


def quaternion_angle_deg(a, b):
    """Angle between two rotations given as unit quaternions [x, y, z, w]."""
    dot = abs(sum(x * y for x, y in zip(a, b)))
    return math.degrees(2.0 * math.acos(min(1.0, dot)))


def check_endoscope(args, views):
    endoscope = os.path.join(views, "endoscope-calibration")
    intrinsics_file = os.path.join(endoscope, "intrinsics-endoscope.json")
    run([args.calib, "intrinsics", "--camera", "endoscope", "--images", os.path.join(views, "intrinsics"),
         "--out", intrinsics_file])
    with open(os.path.join(views, "intrinsics", "camera.json")) as f:
        camera = json.load(f)
    with open(intrinsics_file) as f:
        solved = json.load(f)["intrinsics"]
    for axis in (0, 1):
        truth, got = camera["focal_length_px"][axis], solved["focal_length_px"][axis]
        error = 100.0 * abs(got - truth) / truth
        print(f"{NAME}: endoscope focal length {'xy'[axis]}: {got:.2f} px, truth {truth} px, error {error:.3f} %")
        if error > 0.5:
            fail(f"endoscope focal length {'xy'[axis]} {error:.3f} % from the simulator's (limit 0.5 %)")
    registration_views = os.path.join(views, "registration")
    registration_file = os.path.join(endoscope, "registration.json")
    run([args.calib, "registration", "--images", registration_views,
         "--poses", os.path.join(registration_views, "poses.jsonl"), "--intrinsics", intrinsics_file,
         "--out", registration_file])
    with open(os.path.join(registration_views, "truth.json")) as f:
        truth = json.load(f)["base_T_cam"]
    with open(registration_file) as f:
        got = json.load(f)["base_T_cam"]
    translation_mm = math.dist([1000.0 * v for v in truth["p"]], got["p_mm"])
    rotation_deg = quaternion_angle_deg(truth["q"], got["q"])
    print(f"{NAME}: endoscope registration {rotation_deg:.3f} deg, {translation_mm:.3f} mm from the simulator's")
    if rotation_deg > 0.5 or translation_mm > 2.0:
        fail(f"endoscope registration {rotation_deg:.3f} deg / {translation_mm:.3f} mm off (limits 0.5 deg / 2 mm)")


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
        check_endoscope(args, views)
    finally:
        shutil.rmtree(views, ignore_errors=True)
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    main()
