"""The Python module arches (pymodule/): hand-built packings with known answers, agreement with
arches-analyzer's JSON, the readers, the store reader and the errors bad input gets.

Run by ctest under /usr/bin/python3 with PYTHONPATH=<build>/python; ARCHES_GENERATOR,
ARCHES_ANALYZER (and ARCHES_SMALL_DATA for the store) name what the build made."""
import json
import math
import os
import subprocess
import sys
import tempfile
import threading
import unittest
from pathlib import Path

import numpy as np

import arches

ROOT = Path(__file__).resolve().parents[2]
H = math.sqrt(2.0 / 3.0)  # height of a unit sphere resting on three touching unit spheres


def tetrahedron():
    """Three touching base spheres in a triangle on the floor and one mobile sphere on them."""
    base = np.array([[2.0, 2.0, 0.5], [3.0, 2.0, 0.5], [2.5, 2.0 + math.sqrt(3) / 2, 0.5]])
    top = base.mean(axis=0) + [0, 0, H]
    return top[None, :], base


def mutual_pair():
    """Two mobile spheres that support each other, each also on two base spheres (supports given:
    the analyzer reads the support graph, so the geometry only has to be a valid message)."""
    base = np.array([[1.0, 1.0, 0.5], [1.0, 2.0, 0.5], [3.0, 1.0, 0.5], [3.0, 2.0, 0.5]])
    mobile = np.array([[1.5, 1.5, 1.2], [2.5, 1.5, 1.2]])
    supports = np.array([[2, 3, 1], [4, 5, 0]])
    return mobile, base, supports


def lammps_dump(path, positions, radii, types, box, timestep=0, extra_frames=0):
    """Writes a LAMMPS `dump custom` text file (id type radius x y z) for the readers."""
    with open(path, "w") as f:
        for k in range(1 + extra_frames):
            f.write(f"ITEM: TIMESTEP\n{timestep + k}\nITEM: NUMBER OF ATOMS\n{len(positions)}\n")
            f.write(f"ITEM: BOX BOUNDS pp pp ff\n0 {box[0]}\n0 {box[1]}\n0 {box[2]}\n")
            f.write("ITEM: ATOMS id type radius x y z\n")
            for i, (p, r, t) in enumerate(zip(positions, radii, types)):
                f.write(f"{i + 1} {t} {r:.17g} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")


class HandBuilt(unittest.TestCase):
    def test_sphere_on_three_base_spheres(self):
        top, base = tetrahedron()
        r = arches.analyze(top, box=(10, 10), base_positions=base)
        self.assertEqual(r["supports"].tolist(), [[1, 2, 3]])
        self.assertEqual(r["alpha"].tolist(), [0])
        self.assertEqual(r["bridge"].tolist(), [0])
        self.assertEqual(r["n_bridges"], 1)
        b = r["bridges"]
        self.assertEqual(b["size"].tolist(), [1])
        self.assertEqual(b["n_base"].tolist(), [3])
        members, base_ids = arches.bridge_slices(b, 0)
        self.assertEqual(members.tolist(), [0])
        self.assertEqual(base_ids.tolist(), [1, 2, 3])
        self.assertAlmostEqual(b["theta"][0], 0.0, places=12)  # the base triangle is horizontal
        self.assertEqual(r["p_alpha"].tolist(), [1.0, 0.0, 0.0, 0.0])
        self.assertEqual(r["z_mean_eq1"], 6.0)
        self.assertEqual(r["inference"]["balanced"], 1)
        self.assertEqual(r["inference"]["floor_contacts"], 3)  # the base spheres' (mobile only count)
        # A regular tetrahedron of edge σ: volume σ³/(6√2).
        self.assertAlmostEqual(r["tetrahedron_volume"][0], 1 / (6 * math.sqrt(2)), places=10)

    def test_contacts_given_instead_of_found(self):
        top, base = tetrahedron()
        r = arches.analyze(top, box=(10, 10), base_positions=base, contacts=[[0, 1], [0, 2], [0, 3]])
        self.assertEqual(r["supports"].tolist(), [[1, 2, 3]])
        # One listed contact short: two contacts cannot hold a frictionless sphere.
        r = arches.analyze(top, box=(10, 10), base_positions=base, contacts=[[0, 1], [0, 2]])
        self.assertEqual(r["supports"].tolist(), [[-2, -2, -2]])
        self.assertEqual(r["alpha"].tolist(), [-1])
        self.assertEqual(r["inference"]["friction_held"], 1)
        self.assertEqual(r["n_unstabilised"], 1)

    def test_sphere_on_the_floor(self):
        r = arches.analyze([[1.0, 1.0, 0.5]], box=(4, 4))
        self.assertEqual(r["supports"].tolist(), [[-1, -1, -1]])
        self.assertEqual(r["alpha"].tolist(), [0])

    def test_mutual_pair(self):
        mobile, base, supports = mutual_pair()
        r = arches.analyze(mobile, box=(6, 6), base_positions=base, supports=supports)
        self.assertEqual(r["alpha"].tolist(), [1, 1])
        self.assertEqual(r["bridge"].tolist(), [0, 0])
        self.assertEqual(r["n_bridges"], 1)
        b = r["bridges"]
        self.assertEqual(b["size"].tolist(), [2])
        self.assertEqual(b["mutual_pairs"].tolist(), [1])
        self.assertEqual(arches.bridge_slices(b, 0)[1].tolist(), [2, 3, 4, 5])
        self.assertEqual(r["size_counts"].tolist(), [0, 0, 1])
        self.assertIsNone(r["inference"])

    def test_request_subset(self):
        mobile, base, supports = mutual_pair()
        r = arches.analyze(mobile, box=(6, 6), base_positions=base, supports=supports, request={"sphere_states"})
        self.assertEqual(r["alpha"].tolist(), [1, 1])
        self.assertIsNone(r["bridge"])
        self.assertIsNone(r["bridges"])

    def test_gil_released_threads_agree(self):
        top, base = tetrahedron()
        results = [None] * 4

        def run(k):
            results[k] = arches.analyze(top, box=(10, 10), base_positions=base)["supports"].tolist()

        threads = [threading.Thread(target=run, args=(k,)) for k in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(results, [[[1, 2, 3]]] * 4)


class BadInput(unittest.TestCase):
    def assertValueError(self, fragment, *args, **kwargs):
        with self.assertRaises(ValueError) as e:
            arches.analyze(*args, **kwargs)
        self.assertIn(fragment, str(e.exception))

    def test_shapes(self):
        self.assertValueError("positions must have shape (n, 3), got (2, 2)", [[1, 1], [2, 2]], box=(4, 4))
        top, base = tetrahedron()
        self.assertValueError("base_positions must have shape (n, 3)", top, box=(10, 10), base_positions=base[:, :2])
        self.assertValueError("supports must have one row per mobile sphere", top, box=(10, 10), base_positions=base,
                              supports=[[1, 2, 3], [1, 2, 3]])
        self.assertValueError("positions is empty", np.zeros((0, 3)), box=(4, 4))
        self.assertValueError("box", top, box=(10,))

    def test_not_finite(self):
        self.assertValueError("positions[1][2] = nan is not finite", [[1, 1, 0.5], [3, 3, float("nan")]], box=(5, 5))
        self.assertValueError("must be finite and positive", [[1, 1, 0.5]], box=(float("inf"), 5))

    def test_overlap(self):
        self.assertValueError("overlap", [[1, 1, 0.5], [1.5, 1, 0.5]], box=(5, 5))

    def test_below_the_floor(self):
        self.assertValueError("below the floor", [[1, 1, 0.2]], box=(5, 5))

    def test_spheres_of_two_sizes_are_measured_with_their_own_radii(self):
        # A sphere of diameter 0.6 on three touching base spheres of diameter 1 (side 1): it
        # touches them at 0.8, which one size would call a 20 % overlap; and one of diameter 0.6
        # on the floor at z = 0.3, below where a unit sphere could sit.
        side, contact = 1.0, 0.8
        h = (contact ** 2 - side ** 2 / 3) ** 0.5
        base = [[2, 2, 0.5], [3, 2, 0.5], [2.5, 2 + 3 ** 0.5 / 2, 0.5]]
        top = [[2.5, 2 + 3 ** 0.5 / 6, 0.5 + h], [4.5, 4.5, 0.3]]
        r = arches.analyze(top, box=(6, 6), base_positions=base, diameters=[0.6, 0.6], base_diameters=[1, 1, 1])
        self.assertEqual(sorted(r["supports"][0].tolist()), [2, 3, 4])
        self.assertEqual(r["supports"][1].tolist(), [-1, -1, -1])
        self.assertEqual(r["alpha"].tolist(), [0, 0])
        self.assertEqual(r["inference"]["balanced"], 1)
        self.assertEqual(r["inference"]["on_floor"], 1)
        self.assertAlmostEqual(r["tetrahedron_volume"][0], side ** 2 * 3 ** 0.5 / 4 * h / 3, places=12)
        # Lists equal to `diameter` are one size: the same analysis as without them.
        one = arches.analyze([[1, 1, 0.5], [3, 3, 0.5]], box=(5, 5))
        listed = arches.analyze([[1, 1, 0.5], [3, 3, 0.5]], box=(5, 5), diameters=[1.0, 1.0])
        self.assertEqual(listed["alpha"].tolist(), [0, 0])
        self.assertEqual(listed["z_mean_eq1"], one["z_mean_eq1"])

    def test_invalid_supports(self):
        mobile, base, supports = mutual_pair()
        self.assertValueError("out of range", mobile, box=(6, 6), base_positions=base, supports=supports + 10)
        self.assertValueError("friction", [[1, 1, 0.5]], box=(5, 5), friction="sticky")
        self.assertValueError("unknown descriptor", [[1, 1, 0.5]], box=(5, 5), request=["phi"])


class Readers(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_lammps_dump_to_analysis(self):
        top, base = tetrahedron()
        atoms = np.vstack([base, top])  # source ids 1..3 the base, 4 the mobile sphere
        path = self.dir / "t.dump"
        lammps_dump(path, atoms + [0, 0, 2.0], [0.5] * 4, [2, 2, 2, 1], (10, 10, 20), timestep=500, extra_frames=1)
        frames = list(arches.read_lammps_dump(path))
        self.assertEqual(len(frames), 2)
        f = frames[0]
        self.assertEqual(f["timestep"], 500)
        self.assertEqual(f["ids"].tolist(), [1, 2, 3, 4])
        self.assertEqual(list(f["types"]), ["2", "2", "2", "1"])
        self.assertEqual(f["radii"].tolist(), [0.5] * 4)
        self.assertEqual(f["periodic"], (True, True, False))
        np.testing.assert_allclose(f["positions"][3], top[0] + [0, 0, 2.0])
        imported = arches.import_frame(f, base_types={"2"}, floor=2.0)
        self.assertEqual(imported["ids"].tolist(), [4, 1, 2, 3])
        self.assertEqual(imported["supports"].tolist(), [[1, 2, 3]])
        self.assertEqual(imported["report"]["balanced"], 1)
        r = arches.analyze(imported)
        self.assertEqual(r["alpha"].tolist(), [0])
        self.assertEqual(r["cycle"], 500)

    def test_xyz_and_contacts(self):
        top, base = tetrahedron()
        atoms = np.vstack([top, base])
        path = self.dir / "t.xyz"
        with open(path, "w") as f:
            f.write('4\nLattice="10 0 0 0 10 0 0 0 10" pbc="T T F" Properties=species:S:1:pos:R:3:radius:R:1\n')
            for k, p in enumerate(atoms):
                f.write(f"{'M' if k == 0 else 'B'} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g} 0.5\n")
        (frame,) = arches.read_xyz(path)
        self.assertEqual(list(frame["types"]), ["M", "B", "B", "B"])
        contacts_path = self.dir / "pairs.dump"
        contacts_path.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp pp ff\n"
                                 "0 10\n0 10\n0 10\nITEM: ENTRIES c_p[1] c_p[2]\n1 2\n1 3\n")
        (pairs,) = arches.read_lammps_contacts(contacts_path)
        self.assertEqual(pairs["pairs"].tolist(), [[1, 2], [1, 3]])
        # Two listed contacts: not held without friction; all three from the geometry: held.
        imported = arches.import_frame(frame, base_types="B", contacts=pairs["pairs"])
        self.assertEqual(imported["report"]["friction_held"], 1)
        self.assertEqual(arches.import_frame(frame, base_types="B")["supports"].tolist(), [[1, 2, 3]])

    def test_reader_errors(self):
        with self.assertRaises(OSError):
            list(arches.read_lammps_dump(self.dir / "missing.dump"))
        bad = self.dir / "bad.dump"
        bad.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\n"
                       "ITEM: ATOMS id type x y z\n1 1 0 0 nan\n")
        with self.assertRaises(ValueError) as e:
            list(arches.read_lammps_dump(bad))
        self.assertIn("bad.dump", str(e.exception))


@unittest.skipUnless(os.environ.get("ARCHES_GENERATOR") and os.environ.get("ARCHES_ANALYZER"),
                     "needs the generator and the analyzer executables")
class AgainstTheCli(unittest.TestCase):
    """analyze() on a generated, shaken configuration gives arches-analyzer analyze's numbers."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = Path(cls.tmp.name)
        cls.pb = d / "shaken.pb"
        subprocess.run([os.environ["ARCHES_GENERATOR"], "shake", "--n", "600", "--preset", "phi0.580", "--cycles",
                        "2", "--sample-every", "2", "--seed", "4", "-o", str(cls.pb)], check=True,
                       capture_output=True)
        out = d / "analysis.json"
        subprocess.run([os.environ["ARCHES_ANALYZER"], "analyze", "-i", str(cls.pb), "-o", str(out)], check=True,
                       capture_output=True)
        cls.cli = json.loads(out.read_text())
        (cls.config,) = arches.read_configurations(cls.pb)
        cls.result = arches.analyze(cls.config)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_scalars(self):
        for key in ("n_mobile", "n_stabilised", "n_unstabilised", "z_mean_eq1", "z_mean_contacts", "phi_bulk",
                    "slab_z_min", "slab_z_max", "n_bridges", "base_top_z", "free_surface_z", "phi_defined"):
            self.assertEqual(self.result[key], self.cli[key], key)
        self.assertEqual(self.result["p_alpha"].tolist(), self.cli["p_alpha"])
        self.assertEqual(self.result["size_counts"].tolist(), self.cli["size_counts"])
        self.assertGreater(int(self.cli["size_counts"][2]), 0)  # mutual pairs: a real test

    def test_per_sphere(self):
        self.assertEqual(self.result["alpha"].tolist(), self.cli["sphere_alpha"])
        self.assertEqual(self.result["bridge"].tolist(), self.cli["sphere_bridge"])
        np.testing.assert_array_equal(self.result["tetrahedron_volume"],
                                      np.array([float(v) for v in self.cli["tetrahedron_volume"]]))

    def test_bridge_table(self):
        b = self.result["bridges"]
        cli = self.cli["bridges"]
        self.assertEqual(len(b["size"]), len(cli))
        for key in ("label", "size", "n_base", "mutual_pairs", "string_like", "wraps", "axis_defined",
                    "unstabilised", "theta", "inertia", "sharpness", "inertia_sum", "sharpness_sum"):
            self.assertEqual(b[key].tolist(), [c[key] for c in cli], key)
        self.assertEqual(b["com"].tolist(), [[c["com_x"], c["com_y"], c["com_z"]] for c in cli])
        self.assertEqual(b["axis"].tolist(), [[c["axis_x"], c["axis_y"], c["axis_z"]] for c in cli])
        for label in (0, len(cli) - 1):
            members, base = arches.bridge_slices(b, label)
            self.assertEqual(members.tolist(), cli[label]["members"])
            self.assertEqual(base.tolist(), cli[label]["base"])

    def test_configuration_round_trip_and_inference(self):
        c = self.config
        self.assertEqual(c["positions"].shape, (600, 3))
        self.assertEqual(c["generation"]["kind"], "GENERATION_KIND_SHAKEN")
        # Supports left out: inferred from the geometry, as arches-import would (docs/importing.md
        # measures how close a shaken packing comes back).
        r = arches.analyze(c["positions"], box=c["box"], base_positions=c["base_positions"])
        self.assertEqual(r["inference"]["balanced"] + r["inference"]["on_floor"], 600)
        self.assertLess(abs(r["n_bridges"] - self.result["n_bridges"]), 0.1 * self.result["n_bridges"])

    def test_example_script(self):
        """examples/lammps_dump_to_pn.py on a dump of this configuration draws p(n)."""
        c = self.config
        atoms = np.vstack([c["positions"], c["base_positions"]])
        types = [1] * len(c["positions"]) + [2] * len(c["base_positions"])
        d = Path(self.tmp.name)
        lammps_dump(d / "p.dump", atoms, [0.5] * len(atoms), types, (c["box"][0], c["box"][1], 100))
        env = dict(os.environ, MPLBACKEND="Agg")
        subprocess.run([sys.executable, str(ROOT / "examples" / "lammps_dump_to_pn.py"), str(d / "p.dump"),
                        str(d / "pn.png")], check=True, env=env, capture_output=True)
        self.assertGreater((d / "pn.png").stat().st_size, 1000)


@unittest.skipUnless(os.environ.get("ARCHES_SMALL_DATA"), "needs the small database (ctest fixture figures_small_db)")
class Store(unittest.TestCase):
    def test_read_store_matches_a_fresh_analysis(self):
        db = Path(os.environ["ARCHES_SMALL_DATA"]) / "arches.db"
        stored = arches.read_store(db, sequence=1)
        config = stored["configuration"]
        self.assertEqual(config["sequence"], 1)
        r = arches.analyze(config)
        b = stored["bridges"]
        self.assertEqual(len(b["label"]), r["n_bridges"])
        self.assertEqual(b["size"].tolist(), r["bridges"]["size"].tolist())
        self.assertEqual(b["members"][0], arches.bridge_slices(r["bridges"], 0)[0].tolist())
        self.assertAlmostEqual(stored["stats"]["z_mean_eq1"], r["z_mean_eq1"], places=12)
        with self.assertRaises(ValueError):
            arches.read_store(db, run="no-such-run")
        with self.assertRaises(ValueError):
            arches.configuration_from_bytes(b"\xff\xff\xff")


if __name__ == "__main__":
    unittest.main()
