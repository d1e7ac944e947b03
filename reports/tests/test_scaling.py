"""The scaling model (reports/make_scaling.py) on inputs with known answers."""
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import make_scaling as ms  # noqa: E402

RATES = [(4163, 20.0), (41630, 30.0), (416300, 40.0)]
HALO = {"latency_s": 1e-6, "per_element_s": 2e-9, "pack_s": 3e-9, "unpack_s": 4e-9}


class Model(unittest.TestCase):
    def test_rate_is_the_measured_one_at_each_size_and_between_them_in_log_size(self):
        for e, ns in RATES:
            self.assertEqual(ms.rate_at(RATES, e), ns)
        # a decade is an equal step in log(elements): the middle in log is the mean (1e-12: rounding)
        self.assertAlmostEqual(ms.rate_at(RATES, 4163 * 10 ** 0.5), 25.0, delta=1e-12)
        self.assertEqual(ms.rate_at(RATES, 10), 20.0)   # held beyond the measured sizes
        self.assertEqual(ms.rate_at(RATES, 10 ** 8), 40.0)

    def test_one_process_without_halo_costs_its_pairs_alone(self):
        d = {"processes": 1, "process": [[41630, 0, 250000, 0]]}
        # log2(1) = 0 reductions: exactly pairs x rate
        self.assertAlmostEqual(ms.step_time(d, RATES, HALO, None), 250000 * 30e-9, delta=1e-18)

    def test_the_slowest_process_sets_the_step_with_its_halo_messages_and_the_reduction(self):
        d = {"processes": 4, "process": [[4163, 0, 1000, 0], [4163, 0, 1000, 3]]}
        # the second: 1000 pairs x 20 ns + 3 messages x 1 us (no halo elements), + 2 latencies
        self.assertAlmostEqual(ms.step_time(d, RATES, HALO, None), 1000 * 20e-9 + 3e-6 + 2e-6, delta=1e-15)
        d = {"processes": 2, "process": [[4163, 100, 0, 1]]}
        net = {"latency_s": 5e-6, "bandwidth_Bps": 4.8e9}
        # 1 message, 100 x 48 bytes at 4.8 GB/s = 1 us, pack + unpack 100 x 7 ns, 1 reduction latency
        self.assertAlmostEqual(ms.step_time(d, RATES, HALO, net), 5e-6 + 1e-6 + 0.7e-6 + 5e-6, delta=1e-15)

    def test_the_benchmarks_outputs_are_read(self):
        halo = ms.halo_costs("halo_exchange: 2 processes\n  elements pack\n         1  132.15  4.00  29.55\n"
                             "    100000  9.77  9459.75  5.67\nper message 4.00 us (at 1 element), per element 73.76 ns (48 bytes: 0.65 GB/s)\n")
        # the printed figures in seconds (1e-15 relative: the unit's factor rounds)
        for key, value in {"latency_s": 4.00e-6, "per_element_s": 73.76e-9, "pack_s": 9.77e-9, "unpack_s": 5.67e-9}.items():
            self.assertAlmostEqual(halo[key] / value, 1.0, delta=1e-15, msg=key)
        bench = ("cpu: X\n\nscale series: 200 steps each, 1 thread(s), fastest of 3 round(s)\n"
                 "grid elements pairs wall_s ns/bond-step elem-steps/s peak_rss_mb\n"
                 "  15,  15,  37       4163      22372        0.100        22.40          8.3e+06           40\n"
                 "  31,  31,  75      36038     201000        1.400        35.30          5.1e+06          100\n")
        self.assertEqual(ms.bench_rates(bench), [(4163, 22.4), (36038, 35.3)])
        # the largest sample's peak resident size over its elements: 100 MiB / 36038
        self.assertAlmostEqual(ms.bytes_per_element(bench), 100 * 2 ** 20 / 36038, delta=1e-9)


class Search(unittest.TestCase):
    TEXT = ("rockdem bench: case_a, 5 steps (timed after one step) on 2 processes of 1 thread(s)\n"
            "process   elements    halo     pairs  compute_s     wait_s exchange_s   search_s   ns/bond-step  peak_rss_mb   rss_mb\n"
            "0             1000     100      6000      0.100      0.010      0.001      0.000          34.80        814.0    400.0\n"
            "1             3000     200      6000      0.100      0.010      0.001      0.000          34.80        349.7    300.0\n"
            "all: 0.1 s wall, 24.63 ns per bond-step (...), 33835.3 us per step\n"
            "one contact search: 0.320 s at most, 0.100 s at least over the processes (each its part: ...); "
            "0.03 MB at most to or from one process, 10 bytes per element it holds\n")

    def test_the_benchmarks_search_is_read(self):
        # the slowest process's time over the largest part held (own and halo: 3200 elements)
        c = ms.search_cost(self.TEXT)
        self.assertEqual((c["processes"], c["held"], c["bytes_per_element"]), (2, 3200, 10.0))
        self.assertAlmostEqual(c["per_element_s"], 1e-4, delta=1e-18)

    def test_a_search_is_the_slowest_part_s_elements_bytes_and_messages(self):
        search = {"per_element_s": 1e-6, "bytes_per_element": 100.0}
        net = {"latency_s": 2e-6, "bandwidth_Bps": 1e9}
        # parts of (owned, halo, pairs, neighbours): the second holds 3000 elements, 26 neighbours
        d = {"processes": 8, "process": [[1000, 500, 0, 7], [2000, 1000, 0, 26]]}
        # 3000 x 1 us + 3000 x 100 B at 1 GB/s + (4 x 26 + 5 x log2 8) x 2 us (1e-15: rounding)
        expected = 3e-3 + 3e-4 + (4 * 26 + 5 * 3) * 2e-6
        self.assertAlmostEqual(ms.search_time(d, search, net), expected, delta=1e-15)

    def test_the_steps_between_searches_are_case_a_runs_own(self):
        runs = [{"case": "case_a", "k": 2, "summary": {"steps": 1000, "contact_searches": 4}},
                {"case": "case_b", "k": 1, "summary": {"steps": 1000, "contact_searches": 1}},
                {"case": "case_a", "k": 1, "summary": {"steps": 1000, "contact_searches": 2}},
                {"case": "case_a", "k": 3, "summary": {"steps": 1000}}]  # not recorded: left out
        self.assertEqual(ms.steps_per_search(runs), [(1, 500.0), (2, 250.0)])


if __name__ == "__main__":
    unittest.main()
