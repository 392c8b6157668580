"""Independent NumPy kinematics of the Unitree G1's arms, from its URDF.

Written from the URDF specification and docs/g1.md ("Kinematics") only, not
from core/, so that the C++ model (urdfdom + orocos-kdl) and `lapsurgie-kin
g1` can be checked against it.  Per arm the chain pelvis -> waist_yaw_link ->
waist_roll_link -> torso_link -> <side>_shoulder_pitch_link ... ->
<side>_wrist_yaw_link; the 3 waist joints are held, the 7 arm joints move.
SI units (metres, radians); quaternions x, y, z, w (SciPy's order).

URDF rules used: a joint's <origin xyz rpy> places the joint frame in the
parent link frame, rpy being fixed-axis roll-pitch-yaw (R = Rz(y) Ry(p)
Rx(r)); a revolute joint then rotates the child link about <axis> (in the
joint frame) by q.

Also xr_teleoperate's IK cost (50|dp|^2 + |drot|^2 + 0.02|q|^2 +
0.1|q - q_last|^2, drot = log(R(q) R*^T)) with its exact gradient, for the
SciPy reference solver of bench/compare_g1_ik.py.

Run it directly for a self-consistency check:  /usr/bin/python3 g1_kinematics.py
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
from scipy.spatial.transform import Rotation

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SHIPPED_URDF = os.path.join(REPO, "resources", "robots", "unitree_g1", "g1_29dof_rev_1_0.urdf")

WAIST_LINKS = ["pelvis", "waist_yaw_link", "waist_roll_link", "torso_link"]
ARM_LINKS = ["shoulder_pitch_link", "shoulder_roll_link", "shoulder_yaw_link", "elbow_link",
             "wrist_roll_link", "wrist_pitch_link", "wrist_yaw_link"]

# xr_teleoperate's weights (teleop/robot_control/robot_arm_ik.py)
W_POS, W_ROT, W_REG, W_SMOOTH = 50.0, 1.0, 0.02, 0.1


def _floats(text, default):
    return np.array([float(v) for v in text.split()]) if text else np.array(default, dtype=float)


def rpy_matrix(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle_matrix(axis, angle):
    """Rodrigues' formula."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


class Joint:
    def __init__(self, element):
        self.name = element.get("name")
        self.type = element.get("type")
        self.parent = element.find("parent").get("link")
        self.child = element.find("child").get("link")
        origin = element.find("origin")
        xyz = origin.get("xyz") if origin is not None else None
        rpy = origin.get("rpy") if origin is not None else None
        self.origin = np.eye(4)
        self.origin[:3, :3] = rpy_matrix(_floats(rpy, [0, 0, 0]))
        self.origin[:3, 3] = _floats(xyz, [0, 0, 0])
        axis = element.find("axis")
        self.axis = _floats(axis.get("xyz") if axis is not None else None, [1, 0, 0])
        limit = element.find("limit")
        self.lower = float(limit.get("lower")) if limit is not None else None
        self.upper = float(limit.get("upper")) if limit is not None else None
        self.velocity = float(limit.get("velocity")) if limit is not None else None

    def transform(self, q):
        """parent_T_child at joint value q."""
        motion = np.eye(4)
        motion[:3, :3] = axis_angle_matrix(self.axis, q)
        return self.origin @ motion


class G1Arm:
    """One arm's chain from the pelvis to <side>_wrist_yaw_link."""

    def __init__(self, urdf_path, side):
        root = ET.parse(urdf_path).getroot()
        self.robot_name = root.get("name")
        by_child = {}
        for element in root.findall("joint"):
            joint = Joint(element)
            by_child[joint.child] = joint
        links = WAIST_LINKS + [f"{side}_{name}" for name in ARM_LINKS]
        self.joints = []
        for parent, child in zip(links[:-1], links[1:]):
            joint = by_child[child]
            assert joint.parent == parent and joint.type == "revolute", joint.name
            self.joints.append(joint)
        self.waist_joints, self.arm_joints = self.joints[:3], self.joints[3:]
        self.joint_names = [j.name for j in self.arm_joints]
        self.lower = np.array([j.lower for j in self.arm_joints])
        self.upper = np.array([j.upper for j in self.arm_joints])
        self.velocity = np.array([j.velocity for j in self.arm_joints])

    def frames(self, q, waist=(0.0, 0.0, 0.0)):
        """pelvis_T_(child link of each joint), 10 of them."""
        values = list(waist) + list(q)
        T = np.eye(4)
        out = []
        for joint, value in zip(self.joints, values):
            T = T @ joint.transform(value)
            out.append(T)
        return out

    def fk(self, q, waist=(0.0, 0.0, 0.0)):
        """pelvis_T_wrist (4x4)."""
        return self.frames(q, waist)[-1]

    def fk_jacobian(self, q, waist=(0.0, 0.0, 0.0)):
        """pelvis_T_wrist and the 6x7 geometric Jacobian of the arm joints:
        rows linear velocity of the wrist origin, angular velocity, pelvis frame."""
        frames = self.frames(q, waist)
        tip = frames[-1][:3, 3]
        J = np.zeros((6, 7))
        for i, (joint, T) in enumerate(zip(self.arm_joints, frames[3:])):
            # The joint axis is fixed in the child frame (it rotates about it).
            z = T[:3, :3] @ (joint.axis / np.linalg.norm(joint.axis))
            J[:3, i] = np.cross(z, tip - T[:3, 3])
            J[3:, i] = z
        return frames[-1], J


def pose_error(T, target):
    """(position error m, rotation angle rad) of T against target."""
    dp = np.linalg.norm(T[:3, 3] - target[:3, 3])
    dr = np.linalg.norm(Rotation.from_matrix(T[:3, :3] @ target[:3, :3].T).as_rotvec())
    return dp, dr


def pose_matrix(p, quat_xyzw):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(quat_xyzw).as_matrix()
    T[:3, 3] = p
    return T


def matrix_pose(T):
    return list(T[:3, 3]), list(Rotation.from_matrix(T[:3, :3]).as_quat())


def xr_cost(arm, q, target, q_last, waist=(0.0, 0.0, 0.0)):
    """xr_teleoperate's cost and its exact gradient.  For drot = log(R R*^T),
    d|drot|^2/dq = 2 drot^T J_w (drot is an eigenvector of the SO(3) left
    Jacobian's inverse, eigenvalue 1)."""
    T, J = arm.fk_jacobian(q, waist)
    dp = T[:3, 3] - target[:3, 3]
    dr = Rotation.from_matrix(T[:3, :3] @ target[:3, :3].T).as_rotvec()
    dq = q - q_last
    cost = W_POS * dp @ dp + W_ROT * dr @ dr + W_REG * q @ q + W_SMOOTH * dq @ dq
    grad = 2 * W_POS * dp @ J[:3] + 2 * W_ROT * dr @ J[3:] + 2 * W_REG * q + 2 * W_SMOOTH * dq
    return cost, grad


def _self_check():
    rng = np.random.default_rng(3)
    print("seed 3")
    worst_j = worst_g = 0.0
    for side in ("left", "right"):
        arm = G1Arm(SHIPPED_URDF, side)
        assert arm.robot_name == "g1_29dof_rev_1_0"
        for _ in range(50):
            q = rng.uniform(arm.lower, arm.upper)
            waist = rng.uniform(-0.3, 0.3, size=3)
            T, J = arm.fk_jacobian(q, waist)
            assert np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-12)
            h = 1e-6
            for i in range(7):
                dq = np.zeros(7)
                dq[i] = h
                Tp, Tm = arm.fk(q + dq, waist), arm.fk(q - dq, waist)
                v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
                w = Rotation.from_matrix(Tp[:3, :3] @ Tm[:3, :3].T).as_rotvec() / (2 * h)
                worst_j = max(worst_j, np.abs(v - J[:3, i]).max(), np.abs(w - J[3:, i]).max())
            target = arm.fk(rng.uniform(arm.lower, arm.upper), waist)
            q_last = rng.uniform(arm.lower, arm.upper)
            _, grad = xr_cost(arm, q, target, q_last, waist)
            for i in range(7):
                dq = np.zeros(7)
                dq[i] = h
                fd = (xr_cost(arm, q + dq, target, q_last, waist)[0]
                      - xr_cost(arm, q - dq, target, q_last, waist)[0]) / (2 * h)
                worst_g = max(worst_g, abs(fd - grad[i]) / max(1.0, abs(fd)))
    print(f"Jacobian vs finite differences: worst {worst_j:.2e}")
    print(f"cost gradient vs finite differences: worst relative {worst_g:.2e}")
    ok = worst_j < 1e-6 and worst_g < 1e-5
    print("ok" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(_self_check())
