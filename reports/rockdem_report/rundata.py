"""The small data of one run that the readings section needs, made from its run folder and
kept in reports/readings/<reading>/<run>.json (committed), so that the report can be made again
without the runs: the headline numbers under every definition, the peak and the end of the drop,
the largest rotation in the drop, and per stage of the fracture the units and the pattern class
(pattern.py)."""
import json
from pathlib import Path

import numpy as np

from . import analysis as an
from . import localisation as lo
from . import pattern as pt
from .runio import Run

FORMAT = 1


def extract(folder):
    r = Run(folder)
    s = r.summary
    c = r.curve
    e, st, steps = c["strain_wall_gap"], c["stress_top_envelope_pa"], c["step"]
    pk = an.peak(e, st)
    end = an.first_below_after_peak(e, st, an.DROP_END_FRACTION)
    peak_step = int(steps[pk[0]]) if pk else None
    end_step = int(steps[end[0]]) if end else None
    out = {"format": FORMAT, "name": s.get("name"), "seed": s.get("seed"), "status": s.get("status"),
           "message": s.get("message", ""), "options": s.get("options", {}), "elements": s.get("elements"),
           "bonds_initial": s.get("bonds_initial"), "version": s.get("version"),
           "by_definition": s.get("by_definition", {}),
           "youngs_modulus_pa": s.get("youngs_modulus_pa"), "peak_stress_pa": s.get("peak_stress_pa"),
           "strain_at_peak": s.get("strain_at_peak"), "strain_at_drop": s.get("strain_at_drop"),
           "bonds_broken_final": s.get("bonds_broken_final"),
           "peak_step": peak_step, "drop_end_step": end_step,
           "drop_end_strain": float(e[end[0]]) if end else None,
           "max_rotation_drop_deg": (an.max_in_window(steps, c["max_rotation_deg"], peak_step, end_step)
                                     if end else None),
           "cracking_duration_s": None, "stages": []}
    for k in ("strain_at_drop",):
        if out[k] is not None and out[k] < 0:
            out[k] = None
    b = r.breaks
    grid = r.case.get("sample", {}).get("grid")
    if len(b["step"]):
        t0, t1 = an.central_span(b["time_s"], 0.9)
        out["cracking_duration_s"] = float(t1 - t0)
    if grid and len(b["step"]):
        r0 = r.radius()
        pos, bonds = lo.fcc_block(grid, r0)
        which = lo.bond_indices(bonds, len(pos), b["i"].astype(np.int64), b["j"].astype(np.int64))
        lo_, hi_ = pos.min(axis=0), pos.max(axis=0)
        axis = (0.5 * (lo_[0] + hi_[0]), 0.5 * (lo_[1] + hi_[1]))
        zmid = 0.5 * (lo_[2] + hi_[2])
        dt = float(s.get("time_step_s", 1e-4))
        weak = b["cohesion_n"] < r.material("cohesion", 127.0) * (1 - 1e-12)
        for label, step in lo.stage_steps(b["step"], end_step, int(s["steps"])):
            sel = (b["step"] < step) & (which >= 0)
            broken = np.zeros(len(bonds), bool)
            broken[which[sel]] = True
            nu, largest = lo.unit_numbers(lo.units(len(pos), bonds, ~broken))
            mids = 0.5 * (pos[bonds[broken, 0]] + pos[bonds[broken, 1]])
            cls = pt.classify(mids, pos, axis, zmid)
            bot, mid, top = an.end_fractions(mids, lo_[2], hi_[2]) if len(mids) else (None, None, None)
            out["stages"].append({"stage": label, "step": int(step), "strain": r.strain_rate() * dt * step,
                                  "breaks": int(broken.sum()), "weak_breaks": int((weak & (b["step"] < step)).sum()),
                                  "units": nu, "largest_share": largest, "class": cls["class"],
                                  "shares": cls["shares"], "tilt_deg": cls["tilt_deg"],
                                  "angle_deg": cls["angle_deg"], "thirds": [bot, mid, top]})
    return out


def write(folder, path, of=extract):
    """of(folder), the run's small data, written whole into path (a temporary file renamed)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.part")
    tmp.write_text(json.dumps(of(folder), indent=1, sort_keys=True) + "\n")
    tmp.replace(path)


def collect(runs_into, data_into, of=extract):
    """Small data of(folder) for every finished run under runs_into/<variant>/<run>/ into
    data_into/<variant>/<run>.json (made again when the run's summary is newer)."""
    runs_into, data_into = Path(runs_into), Path(data_into)
    if not runs_into.is_dir():
        return
    for summary in sorted(runs_into.glob("*/*/summary.json")):
        folder = summary.parent
        if json.loads(summary.read_text()).get("status") not in ("completed", "failed"):
            continue
        out = data_into / folder.parent.name / (folder.name + ".json")
        if not out.exists() or out.stat().st_mtime < summary.stat().st_mtime:
            write(folder, out, of)


def load(data_into):
    """{variant: {run name: data}}."""
    out = {}
    for f in sorted(Path(data_into).glob("*/*.json")):
        out.setdefault(f.parent.name, {})[f.stem] = json.loads(f.read_text())
    return out
