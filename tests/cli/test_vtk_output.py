#!/usr/bin/python3
"""The ParaView output read by VTK itself (python3-vtk9's XML reader): the .pvd series lists
readable files; array names, sizes and values agree with the run's CSV and JSON outputs.

Usage: test_vtk_output.py ROCKDEM CASE_A_TOML WORKDIR
"""
import csv
import json
import re
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

ROCKDEM, CASE_A, WORK = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
VTK_VERTEX, VTK_LINE = 1, 3


def read_vtu(path):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    if r.GetErrorCode() != 0:
        raise RuntimeError(f"VTK could not read {path}")
    return r.GetOutput()


def rows(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    return list(csv.DictReader(lines))


class ParaViewOutput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        t = CASE_A.read_text()
        for k, v in [("grid", "[5, 5, 11]"), ("cohesion", "5.0"), ("final_strain", "0.0008"),
                     ("snapshot_strains", "[0.0002, 0.0005, 0.0008]"), ("snapshot_broken", "[]"), ("snapshot_drop", "[]")]:
            t = re.sub(rf"^{k} = .*$", f"{k} = {v}", t, flags=re.M)
        case = WORK / "vtk_case.toml"
        WORK.mkdir(parents=True, exist_ok=True)
        case.write_text(t)
        cls.run_dir = WORK / "vtk_run"
        subprocess.run([ROCKDEM, "run", case, "--out", cls.run_dir, "--force", "--quiet"], check=True)
        cls.summary = json.loads((cls.run_dir / "summary.json").read_text())
        pvd = ET.parse(cls.run_dir / "snapshots.pvd").getroot()
        cls.datasets = [(float(d.get("timestep")), d.get("part"), d.get("file"))
                        for d in pvd.iter("DataSet")]
        cls.breaks = rows(cls.run_dir / "breaks.csv")

    def test_series_lists_both_parts_at_every_stage(self):
        times = sorted({t for t, _, _ in self.datasets})
        self.assertEqual(len(times), 3)  # the three snapshot strains of the case
        for t in times:
            self.assertEqual(sorted(p for tt, p, _ in self.datasets if tt == t), ["0", "1"])
        for _, _, f in self.datasets:
            self.assertTrue((self.run_dir / f).exists(), f)

    def test_elements_arrays(self):
        n = self.summary["elements"]
        for t, part, f in self.datasets:
            if part != "0":
                continue
            g = read_vtu(self.run_dir / f)
            self.assertEqual(g.GetNumberOfPoints(), n)
            self.assertEqual(g.GetNumberOfCells(), n)
            self.assertTrue(all(g.GetCellType(c) == VTK_VERTEX for c in range(0, n, 17)))
            pd = g.GetPointData()
            for name, comps in [("normal_force_sum", 1), ("rotation", 3), ("rotation_x", 1),
                                ("rotation_deg", 1), ("velocity", 3), ("cluster_id", 1), ("unit_id", 1)]:
                a = pd.GetArray(name)
                self.assertIsNotNone(a, name)
                self.assertEqual(a.GetNumberOfComponents(), comps, name)
                self.assertEqual(a.GetNumberOfTuples(), n, name)
            rot = vtk_to_numpy(pd.GetArray("rotation"))
            self.assertTrue((vtk_to_numpy(pd.GetArray("rotation_x")) == rot[:, 0]).all())

    def test_normal_force_sum_matches_the_pair_table(self):
        """Away from the walls an element's normal_force_sum is the sum of fn over its pairs."""
        g = read_vtu(self.run_dir / "elements_0000.vtu")
        z = vtk_to_numpy(g.GetPoints().GetData())[:, 2]
        fn_sum = vtk_to_numpy(g.GetPointData().GetArray("normal_force_sum"))
        expect = defaultdict(float)
        for r in rows(self.run_dir / "pairs_0000.csv"):
            expect[int(r["i"])] += float(r["fn_n"])
            expect[int(r["j"])] += float(r["fn_n"])
        inner = [e for e in range(len(z)) if z.min() + 0.2 < z[e] < z.max() - 0.2]
        self.assertGreater(len(inner), 50)
        for e in inner:
            self.assertAlmostEqual(fn_sum[e], expect[e], delta=1e-9 * (1 + abs(expect[e])))
        self.assertGreater(max(abs(fn_sum[e]) for e in inner), 1.0)  # the check is not vacuous

    def test_cracks_are_the_broken_bonds_so_far(self):
        dt = 1e-4
        broken_steps = sorted(int(b["step"]) for b in self.breaks)
        self.assertGreater(len(broken_steps), 100)
        for t, part, f in self.datasets:
            if part != "1":
                continue
            g = read_vtu(self.run_dir / f)
            step = round(t / dt)
            expect = sum(1 for s in broken_steps if s <= step)
            self.assertEqual(g.GetNumberOfCells(), expect, f)
            self.assertEqual(g.GetNumberOfPoints(), 2 * expect)
            if expect:
                self.assertTrue(all(g.GetCellType(c) == VTK_LINE for c in range(expect)))
                steps = vtk_to_numpy(g.GetCellData().GetArray("break_step"))
                self.assertEqual(sorted(steps.tolist()), [s for s in broken_steps if s <= step])
                pts = vtk_to_numpy(g.GetPoints().GetData())
                lengths = ((pts[1::2] - pts[0::2]) ** 2).sum(axis=1) ** 0.5
                self.assertTrue(((lengths > 0.05) & (lengths < 0.2)).all())  # neighbours ~2 r0 apart


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
