"""The sweep section's numbers on hand-made rows with known answers."""
import json
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rockdem_report import sweep as sw  # noqa: E402

PAPER = json.loads((Path(__file__).resolve().parents[1] / "paper_values.json").read_text())


class Sweep(unittest.TestCase):
    def test_localisation_cells_keep_their_stage_column_when_a_stage_is_missing(self):
        def x(units, share, cls):
            return {"units": units, "largest_share": share, "class": cls}
        stages = [("5% of breaks", 0.005, x(1, 1.0, "n/a"), "n/a"),
                  ("20% of breaks", 0.0055, x(1, 0.99, "oblique plane"), "oblique plane"),
                  ("50% of breaks", 0.006, x(3, 0.5, "diffuse"), "diffuse"),
                  ("end of run", 0.01, x(7, 0.25, "diffuse"), "diffuse")]
        self.assertEqual(sw.localisation_cells(stages),
                         ["1 / 1.00 / n/a", "1 / 0.99 / oblique plane", "3 / 0.50 / diffuse", "n/a",
                          "7 / 0.25 / diffuse"])

    def test_relative_change(self):
        self.assertAlmostEqual(sw.rel_change(1.1, 1.0), 0.1, places=15)
        self.assertIsNone(sw.rel_change(None, 1.0))
        self.assertIsNone(sw.rel_change(1.0, 0.0))

    def test_misfit_is_zero_on_the_paper_and_grows_with_deviation(self):
        pv = PAPER["values"]
        exact = {"a": {"E": pv["youngs_modulus_pa"]["value"], "drop": pv["strain_at_drop_a"]["value"]},
                 "b": {"drop": pv["strain_at_drop_b"]["value"]}, "ratio": pv["strength_ratio_b_over_a"]["value"]}
        m, devs = sw.paper_misfit(exact, PAPER)
        self.assertEqual(m, 0.0)
        off = json.loads(json.dumps(exact))
        off["a"]["E"] *= 1.10  # one of four quantities 10% off: mean 2.5%
        m, devs = sw.paper_misfit(off, PAPER)
        self.assertAlmostEqual(m, 0.025, places=12)
        missing = dict(exact, ratio=None)
        self.assertIsNone(sw.paper_misfit(missing, PAPER)[0])

    def test_headline_reads_a_named_definition(self):
        s = {"youngs_modulus_pa": 1.0, "peak_stress_pa": 2.0, "strain_at_drop": -1,
             "by_definition": {"end_layers/envelope": {"youngs_modulus_pa": 3.0, "peak_stress_pa": 4.0,
                                                       "strain_at_drop": 0.005}}}
        self.assertEqual(sw.headline_of(s), {"E": 1.0, "peak": 2.0, "drop": None})
        self.assertEqual(sw.headline_of(s, "end_layers/envelope"), {"E": 3.0, "peak": 4.0, "drop": 0.005})

    def test_status_names_why_and_where_a_run_stopped(self):
        # the message as lib/src/driver/run.cpp writes it for the energy watchdog
        s = {"status": "failed", "steps": 270, "message": "energy balance violated at step 270 "
             "(strain 2.6999999990537597e-05): kinetic + elastic + dissipated = 1 J"}
        self.assertEqual(sw.status_of(s), "creates energy at e = 2.7e-05")
        nan = {"status": "failed", "steps": 230, "message": "non-finite force of element 16 at step 230"}
        self.assertEqual(sw.status_of(nan), "failed at step 230")
        self.assertEqual(sw.status_of({"status": "completed"}), "completed")

    def test_energy_creation_is_found_in_the_ledger(self):
        import numpy as np
        z = np.zeros(4)
        curve = {"strain_wall_gap": np.array([0.0, 1e-4, 2e-4, 3e-4]),
                 "wall_work_j": np.array([0.0, 1.0, 2.0, 3.0]),
                 "kinetic_translation_j": np.array([0.0, 0.5, 4.5, 9.0]),  # held > 2 x work from row 2
                 "kinetic_rotation_j": z, "elastic_stored_j": np.array([0.0, 0.4, 0.5, 0.5]),
                 "viscous_dissipated_j": z, "friction_dissipated_j": z, "break_released_j": z}
        self.assertEqual(sw.energy_created_at(curve), 2e-4)
        curve["kinetic_translation_j"] = np.array([0.0, 0.5, 1.4, 2.9])  # within the ledger's error
        self.assertIsNone(sw.energy_created_at(curve))


if __name__ == "__main__":
    unittest.main()
