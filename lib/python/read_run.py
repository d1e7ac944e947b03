"""Reading a run folder into numpy: rockdem.read_run(dir).

    run = rockdem.read_run("runs/case_a")
    run.curve["strain_wall_gap"], run.curve["stress_top_envelope_pa"]   # stress_strain.csv
    run.breaks["step"], run.breaks["i"], run.breaks["j"]                  # breaks.csv
    run.summary["peak_stress_pa"], run.case["loading"]["final_strain"]   # summary.json, case.toml
    snap = run.snapshots[-1]; snap.strain, snap.elements["position"], snap.pairs["fn_n"]
    run.damage()                     # per element, the share of its initial bonds broken
"""
import json as _json
import tomllib as _tomllib
import xml.etree.ElementTree as _xml
from pathlib import Path as _Path

import numpy as _np

# columns that hold counts or indices (the others are floats)
_INTEGER_COLUMNS = {"step", "i", "j", "intact_bonds", "contacts", "bonded"}


def read_csv(path):
    """A rockdem CSV (its '#' provenance lines, then a header) as a numpy structured array, one
    field per column, integers for counts and indices; (array, the '#' lines)."""
    comments, rows, header = [], [], None
    with open(path) as f:
        for line in f:
            if line.startswith("#") and header is None:
                comments.append(line[1:].strip())
            elif header is None:
                header = line.strip().split(",")
            elif line.strip():
                rows.append(line.strip().split(","))
    if header is None:
        raise ValueError(f"{path}: no header line")
    dtype = [(n, _np.int64 if n in _INTEGER_COLUMNS else _np.float64) for n in header]
    out = _np.empty(len(rows), dtype=dtype)
    for k, (name, _) in enumerate(dtype):
        out[name] = [r[k] for r in rows]
    return out, comments


def _vtu_arrays(path):
    """The point (or cell) data and the points of a snapshot's VTU file, as numpy arrays."""
    root = _xml.parse(path).getroot()
    piece = root.find("UnstructuredGrid/Piece")
    out = {}
    for section in ("Points", "PointData", "CellData"):
        node = piece.find(section)
        if node is None:
            continue
        for a in node.findall("DataArray"):
            kind = _np.float64 if a.get("type").startswith("Float") else _np.int64
            v = _np.array((a.text or "").split(), dtype=kind)
            c = int(a.get("NumberOfComponents", "1"))
            out[a.get("Name")] = v.reshape(-1, c) if c > 1 else v
    return out


class Snapshot:
    """One snapshot of a run: `index`, `time` (s), `step`, `strain` (nominal); `elements` (the
    VTU's arrays: position, rotation, velocity, radius, element_id, broken_bonds, intact_bonds,
    cluster_id, unit_id, ...), `cracks` (position of both ends of each broken bond, break_step)
    and `pairs` (pairs_NNNN.csv: i, j, bonded, fn_n, fs_n), each read when first asked for."""

    def __init__(self, folder, index, time, elements_file, cracks_file):
        self.folder, self.index, self.time = folder, index, time
        self.elements_file, self.cracks_file = elements_file, cracks_file
        self.pairs_file = f"pairs_{index:04d}.csv"
        self._cache = {}
        first = (folder / self.pairs_file).read_text().split("\n", 2)[1]  # "# step N, strain E"
        step, strain = first.lstrip("# ").split(", ")
        self.step, self.strain = int(step.split()[1]), float(strain.split()[1])

    def _read(self, name, reader):
        if name not in self._cache:
            self._cache[name] = reader()
        return self._cache[name]

    @property
    def elements(self):
        """elements_NNNN.vtu: position (n, 3) and the point data arrays, by name."""
        return self._read("elements", lambda: _vtu_arrays(self.folder / self.elements_file))

    @property
    def cracks(self):
        """cracks_NNNN.vtu: position (both ends of each broken bond) and break_step."""
        return self._read("cracks", lambda: _vtu_arrays(self.folder / self.cracks_file))

    @property
    def pairs(self):
        """pairs_NNNN.csv as a structured array: i, j, bonded, fn_n, fs_n."""
        return self._read("pairs", lambda: read_csv(self.folder / self.pairs_file)[0])

    def __repr__(self):
        return f"<rockdem.Snapshot {self.index}: step {self.step}, strain {self.strain:g}>"


class RunFolder:
    """A run folder read by read_run(): `curve` (stress_strain.csv) and `breaks` (breaks.csv)
    as numpy structured arrays with the files' column names, `summary` (summary.json, None for
    absent values) and `case` (case.toml) as dicts, `provenance` (the CSVs' '#' line),
    `snapshots` (a list of Snapshot, in the order of snapshots.pvd), `centres` (centres.csv of
    a sample of given centres, else None)."""

    def __init__(self, folder):
        self.folder = _Path(folder)
        if not (self.folder / "case.toml").exists():
            raise FileNotFoundError(f"{self.folder}: no case.toml: not a rockdem run folder")
        self.case = _tomllib.loads((self.folder / "case.toml").read_text())
        s = self.folder / "summary.json"
        self.summary = _json.loads(s.read_text()) if s.exists() else None
        self.curve, comments = read_csv(self.folder / "stress_strain.csv")
        self.provenance = comments[0] if comments else ""
        self.breaks = read_csv(self.folder / "breaks.csv")[0]
        c = self.folder / "centres.csv"
        self.centres = None
        if c.exists():
            a = read_csv(c)[0]
            self.centres = _np.stack([a["x"], a["y"], a["z"]], axis=1)
        self.snapshots = []
        pvd = self.folder / "snapshots.pvd"
        if pvd.exists():
            sets = _xml.parse(pvd).getroot().findall("Collection/DataSet")
            elements = [d for d in sets if d.get("part") == "0"]
            cracks = [d for d in sets if d.get("part") == "1"]
            for k, (e, c_) in enumerate(zip(elements, cracks)):
                index = int(e.get("file").split("_")[1].split(".")[0])
                self.snapshots.append(Snapshot(self.folder, index, float(e.get("timestep")),
                                               e.get("file"), c_.get("file")))

    @property
    def elements(self):
        """The number of elements of the sample."""
        if self.summary is not None:
            return int(self.summary["elements"])
        if self.snapshots:
            return len(self.snapshots[0].elements["element_id"])
        raise ValueError(f"{self.folder}: neither summary.json nor a snapshot gives the element count")

    def broken_bonds(self, step=None):
        """Per element, how many of its initial bonds broke by the end of `step` (default: the
        whole run), from breaks.csv (each break counts for both its elements)."""
        b = self.breaks if step is None else self.breaks[self.breaks["step"] <= step]
        n = self.elements
        return _np.bincount(b["i"], minlength=n) + _np.bincount(b["j"], minlength=n)

    def initial_bonds(self):
        """Per element, its bonds at t = 0: intact_bonds + broken_bonds of any snapshot."""
        if not self.snapshots:
            raise ValueError(f"{self.folder}: no snapshot gives the elements' initial bonds")
        e = self.snapshots[0].elements
        return e["intact_bonds"] + e["broken_bonds"]

    def damage(self, step=None):
        """Per element, the share of its initial bonds broken by the end of `step` (default:
        the whole run); 0 for an element that had none."""
        initial = self.initial_bonds()
        return _np.divide(self.broken_bonds(step), initial, out=_np.zeros(len(initial)), where=initial > 0)

    def __repr__(self):
        status = self.summary["status"] if self.summary else "no summary"
        return (f"<rockdem.RunFolder {str(self.folder)!r}: {self.case.get('name')}, {status}, {len(self.curve)} rows, "
                f"{len(self.breaks)} breaks, {len(self.snapshots)} snapshots>")


def read_run(folder):
    """A run folder as numpy arrays and dicts (RunFolder): the curve, the breaks, the summary,
    the case, the snapshots and per-element damage."""
    return RunFolder(folder)
