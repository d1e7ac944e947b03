"""Case 18's expected values (its README:
"The laboratory's tests: confined compression, direct tension, the Brazilian disc").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
from derivation import PAPER, q, write  # noqa: E402


def derive():
    # the paper's element, damped, walls as the cases'; three small samples (README)
    p = dict(PAPER, hn=0.2, hs=0.2, hr=0.2, dt=1.0e-4, mu_wall=0.6, wall_factor=1.0,
             grid_x=9, grid_z=19, pressure=2.0e4, ramp=0.5, strain_rate=1.0e-3,
             axial_strain=1.0e-3, tension_strain=6.0e-4, disc_diameter=3.0, disc_thickness=1.0,
             disc_strain=5.0e-4, centre_radius_over_d=0.15, control_stiffness=0.03,
             control_arc=math.pi / 3)
    # the bulk lattice (README): C11 = a^2 (kn + ks) / V, C12 = a^2 (kn - ks) / (2 V), a = 2 r0,
    # V = 4 sqrt(2) r0^3: nu = C12 / (C11 + C12) = 0 for kn = ks
    quasi = ("the quasi-static requirement of case 13 (0.5%): the damped transients of the ramp and "
             "of the start have decayed (many transits, L / c ~ 0.01 s), geometric terms O(strain) ~ 1e-3")
    ctrl = f"a static model with every stiffness {p['control_stiffness']:.0%} off moves the ratio by 3%: rejected"
    write("18_laboratory", p, dict(
        confined_bonds_broken=q(0.0, 0.0, 0.0, "p and the platens' 1e-3 strain stay below the first break: none breaks"),
        confined_platen_force_during_ramp=q(0.0, 0.0, 0.0,
            "during the ramp the platens follow the end layers at touching distance: no overlap, no force"),
        confined_lateral_stress_deviation=q(0.0, 0.0, 1e-9 * p["pressure"],
            "after the ramp, while the platens load, the membrane applies p exactly (round-off of p x 1)"),
        confined_membrane_force_over_p_area=q(0.0, 0.0, 1e-12,
            "each face's membrane forces sum to p times its area now, computed here from the positions: round-off"),
        confined_static_residual=q(0.0, 0.0, 1e-12, "|K q - f| / |f| of the CG solve: its tolerance 1e-13"),
        confined_lateral_x_ratio=q(1.0, 0.005, 0.0, "dynamic over static lateral strain at the end of the ramp of p on all six faces (the platens untouched): " + quasi + "; " + ctrl),
        confined_lateral_y_ratio=q(1.0, 0.005, 0.0, "the same along y (the x-y symmetric block)"),
        confined_axial_ratio=q(1.0, 0.005, 0.0,
            "dynamic over static axial strain (the end layers' mean centres) under p on all six faces: " + quasi + "; " + ctrl),
        confined_loading_bonds_broken=q(0.0, 0.0, 0.0, "the axial loading to 1e-3 stays elastic"),
        confined_poisson_difference=q(0.0, 0.0, 0.005,
            "Poisson's ratio of the platens' loading, dynamic minus static: the lateral strains are ~1e-6 "
            "here (nu ~ 0, the bulk's C12 = 0 for kn = ks), so an absolute 0.005 (0.5% of the axial strain)"),
        tension_bonds_broken=q(0.0, 0.0, 0.0, "the pull stops well before the first break"),
        tension_modulus_ratio=q(1.0, 0.005, 0.0, "dynamic over static modulus with the end layers held: " + quasi + "; " + ctrl),
        disc_bonds_broken=q(0.0, 0.0, 0.0, "the disc stops before its first break"),
        disc_slope_ratio=q(1.0, 0.005, 0.0, "dynamic over static load-displacement slope: " + quasi + "; " + ctrl),
        disc_centre_static_over_hondros=q(1.0, 0.05, 0.0,
            "the static network's centre sigma_xx / P over Hondros' point-load field averaged over the same "
            "elements: the disc's boundary is known to within 2 r0 - r0 sqrt 2 = 0.3 r0 on each side and the load "
            "enters over a row of spheres, O(r0 / D) = 1.7% each at D = 3 m (30 elements across); 5% (at D = 1.5 m "
            "the ratio is 0.89: the discretisation's size is seen, README) Control: the field of a load spread over "
            "60 degrees of arc (Hondros: x sin(2 alpha) / (2 alpha) = 0.83) is rejected"),
        disc_centre_dynamic_over_static=q(1.0, 0.01, 0.0,
            "the dynamic run's centre stress over the static one, each per its own load: quasi-static, "
            "the dynamic state's geometry moved by O(strain) = 2e-3, damping offsets 1e-3 of the bond forces"),
    ))


if __name__ == "__main__":
    derive()
