"""One run's own fracture, stage by stage, from its snapshots: the paper's stages (Sec. 4.2:
elastic, stress concentrating before the peak, during the drop, after it) mapped onto this
run by its own peak and drop, and what the paper says of each stage measured on the elements:
rotation among the elements free to turn, neighbours turning opposite ways, stress against
rotation, stress at the corners, shear on the friction line.

Free to turn: an element with no intact bond left (under the paper cases' reading,
held_while_bonded, the others are held; lib/MODEL.md, "Constrained rotation")."""
import numpy as np

from . import analysis as an
from . import localisation as lo

# The paper's stages as shares of its own drop strain (A: 0.00572), so that each maps to the
# same place on our curve: elastic e < 0.003 (0.52), stress concentrating e ~ 0.00498 (0.87).
ELASTIC_SHARE = 0.003 / 0.00572
CONCENTRATING_SHARE = 0.00498 / 0.00572
PAPER_STRAINS = {"case_a": {"elastic": 0.00300, "before the peak": 0.00498, "during the drop": 0.00571,
                            "after the drop": 0.00590},
                 "case_b": {"elastic": 0.00300, "before the peak": 0.00490, "during the drop": 0.00500,
                            "after the drop": 0.00600}}
STAGES = ("elastic", "before the peak", "during the drop", "after the drop", "end of run")
ROTATION_PERCENTILE = 99
EDGE_R0 = 2.0      # "corner" elements: within 2 r0 of an edge where an end face meets a side
SLIDING = 0.9      # a contact on the friction line: |fs| >= 0.9 mu fn


class Fracture:
    """The run's stages and the per-element measures at its snapshots."""

    def __init__(self, run):
        self.run = run
        c = run.curve
        self.e, self.s, self.steps = c["strain_wall_gap"], c["stress_top_envelope_pa"], c["step"]
        pk = an.peak(self.e, self.s)
        end = an.first_below_after_peak(self.e, self.s, an.DROP_END_FRACTION)
        half = an.first_below_after_peak(self.e, self.s, 0.5)
        self.peak_step = int(self.steps[pk[0]]) if pk else None
        self.peak_strain = float(self.e[pk[0]]) if pk else None
        self.half_step = int(self.steps[half[0]]) if half else None
        self.end_step = int(self.steps[end[0]]) if end else None
        self.drop_strain = float(self.e[half[0]]) if half else None
        dt = float(run.summary.get("time_step_s", 1e-4))
        self.dt = dt
        self.snaps = [(k, t, e, int(round(t / dt))) for k, t, e in run.snapshots()]
        grid = run.case.get("sample", {}).get("grid")
        self.r0 = run.radius()
        self.pos, self.bonds = lo.fcc_block(grid, self.r0)
        b = run.breaks
        self.which = lo.bond_indices(self.bonds, len(self.pos), b["i"].astype(np.int64), b["j"].astype(np.int64))
        self.break_step = b["step"]

    def stage_snapshots(self):
        """{stage: (snapshot index, strain, step)}: elastic, the last snapshot at most the
        paper's elastic share of the drop strain; before the peak, the snapshot nearest the
        paper's share of it and before the peak; during the drop, the first at or after the
        stress fell below half the peak; after the drop, the first at or after its end (the
        stress below 10% of the peak); the end of the run."""
        out = {}
        if self.drop_strain is None or not self.snaps:
            return out
        el = [x for x in self.snaps if x[2] <= ELASTIC_SHARE * self.drop_strain + 1e-12]
        if el:
            out["elastic"] = el[-1]
        pre = [x for x in self.snaps if x[3] < self.peak_step]
        if pre:
            out["before the peak"] = min(pre, key=lambda x: abs(x[2] - CONCENTRATING_SHARE * self.drop_strain))
        for stage, step in (("during the drop", self.half_step), ("after the drop", self.end_step)):
            later = [x for x in self.snaps if step is not None and x[3] >= step]
            if later:
                out[stage] = later[0]
        out["end of run"] = self.snaps[-1]
        return {k: (v[0], v[2], v[3]) for k, v in out.items()}

    def window(self):
        """Snapshots from the peak to the end of the drop (inclusive)."""
        if self.peak_step is None or self.end_step is None:
            return []
        return [(k, e, st) for k, t, e, st in self.snaps if self.peak_step <= st <= self.end_step]

    def intact_count(self, step):
        broken = np.zeros(len(self.bonds), bool)
        sel = (self.break_step < step) & (self.which >= 0)
        broken[self.which[sel]] = True
        keep = self.bonds[~broken]
        return np.bincount(keep.ravel(), minlength=len(self.pos))

    def free(self, step):
        return self.intact_count(step) == 0

    def rotation(self):
        """Largest p99 and largest |phi| (deg) among free elements over the drop window, the
        same over all elements, and the p99 of the rotation gained after the drop (spin)."""
        best = {"p99_free": None, "max_free": None, "max_all": None, "free_share": None, "spin_p99": None}
        for k, e, st in self.window():
            el = self.run.elements(k)
            free = self.free(st)
            rd = el["rotation_deg"]
            best["max_all"] = max(best["max_all"] or 0.0, float(rd.max()))
            if free.sum() >= 20:
                p = float(np.percentile(rd[free], ROTATION_PERCENTILE))
                best["p99_free"] = max(best["p99_free"] or 0.0, p)
                best["max_free"] = max(best["max_free"] or 0.0, float(rd[free].max()))
                best["free_share"] = float(free.mean())
        st = self.stage_snapshots()
        if "after the drop" in st and "end of run" in st and st["end of run"][0] != st["after the drop"][0]:
            a, b = self.run.elements(st["after the drop"][0]), self.run.elements(st["end of run"][0])
            free = self.free(st["end of run"][2])
            if free.sum() >= 20:
                d = np.degrees(np.linalg.norm(b["rotation"] - a["rotation"], axis=1))
                best["spin_p99"] = float(np.percentile(d[free], ROTATION_PERCENTILE))
                best["spin_seconds"] = (st["end of run"][2] - st["after the drop"][2]) * self.dt
        return best

    def correlation(self):
        """Spearman rho of the element's normal force sum against |phi| among free elements, at
        each snapshot of the drop window: [(strain, rho free, n free, rho all)]."""
        out = []
        for k, e, st in self.window():
            el = self.run.elements(k)
            free = self.free(st)
            f, rd = el["normal_force_sum"], el["rotation_deg"]
            rho_f = an.spearman(f[free], rd[free]) if free.sum() >= 20 else None
            out.append((e, rho_f, int(free.sum()), an.spearman(f, rd)))
        return out

    def opposite_neighbours(self):
        """Among neighbouring pairs (a pair of the snapshot's pairs file) of free elements both
        turned by more than 1 degree about x, the share turning in opposite senses, at the end
        of the drop; None without such pairs."""
        st = self.stage_snapshots().get("after the drop")
        if not st:
            return None
        el = self.run.elements(st[0])
        p = self.run.pairs(st[0])
        free = self.free(st[2])
        rx = el["rotation_x"]
        i, j = p["i"].astype(int), p["j"].astype(int)
        turned = free[i] & free[j] & (np.degrees(np.abs(rx[i])) > 1) & (np.degrees(np.abs(rx[j])) > 1)
        if turned.sum() < 20:
            return None
        return float((np.sign(rx[i[turned]]) != np.sign(rx[j[turned]])).mean()), int(turned.sum())

    def corners(self):
        """The corner sites: within EDGE_R0 r0 of an edge where an end face meets a side face."""
        lo_, hi_ = self.pos.min(axis=0), self.pos.max(axis=0)
        d_side = np.minimum(np.minimum(self.pos[:, 0] - lo_[0], hi_[0] - self.pos[:, 0]),
                            np.minimum(self.pos[:, 1] - lo_[1], hi_[1] - self.pos[:, 1]))
        d_end = np.minimum(self.pos[:, 2] - lo_[2], hi_[2] - self.pos[:, 2])
        return (d_side <= EDGE_R0 * self.r0) & (d_end <= EDGE_R0 * self.r0)

    def corner_stress(self):
        """Mean normal force sum of the corner elements (within EDGE_R0 r0 of an edge where an
        end face meets a side face) over the whole block's mean, before the peak; and the
        block's mean after the drop over its mean before the peak."""
        st = self.stage_snapshots()
        if "before the peak" not in st:
            return None
        corner = self.corners()
        f = self.run.elements(st["before the peak"][0])["normal_force_sum"]
        out = {"corner_over_mean": float(f[corner].mean() / f.mean()), "corners": int(corner.sum())}
        if "after the drop" in st:
            g = self.run.elements(st["after the drop"][0])["normal_force_sum"]
            out["after_over_before"] = float(g.mean() / f.mean())
        return out

    def sliding_share(self, stage="end of run"):
        """Share of the contacts (pairs not bonded) with fn > 0 on the friction line, at a stage."""
        st = self.stage_snapshots().get(stage)
        if not st:
            return None
        p = self.run.pairs(st[0])
        mu = self.run.material("friction", 0.6)
        c = (p["bonded"] == 0) & (p["fn_n"] > 0)
        if c.sum() < 20:
            return None
        return float((np.abs(p["fs_n"][c]) >= SLIDING * mu * p["fn_n"][c]).mean()), int(c.sum())

    def first_breaks(self, cohesion, first=20, corner_first=0.05):
        """Share of the first `first` breaks that are weak bonds (cohesion below c); and of the
        first `corner_first` of the other breaks, the share at corner sites (either element
        within EDGE_R0 r0 of an end face's edge), beside the corner sites' share of the elements."""
        b = self.run.breaks
        order = np.argsort(b["step"], kind="stable")
        weak = b["cohesion_n"][order] < cohesion * (1 - 1e-12)
        n = min(first, len(order))
        corner = self.corners()
        strong = order[~weak]
        m = max(1, int(corner_first * len(strong)))
        i, j = b["i"][strong[:m]].astype(int), b["j"][strong[:m]].astype(int)
        return {"weak_share_first": float(weak[:n].mean()) if n else None, "first": n,
                "corner_share": float((corner[i] | corner[j]).mean()), "corner_sites": float(corner.mean()),
                "strong_counted": m}
