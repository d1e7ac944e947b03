#!/usr/bin/python3
"""The mechanism study's small data (reports/mechanism/mechanism.json) from run folders:
where and how the first bonds break, how far the damage around each broken weak bond spreads
before the peak, how much the elements at weak bonds turn, and how loaded the bonds around them
are, for case B (and A) under each reading of constrained rotation. Usage:

    /usr/bin/python3 reports/mechanism/make_mechanism.py LABEL=RUN_FOLDER ... [--out FILE]

LABEL is <case>_<reading> (b_none, b_held, b_bm, a_held, ...). The runs are full cases A or B,
with snapshots before the peak (output.snapshot_strains; reports/mechanism/README.md gives the
command lines). Every number is computed from the folder's breaks.csv, stress_strain.csv,
summary.json and snapshots (elements_*.vtu, pairs_*.csv), with the t = 0 block and its weak-bond
draw rebuilt as the library builds them (lib/src/model/sample.cpp: the fcc block; gsl_rng_mt19937 and
a partial Fisher-Yates for the weak bonds, checked here against every break's cohesion).
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from rockdem_report import localisation as L  # noqa: E402
from rockdem_report import runio  # noqa: E402
from rockdem_report import weak_bonds  # noqa: E402

RADII_R0 = (2.0, 4.0)   # the damage around a broken weak bond: breaks within 2 r0 and 4 r0
FIRST = 50              # the first breaks described one by one


def snapshots(folder):
    """[(step, strain, elements file, pairs file)] of a run's snapshots, in order."""
    out = []
    for f in sorted(folder.glob("pairs_*.csv")):
        with f.open() as h:
            h.readline()
            step_line = h.readline()  # "# step N, strain e"
        parts = step_line.strip("# \n").replace(",", "").split()
        out.append((int(parts[1]), float(parts[3]), folder / f.name.replace("pairs_", "elements_").replace(".csv", ".vtu"), f))
    return out


def analyse(folder, label):
    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text())
    case = runio.read_case_toml(folder / "case.toml")
    r0 = case["sample"]["radius"]
    c0 = case["material"]["cohesion"]
    mu = case["material"]["friction"]
    pos, bonds = L.fcc_block(case["sample"]["grid"], r0)
    n, nb = len(pos), len(bonds)
    coh = weak_bonds.cohesions(nb, c0, case["sample"].get("weak_fraction", 0.0), case["sample"].get("weak_seed", 0))
    weak = coh < c0
    mids = 0.5 * (pos[bonds[:, 0]] + pos[bonds[:, 1]])
    br, _ = runio.read_csv(folder / "breaks.csv")
    bond = L.bond_indices(bonds, n, br["i"].astype(int), br["j"].astype(int))
    keep = bond >= 0  # t = 0 bonds only (every break is one)
    if not np.allclose(coh[bond[keep]], br["cohesion_n"][keep], rtol=1e-12, atol=0):
        raise SystemExit(f"{folder}: the weak-bond draw rebuilt here differs from breaks.csv's cohesions")
    strain = br["strain_wall_gap"][keep]
    bond, fn, fs = bond[keep], br["fn_n"][keep], br["fs_n"][keep]
    peak_strain = summary["strain_at_peak"]
    pre = strain <= peak_strain
    util = (fs - mu * fn) / c0  # the load at the break against a normal bond's strength
    tension = fn <= -coh[bond] / mu
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    corner_r0 = np.min(np.linalg.norm(mids[bond][:, None, :] - corners[None], axis=2), axis=1) / r0
    zrel = (mids[bond][:, 2] - lo[2]) / (hi[2] - lo[2])

    first = [dict(strain=float(strain[k]), weak=bool(weak[bond[k]]), cohesion_share=float(coh[bond[k]] / c0),
                  utilisation=float(util[k]), tension=bool(tension[k]), z_share=float(zrel[k]),
                  corner_distance_r0=float(corner_r0[k])) for k in range(min(FIRST, len(bond)))]

    # the damage around each weak bond broken before the peak: other pre-peak breaks whose
    # t = 0 midpoints lie within R, against the count the same number of breaks spread evenly
    # over the bonds would put there (bonds within R, times the pre-peak breaks' share of bonds)
    pre_bonds = bond[pre]
    broken_pre = np.zeros(nb, bool)
    broken_pre[pre_bonds] = True
    spread = {}
    centres = {"weak": pre_bonds[weak[pre_bonds]], "first 20": bond[:20]}
    for name, at in centres.items():
        rows = {}
        for R in RADII_R0:
            obs, exp = [], []
            for b in at:
                near = np.linalg.norm(mids - mids[b], axis=1) <= R * r0
                near[b] = False
                obs.append(int((near & broken_pre).sum()))
                exp.append(near.sum() * (broken_pre.sum() - 1) / (nb - 1))
            rows[f"{R:g}"] = dict(mean=float(np.mean(obs)) if obs else None,
                                  uniform=float(np.mean(exp)) if exp else None,
                                  ratio=float(np.mean(obs) / np.mean(exp)) if obs and np.mean(exp) > 0 else None,
                                  none_near=float(np.mean(np.array(obs) == 0)) if obs else None)
        spread[name] = dict(count=int(len(at)), within=rows)

    # the normal bonds broken before the peak: how many lie near a weak bond broken before them,
    # and how far from the block's corners they lie
    normal_pre = np.nonzero(pre & ~weak[bond])[0]
    near_weak = {f"{R:g}": 0 for R in RADII_R0}
    for q in normal_pre:
        earlier = bond[:q][weak[bond[:q]]]
        if len(earlier):
            dist = np.linalg.norm(mids[earlier] - mids[bond[q]], axis=1).min() / r0
            for R in RADII_R0:
                near_weak[f"{R:g}"] += int(dist <= R)
    normal_pre_breaks = dict(
        count=int(len(normal_pre)),
        first_strain=float(strain[normal_pre[0]]) if len(normal_pre) else None,
        near_earlier_weak_break={R: (v / len(normal_pre) if len(normal_pre) else None) for R, v in near_weak.items()},
        corner_distance_r0_median=float(np.median(corner_r0[normal_pre])) if len(normal_pre) else None,
        z_share_from_nearer_end_median=float(np.median(np.minimum(zrel[normal_pre], 1 - zrel[normal_pre]))) if len(normal_pre) else None)

    # snapshots: the turn of the elements at weak bonds and the load on the bonds around them
    snaps = []
    weak_elements = np.unique(bonds[weak].ravel())
    for s_step, s_strain, efile, pfile in snapshots(folder):
        if not efile.exists():
            continue
        el = runio.read_vtu(efile)
        rot = np.asarray(el["rotation_deg"], float)
        p, _ = runio.read_csv(pfile)
        pb = L.bond_indices(bonds, n, p["i"].astype(int), p["j"].astype(int))
        ok = pb >= 0
        intact = np.zeros(nb, bool)
        fn_b, fs_b = np.zeros(nb), np.zeros(nb)
        intact[pb[ok]] = p["bonded"][ok] > 0
        fn_b[pb[ok]], fs_b[pb[ok]] = p["fn_n"][ok], p["fs_n"][ok]
        u_b = (fs_b - mu * fn_b) / coh  # utilisation of the bond's own strength, eq. (12)
        u_b = np.maximum(u_b, -fn_b * mu / coh)  # tension: fn <= -c / mu fails too
        broken_weak = np.nonzero(weak & ~intact)[0]
        ring = np.zeros(nb, bool)  # intact normal bonds within 2 r0 of a broken weak bond
        for b in broken_weak:
            ring |= np.linalg.norm(mids - mids[b], axis=1) <= 2.0 * r0
        ring &= intact & ~weak
        normal_intact = intact & ~weak
        elements_bw = np.unique(bonds[broken_weak].ravel()) if len(broken_weak) else np.zeros(0, int)
        snaps.append(dict(
            step=s_step, strain=s_strain, before_peak=bool(s_strain <= peak_strain),
            broken=int((~intact).sum()), broken_weak=int(len(broken_weak)),
            rotation_deg=dict(all_mean=float(rot.mean()), all_p99=float(np.percentile(rot, 99)),
                              weak_elements_mean=float(rot[weak_elements].mean()) if len(weak_elements) else None,
                              broken_weak_elements_mean=float(rot[elements_bw].mean()) if len(elements_bw) else None,
                              broken_weak_elements_max=float(rot[elements_bw].max()) if len(elements_bw) else None),
            utilisation=dict(normal_mean=float(u_b[normal_intact].mean()),
                             normal_p99=float(np.percentile(u_b[normal_intact], 99)),
                             near_broken_weak_mean=float(u_b[ring].mean()) if ring.any() else None,
                             near_broken_weak_p99=float(np.percentile(u_b[ring], 99)) if ring.any() else None,
                             near_broken_weak_bonds=int(ring.sum())),
            compression_n=dict(normal_mean=float(fn_b[normal_intact].mean()),
                               near_broken_weak_mean=float(fn_b[ring].mean()) if ring.any() else None)))

    edges = np.linspace(0.0, max(float(strain.max()) if len(strain) else 0.0, peak_strain) * 1.0001, 141)
    cum = lambda sel: np.searchsorted(np.sort(strain[sel]), edges, side="right").tolist()
    return dict(
        label=label, case=summary["name"], rotation_constraint=summary["options"]["rotation_constraint"],
        peak_stress_pa=summary["peak_stress_pa"], strain_at_peak=peak_strain,
        strain_at_drop=summary["strain_at_drop"], first_break_strain=summary["first_break_strain"],
        bonds=nb, weak_bonds=int(weak.sum()), bonds_broken_final=summary["bonds_broken_final"],
        pre_peak=dict(breaks=int(pre.sum()), weak=int((weak[bond] & pre).sum()),
                      weak_share=float(np.mean(weak[bond][pre])) if pre.any() else None,
                      weak_broken_share_of_weak=float((weak[bond] & pre).sum() / max(1, weak.sum())),
                      normal_utilisation_mean=float(util[pre & ~weak[bond]].mean()) if (pre & ~weak[bond]).any() else None,
                      tension_share=float(tension[pre].mean()) if pre.any() else None,
                      corner_distance_r0_median=float(np.median(corner_r0[pre])) if pre.any() else None),
        first_breaks=first, spread=spread, normal_pre_peak_breaks=normal_pre_breaks, snapshots=snaps,
        curve=dict(strain=edges.tolist(), weak=cum(weak[bond]), normal=cum(~weak[bond])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="LABEL=RUN_FOLDER")
    ap.add_argument("--out", type=Path, default=HERE / "mechanism.json")
    args = ap.parse_args()
    data = {}
    for arg in args.runs:
        label, folder = arg.split("=", 1)
        data[label] = analyse(folder, label)
        print(f"{label}: {data[label]['pre_peak']}", file=sys.stderr)
    tmp = args.out.with_suffix(".json.part")
    tmp.write_text(json.dumps(data, indent=0, sort_keys=True, allow_nan=False) + "\n")
    tmp.replace(args.out)


if __name__ == "__main__":
    main()
