"""Unit tests of the packing comparison (figures/paperfigs/comparison.py): the two-sample tests
against hand-computed values, and the grouping of seeds into packings on synthetic runs whose
shift is known by construction."""

import math
import os
import sys
import unittest
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "figures"))

from paperfigs.comparison import (compare, group_packings, json_ready, ks_two_sample, markdown,  # noqa: E402
                                  pool_seeds, welch)
from paperfigs.store import RunData, Store, load_runs  # noqa: E402


def synthetic_run(run_id, amplitude, preset, thetas_deg, com_z, phi=0.58, configurations=4):
    """A shaken run whose bridges are all pairs with the given θ and heights, spread over its
    configurations in turn."""
    k = len(thetas_deg)
    bridges = {
        "config": np.arange(k) % configurations,
        "size": np.full(k, 2),
        "base_count": np.full(k, 4),
        "string_like": np.ones(k, dtype=bool),
        "axis_defined": np.ones(k, dtype=bool),
        "wraps": np.zeros(k, dtype=bool),
        "com_z": np.asarray(com_z, dtype=float),
        "theta": np.radians(np.asarray(thetas_deg, dtype=float)),
        "inertia": np.full(k, 0.25), "sharpness": np.full(k, 1.0),
        "inertia_sum": np.full(k, 0.5), "sharpness_sum": np.full(k, 1 / math.sqrt(2)),
    }
    bridges["geometric"] = bridges["axis_defined"] & ~bridges["wraps"]
    counts = np.zeros((configurations, 3))
    counts[:, 2] = k / configurations
    return RunData(run_id=run_id, kind="shaken", amplitude=amplitude, preset=preset, n_mobile=100,
                   box_lx=6.0, box_ly=6.0, diameter=1.0, config_id=np.arange(configurations),
                   cycle=np.arange(configurations) * 100.0, phi=np.full(configurations, phi),
                   z_eq1=np.full(configurations, 4.6), z_contacts=np.full(configurations, 4.6),
                   p_alpha=np.tile([0.15, 0.4, 0.35, 0.1], (configurations, 1)),
                   n_unstabilised=np.zeros(configurations), n_stabilised=np.full(configurations, 100.0),
                   free_surface_z=np.full(configurations, 30.0), size_counts=counts, bridges=bridges,
                   tetra_config=np.zeros(0, dtype=int), tetra_volume=np.array([0.1, 0.12]))


class TwoSampleTests(unittest.TestCase):
    def test_ks_statistic_by_hand(self):
        ks = ks_two_sample([1.0, 2.0, 3.0], [2.5, 3.5, 4.5])
        self.assertAlmostEqual(ks["D"], 2 / 3, places=12)
        self.assertEqual((ks["n_a"], ks["n_b"]), (3, 3))

    def test_ks_same_and_separated_samples(self):
        rng = np.random.default_rng(1)
        a = rng.normal(20, 5, 4000)
        self.assertEqual(ks_two_sample(a, a)["D"], 0.0)
        self.assertEqual(ks_two_sample(a, a)["p"], 1.0)
        far = ks_two_sample(a, a + 5.0)
        self.assertGreater(far["D"], 0.3)
        self.assertLess(far["p"], 1e-10)
        # Two draws of the same distribution: D of order 1/sqrt(n), p not small.
        near = ks_two_sample(a, rng.normal(20, 5, 4000))
        self.assertLess(near["D"], 0.05)
        self.assertGreater(near["p"], 1e-3)

    def test_welch_by_hand(self):
        w = welch([1.0, 2.0, 3.0], [2.0, 3.0, 4.0])
        self.assertAlmostEqual(w["shift"], 1.0, places=12)
        self.assertAlmostEqual(w["se"], math.sqrt(2 / 3), places=12)
        self.assertAlmostEqual(w["t"], 1.0 / math.sqrt(2 / 3), places=12)
        self.assertAlmostEqual(w["dof"], 4.0, places=12)

    def test_welch_needs_two_seeds_for_an_error(self):
        w = welch([1.0], [2.0, 3.0])
        self.assertAlmostEqual(w["shift"], 1.5)
        self.assertTrue(math.isnan(w["se"]))


class Compare(unittest.TestCase):
    def runs(self):
        runs = []
        # Loose packing (A = 0.16): θ around 21°; dense (A = 0.02): 1° lower; three seeds each,
        # each seed offset a little so the error over seeds is not zero.
        for seed, offset in enumerate((-0.1, 0.0, 0.1), start=1):
            runs.append(synthetic_run(f"dense-s{seed}", 0.02, "phi0.595", [19.0 + offset, 21.0 + offset] * 10,
                                      [5.0, 15.0] * 10, phi=0.595))
            runs.append(synthetic_run(f"loose-s{seed}", 0.16, "phi0.560", [20.0 + offset, 22.0 + offset] * 10,
                                      [5.0, 15.0] * 10, phi=0.560))
        return runs

    def test_seeds_are_grouped_into_packings_loosest_first(self):
        groups = group_packings(self.runs())
        self.assertEqual(list(groups), ["phi0.560", "phi0.595"])
        self.assertEqual(sorted(r.run_id for r in groups["phi0.595"]), ["dense-s1", "dense-s2", "dense-s3"])

    def test_known_shift_and_its_error(self):
        result = compare(self.runs(), slab=10.0)
        dense = result["packings"]["phi0.595"]
        self.assertEqual(dense["seeds"], 3)
        self.assertAlmostEqual(dense["theta_mean"]["mean"], 20.0, places=9)
        self.assertAlmostEqual(dense["theta_mean"]["se"], 0.1 / math.sqrt(3), places=9)
        shift = result["shift"]["theta_mean"]
        self.assertAlmostEqual(shift["shift"], -1.0, places=9)
        self.assertAlmostEqual(shift["se"], math.sqrt(2 * (0.01 / 3)), places=9)
        self.assertAlmostEqual(result["shift"]["phi"]["shift"], 0.035, places=12)
        # Vertical profiles: one bridge in each 10σ slab per configuration pair, 20 bridges over
        # 4 configurations and two slabs: 10 / (4 × 36 × 10) per σ³ in each slab.
        self.assertEqual(result["slab_edges"], [0.0, 10.0, 20.0, 30.0])
        self.assertAlmostEqual(dense["bridges_per_volume"][0]["mean"], 10 / (4 * 36 * 10), places=12)
        self.assertAlmostEqual(dense["bridges_per_volume"][2]["mean"], 0.0, places=12)
        self.assertAlmostEqual(dense["theta_by_slab"][0]["mean"], 19.0, places=9)
        self.assertIn("Shift phi0.560 → phi0.595", markdown(result))

    def test_pooled_seeds_keep_every_bridge_with_its_configuration(self):
        runs = self.runs()
        pooled = {r.run_id: r for r in pool_seeds(runs)}
        self.assertEqual(sorted(pooled), ["phi0.560 (3 seeds)", "phi0.595 (3 seeds)"])
        dense = pooled["phi0.595 (3 seeds)"]
        self.assertEqual(dense.configurations, 12)
        self.assertEqual(len(dense.bridges["theta"]), 60)
        # The third seed's bridges point at configurations 8..11 of the pooled run.
        self.assertEqual(sorted(set(dense.bridges["config"][40:].tolist())), [8, 9, 10, 11])
        self.assertAlmostEqual(float(np.degrees(dense.bridges["theta"]).mean()), 20.0, places=9)

    def test_json_has_no_nan(self):
        cleaned = json_ready({"a": float("nan"), "b": [1.0, float("inf")], "c": {"d": 2}})
        self.assertEqual(cleaned, {"a": None, "b": [1.0, None], "c": {"d": 2}})


@unittest.skipUnless(os.environ.get("ARCHES_SMALL_DATA"), "needs the small database (ctest fixture figures_small_db)")
class BridgeClassesOnTheSmallDatabase(unittest.TestCase):
    """Linear and complex bridges from a real store: the classes partition the bridges."""

    def test_classes_partition_the_spheres_in_bridges(self):
        store = Store(Path(os.environ["ARCHES_SMALL_DATA"]) / "arches.db")
        runs = load_runs(store)
        result = compare(runs, 10.0, store)
        self.assertEqual(len(result["packings"]), 3)
        for key, packing in result["packings"].items():
            c = packing["classes"]
            self.assertGreaterEqual(c["linear_share_of_bridges"]["mean"], 0.0)
            self.assertLessEqual(c["linear_share_of_bridges"]["mean"], 1.0)
            # Every sphere in a bridge of n >= 2 is in exactly one class.
            total = c["linear"]["fraction_of_spheres"] + c["complex"]["fraction_of_spheres"]
            self.assertAlmostEqual(total, packing["in_bridges"]["mean"], places=9, msg=key)
            # ⟨α⟩ = 6 − ⟨Z⟩ = 2 (f − B + L) holds exactly per configuration, so also in the means
            # weighted by stabilised spheres (the small runs have no unstabilised sphere).
            identity = 2 * (c["f"]["mean"] - c["B"]["mean"] + c["L"]["mean"])
            self.assertAlmostEqual(identity, 6 - packing["z"]["mean"], places=6, msg=key)
            # A pair has one bond and α = 1 at both ends: every n = 2 bridge is linear.
            self.assertEqual(c["complex"]["p_n"][2], 0.0, msg=key)
            self.assertGreater(c["linear"]["p_n"][2], 0.0, msg=key)
        self.assertIn("Linear bridges", markdown(result))


if __name__ == "__main__":
    unittest.main()
