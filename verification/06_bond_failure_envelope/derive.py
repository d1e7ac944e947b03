"""Case 06's expected values (its README: "Bond failure envelope (Mohr-Coulomb, eq. 12)")."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-4, preload_steps=200, ds_per_step=1.07e-7,
             dn_per_step=1.0e-8)
    c, mu, kn, ks, r0 = p["c"], p["mu"], p["kn"], p["ks"], p["r0"]
    fn_targets = [x * c / mu for x in [-0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0, 1.5, 2.0, 3.0]]
    p["fn_targets"] = fn_targets
    qs = {}
    for k, fn in enumerate(fn_targets):
        a = 2 * r0 - fn / kn                      # centre distance held during the shear
        dtheta = p["ds_per_step"] / a             # the pair turns by dtheta per step
        steps = (c + mu * fn) / (ks * p["ds_per_step"]) + 2
        # eq. (2) for a turn at constant |d|: dn = a (1 - cos dtheta) > 0 every step
        drift = kn * a * (1 - math.cos(dtheta)) * steps
        inc = ks * p["ds_per_step"]
        qs[f"envelope_{k:02d}_fs"] = q(c + mu * fn, 0.0, inc + mu * drift + 1e-9,
            f"fn = {fn:.4g} N: eq. (12) met within one increment ks ds = {inc:.2g} N; fn drifts "
            f"by kn a (1 - cos dtheta) per step, {drift:.1e} N in all")
        qs[f"envelope_{k:02d}_fn"] = q(fn, 0.0, drift + 1e-9,
            f"held normal force {fn:.4g} N; drift from eq. (2) under the turn, {drift:.1e} N")
        qs[f"envelope_{k:02d}_overshoot"] = q(0.5, 0.0, 0.5,
            "(|fs| - (c + mu fn)) / (ks ds) at the break: in [0, 1), the trial force of the "
            "first step beyond the envelope")
    inc = kn * p["dn_per_step"]
    qs["tension_fn"] = q(-c / mu - inc / 2, 0.0, inc / 2 + 1e-9,
        f"pure tension fails when c + mu fn <= 0: fn in (-c/mu - kn dn, -c/mu], kn dn = {inc:.2g} N")
    write("06_bond_failure_envelope", p, qs)


if __name__ == "__main__":
    derive()
