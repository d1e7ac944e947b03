"""Case 01's expected values (its README:
"Two bonded elements: undamped normal oscillation").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-5, v_rel=0.1, steps=20000)
    w = math.sqrt(2 * p["kn"] / p["m0"])          # relative coordinate, reduced mass m0/2
    wdt = w * p["dt"]
    write("01_pair_normal_oscillation", p, dict(
        period=q(2 * math.pi / w, 1e-4, 0.0,
                 f"Verlet frequency error (w dt)^2/24 = {wdt**2/24:.1e}; crossing interpolation "
                 "averages out over ~40 periods"),
        amplitude=q(p["v_rel"] / w, 1e-4, 0.0,
                    f"leapfrog amplitude excess (w dt)^2/8 = {wdt**2/8:.1e} plus peak sampling "
                    f"(w dt)^2/8"),
        energy_fluctuation=q(wdt / 2, 1e-3, 0.0,
                             "E_n = E(1 + (w dt/2) sin(2 w t_n)) exactly for leapfrog with the "
                             f"half-step KE; sampling of the extreme phase (w dt)^2/2 = {wdt**2/2:.1e}"),
        energy_drift=q(0.0, 0.0, 1e-10,
                       "shadow energy conserved exactly by the linear leapfrog; round-off ~1e-16 "
                       "per step over 2e4 steps"),
    ))


if __name__ == "__main__":
    derive()
