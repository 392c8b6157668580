"""Independent NumPy reference of /work/shared/docs/kinematics.md.

Written from the contract text only (not from core/), so that the C++
instrument model and `lapsurgie-kin` can be checked against it.  SI units
inside (metres, radians); degrees appear only in the profile file.

Run it directly for a self-consistency check:  /usr/bin/python3 lapsurgie_ref.py
"""
import json
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

E_X = np.array([1.0, 0.0, 0.0])
E_Y = np.array([0.0, 1.0, 0.0])
E_Z = np.array([0.0, 0.0, 1.0])

# Degenerate-geometry thresholds (metres).  The contract says "|q| ~ 0" and
# "tip at the port" without a number; 1e-9 m is far below any physical pose
# and far above rounding noise of ~0.3 m lengths.
Q_EPS = 1e-9
PORT_EPS = 1e-9
UNIT_QUAT_TOL = 1e-6  # |‖q‖ − 1| accepted as "unit" when parsing JSON poses


# ---------------------------------------------------------------- rotations
def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def quat_to_matrix(q):
    """[x, y, z, w] -> 3x3 (scipy uses the same scalar-last order)."""
    return Rotation.from_quat(np.asarray(q, dtype=float)).as_matrix()


def matrix_to_quat(R):
    return Rotation.from_matrix(R).as_quat()


def so3_log(R):
    """SO(3) logarithm as a rotation vector."""
    return Rotation.from_matrix(R).as_rotvec()


def so3_exp(w):
    return Rotation.from_rotvec(np.asarray(w, dtype=float)).as_matrix()


def rotation_angle(Ra, Rb):
    """Angle of Raᵀ Rb (insensitive to quaternion sign by construction)."""
    return float(np.linalg.norm(so3_log(Ra.T @ Rb)))


def euler_xyz(M):
    """M = Rx(a) Ry(b) Rz(c), branch cos(b) > 0 (b in [-90°, 90°])."""
    b = math.atan2(M[0, 2], math.hypot(M[0, 0], M[0, 1]))
    a = math.atan2(-M[1, 2], M[2, 2])
    c = math.atan2(-M[0, 1], M[0, 0])
    return a, b, c


def cross(a, b):
    """3-vector cross product; np.cross costs ~20 us per call in NumPy 1.24,
    which would dominate the residual and make the SciPy baseline unfairly slow."""
    return np.array([a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def frame_with_x_axis(s):
    """Some rotation whose x axis is the unit vector s (the contract's S0).

    Any choice works: the result R_h1 = S0 Rx(psi) ... does not depend on it.
    """
    helper = E_Z if abs(s[2]) < 0.9 else E_X
    y = cross(helper, s)
    y /= np.linalg.norm(y)
    z = cross(s, y)
    return np.column_stack((s, y, z))


# -------------------------------------------------------------------- poses
@dataclass
class Pose:
    p: np.ndarray
    R: np.ndarray

    @staticmethod
    def from_json(obj, unit_tol=UNIT_QUAT_TOL):
        """Parse {"p":[3],"q":[x,y,z,w]}; raises ValueError on bad input."""
        p = np.array([float(v) for v in obj["p"]], dtype=float)
        q = np.array([float(v) for v in obj["q"]], dtype=float)
        if p.shape != (3,) or q.shape != (4,):
            raise ValueError("pose needs p[3] and q[4]")
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
            raise ValueError("non-finite pose")
        n = np.linalg.norm(q)
        if abs(n - 1.0) > unit_tol:
            raise ValueError("non-unit quaternion (norm %g)" % n)
        return Pose(p, quat_to_matrix(q / n))

    def to_json(self):
        return {"p": [float(v) for v in self.p],
                "q": [float(v) for v in matrix_to_quat(self.R)]}

    def times_trans(self, t):
        """self · Trans(t): a translation expressed in this pose's frame."""
        return Pose(self.p + self.R @ np.asarray(t, dtype=float), self.R.copy())


# ------------------------------------------------------------------ profile
@dataclass
class Profile:
    name: str = "artisential-fenestrated"
    l12: float = 0.05
    l1: float = 0.40
    k: float = 2.0
    theta_max: float = math.radians(45.0)
    t_offset: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, -0.04]))
    w_t: float = 10.0
    w_a: float = 10.0
    jaw_max: float = math.radians(60.0)
    note: str = ""


def load_profile(path=None):
    """Load the JSON instrument profile (degrees in the file); defaults if None."""
    if path is None:
        return Profile()
    with open(path, "r", encoding="utf-8") as f:
        d = json.load(f)
    t = np.array([float(v) for v in d["t_offset"]], dtype=float)
    if t.shape != (3,):
        raise ValueError("t_offset must have 3 entries")
    return Profile(name=str(d["name"]), l12=float(d["l12"]), l1=float(d["l1"]),
                   k=float(d["k"]), theta_max=math.radians(float(d["theta_max_deg"])),
                   t_offset=t, w_t=float(d["w_t"]), w_a=float(d["w_a"]),
                   jaw_max=math.radians(float(d["jaw_max_deg"])),
                   note=str(d.get("note", "")))


def ee_from_handle(prof, handle):
    return handle.times_trans(prof.t_offset)


def handle_from_ee(prof, ee):
    return ee.times_trans(-prof.t_offset)


# -------------------------------------------------------------- forward map
@dataclass
class FkResult:
    status: str            # "ok" | "unreachable" | "invalid"
    tip: Pose = None
    theta1: float = float("nan")
    theta2: float = float("nan")
    l0: float = float("nan")
    insertion: float = float("nan")
    x_h2: np.ndarray = None
    s: np.ndarray = None
    v: np.ndarray = None
    within_limits: bool = False
    error: str = ""


def forward(prof, handle, rcm):
    """F(P_h1, x_rcm) -> tip pose and passive angles, formulas verbatim.

    Geometry is returned even when the chain is unreachable (status says so),
    because the least-squares residual needs it near the boundary.
    """
    rcm = np.asarray(rcm, dtype=float)
    R_h1, x_h1 = handle.R, handle.p
    n1 = R_h1[:, 2]
    n2 = rcm - x_h1
    q = n2 - np.dot(n1, n2) * n1
    qn = np.linalg.norm(q)
    if not qn > Q_EPS:
        return FkResult("invalid", error="handle z axis points at the port (|q| ~ 0)")
    v = q / qn
    x_h2 = x_h1 - prof.l12 * v
    d = rcm - x_h2
    l0 = np.linalg.norm(d)
    s = d / l0
    hx = R_h1[:, 0]
    theta2 = math.atan2(np.dot(cross(hx, v), n1), np.dot(hx, v))
    theta1 = math.atan2(-np.dot(n1, s), np.dot(v, s))
    R_shaft = R_h1 @ rz(theta2) @ ry(theta1)
    R_tt = R_shaft @ ry(-prof.k * theta1) @ rz(-prof.k * theta2)
    x_tt = x_h2 + prof.l1 * s
    ok = (l0 * math.cos(theta1) > prof.l12) and (prof.l1 > l0)
    within = abs(theta1) <= prof.theta_max and abs(theta2) <= prof.theta_max
    return FkResult("ok" if ok else "unreachable", Pose(x_tt, R_tt), theta1, theta2,
                    l0, prof.l1 - l0, x_h2, s, v, within)


# ---------------------------------------------------------- inverse (closed)
@dataclass
class IkResult:
    status: str            # "ok" | "limited" | "unreachable" | "invalid"
    handle: Pose = None
    theta1: float = float("nan")
    theta2: float = float("nan")
    psi: float = float("nan")
    insertion: float = float("nan")
    error: str = ""


def handle_from_config(prof, rcm, s, S0, psi, theta1, theta2, l0):
    """Handle-1 pose for shaft s (through the port), roll psi and angles."""
    rcm = np.asarray(rcm, dtype=float)
    x_h2 = rcm - l0 * s
    A = S0 @ rx(psi) @ ry(-theta1)
    R_h1 = A @ rz(-theta2)
    x_h1 = x_h2 + prof.l12 * (A @ E_X)
    return Pose(x_h1, R_h1)


def inverse_closed_form(prof, tip, rcm, clip=False):
    """Exact inverse G(P_tt*, x_rcm) (status "ok" inside the limits).

    Outside the limits it still returns the exact (unclipped) solution with
    status "limited", or with clip=True the solution with theta1, theta2
    clipped to ±theta_max keeping the shaft and psi (a feasible baseline).
    """
    rcm = np.asarray(rcm, dtype=float)
    d = tip.p - rcm
    ins = float(np.linalg.norm(d))
    if not ins > PORT_EPS:
        return IkResult("invalid", error="tip at the port")
    s = d / ins
    l0 = prof.l1 - ins
    if not l0 > 0.0:
        return IkResult("unreachable", insertion=ins, error="tip deeper than the shaft allows")
    S0 = frame_with_x_axis(s)
    psi, b, c = euler_xyz(S0.T @ tip.R)
    th1, th2 = -b / prof.k, -c / prof.k
    if not l0 * math.cos(th1) > prof.l12:
        return IkResult("unreachable", theta1=th1, theta2=th2, psi=psi, insertion=ins,
                        error="l0 cos(theta1) <= l12")
    limited = abs(th1) > prof.theta_max or abs(th2) > prof.theta_max
    if clip:
        th1 = float(np.clip(th1, -prof.theta_max, prof.theta_max))
        th2 = float(np.clip(th2, -prof.theta_max, prof.theta_max))
    h = handle_from_config(prof, rcm, s, S0, psi, th1, th2, l0)
    return IkResult("limited" if limited else "ok", h, th1, th2, psi, ins)


# ----------------------------------------------------------------- residual
def residual(prof, handle, rcm, tip_target):
    """r(P_h1) of kinematics.md (8 entries); cost is ½|r|²."""
    fk = forward(prof, handle, rcm)
    if fk.tip is None:
        raise ValueError(fk.error)
    r = np.empty(8)
    r[0:3] = prof.w_t * (fk.tip.p - tip_target.p)
    r[3:6] = so3_log(fk.tip.R.T @ tip_target.R)
    r[6] = prof.w_a * max(0.0, abs(fk.theta1) - prof.theta_max)
    r[7] = prof.w_a * max(0.0, abs(fk.theta2) - prof.theta_max)
    return r


def cost(prof, handle, rcm, tip_target):
    r = residual(prof, handle, rcm, tip_target)
    return 0.5 * float(r @ r)


# ---------------------------------------------------------------- self test
def _self_test(n=2000, seed=1):
    prof = Profile()
    rng = np.random.default_rng(seed)
    worst = dict(round_trip_pos=0.0, round_trip_rot=0.0, handle_pos=0.0, handle_rot=0.0,
                 arccos_t1=0.0, arccos_t2=0.0, euler_vs_scipy=0.0, angles=0.0)
    for _ in range(n):
        rcm = rng.uniform(-0.1, 0.1, 3)
        s = rng.normal(size=3)
        s /= np.linalg.norm(s)
        th1, th2 = rng.uniform(-0.7, 0.7, 2)
        psi = rng.uniform(-math.pi, math.pi)
        l0 = rng.uniform(0.2, 0.35)
        S0 = frame_with_x_axis(s) @ rx(rng.uniform(-3, 3))  # any frame with x axis s
        h = handle_from_config(prof, rcm, s, S0, psi, th1, th2, l0)
        fk = forward(prof, h, rcm)
        assert fk.status == "ok", fk
        worst["angles"] = max(worst["angles"], abs(fk.theta1 - th1), abs(fk.theta2 - th2))
        # paper's arccos formulas for |theta1| (law of cosines at h2) and |theta2|
        n2 = np.linalg.norm(rcm - h.p)
        c1 = (prof.l12 ** 2 + fk.l0 ** 2 - n2 ** 2) / (2 * prof.l12 * fk.l0)
        worst["arccos_t1"] = max(worst["arccos_t1"], abs(math.acos(c1) - abs(fk.theta1)))
        c2 = np.clip(np.dot(fk.v, h.R[:, 0]), -1, 1)
        worst["arccos_t2"] = max(worst["arccos_t2"], abs(math.acos(c2) - abs(fk.theta2)))
        ik = inverse_closed_form(prof, fk.tip, rcm)
        worst["handle_pos"] = max(worst["handle_pos"], np.linalg.norm(ik.handle.p - h.p))
        worst["handle_rot"] = max(worst["handle_rot"], rotation_angle(ik.handle.R, h.R))
        fk2 = forward(prof, ik.handle, rcm)
        worst["round_trip_pos"] = max(worst["round_trip_pos"], np.linalg.norm(fk2.tip.p - fk.tip.p))
        worst["round_trip_rot"] = max(worst["round_trip_rot"], rotation_angle(fk2.tip.R, fk.tip.R))
        a, b, c = Rotation.from_matrix(S0.T @ fk.tip.R).as_euler("XYZ")
        worst["euler_vs_scipy"] = max(worst["euler_vs_scipy"],
                                      abs(b - (-prof.k * ik.theta1)),
                                      abs(c - (-prof.k * ik.theta2)))
        assert cost(prof, ik.handle, rcm, fk.tip) < 1e-24
    # Generic handle poses (not built by handle_from_config): the closed form
    # must give the handle back whenever its angles are on the cos(b)>0 branch.
    recovered = 0
    worst["generic_handle"] = 0.0
    while recovered < n:
        rcm = rng.uniform(-0.1, 0.1, 3)
        d = rng.normal(size=3)
        h = Pose(rcm + rng.uniform(0.15, 0.35) * d / np.linalg.norm(d),
                 Rotation.random(random_state=rng.integers(1 << 31)).as_matrix())
        fk = forward(prof, h, rcm)
        if fk.status != "ok" or abs(fk.theta1) > 0.77 or abs(fk.theta2) > 1.55:
            continue
        ik = inverse_closed_form(prof, fk.tip, rcm)
        err = max(np.linalg.norm(ik.handle.p - h.p), rotation_angle(ik.handle.R, h.R))
        worst["generic_handle"] = max(worst["generic_handle"], err)
        recovered += 1
    for k, v in worst.items():
        print("%-16s max %.3g" % (k, v))
    assert max(worst.values()) < 1e-9, worst
    print("self-test OK (%d random configurations)" % n)


if __name__ == "__main__":
    _self_test()
