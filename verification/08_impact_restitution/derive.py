"""Case 08's expected values (its README:
"Impact: coefficient of restitution and contact duration").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, hs=0.0, hr=0.0, dt=1.0e-6, v=0.1, gap=5.0e-4, max_steps=40000)
    qs = {}
    for where, hs, w, zeta_of in [
            ("pair", [0.05, 0.2, 0.5], math.sqrt(2 * p["kn"] / p["m0"]), lambda h: math.sqrt(2) * h),
            ("wall", [0.05, 0.2, 0.5, 0.7], math.sqrt(p["kn"] / p["m0"]), lambda h: h)]:
        for h in hs:
            zeta = zeta_of(h)
            e = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
            tc = math.pi / (w * math.sqrt(1 - zeta**2))
            dzeta = zeta * w * p["dt"]   # first-order lag of the damping: zeta errs by ~zeta w dt
            tol_e = max(1e-3, 2 * math.pi / (1 - zeta**2)**1.5 * dzeta)
            tol_t = max(1e-3, 2 * zeta / (1 - zeta**2) * dzeta)
            qs[f"{where}_restitution_h{h:.2f}"] = q(e, tol_e, 0.0,
                f"2x |d ln e/d zeta| * zeta w dt (first-order damping lag), zeta w dt = {dzeta:.1e}")
            qs[f"{where}_duration_h{h:.2f}"] = q(tc, tol_t, 0.0,
                "max(1e-3, 2x |d ln tc/d zeta| * zeta w dt); entry/exit interpolation error ~(w dt)^2")
    write("08_impact_restitution", p, qs)


if __name__ == "__main__":
    derive()
