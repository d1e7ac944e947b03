"""Case 02's expected values (its README: "Two bonded elements: damped normal motion")."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, hs=0.0, hr=0.0, dt=1.0e-6, v_rel=0.1, steps_underdamped=25000,
             overdamped_n1=6000, overdamped_n2=12000)
    w = math.sqrt(2 * p["kn"] / p["m0"])
    qs = {}
    for h in [0.05, 0.2, 0.5]:
        zeta = math.sqrt(2) * h           # a_n = 2 h sqrt(m0 kn), reduced mass m0/2
        delta = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)
        qs[f"log_decrement_h{h:.2f}"] = q(delta, 2e-3, 0.0,
            f"backward-difference damping lags dt/2: discrete log decrement differs by "
            f"~zeta w dt = {zeta*w*p['dt']:.1e} (root of the discrete characteristic equation)")
    zeta = math.sqrt(2) * 1.0
    lam = w * (zeta - math.sqrt(zeta**2 - 1))
    qs["decay_rate_h1.00"] = q(lam, 2e-3, 0.0,
        "slow root of the over-damped oscillator; discrete root differs by 3.9e-4; fast mode "
        f"decayed by exp(-2 w sqrt(zeta^2-1) t1) = {math.exp(-2*w*math.sqrt(zeta**2-1)*p['overdamped_n1']*p['dt']):.0e} at t1")
    qs["sign_changes_h1.00"] = q(0, 0.0, 0.5, "over-damped from x = 0 with x' > 0: x > 0 for all t > 0 (an integer)")
    write("02_pair_normal_damped", p, qs)


if __name__ == "__main__":
    derive()
