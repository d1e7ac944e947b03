"""Case 11's expected values (its README: "Time-step stability")."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    p = dict(PAPER, hn=0.0, hs=0.0, hr=0.0, dt=1.0e-4, steps=1000, bisection_rel_width=5e-4,
             lanczos_iterations=300, h_damped=0.2, damped_steps=4000,
             damped_bisection_rel_width=5e-4)
    m0, ks = p["m0"], p["ks"]
    # pair: normal w^2 = 2 kn/m0; shear-rotation w^2 = ks (2/m0 + 2 r0^2/I0) = 7 ks/m0
    I0 = 0.4 * m0 * p["r0"] ** 2
    w2 = max(2 * p["kn"] / m0, ks * (2 / m0 + 2 * p["r0"] ** 2 / I0))
    pair_dt = 2 / math.sqrt(w2)
    # Gershgorin bound of the block with walls (2.16e-4 s, MODEL.md): the block's limit lies
    # between it and the pair's (K_block >= K_pair: more springs, same masses)
    gersh = 2.16e-4
    lo, hi = gersh * 0.99, pair_dt
    bisect_why = ("bisection to 5e-4 relative; an unstable run at 1e-5 beyond the limit grows "
                  "KE by >1e8 in 1000 steps, a stable one near it by < 1/(8 eps)")
    paper_bound = 2 * math.sqrt(m0 / ks)
    # damped: every damper has a/k = r = 2 h sqrt(m0/k) (kn = ks = kr / 2 r0), C = r K, so the
    # top mode meets the Jury limit w^2 dt^2 + 2 r w^2 dt = 4 first (README)
    h = p["h_damped"]
    r = 2 * h * math.sqrt(m0 / ks)

    def damped(w2):
        return -r + math.sqrt(r * r + 4 / w2)

    # 1 + eps beyond the limit the top mode's root has |z| = 1 + k eps, k = 2 + 2 dt/r; its
    # share of the random start's energy is ~1/(6 N); growth past 1e8 x the start within the
    # run needs 2 n k eps > ln(1e8 6 N). Limit of the block from the case's own eigenvalue:
    # 2/w_max = 3.367e-4 s (README) gives dt = 1.176e-4 s.
    dt_lim = damped((2 / 3.367e-4) ** 2)
    k = 2 + 2 * dt_lim / r
    eps = math.log(1e8 * 6 * 4163) / (2 * p["damped_steps"] * k) + p["damped_bisection_rel_width"]
    damped_why = (f"one-sided: no run below the limit grows (Jury); above it the growth past 1e8 "
                  f"needs eps > ln(1e8 6N)/(2 n k) = {eps - p['damped_bisection_rel_width']:.1e} "
                  f"(k = {k:.2f}, n = {p['damped_steps']}), plus the bisection width 5e-4; "
                  "below 1 only by the Lanczos tolerance (1e-5)")
    paper_lo, paper_hi = 1e-4 / damped((2 / pair_dt) ** 2), 1.0
    write("11_time_step_stability", p, dict(
        pair_dt_eigen=q(pair_dt, 1e-10, 0.0, "dense eigen-solve of the 12x12 system: round-off"),
        pair_dt_bisection=q(pair_dt, 2e-3, 0.0, bisect_why),
        chain_dt_bisection_over_eigen=q(1.0, 2e-3, 0.0, bisect_why),
        block_dt_bisection_over_eigen=q(1.0, 2e-3, 0.0, bisect_why),
        block_elements=q(4163, 0.0, 0.0, "the paper's sample: exact"),
        block_dt_eigen=q((lo + hi) / 2, 0.0, (hi - lo) / 2,
                         "bounded below by the Gershgorin bound (2.16e-4 s, MODEL.md) and above by the pair's limit"),
        paper_bound_over_block_limit=q((paper_bound / hi + paper_bound / lo) / 2, 0.0,
                                       (paper_bound / lo - paper_bound / hi) / 2,
                                       "2 sqrt(m0/ks) over a limit within [Gershgorin, pair]"),
        library_undamped_over_block_limit=q(1.0, 1e-5, 0.0,
            "the library's Lanczos (stops at 1e-7 change per 10 steps) against this case's "
            "300-step Lanczos on the same network"),
        library_damped_over_closed_form=q(1.0, 1e-5, 0.0,
            "the root -r + sqrt(r^2 + 4/w^2), r = 2 h sqrt(m0/k), with this case's w_max: the "
            "eigenvalue's tolerance"),
        block_damped_dt_bisection_over_bound=q(1.0 + (eps - 1e-5) / 2, 0.0, (eps + 1e-5) / 2, damped_why),
        paper_dt_over_damped_bound=q((paper_lo + paper_hi) / 2, 0.0, (paper_hi - paper_lo) / 2,
            "above the pair's damped root (K_block >= K_pair) and below 1: the paper's dt is "
            "stable (Table 2; the default runs of case A and B)"),
    ))


if __name__ == "__main__":
    derive()
