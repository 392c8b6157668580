#!/usr/bin/python3
"""Checks `lapsurgie-calib` on synthetic image folders with known truth.

    /usr/bin/python3 tests/integration/calib_cli_check.py --calib PATH --writer PATH --work DIR

calib_views_writer renders the datasets (seeded; noise, blur, occluders) into
DIR; each calibration runs on its folder and its result file is compared with
the truth: focal length within 0.5 %, RCM within 1 mm, registration within
0.5 deg / 2 mm.  Then the refusals: too few images (exit 2, the reason on
stderr), a bad board file and a missing pose (exit 1, naming the file and the
key).  Exit status 0 = all checks passed.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
from scipy.spatial.transform import Rotation

FAILS = []


def check(ok, what, detail=""):
    print("%s %s%s" % ("ok  " if ok else "FAIL", what, (": " + detail) if detail and not ok else ""))
    if not ok:
        FAILS.append(what)
    return ok


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    lines = [json.loads(line) for line in p.stdout.splitlines() if line.strip()]
    return p, lines


def pose_m(doc):
    """4x4 from {"p": [m], "q"} or {"p_mm": [mm], "q"}."""
    p = np.array(doc["p"]) if "p" in doc else np.array(doc["p_mm"]) / 1000.0
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat(doc["q"]).as_matrix()
    out[:3, 3] = p
    return out


def rotation_deg(a, b):
    return math.degrees(Rotation.from_matrix(a[:3, :3].T @ b[:3, :3]).magnitude())


def check_run(name, p, lines, images):
    check(p.returncode == 0, "%s: exit status 0" % name, "exit %d, stderr %s" % (p.returncode, p.stderr[-400:]))
    frames = [l for l in lines if "image" in l]
    check(len(frames) == images, "%s: one line per image" % name, "%d lines" % len(frames))
    check(all(set(l) >= {"image", "verdict", "markers", "corners"} for l in frames),
          "%s: image lines carry image, verdict, markers, corners" % name)
    check([l["image"] for l in frames] == sorted(l["image"] for l in frames), "%s: name order" % name)
    summary = lines[-1] if lines else {}
    check(summary.get("summary") == name and summary.get("status") == "written",
          "%s: summary says written" % name, json.dumps(summary)[:400])
    return summary


def check_intrinsics(args, data):
    out = os.path.join(args.work, "out", "intrinsics-endoscope.json")
    p, lines = run([args.calib, "intrinsics", "--camera", "endoscope", "--images",
                    os.path.join(data, "images"), "--board", os.path.join(data, "board.json"),
                    "--out", out])
    check_run("intrinsics", p, lines, len(os.listdir(os.path.join(data, "images"))))
    if not os.path.exists(out):
        return check(False, "intrinsics: result written")
    truth = json.load(open(os.path.join(data, "truth.json")))
    doc = json.load(open(out))
    fx, fy = doc["intrinsics"]["focal_length_px"]
    cx, cy = doc["intrinsics"]["principal_point_px"]
    print("     intrinsics: fx %.3f fy %.3f cx %.3f cy %.3f rms %.3f px (truth %.1f %.1f %.1f %.1f)"
          % (fx, fy, cx, cy, doc["residuals"]["rms_reprojection_px"], truth["fx"], truth["fy"],
             truth["cx"], truth["cy"]))
    check(doc["kind"] == "lapsurgie.calibration.intrinsics" and doc["camera"] == "endoscope",
          "intrinsics: kind and camera")
    check(abs(fx / truth["fx"] - 1) <= 0.005 and abs(fy / truth["fy"] - 1) <= 0.005,
          "intrinsics: focal lengths within 0.5 %")
    check(abs(cx - truth["cx"]) <= 5 and abs(cy - truth["cy"]) <= 5,
          "intrinsics: principal point within 5 px")
    check(lines[-1]["result"]["intrinsics"] == doc["intrinsics"], "intrinsics: summary holds the result")


def check_rcm(args, data):
    out = os.path.join(args.work, "out", "rcm.json")
    p, lines = run([args.calib, "rcm", "--images", os.path.join(data, "images"), "--intrinsics",
                    os.path.join(data, "intrinsics.json"), "--camera-pose",
                    os.path.join(data, "camera-pose.json"), "--board", "shipped", "--out", out])
    check_run("rcm", p, lines, len(os.listdir(os.path.join(data, "images"))))
    if not os.path.exists(out):
        return check(False, "rcm: result written")
    truth = json.load(open(os.path.join(data, "truth.json")))
    doc = json.load(open(out))
    for arm in ("left", "right"):
        error_mm = np.linalg.norm(np.array(doc["rcm_mm"][arm]) / 1000.0 - np.array(truth["rcm_m"][arm])) * 1000
        print("     rcm %s: error %.3f mm, spread %.3f mm" % (arm, error_mm, doc["residuals"]["port_spread_mm"][arm]))
        check(error_mm <= 1.0, "rcm: %s port within 1 mm" % arm, "%.3f mm" % error_mm)


def check_registration(args, data):
    out = os.path.join(args.work, "out", "registration.json")
    p, lines = run([args.calib, "registration", "--images", os.path.join(data, "images"), "--poses",
                    os.path.join(data, "poses.jsonl"), "--intrinsics", os.path.join(data, "camera.json"),
                    "--out", out])
    check_run("registration", p, lines, len(os.listdir(os.path.join(data, "images"))))
    if not os.path.exists(out):
        return check(False, "registration: result written")
    truth = json.load(open(os.path.join(data, "truth.json")))
    doc = json.load(open(out))
    for key in ("base_T_cam", "gripper_T_target"):
        got, want = pose_m(doc[key]), pose_m(truth[key])
        angle = rotation_deg(got, want)
        offset_mm = np.linalg.norm(got[:3, 3] - want[:3, 3]) * 1000
        print("     registration %s: %.3f deg, %.3f mm" % (key, angle, offset_mm))
        check(angle <= 0.5 and offset_mm <= 2.0, "registration: %s within 0.5 deg / 2 mm" % key,
              "%.3f deg, %.3f mm" % (angle, offset_mm))


def check_refusals(args, datasets):
    few = os.path.join(args.work, "few")
    shutil.rmtree(few, ignore_errors=True)
    os.makedirs(few)
    for name in sorted(os.listdir(os.path.join(datasets, "intrinsics", "images")))[:3]:
        shutil.copy(os.path.join(datasets, "intrinsics", "images", name), few)
    out = os.path.join(args.work, "out", "refused.json")
    p, lines = run([args.calib, "intrinsics", "--camera", "endoscope", "--images", few, "--board",
                    os.path.join(datasets, "intrinsics", "board.json"), "--out", out])
    check(p.returncode == 2, "too few images: exit status 2", "exit %d" % p.returncode)
    check("refused" in p.stderr and len(p.stderr.strip()) > 20, "too few images: the reason on stderr",
          p.stderr)
    check(bool(lines) and lines[-1].get("status") == "refused" and lines[-1].get("reason"),
          "too few images: summary says refused with the reason")
    check(not os.path.exists(out), "too few images: nothing written")

    bad_board = os.path.join(args.work, "bad-board.json")
    board = json.load(open(os.path.join(datasets, "intrinsics", "board.json")))
    board["marker_mm"] = -3
    json.dump(board, open(bad_board, "w"))
    p, _ = run([args.calib, "intrinsics", "--camera", "endoscope", "--images", few, "--board",
                bad_board, "--out", out])
    check(p.returncode == 1 and bad_board + ": key 'marker_mm': must be a positive number in mm (got -3)"
          in p.stderr, "bad board file: exit 1 naming the file, the key and the rule", p.stderr)

    poses = os.path.join(args.work, "few-poses.jsonl")
    open(poses, "w").write('{"image": "view-00.png", "base_T_gripper": {"p": [0, 0, 0], "q": [0, 0, 0, 1]}}\n')
    p, _ = run([args.calib, "registration", "--images", few, "--poses", poses, "--intrinsics",
                os.path.join(datasets, "registration", "camera.json"), "--out", out])
    check(p.returncode == 1 and "has no pose for the image" in p.stderr and "view-01.png" in p.stderr,
          "image without a pose: exit 1 naming it", p.stderr)
    p, _ = run([args.calib, "rcm", "--images", few, "--out", out])
    check(p.returncode == 1 and "missing --intrinsics" in p.stderr, "missing option: exit 1 naming it",
          p.stderr)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--calib", required=True)
    parser.add_argument("--writer", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    datasets = os.path.join(args.work, "data")
    writer = subprocess.run([args.writer, datasets], capture_output=True, text=True, timeout=240)
    print(writer.stdout.strip())
    if not check(writer.returncode == 0, "calib_views_writer", writer.stderr):
        return 1
    check_intrinsics(args, os.path.join(datasets, "intrinsics"))
    check_rcm(args, os.path.join(datasets, "rcm"))
    check_registration(args, os.path.join(datasets, "registration"))
    check_refusals(args, datasets)
    print("%d check(s) failed" % len(FAILS) if FAILS else "all checks passed")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
