"""Reading a rockdem run folder: CSV with '#' provenance lines, summary.json, ASCII VTU."""
import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np


def read_csv(path):
    """Returns (dict name -> numpy array, list of '#' comment lines)."""
    path = Path(path)
    comments, header, rows = [], None, []
    with path.open() as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("#"):
                comments.append(line[1:].strip())
            elif header is None:
                header = line.split(",")
            elif line:
                rows.append(line)
    if header is None:
        raise ValueError(f"{path}: no header line")
    if rows:
        data = np.loadtxt(rows, delimiter=",", ndmin=2)
    else:
        data = np.zeros((0, len(header)))
    return {h: data[:, k] for k, h in enumerate(header)}, comments


def read_vtu(path):
    """ASCII VTK XML UnstructuredGrid: dict with 'points' (n,3), 'connectivity' (m,2) when there
    are cells, and every PointData / CellData array by name, plus 'comment'."""
    path = Path(path)
    text = path.read_text()
    m = re.search(r"<!--(.*?)-->", text, re.S)
    root = ET.fromstring(text)
    out = {"comment": m.group(1).strip() if m else ""}
    piece = root.find("UnstructuredGrid/Piece")
    for arr in piece.iter("DataArray"):
        name = arr.get("Name")
        ncomp = int(arr.get("NumberOfComponents", "1"))
        kind = arr.get("type", "Float64")
        dtype = np.int64 if kind.startswith(("Int", "UInt")) else float
        body = (arr.text or "").split()
        vals = np.array(body, dtype=dtype)
        if ncomp > 1:
            vals = vals.reshape(-1, ncomp)
        out[name] = vals
    out["points"] = out.get("position", np.zeros((0, 3))).reshape(-1, 3)
    conn = out.get("connectivity", np.zeros(0, dtype=np.int64))
    offs = out.get("offsets", np.zeros(0, dtype=np.int64))
    if conn.size and offs.size and conn.size == 2 * offs.size:  # line cells (cracks)
        out["lines"] = conn.reshape(-1, 2)
    else:
        out["lines"] = np.zeros((0, 2), dtype=np.int64)
    return out


def read_pvd(path):
    """[(time, {part: file})] in the order written."""
    root = ET.parse(path).getroot()
    steps = {}
    order = []
    for ds in root.iter("DataSet"):
        t = float(ds.get("timestep"))
        if t not in steps:
            steps[t] = {}
            order.append(t)
        steps[t][int(ds.get("part"))] = ds.get("file")
    return [(t, steps[t]) for t in order]


def read_case_toml(path):
    try:
        import tomllib
    except ImportError:  # python < 3.11
        return {}
    with open(path, "rb") as f:
        return tomllib.load(f)


class Run:
    """One run folder, lazily loaded."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.summary = json.loads((self.folder / "summary.json").read_text())
        self.name = self.summary.get("name", self.folder.name)
        self._curve = self._breaks = None
        self._snaps = {}
        self._pairs = {}
        self.case = read_case_toml(self.folder / "case.toml") if (self.folder / "case.toml").exists() else {}

    @property
    def curve(self):
        if self._curve is None:
            self._curve, self.provenance = read_csv(self.folder / "stress_strain.csv")
        return self._curve

    @property
    def breaks(self):
        if self._breaks is None:
            self._breaks, _ = read_csv(self.folder / "breaks.csv")
        return self._breaks

    def snapshots(self):
        """[(index, time, strain)] of the snapshots (strain = strain_rate * time, the wall gap)."""
        pvd = self.folder / "snapshots.pvd"
        if not pvd.exists():
            return []
        rate = self.strain_rate()
        out = []
        for t, parts in read_pvd(pvd):
            m = re.search(r"(\d+)\.vtu$", parts[0])
            out.append((int(m.group(1)), t, rate * t))
        return out

    def strain_rate(self):
        return float(self.case.get("loading", {}).get("strain_rate", 1e-3))

    def elements(self, k):
        key = ("e", k)
        if key not in self._snaps:
            self._snaps[key] = read_vtu(self.folder / f"elements_{k:04d}.vtu")
        return self._snaps[key]

    def cracks(self, k):
        key = ("c", k)
        if key not in self._snaps:
            self._snaps[key] = read_vtu(self.folder / f"cracks_{k:04d}.vtu")
        return self._snaps[key]

    def pairs(self, k):
        if k not in self._pairs:
            self._pairs[k], _ = read_csv(self.folder / f"pairs_{k:04d}.csv")
        return self._pairs[k]

    def radius(self):
        return float(self.case.get("sample", {}).get("radius", 0.05))

    def material(self, key, default):
        return float(self.case.get("material", {}).get(key, default))
