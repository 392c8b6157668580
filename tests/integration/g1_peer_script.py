"""The scenario g1_peer_check.py plays with lapsurgie-g1-peer: the G1's own
posture, the test's mount and base_T_pelvis (not the shipped ones), the
script (peer time, s) and the windows each check looks at."""
import json

import numpy as np
from scipy.spatial.transform import Rotation


def pose_matrix(p, q_xyzw):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(q_xyzw).as_matrix()
    T[:3, 3] = p
    return T


def transform(p, rotation):
    T = np.eye(4)
    T[:3, :3] = rotation.as_matrix()
    T[:3, 3] = p
    return T


# The robot's own posture: elbows bent, hands forward (not the shipped hold posture).
LEFT = [-0.25, 0.15, 0.05, 0.2, 0.1, -0.1, 0.05]
RIGHT = [-0.25, -0.15, -0.05, 0.2, -0.1, -0.1, -0.05]
INITIAL_Q = [0.0] * 15 + LEFT + RIGHT + [0.0] * 6

# A mount of the test's own: ee 9 cm along the hand, a little off-axis, tilted.
MOUNT = transform([0.09, 0.015, -0.02], Rotation.from_euler("yz", [85, 8], degrees=True))
MOUNTS = {"left": MOUNT, "right": MOUNT}
# The console's base 3 cm ahead of the pelvis, 1 cm right, 2 cm up, turned 4 deg.
BASE_T_PELVIS = transform([0.03, -0.01, 0.02], Rotation.from_euler("z", 4, degrees=True))

# Times leave 2 s for discovery (the peer's SPDP every second) and 2 s for the takeover.
SCRIPT = [
    {"initial_q": INITIAL_Q},
    {"t": 5.0, "arm": "left", "anchor": "measured"},
    {"t": 5.0, "arm": "right", "anchor": "measured"},
    {"t": 5.2, "arm": "left", "move_by": {"p": [0.03, 0.02, -0.02], "rpy": [0.1, -0.1, 0.15]}, "duration": 3.0},
    {"t": 5.2, "arm": "right", "move_by": {"p": [-0.02, -0.03, 0.03], "rpy": [-0.1, 0.05, 0.1]}, "duration": 3.0},
    {"t": 8.6, "arm": "left", "servo": "stop"},
    {"t": 9.6, "arm": "left", "servo": "start"},
    {"t": 10.0, "lowstate": "stop"},
    {"t": 10.5, "lowstate": "start"},
    {"t": 11.0, "lowstate": "bad_crc"},
    {"t": 11.3, "lowstate": "good_crc"},
    # Beyond the left arm's reach, 70 mm/s forward: it follows to the edge, then holds.
    {"t": 12.0, "arm": "left", "move_by": {"p": [0.35, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}, "duration": 5.0},
    # The console re-anchors at the arm and moves on: the arm follows again.
    {"t": 17.5, "arm": "left", "anchor": "measured"},
    {"t": 17.7, "arm": "left", "move_by": {"p": [-0.03, 0.0, -0.02], "rpy": [0.0, 0.0, 0.0]}, "duration": 2.0},
    {"t": 23.5, "end": True},
]

WINDOWS = {
    "follow": (5.3, 8.4),
    "stale": (8.7, 9.55),
    "silence": (10.07, 10.48),
    "bad_crc": (11.01, 11.28),
    "reach_fault": (12.0, 17.4),
    "reach_end": 17.0,
    "resume": (17.8, 19.7),
    "release_after": 19.9,
    "bridge_run_for": 20.5,  # s after the bridge started (a few tenths before the peer)
}


def write_lines(path, lines):
    with open(path, "w") as f:
        for line in lines:
            f.write(json.dumps(line) + "\n")
