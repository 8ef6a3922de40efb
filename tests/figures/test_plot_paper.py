"""figures/plot_paper.py on the small preset's store database (made by the ctest fixture with
scripts/paper-runs.sh --preset small): every figure is drawn with its series, and the plotted numbers
agree with values recomputed here by independent SQL, mostly from the per-sphere and per-bridge rows
rather than the per-configuration columns the tool reads."""

import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "figures" / "plot_paper.py"
DATA = Path(os.environ.get("ARCHES_SMALL_DATA", ""))
DB = DATA / "arches.db"
FIGURES = ["fig02_bridges", "fig03_p_alpha", "fig04_size_distribution", "fig05_inertia", "fig06_sharpness",
           "fig07_theta", "fig08_vertical", "fig09_theta_vs_height", "fig10_tetrahedra", "fig11_theta_by_size",
           "figS1_steady_state"]
REL = 1e-9   # plotted and recomputed numbers are the same sums in another order


def _sql_mean_std(values):
    values = [v for v in values if v is not None]
    k = len(values)
    mean = sum(values) / k
    std = math.sqrt(sum((v - mean) ** 2 for v in values) / (k - 1)) if k > 1 else 0.0
    return mean, std


@unittest.skipUnless(DB.is_file(), f"no small-preset database at '{DB}' (run through ctest)")
class PlotPaper(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="plot-paper-")
        cls.out = Path(cls.tmp.name)
        series = []
        for p in ("phi0.560", "phi0.580", "phi0.595"):
            series += ["--cycle-series", f"small-{p}={DATA / (p + '.pb.cycles.csv')}"]
        cls.result = subprocess.run([sys.executable, str(TOOL), "--db", str(DB), "--out", str(cls.out),
                                     "--bootstrap", "50", *series], capture_output=True, text=True, timeout=300)
        cls.db = sqlite3.connect(f"file:{DB}?mode=ro", uri=True)
        # SQLite's own degrees() needs its optional math functions; Python's is always there.
        cls.db.create_function("degrees", 1, math.degrees, deterministic=True)
        cls.runs = {r[0]: r for r in cls.db.execute("SELECT run_id, generation_kind, n_mobile, box_lx, box_ly FROM runs")}
        cls.shaken = sorted(r for r, v in cls.runs.items() if v[1] == "shaken")

    @classmethod
    def tearDownClass(cls):
        cls.db.close()
        cls.tmp.cleanup()

    def fig(self, name):
        return json.loads((self.out / f"{name}.json").read_text())

    def series(self, name, run_id):
        return next(s for s in self.fig(name)["series"] if s["run_id"] == run_id)

    def assertClose(self, got, want, msg=None):
        self.assertTrue(math.isclose(got, want, rel_tol=REL, abs_tol=1e-12), f"{msg}: plotted {got}, SQL {want}")

    # --- what is drawn ---------------------------------------------------------------------------
    def test_tool_succeeds_and_writes_every_figure_in_every_format(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for name in FIGURES:
            for ext in ("png", "pdf", "json"):
                path = self.out / f"{name}.{ext}"
                self.assertTrue(path.is_file(), path)
                self.assertGreater(path.stat().st_size, 500, path)
            self.assertEqual((self.out / f"{name}.png").read_bytes()[:8], b"\x89PNG\r\n\x1a\n")
            self.assertEqual((self.out / f"{name}.pdf").read_bytes()[:5], b"%PDF-")
        for name in ("summary.json", "summary.md"):
            self.assertTrue((self.out / name).is_file())

    def test_every_figure_has_the_papers_series(self):
        self.assertEqual(len(self.shaken), 3)
        for name in ("fig03_p_alpha", "fig04_size_distribution", "fig05_inertia", "fig06_sharpness", "fig07_theta",
                     "fig08_vertical", "fig09_theta_vs_height", "fig11_theta_by_size", "figS1_steady_state"):
            runs = sorted(s["run_id"] for s in self.fig(name)["series"])
            self.assertEqual(runs, self.shaken, name)
        # Fig. 10 is the one with the sequential deposit beside the shaken runs.
        runs = sorted(s["run_id"] for s in self.fig("fig10_tetrahedra")["series"])
        self.assertEqual(runs, sorted(self.shaken + ["small-sequential"]))
        for name in ("fig03_p_alpha", "fig04_size_distribution", "fig07_theta", "fig10_tetrahedra"):
            for s in self.fig(name)["series"]:
                self.assertTrue(len(s["x"]) > 0 and len(s["x"]) == len(s["y"]) == len(s["yerr"]), name)
                self.assertTrue(any(y and y > 0 for y in s["y"]), name)

    def test_fitted_exponents_are_finite_and_of_the_right_sign(self):
        signs = {"fig04_size_distribution": -1, "fig05_inertia": +1, "fig06_sharpness": None}
        for name, sign in signs.items():
            for s in self.fig(name)["series"]:
                fit = s["fit"]
                self.assertIsNotNone(fit, f"{name} {s['run_id']}: no fit")
                self.assertTrue(math.isfinite(fit["exponent"]), name)
                self.assertGreaterEqual(fit["points"], 3)
                if sign:
                    self.assertEqual(math.copysign(1, fit["exponent"]), sign, f"{name} {s['run_id']}: {fit['exponent']}")

    def test_fig2_draws_real_bridges_with_their_base(self):
        panels = self.fig("fig02_bridges")["panels"]
        self.assertIsNotNone(panels[0], "no two-sphere bridge picture")
        self.assertEqual(panels[0]["size"], 2)
        self.assertIsNotNone(panels[1], "no larger bridge picture")
        self.assertGreater(panels[1]["size"], 2)
        for p in panels:
            row = self.db.execute("SELECT size, base_count, members, base FROM bridges WHERE analysis_id = ? AND "
                                  "config_id = ? AND label = ?", (p["analysis_id"], p["config_id"], p["label"])).fetchone()
            self.assertEqual((row[0], row[1]), (p["size"], p["base_count"]))
            self.assertEqual(json.loads(row[2]), p["members"])
            members = p["member_positions_unwrapped"]
            # Unwrapped, every member touches another member and every base sphere touches a member.
            for i, a in enumerate(members):
                nearest = min(math.dist(a, b) for j, b in enumerate(members) if j != i)
                self.assertAlmostEqual(nearest, 1.0, delta=1e-6)
            for q in p["base_positions_unwrapped"]:
                self.assertAlmostEqual(min(math.dist(q, a) for a in members), 1.0, delta=1e-6)

    # --- plotted numbers against direct SQL -------------------------------------------------------
    def test_p_alpha_equals_the_fraction_of_spheres_in_each_state(self):
        for run in self.shaken:
            s = self.series("fig03_p_alpha", run)
            for alpha in range(4):
                rows = self.db.execute(
                    "SELECT AVG(s.alpha = ?) FROM spheres s JOIN configurations c ON c.config_id = s.config_id "
                    "WHERE c.run_id = ? AND s.fixed = 0 AND s.alpha IS NOT NULL GROUP BY s.config_id", (alpha, run)).fetchall()
                mean, std = _sql_mean_std([r[0] for r in rows])
                self.assertClose(s["y"][alpha], mean, f"{run} p({alpha})")
                self.assertClose(s["yerr"][alpha], std, f"{run} p({alpha}) sd")

    def test_size_distribution_equals_bridge_rows_and_the_analyzers_counts(self):
        for run in self.shaken:
            s = self.series("fig04_size_distribution", run)
            n_mobile = self.runs[run][2]
            for n in (1, 2, 3):
                rows = self.db.execute(
                    "SELECT c.config_id, (SELECT COUNT(*) FROM bridges b WHERE b.config_id = c.config_id AND b.size = ? "
                    "AND b.unstabilised = 0) FROM configurations c WHERE c.run_id = ? ORDER BY c.config_id", (n, run)).fetchall()
                mean, _ = _sql_mean_std([n * k / n_mobile for _, k in rows])
                self.assertClose(s["y"][s["x"].index(n)], mean, f"{run} p({n})")
                # The analyzer's own N(n) array (configuration_results.size_counts) says the same.
                counts = [json.loads(r[0]) for r in self.db.execute(
                    "SELECT r.size_counts FROM configuration_results r JOIN configurations c ON c.config_id = r.config_id "
                    "WHERE c.run_id = ? ORDER BY c.config_id", (run,))]
                self.assertEqual([c[n] if n < len(c) else 0 for c in counts], [k for _, k in rows])

    def assert_per_configuration_means(self, drawn, run, column, n):
        """A drawn point at size n is the mean over configurations of the per-configuration mean of
        `column`, its error bar their standard deviation, straight from SQL."""
        rows = self.db.execute(
            f"SELECT AVG(b.{column}) FROM bridges b JOIN configurations c ON c.config_id = b.config_id "
            "WHERE c.run_id = ? AND b.size = ? AND b.axis_defined = 1 AND b.wraps = 0 GROUP BY b.config_id", (run, n)).fetchall()
        mean, std = _sql_mean_std([r[0] for r in rows])
        i = drawn["x"].index(n)
        self.assertClose(drawn["y"][i], mean, f"{run} {column}({n})")
        self.assertClose(drawn["yerr"][i], std, f"{run} {column}({n}) sd")

    def test_inertia_and_sharpness_equal_per_configuration_means(self):
        for run in self.shaken:
            for name, column, n in (("fig05_inertia", "inertia", 3), ("fig06_sharpness", "sharpness", 2)):
                self.assert_per_configuration_means(self.series(name, run), run, column, n)

    # --- both forms of M and of the sharpness ------------------------------------------------------
    def test_stored_sum_forms_are_size_times_inertia_and_sharpness_over_root_size(self):
        rows = self.db.execute("SELECT size, inertia, inertia_sum, sharpness, sharpness_sum FROM bridges").fetchall()
        with_axis = 0
        for size, m, m_sum, sharp, sharp_sum in rows:
            self.assertEqual(m is None, m_sum is None, "the sum form is NULL exactly where M is")
            self.assertEqual(sharp is None, sharp_sum is None)
            if m is not None:
                with_axis += 1
                self.assertTrue(math.isclose(m_sum, size * m, rel_tol=1e-12, abs_tol=1e-15), f"n {size}: {m_sum} vs {size} × {m}")
            if sharp is not None:
                self.assertTrue(math.isclose(sharp_sum, sharp / math.sqrt(size), rel_tol=1e-12, abs_tol=1e-15))
        self.assertGreater(with_axis, 100)

    def test_both_forms_are_drawn_with_their_formulas_and_every_fit(self):
        for name, mean_col, sum_col, shift in (("fig05_inertia", "inertia", "inertia_sum", 1.0),
                                                ("fig06_sharpness", "sharpness", "sharpness_sum", -0.5)):
            for s in self.fig(name)["series"]:
                forms = s["forms"]
                self.assertEqual((forms["mean"]["column"], forms["sum"]["column"]), (mean_col, sum_col))
                self.assertIn("(1/n)Σ|r×u|²", forms["mean"]["formula"])
                self.assertIn("Σ|r×u|²", forms["sum"]["formula"])
                self.assertNotIn("(1/n)", forms["sum"]["formula"])
                self.assertEqual(s["fit"], forms["mean"]["fit"], "the top-level fit is the printed form's")
                # The sum form is n (or 1/√n) times the mean form bridge by bridge, so its exponent
                # is the mean form's + 1 (− 1/2) in every fit: a fit of the wrong column breaks this.
                for form in ("mean", "sum"):
                    self.assertIsNotNone(forms[form]["fit"], f"{name} {s['run_id']} {form}: no fit")
                    self.assertEqual(sorted(forms[form]["fits"]), ["10-40", "20-100", "5-20"])
                self.assertAlmostEqual(forms["sum"]["fit"]["exponent"] - forms["mean"]["fit"]["exponent"], shift, places=9)
                for key, fits in forms["mean"]["fits"].items():
                    for wraps in ("without_wraps", "with_wraps"):
                        a, b = fits[wraps], forms["sum"]["fits"][key][wraps]
                        self.assertEqual(a is None, b is None, f"{name} {key} {wraps}")
                        if a:
                            self.assertEqual(a["range"], [float(v) for v in key.split("-")])
                            self.assertAlmostEqual(b["exponent"] - a["exponent"], shift, places=9, msg=f"{name} {key} {wraps}")
                self.assertIsNotNone(forms["mean"]["fits"]["5-20"]["without_wraps"])
                self.assertIsNotNone(forms["mean"]["fits"]["10-40"]["without_wraps"])

    def test_sum_forms_equal_per_configuration_means_of_the_stored_columns(self):
        for run in self.shaken:
            for name, column, n in (("fig05_inertia", "inertia_sum", 3), ("fig06_sharpness", "sharpness_sum", 2)):
                self.assert_per_configuration_means(self.series(name, run)["forms"]["sum"], run, column, n)

    def test_wrapping_bridges_are_counted_per_size_and_enter_only_the_with_wraps_fits(self):
        seen_effect = False
        for run in self.shaken:
            want = self.db.execute(
                "SELECT b.size, COUNT(*) FROM bridges b JOIN configurations c ON c.config_id = b.config_id "
                "WHERE c.run_id = ? AND b.size >= 2 AND b.unstabilised = 0 AND b.wraps = 1 GROUP BY b.size ORDER BY b.size",
                (run,)).fetchall()
            for name in ("fig05_inertia", "fig06_sharpness"):
                w = self.series(name, run)["wrapping_bridges"]
                self.assertEqual(list(zip(w["x"], w["count"])), [(float(n), k) for n, k in want])
                self.assertEqual(w["total"], sum(k for _, k in want))
            # A wrapping bridge with an axis inside n 5-20 changes the with-wraps fit of that range.
            inside = self.db.execute(
                "SELECT COUNT(*) FROM bridges b JOIN configurations c ON c.config_id = b.config_id WHERE c.run_id = ? "
                "AND b.wraps = 1 AND b.axis_defined = 1 AND b.size BETWEEN 5 AND 20", (run,)).fetchone()[0]
            fits = self.series("fig05_inertia", run)["forms"]["sum"]["fits"]["5-20"]
            if inside:
                seen_effect = True
                self.assertNotAlmostEqual(fits["with_wraps"]["exponent"], fits["without_wraps"]["exponent"], places=9)
            else:
                self.assertEqual(fits["with_wraps"]["exponent"], fits["without_wraps"]["exponent"])
        if not seen_effect:
            self.skipTest("no wrapping bridge of n 5-20 in the small database: the with-wraps fits equal the others")

    def test_small_n_values_of_both_forms(self):
        for run in self.shaken:
            forms = self.series("fig05_inertia", run)["forms"]
            for key in ("mean", "sum"):
                f, v = forms[key], forms[key]["small_n"]
                self.assertEqual(v["n2"], f["y"][f["x"].index(2)])
                self.assertEqual(v["n3"], f["y"][f["x"].index(3)])
                self.assertAlmostEqual(v["ratio_n3_n2"], v["n3"] / v["n2"], places=12)
                self.assertEqual(v["slope_range"], [2, 5])
            self.assertAlmostEqual(forms["sum"]["small_n"]["n2"], 2 * forms["mean"]["small_n"]["n2"], places=12)
            self.assertAlmostEqual(forms["sum"]["small_n"]["ratio_n3_n2"], 1.5 * forms["mean"]["small_n"]["ratio_n3_n2"], places=9)
            self.assertAlmostEqual(forms["sum"]["small_n"]["slope"] - forms["mean"]["small_n"]["slope"], 1.0, places=9)
            # Two touching spheres lie across their axis at ±σ/2: M ≈ 1/4 as printed, 1/2 as the sum.
            self.assertGreater(forms["mean"]["small_n"]["n2"], 0.15)
            self.assertLess(forms["mean"]["small_n"]["n2"], 0.26)

    def test_summary_has_both_forms(self):
        summary = {r["run_id"]: r for r in json.loads((self.out / "summary.json").read_text())["runs"]}
        md = (self.out / "summary.md").read_text()
        for run in self.shaken:
            s = summary[run]
            for quantity, name in (("inertia", "fig05_inertia"), ("sharpness", "fig06_sharpness")):
                forms = self.series(name, run)["forms"]
                self.assertEqual(s[f"{quantity}_exponent"]["exponent"], forms["mean"]["fit"]["exponent"])
                self.assertEqual(s[f"{quantity}_sum_exponent"]["exponent"], forms["sum"]["fit"]["exponent"])
                self.assertEqual(s[f"{quantity}_forms"]["sum"]["small_n"], forms["sum"]["small_n"])
            self.assertEqual(s["wrapping_bridges"], self.series("fig05_inertia", run)["wrapping_bridges"])
        for label in ("M(n) exponent, M = (1/n)Σ\\|r×u\\|² as printed |", "M(n) exponent, Σ\\|r×u\\|² |",
                      "sharpness(n) exponent, max\\|Δr·u\\|/√Σ\\|r×u\\|² |", "n 5–20 / 10–40 / 20–100, wrapping bridges included |",
                      "Σ\\|r×u\\|²: M(2) / M(3) / M(3)/M(2) / slope n 2–5 |", "wrapping bridges n ≥ 2"):
            self.assertIn(label, md)
        # Every table row has as many cells as the header: no formula's '|' splits a cell.
        lines = [line for line in md.splitlines() if line.startswith("|")]
        cells = {len(line.replace("\\|", "").split("|")) for line in lines}
        self.assertEqual(len(cells), 1, cells)

    def test_a_database_without_the_sum_columns_gives_the_same_sum_forms(self):
        # A store database of schema version 2: the two columns dropped again, migration 3 forgotten.
        with tempfile.TemporaryDirectory(prefix="plot-paper-v2-") as tmp:
            tmp = Path(tmp)
            old = tmp / "v2.db"
            with sqlite3.connect(f"file:{DB}?mode=ro", uri=True) as src, sqlite3.connect(old) as dst:
                src.backup(dst)
            with sqlite3.connect(old) as db:
                db.execute("ALTER TABLE bridges DROP COLUMN inertia_sum")
                db.execute("ALTER TABLE bridges DROP COLUMN sharpness_sum")
                db.execute("DELETE FROM schema_migrations WHERE version = 3")
            r = subprocess.run([sys.executable, str(TOOL), "--db", str(old), "--out", str(tmp / "out"), "--bootstrap", "5",
                                "--formats", "png"], capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            for name in ("fig05_inertia", "fig06_sharpness"):
                got = {s["run_id"]: s for s in json.loads((tmp / "out" / f"{name}.json").read_text())["series"]}
                for run in self.shaken:
                    want = self.series(name, run)["forms"]["sum"]
                    have = got[run]["forms"]["sum"]
                    self.assertEqual(have["x"], want["x"])
                    for a, b in zip(have["y"], want["y"]):
                        self.assertTrue(math.isclose(a, b, rel_tol=1e-12), f"{name} {run}: {a} vs {b}")
                    self.assertAlmostEqual(have["fit"]["exponent"], want["fit"]["exponent"], places=9)

    def test_theta_density_bin_equals_sql_count(self):
        lo, hi = 15.0, 20.0
        for run in self.shaken:
            s = self.series("fig07_theta", run)
            rows = self.db.execute(
                "SELECT AVG(degrees(b.theta) >= ? AND degrees(b.theta) < ?) / ? FROM bridges b "
                "JOIN configurations c ON c.config_id = b.config_id WHERE c.run_id = ? AND b.size >= 2 "
                "AND b.axis_defined = 1 AND b.wraps = 0 GROUP BY b.config_id", (lo, hi, hi - lo, run)).fetchall()
            mean, std = _sql_mean_std([r[0] for r in rows])
            i = s["x"].index(0.5 * (lo + hi))
            self.assertClose(s["y"][i], mean, f"{run} θ bin")
            self.assertClose(s["yerr"][i], std, f"{run} θ bin sd")

    def test_vertical_profiles_equal_sql_counts_per_slab(self):
        fig8, fig9 = self.fig("fig08_vertical"), self.fig("fig09_theta_vs_height")
        z0, z1 = fig8["slab_edges"][0], fig8["slab_edges"][1]
        for run in self.shaken:
            _, _, _, lx, ly = self.runs[run]
            rows = self.db.execute(
                "SELECT c.config_id, (SELECT COUNT(*) FROM bridges b WHERE b.config_id = c.config_id AND b.size >= 2 "
                "AND b.unstabilised = 0 AND b.com_z >= ? AND b.com_z < ?) FROM configurations c WHERE c.run_id = ?",
                (z0, z1, run)).fetchall()
            mean, std = _sql_mean_std([k / (lx * ly * (z1 - z0)) for _, k in rows])
            s = self.series("fig08_vertical", run)
            self.assertClose(s["y"][0], mean, f"{run} bridges per volume")
            self.assertClose(s["yerr"][0], std, f"{run} bridges per volume sd")
            rows = self.db.execute(
                "SELECT AVG(degrees(b.theta)) FROM bridges b JOIN configurations c ON c.config_id = b.config_id "
                "WHERE c.run_id = ? AND b.size >= 2 AND b.axis_defined = 1 AND b.wraps = 0 AND b.com_z >= ? AND b.com_z < ? "
                "GROUP BY b.config_id", (run, z0, z1)).fetchall()
            mean, std = _sql_mean_std([r[0] for r in rows])
            s = self.series("fig09_theta_vs_height", run)
            self.assertClose(s["y"][0], mean, f"{run} mean θ in slab")

    def test_tetrahedron_density_equals_sql_count(self):
        fig = self.fig("fig10_tetrahedra")
        for s in fig["series"]:
            x = s["x"]
            width = x[1] - x[0]
            i = len(x) * 4 // 5      # near the sequential peak
            lo, hi = x[i] - width / 2, x[i] + width / 2
            rows = self.db.execute(
                "SELECT AVG(s.tetra_volume >= ? AND s.tetra_volume < ?) / ? FROM spheres s JOIN configurations c "
                "ON c.config_id = s.config_id WHERE c.run_id = ? AND s.fixed = 0 AND s.tetra_volume IS NOT NULL "
                "GROUP BY s.config_id", (lo, hi, width, s["run_id"])).fetchall()
            mean, _ = _sql_mean_std([r[0] for r in rows])
            self.assertTrue(math.isclose(s["y"][i], mean, rel_tol=1e-6), f"{s['run_id']}: {s['y'][i]} vs {mean}")
            self.assertEqual(s["above_max"], 0, "a tetrahedron above σ³/6 is impossible")

    def test_theta_by_size_equals_pooled_sql_count(self):
        for run in self.shaken:
            s = self.series("fig11_theta_by_size", run)
            total, inside = self.db.execute(
                "SELECT COUNT(*), SUM(degrees(b.theta) >= 15 AND degrees(b.theta) < 20) FROM bridges b "
                "JOIN configurations c ON c.config_id = b.config_id WHERE c.run_id = ? AND b.size = 2 "
                "AND b.axis_defined = 1 AND b.wraps = 0", (run,)).fetchone()
            self.assertEqual(s["by_size"]["2"]["bridges"], total)
            self.assertClose(s["by_size"]["2"]["y"][s["x"].index(17.5)], inside / (total * 5.0), f"{run} n=2 θ")

    def test_steady_state_series_equals_stored_configurations(self):
        for run in self.shaken:
            s = self.series("figS1_steady_state", run)
            rows = self.db.execute(
                "SELECT c.cycle, r.phi_bulk, r.z_mean_eq1 FROM configurations c JOIN configuration_results r "
                "ON r.config_id = c.config_id WHERE c.run_id = ? ORDER BY c.sequence", (run,)).fetchall()
            self.assertEqual(s["cycle"], [float(r[0]) for r in rows])
            self.assertEqual(s["phi_bulk"], [r[1] for r in rows])
            self.assertEqual(s["z_eq1"], [r[2] for r in rows])
            self.assertGreaterEqual(s["autocorrelation_time_cycles"]["phi"], 1.0)

    def test_summary_equals_sphere_level_sql(self):
        summary = {r["run_id"]: r for r in json.loads((self.out / "summary.json").read_text())["runs"]}
        for run in self.shaken + ["small-sequential"]:
            s = summary[run]
            # <Z> by Eq. 1 is 6 - <alpha> over stabilised spheres.
            rows = self.db.execute(
                "SELECT 6 - AVG(s.alpha) FROM spheres s JOIN configurations c ON c.config_id = s.config_id "
                "WHERE c.run_id = ? AND s.fixed = 0 AND s.alpha IS NOT NULL GROUP BY s.config_id", (run,)).fetchall()
            self.assertClose(s["z_eq1"]["mean"], _sql_mean_std([r[0] for r in rows])[0], f"{run} <Z>")
            # Spheres in bridges of two or more, from each sphere's bridge label.
            rows = self.db.execute(
                "SELECT AVG(b.size >= 2 AND b.unstabilised = 0) FROM spheres s JOIN configurations c ON c.config_id = s.config_id "
                "JOIN bridges b ON b.analysis_id = s.analysis_id AND b.config_id = s.config_id AND b.label = s.bridge "
                "WHERE c.run_id = ? AND s.fixed = 0 GROUP BY s.config_id", (run,)).fetchall()
            self.assertClose(s["fraction_in_bridges_n_ge_2"]["mean"], _sql_mean_std([r[0] for r in rows])[0], f"{run} n>=2")
            if run != "small-sequential":
                rows = self.db.execute(
                    "SELECT AVG(b.string_like) FROM bridges b JOIN configurations c ON c.config_id = b.config_id "
                    "WHERE c.run_id = ? AND b.size >= 2 AND b.unstabilised = 0 GROUP BY b.config_id", (run,)).fetchall()
                self.assertClose(s["string_like_fraction_of_n_ge_2"]["mean"], _sql_mean_std([r[0] for r in rows])[0], run)
        self.assertEqual(summary["small-sequential"]["p_alpha"][0]["mean"], 1.0)
        self.assertEqual(summary["small-sequential"]["z_eq1"]["mean"], 6.0)


@unittest.skipUnless(DB.is_file(), f"no small-preset database at '{DB}' (run through ctest)")
class RunsScript(unittest.TestCase):
    def test_rerun_skips_finished_work_and_leaves_the_store_unchanged(self):
        before = self._counts()
        env = {k: v for k, v in os.environ.items()}
        done = subprocess.run([str(ROOT / "scripts" / "paper-runs.sh"), "--preset", "small", "--data-dir", str(DATA)],
                              capture_output=True, text=True, timeout=300, env=env)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("sequential deposit: already done", done.stdout)
        for p in ("phi0.560", "phi0.580", "phi0.595"):
            self.assertIn(f"{p}: already done", done.stdout)
            self.assertIn(f"{p}: already in the store", done.stdout)
        self.assertNotIn("feeding", done.stdout)
        self.assertEqual(self._counts(), before)

    def test_other_parameters_in_the_same_data_directory_are_refused(self):
        done = subprocess.run([str(ROOT / "scripts" / "paper-runs.sh"), "--preset", "small", "--data-dir", str(DATA),
                               "--configs", "5"], capture_output=True, text=True, timeout=300)
        self.assertEqual(done.returncode, 2)
        self.assertIn("other parameters", done.stderr)

    def test_partial_then_finished_run_feeds_each_configuration_once(self):
        with tempfile.TemporaryDirectory(prefix="paper-runs-") as tmp:
            tmp = Path(tmp)
            for f in DATA.iterdir():
                if f.suffix in (".pb", ".params", ".done", ".csv") and not f.name.endswith(".feed.pb"):
                    shutil.copy(f, tmp / f.name)
            full = (tmp / "phi0.580.pb").read_bytes()
            # A run still being written: one complete frame and half of the next (cut inside the
            # second frame itself: frames differ in length, so half of the rest may hold a whole one).
            def frame_end(start):
                length, shift, i = 0, 0, start
                while full[i] & 0x80:
                    length |= (full[i] & 0x7F) << shift
                    shift, i = shift + 7, i + 1
                length |= full[i] << shift
                return i + 1 + length
            first = frame_end(0)
            second = frame_end(first)
            (tmp / "phi0.580.pb").write_bytes(full[:first + (second - first) // 2])
            (tmp / "phi0.580.done").unlink()
            script = [str(ROOT / "scripts" / "paper-runs.sh"), "--preset", "small", "--data-dir", str(tmp)]
            partial = subprocess.run(script + ["--partial"], capture_output=True, text=True, timeout=300)
            self.assertEqual(partial.returncode, 0, partial.stderr)
            self.assertIn("small-phi0.580-0-1", partial.stdout)
            (tmp / "phi0.580.pb").write_bytes(full)
            (tmp / "phi0.580.done").touch()
            finished = subprocess.run(script, capture_output=True, text=True, timeout=300)
            self.assertEqual(finished.returncode, 0, finished.stderr)
            self.assertIn("small-phi0.580-1-3", finished.stdout)
            self.assertIn("phi0.560: already in the store", finished.stdout)
            with sqlite3.connect(f"file:{tmp / 'arches.db'}?mode=ro", uri=True) as db:
                rows = db.execute("SELECT sequence, COUNT(*) FROM configurations c JOIN configuration_results r "
                                  "ON r.config_id = c.config_id WHERE run_id = 'small-phi0.580' GROUP BY sequence").fetchall()
                self.assertEqual(rows, [(0, 1), (1, 1), (2, 1)])

    def _counts(self):
        with sqlite3.connect(f"file:{DB}?mode=ro", uri=True) as db:
            return [db.execute(f"SELECT COUNT(*) FROM {t}").fetchone()[0]
                    for t in ("runs", "configurations", "analyses", "configuration_results", "bridges", "spheres")]


@unittest.skipUnless(os.environ.get("ARCHES_GENERATOR"), "needs the executables (run through ctest)")
class CoreBalancing(unittest.TestCase):
    """--cores 1 with three runs going: one computes, the others wait stopped, and the files written
    are byte for byte those of runs that never waited."""

    def test_waiting_runs_write_the_same_files(self):
        # N = 500: enough CPU per run for the balancer to stop two of them, light enough for a busy machine.
        base = [str(ROOT / "scripts" / "paper-runs.sh"), "--preset", "small", "--n", "500", "--equilibrate", "20",
                "--configs", "3", "--sample-every", "25", "--parallel", "3", "--balance-every", "1"]
        with tempfile.TemporaryDirectory(prefix="paper-runs-cores-") as tmp:
            tmp = Path(tmp)
            # The timeouts only catch a hang: a shared machine may be slow.
            free = subprocess.run(base + ["--cores", "3", "--data-dir", str(tmp / "free")],
                                  capture_output=True, text=True, timeout=600)
            self.assertEqual(free.returncode, 0, free.stderr)
            self.assertNotIn(" waits (", free.stdout)
            one = subprocess.run(base + ["--cores", "1", "--data-dir", str(tmp / "one")],
                                 capture_output=True, text=True, timeout=600)
            self.assertEqual(one.returncode, 0, one.stderr)
            self.assertIn(" waits (", one.stdout)
            for preset in ("phi0.560", "phi0.580", "phi0.595"):
                for suffix in (".pb", ".pb.cycles.csv"):
                    self.assertEqual((tmp / "one" / (preset + suffix)).read_bytes(),
                                     (tmp / "free" / (preset + suffix)).read_bytes(), preset + suffix)

    def test_a_second_script_in_the_same_data_directory_is_refused(self):
        import fcntl
        with tempfile.TemporaryDirectory(prefix="paper-runs-lock-") as tmp:
            with open(Path(tmp) / ".paper-runs.lock", "w") as held:
                fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)   # what a running script holds
                done = subprocess.run([str(ROOT / "scripts" / "paper-runs.sh"), "--preset", "small", "--data-dir", tmp],
                                      capture_output=True, text=True, timeout=300)
            self.assertEqual(done.returncode, 2)
            self.assertIn(".paper-runs.lock", done.stderr)
            self.assertIn(f"{os.getpid()} (", done.stderr)   # the holder is named
            self.assertEqual(sorted(p.name for p in Path(tmp).iterdir()), [".paper-runs.lock"])

    def test_cores_must_be_positive(self):
        done = subprocess.run([str(ROOT / "scripts" / "paper-runs.sh"), "--cores", "0"],
                              capture_output=True, text=True, timeout=300)
        self.assertEqual(done.returncode, 2)
        self.assertIn("cores", done.stderr)


class Cli(unittest.TestCase):
    def run_tool(self, *args):
        return subprocess.run([sys.executable, str(TOOL), *args], capture_output=True, text=True, timeout=300)

    def test_missing_database_is_named(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = self.run_tool("--db", f"{tmp}/absent.db", "--out", tmp)
            self.assertEqual(r.returncode, 2)
            self.assertIn("absent.db", r.stderr)

    def test_a_database_the_store_did_not_write_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "other.db"
            with sqlite3.connect(path) as db:
                db.execute("CREATE TABLE runs (x)")
            r = self.run_tool("--db", str(path), "--out", tmp)
            self.assertEqual(r.returncode, 2)
            self.assertIn("not written by arches-store", r.stderr)

    def test_bad_fit_range_is_rejected(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = self.run_tool("--db", f"{tmp}/x.db", "--out", tmp, "--size-fit", "20:2")
            self.assertEqual(r.returncode, 2)
            self.assertIn("20:2", r.stderr)


if __name__ == "__main__":
    unittest.main()
