"""Reading a rockdem run folder: CSV with '#' provenance lines, summary.json, VTU snapshots."""
import json
import re
import tomllib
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
    """A VTK XML UnstructuredGrid read by VTK's own reader (python3-vtk9): dict with 'points'
    (n, 3), 'lines' (m, 2) when the cells are lines (cracks), every PointData and CellData
    array by name, and 'comment', the provenance line (VTK's reader skips XML comments)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    path = Path(path)
    with path.open() as f:
        head = f.read(4096)
    m = re.search(r"<!--(.*?)-->", head, re.S)
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    if reader.GetErrorCode() or grid is None:
        raise ValueError(f"{path}: not a readable VTK UnstructuredGrid")
    out = {"comment": m.group(1).strip() if m else ""}
    for data in (grid.GetPointData(), grid.GetCellData()):
        for k in range(data.GetNumberOfArrays()):
            out[data.GetArrayName(k)] = vtk_to_numpy(data.GetArray(k))
    points = grid.GetPoints()
    out["points"] = vtk_to_numpy(points.GetData()).reshape(-1, 3) if points else np.zeros((0, 3))
    cells = grid.GetCells()
    conn = vtk_to_numpy(cells.GetConnectivityArray()) if cells else np.zeros(0, dtype=np.int64)
    if grid.GetNumberOfCells() and conn.size == 2 * grid.GetNumberOfCells():
        out["lines"] = conn.reshape(-1, 2).astype(np.int64)
    else:
        out["lines"] = np.zeros((0, 2), dtype=np.int64)
    return out


def read_pvd(path):
    """[(time, {part: file})] in the order written (a ParaView collection file: VTK has no
    reader of its own for it, so it is read as the small XML it is)."""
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
    with open(path, "rb") as f:
        return tomllib.load(f)


ABSENT_STRAINS = ("strain_at_drop", "first_break_strain")


def absent_as_none(summary):
    """summary.json with the strains a curve does not have (no drop, no break) as None: rockdem
    writes them as null; run folders of earlier versions hold -1.0 there."""
    for d in [summary, *summary.get("by_definition", {}).values()]:
        for k in ABSENT_STRAINS:
            if k in d and d[k] is not None and d[k] < 0:
                d[k] = None
    return summary


class Run:
    """One run folder, lazily loaded."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.summary = absent_as_none(json.loads((self.folder / "summary.json").read_text()))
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
