"""Tests of scripts/crystallinity.py, which reads the analyzer's bond-order numbers (the geometry
itself is tested in tests/analyzer/Crystallinity_TEST.cpp): the table row from the analyzer's
fields, the thresholds of a stored analysis, the compaction events of a φ series, and the script
end to end on a fresh sequential deposit (through arches-analyzer) and on the small store (read
from SQL, and through the analyzer from the stored bytes, which must give the stored numbers)."""

import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

import crystallinity as cx  # noqa: E402

SCRIPT = str(ROOT / "scripts" / "crystallinity.py")
BINDINGS = os.environ.get("ARCHES_PYTHON_BINDINGS", str(ROOT / "build" / "python"))
ANALYZER = os.environ.get("ARCHES_ANALYZER")
SMALL = os.environ.get("ARCHES_SMALL_DATA")


def run_script(*args):
    command = [sys.executable, SCRIPT, *args, "--bindings", BINDINGS]
    if ANALYZER:
        command += ["--analyzer", ANALYZER]
    return subprocess.run(command, capture_output=True, text=True)


class Rows(unittest.TestCase):
    def test_flat_and_axis_are_the_shares_of_the_analyzers_bond_counts(self):
        row = cx.row_from({"n_mobile": 2200, "n_crystalline": 300, "crystalline_fraction": 300 / 2200,
                           "largest_crystal": 250, "largest_crystal_z_min": 1.5, "largest_crystal_z_max": 9.0,
                           "q6_global": 0.2, "q6_mean": 0.45, "q6_neighbours_mean": 11.5, "crystal_bonds": 900,
                           "crystal_bonds_horizontal": 300, "crystal_bonds_aligned": 75})
        self.assertEqual(row["largest_cluster"], 250)
        self.assertEqual((row["cluster_zmin"], row["cluster_zmax"]), (1.5, 9.0))
        self.assertAlmostEqual(row["crystal_bonds_horizontal"], 1 / 3)
        self.assertAlmostEqual(row["horizontal_axis_aligned"], 0.25)
        self.assertEqual(row["Q6"], 0.2)

    def test_without_crystal_bonds_there_is_no_orientation_and_no_height(self):
        # The proto3 JSON of an amorphous configuration: zero fields may be left out.
        row = cx.row_from({"n_mobile": 500, "q6_global": 0.02, "q6_mean": 0.39, "q6_neighbours_mean": 10.2})
        self.assertEqual(row["crystalline_fraction"], 0.0)
        self.assertEqual(row["largest_cluster"], 0)
        self.assertIsNone(row["cluster_zmin"])
        self.assertIsNone(row["crystal_bonds_horizontal"])
        self.assertIsNone(row["horizontal_axis_aligned"])
        self.assertIsNone(cx.row_from({"n_mobile": 5}, defined=False)["crystalline_fraction"])

    def test_a_stored_requests_thresholds_default_where_zero_or_absent(self):
        t = cx.effective_thresholds(json.dumps({"crystallinity": True, "crystal_cutoff": 0, "crystal_min_bonds": 8}))
        self.assertEqual(t, {"cutoff": 1.30, "bond": 0.7, "min_bonds": 8})
        self.assertIsNone(cx.effective_thresholds(json.dumps({"sphere_states": True})), "not computed at all")
        self.assertFalse(cx.same_thresholds(t, {"cutoff": 1.30, "bond": 0.7, "min_bonds": 7}))


class Events(unittest.TestCase):
    def test_a_single_plateau_above_the_mean_is_one_event(self):
        phi = {c: 0.58 for c in range(1, 1001)}
        for c in range(400, 450):
            phi[c] = 0.62 + (0.01 if c == 420 else 0.0)
        s = cx.compaction_events(phi, 0.01)
        self.assertEqual(len(s["events"]), 1)
        e = s["events"][0]
        self.assertEqual((e["start"], e["end"], e["length"], e["peak_cycle"]), (400, 449, 50, 420))
        self.assertAlmostEqual(e["peak_phi"], 0.63)
        self.assertAlmostEqual(s["mean_phi"], 0.58)          # the event does not shift the baseline

    def test_runs_closer_than_the_gap_merge(self):
        phi = {c: 0.58 for c in range(1, 1001)}
        for c in list(range(100, 110)) + list(range(115, 120)) + list(range(300, 305)):
            phi[c] = 0.60
        self.assertEqual(len(cx.compaction_events(phi, 0.01, 0)["events"]), 3)
        merged = cx.compaction_events(phi, 0.01, 10)["events"]
        self.assertEqual([(e["start"], e["length"]) for e in merged], [(100, 20), (300, 5)])


class SequentialDeposit(unittest.TestCase):
    """A sequential deposit is amorphous: nothing crystalline. The deposit comes from the generator
    and the numbers from the analyzer (ARCHES_GENERATOR and ARCHES_ANALYZER, as ctest sets them)."""

    def setUp(self):
        generator = os.environ.get("ARCHES_GENERATOR")
        if not (generator and os.path.exists(generator) and ANALYZER and os.path.exists(ANALYZER)):
            self.skipTest("ARCHES_GENERATOR and ARCHES_ANALYZER do not name the executables")
        self.tmp = tempfile.mkdtemp()
        self.pb = os.path.join(self.tmp, "sequential.pb")
        subprocess.run([generator, "sequential", "--n", "2200", "--seed", "5", "-o", self.pb],
                       check=True, capture_output=True)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_sequential_deposit_is_not_crystalline(self):
        done = run_script(self.pb, "--json")
        self.assertEqual(done.returncode, 0, done.stderr)
        doc = json.loads(done.stdout)
        self.assertGreaterEqual(doc["summary"]["configurations"], 1)
        for row in doc["configurations"]:
            self.assertTrue(row["defined"])
            self.assertLess(row["crystalline_fraction"], 0.01)
            self.assertEqual(row["n_mobile"], 2200)
        table = run_script(self.pb)
        self.assertEqual(table.returncode, 0, table.stderr)
        self.assertIn("0 crystallised", table.stdout)

    def test_g_of_r_has_its_contact_peak_and_nothing_inside_contact(self):
        done = run_script(self.pb, "--gr")
        self.assertEqual(done.returncode, 0, done.stderr)
        lines = [l.split() for l in done.stdout.splitlines() if not l.startswith("#")]
        self.assertEqual(len(lines), 125)
        r = [float(a) for a, _ in lines]
        g = [float(b) for _, b in lines]
        self.assertAlmostEqual(r[0], 0.01)
        self.assertEqual(max(g[k] for k in range(len(r)) if r[k] < 0.95), 0.0)
        self.assertTrue(0.98 < r[g.index(max(g))] < 1.06, "the peak sits at contact")


class SmallStore(unittest.TestCase):
    """The small store of tests/figures (ARCHES_SMALL_DATA): the script's numbers are the stored
    columns, and the analyzer on the stored bytes gives the same numbers."""

    def setUp(self):
        if not (SMALL and ANALYZER and (Path(SMALL) / "arches.db").exists()):
            self.skipTest("no small store (ARCHES_SMALL_DATA) or analyzer (ARCHES_ANALYZER)")
        if not (Path(BINDINGS) / "arches" / "v1" / "configuration_pb2.py").exists():
            self.skipTest(f"no python bindings in {BINDINGS}")
        self.tmp = tempfile.mkdtemp()
        self.db = os.path.join(self.tmp, "arches.db")
        src = sqlite3.connect(str(Path(SMALL) / "arches.db"))
        dst = sqlite3.connect(self.db)
        src.backup(dst)
        src.close()
        dst.close()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def rows(self, *extra):
        done = run_script("--db", self.db, "--json", *extra)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done, {r["config_id"]: r for r in json.loads(done.stdout)["configurations"]}

    def test_the_rows_are_the_stored_columns_and_the_analyzer_agrees(self):
        con = sqlite3.connect(self.db)
        stored = {r[0]: r[1:] for r in con.execute(
            "SELECT config_id, crystalline_fraction, largest_crystal, q6_global, q6_neighbours_mean, "
            "1.0 * crystal_bonds_horizontal / NULLIF(crystal_bonds, 0) FROM configuration_results "
            "WHERE crystalline_fraction IS NOT NULL")}
        self.assertGreater(len(stored), 0, "the small store's analyses ask for crystallinity")
        done, from_sql = self.rows()
        self.assertNotIn("analysing their stored bytes", done.stderr)
        for config_id, (fraction, largest, q6, nb, flat) in stored.items():
            row = from_sql[config_id]
            self.assertEqual((row["crystalline_fraction"], row["largest_cluster"], row["Q6"], row["neighbours_mean"]),
                             (fraction, largest, q6, nb))
            self.assertEqual(row["crystal_bonds_horizontal"], flat)
            self.assertIsNotNone(row["analysis_id"])
        # A store whose analyses predate the descriptor: the analyzer on the stored bytes.
        con.execute("UPDATE configuration_results SET crystalline_fraction = NULL")
        con.commit()
        con.close()
        done, computed = self.rows()
        self.assertIn("analysing their stored bytes", done.stderr)
        self.assertEqual(computed.keys(), from_sql.keys())
        for config_id, row in computed.items():
            self.assertIsNone(row["analysis_id"])
            for key in ("crystalline_fraction", "n_crystalline", "largest_cluster", "Q6", "q6_mean",
                        "neighbours_mean", "crystal_bonds", "crystal_bonds_horizontal", "horizontal_axis_aligned"):
                want, got = from_sql[config_id][key], row[key]
                if isinstance(want, float):
                    self.assertAlmostEqual(got, want, places=12, msg=key)
                else:
                    self.assertEqual(got, want, key)

    def test_other_thresholds_are_computed_and_sql_records_the_crystallised(self):
        done, rows = self.rows("--min-bonds", "13")   # more bonds than a sphere has: nothing crystalline
        self.assertIn("analysing their stored bytes", done.stderr)
        self.assertTrue(all(r["n_crystalline"] == 0 for r in rows.values()))
        sql = run_script("--db", self.db, "--sql", "--crystallised", "-1")   # every configuration
        self.assertEqual(sql.returncode, 0, sql.stderr)
        con = sqlite3.connect(self.db)
        con.executescript(sql.stdout)
        self.assertEqual(con.execute("SELECT COUNT(*) FROM crystallised").fetchone()[0], len(rows))

    def test_bad_input_is_one_line_and_exit_2(self):
        done = run_script("--db", os.path.join(self.tmp, "missing.db"))
        self.assertEqual(done.returncode, 2)
        self.assertIn("no store database", done.stderr)
        done = run_script("--db", self.db, "--cutoff", "-1")
        self.assertEqual(done.returncode, 2)
        self.assertIn("bad thresholds", done.stderr)


if __name__ == "__main__":
    unittest.main()
