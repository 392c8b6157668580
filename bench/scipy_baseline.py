"""The LapSurgie paper's inverse mapping: SciPy least squares on the residual.

    scipy.optimize.least_squares(residual, x0, method='trf', loss='linear')

over 6 parameters of the handle-1 pose, with SciPy's defaults otherwise
(2-point finite-difference Jacobian, ftol = xtol = gtol = 1e-8), which is
what "the paper's solver" means here.

Parametrization (our choice): x = [p (3, absolute handle position, metres);
delta (3, rotation vector, radians)] with R_h1 = R0 · Exp(delta), where R0
is the warm-start rotation and delta starts at 0.  A local chart around the
start stays far from the rotation-vector singularity at |w| = pi (an
absolute rotation vector of R_h1 can be anywhere, including near pi, where
its finite-difference Jacobian degrades) and makes the steps act as small
body-frame rotations, as an SO(3) least squares on a manifold would.
"""
import os
import sys
import time

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference"))
import lapsurgie_ref as ref  # noqa: E402


class ScipySolver:
    """Solves one target at a time; warm start = the pose passed in."""

    def __init__(self, prof):
        self.prof = prof

    def _pose(self, x, R0):
        return ref.Pose(x[0:3].copy(), R0 @ ref.so3_exp(x[3:6]))

    def solve(self, tip_target, rcm, start):
        """Returns (handle Pose, final cost ½|r|², nfev, seconds)."""
        prof = self.prof
        rcm = np.asarray(rcm, dtype=float)
        R0 = start.R

        def fun(x):
            return ref.residual(prof, self._pose(x, R0), rcm, tip_target)

        x0 = np.concatenate((start.p, np.zeros(3)))
        t0 = time.perf_counter()
        res = least_squares(fun, x0, method="trf", loss="linear")
        dt = time.perf_counter() - t0
        return self._pose(res.x, R0), float(res.cost), int(res.nfev), dt


def _demo():
    """Quick look: one in-limit and one limited target from a slight offset."""
    prof = ref.Profile()
    rcm = np.zeros(3)
    solver = ScipySolver(prof)
    s = np.array([0.0, 0.3, -1.0])
    s /= np.linalg.norm(s)
    S0 = ref.frame_with_x_axis(s)
    for th2_deg in (20.0, 60.0):
        h = ref.handle_from_config(prof, rcm, s, S0, 0.3, 0.2, np.radians(th2_deg), 0.25)
        tip = ref.forward(prof, h, rcm).tip
        start = ref.inverse_closed_form(prof, tip, rcm, clip=True).handle
        start = ref.Pose(start.p + 1e-4, start.R @ ref.so3_exp([1e-3, 0, 0]))
        sol, c, nfev, dt = solver.solve(tip, rcm, start)
        fk = ref.forward(prof, sol, rcm)
        print("theta2*=%5.1f deg: cost %.3e nfev %d  %.2f ms  theta1 %.3f theta2 %.3f deg"
              % (th2_deg, c, nfev, dt * 1e3, np.degrees(fk.theta1), np.degrees(fk.theta2)))


if __name__ == "__main__":
    _demo()
