"""Case 10's expected values (its README: "Energy ledger closure through failure")."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, c=10.0, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, strain_rate=0.05, grid=[5, 5, 11],
             T=0.02, t_probe=0.013)
    r0 = p["r0"]
    # per-step turn of a pair normal ~ relative tangential displacement / 2 r0; the element
    # speeds stay below ~0.1 m/s (wall speed 0.02 m/s, fragments), so theta <= 0.1 dt / r0
    theta = 0.1 * p["dt"] / r0
    qs = {}
    for k in [1, 2, 4]:
        th = theta / k
        qs[f"closure_pre_break_dt{k}"] = q(0.0, 0.0, th / 2,
            f"dt/{k}: after the derived O(dt) terms only the incremental normal (|d| - d'.n) and "
            f"history-turn mismatch is left, fn |d| (1 - cos theta) per pair and step, at most "
            f"theta/2 = {th/2:.1e} of the work (theta <= 0.1 m/s x dt / r0)")
        qs[f"closure_through_break_dt{k}"] = q(0.0, 0.0, 1e-4,
            f"dt/{k}: as before the break, plus the unsigned shear term of bonds that fail apart "
            "(<= |fs| |ds| / 2 per event, measured 2.5e-5 W at dt) and contact separations "
            "(O(kn (v dt)^2) per event): 1e-4 of the wall work")
    for a, b in [(1, 2), (2, 4)]:
        qs[f"ledger_order_pre_break_{a}{b}"] = q(1.0, 0.0, 0.05,
            "every term by which the ledger differs from the discrete identity is O(dt) "
            "(boundary F dz/2 and F.du/2, damper lag a |dv|^2 dt/4); the same trajectory at both "
            "steps before failure: log2 of the ratio = 1 up to O(w dt) corrections")
        qs[f"ledger_order_through_break_{a}{b}"] = q(1.0, 0.0, 0.1,
            "the friction excess ks |ds|^2 / 2 per sliding step dominates, O(dt); the break "
            "sequence differs slightly between the steps (first-order coefficient varies by a "
            "few %), hence 0.1")
    for held in ["held_while_bonded", "held_until_first_break"]:
        qs[f"closure_pre_break_{held}"] = q(0.0, 0.0, theta / 2,
            f"rotation_constraint = {held}, dt: as closure_pre_break_dt1 (held elements' moments "
            "do no work, their spin energy is zero: no further term)")
        qs[f"closure_through_break_{held}"] = q(0.0, 0.0, 1e-4,
            f"rotation_constraint = {held}, dt: as closure_through_break_dt1")
    qs["closure_pre_break_bond_moment"] = q(0.0, 0.0, theta / 2,
        "rotation_constraint = bond_moment, dt: as closure_pre_break_dt1, with the bonds' moment "
        "energy in the stored term and their dampers' work in the viscous one (the leapfrog "
        "boundary term carries the moments' work)")
    qs["closure_through_break_bond_moment"] = q(0.0, 0.0, 1e-4,
        "rotation_constraint = bond_moment, dt: as closure_through_break_dt1, a broken bond's "
        "moment energy in the released term")
    write("10_energy_ledger", p, qs)


if __name__ == "__main__":
    derive()
