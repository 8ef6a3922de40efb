#!/usr/bin/python3
"""Arches in a DEM packing against the Mehta-Barker ones: one table from arches-import's report,
the analyzer's JSON and the LAMMPS dump's own contact count (scripts/dem-arches.sh runs it).

    /usr/bin/python3 scripts/dem-summary.py --label L --import-report R.jsonl --analysis A.json \
        --dump D.dump [--label ... ] [--mb-db data/famQ/arches.db --mb-run famQ-s1-phi0.560]

Per variant: ⟨Z⟩ as touching spheres per mobile sphere (arches' contact search or the given
contact list) and LAMMPS's `compute contact/atom` mean over the mobile spheres; the fraction of
spheres without three supports (friction-held and rattlers); p(α); the fraction of spheres in
bridges of two or more; the mean bridge size over those; the mean θ of bridges with n >= 5.
When the dump's mobile spheres have more than one radius, a second table gives the same per
sphere size (LAMMPS's contact/atom, spheres without three supports, α, in bridges).
"""
import argparse
import json
import math
import sqlite3
import sys


def lammps_contacts(path):
    """Mean of the c_z (contact/atom) column over the type-1 atoms of the dump's last frame."""
    lines = open(path).read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[start].split()[2:]
    if "c_z" not in cols:
        return float("nan")
    t, z = cols.index("type"), cols.index("c_z")
    values = [float(f[z]) for f in (l.split() for l in lines[start + 1:]) if len(f) == len(cols) and f[t] == "1"]
    return sum(values) / len(values)


def mobile_atoms(path):
    """(radius, c_z) of the type-1 atoms of the dump's last frame, in ascending id: the order of
    the mobile spheres in an imported configuration."""
    lines = open(path).read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[start].split()[2:]
    if "radius" not in cols:
        return []
    i, t, r = cols.index("id"), cols.index("type"), cols.index("radius")
    z = cols.index("c_z") if "c_z" in cols else None
    rows = [f for f in (l.split() for l in lines[start + 1:]) if len(f) == len(cols) and f[t] == "1"]
    rows.sort(key=lambda f: int(f[i]))
    return [(float(f[r]), float(f[z]) if z is not None else float("nan")) for f in rows]


def by_size(label, atoms, a):
    """Rows of the per-size table for one variant."""
    sizes = {b["label"]: b["size"] for b in a.get("bridges", [])}
    out = []
    for radius in sorted({r for r, _ in atoms}):
        ids = [k for k, (r, _) in enumerate(atoms) if r == radius]
        alphas = [a["sphere_alpha"][k] for k in ids]
        held = [x for x in alphas if x >= 0]
        in_bridges = sum(sizes.get(a["sphere_bridge"][k], 1) >= 2 for k in ids)
        out.append(f"| {label} | {2 * radius:g} | {len(ids)} | {sum(atoms[k][1] for k in ids) / len(ids):.3f} | "
                   f"{100 * (len(ids) - len(held)) / len(ids):.1f} % | "
                   f"{sum(held) / len(held) if held else float('nan'):.3f} | {100 * in_bridges / len(ids):.1f} % |")
    return out


def from_analysis(a):
    n = a["n_mobile"]
    sizes = a.get("size_counts", [])
    in_bridges = sum(k * c for k, c in enumerate(sizes) if k >= 2)
    bridges = sum(c for k, c in enumerate(sizes) if k >= 2)
    thetas = [b["theta"] for b in a.get("bridges", []) if b.get("size", 0) >= 5 and b.get("axis_defined")]
    return {
        "p_alpha": a["p_alpha"],
        "in_bridges": in_bridges / n,
        "mean_size": in_bridges / bridges if bridges else float("nan"),
        "theta": math.degrees(sum(thetas) / len(thetas)) if thetas else float("nan"),
        "unstabilised": a.get("n_unstabilised", 0) / n,
    }


def mehta_barker(db, run):
    """The same numbers over every configuration of a stored run, first analysis."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    where = ("JOIN configurations c USING (config_id) WHERE c.run_id = ?1 AND r.analysis_id = "
             "(SELECT MIN(analysis_id) FROM configuration_results JOIN configurations USING (config_id) WHERE run_id = ?1)")
    stats = con.execute("SELECT AVG(r.p_alpha0), AVG(r.p_alpha1), AVG(r.p_alpha2), AVG(r.p_alpha3), SUM(r.n_mobile) "
                        "FROM configuration_results r " + where, (run,)).fetchone()
    if stats[4] is None:
        sys.exit(f"dem-summary.py: no analysed run {run} in {db}")
    sizes = con.execute("SELECT SUM(CASE WHEN r.size >= 2 THEN r.size ELSE 0 END), SUM(r.size >= 2), "
                        "AVG(CASE WHEN r.size >= 5 AND r.axis_defined THEN r.theta END) FROM bridges r " + where,
                        (run,)).fetchone()
    return {"p_alpha": list(stats[:4]), "in_bridges": sizes[0] / stats[4], "mean_size": sizes[0] / sizes[1],
            "theta": math.degrees(sizes[2]) if sizes[2] is not None else float("nan")}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--label", action="append", required=True)
    p.add_argument("--import-report", action="append", required=True)
    p.add_argument("--analysis", action="append", required=True)
    p.add_argument("--dump", action="append", required=True)
    p.add_argument("--mb-db")
    p.add_argument("--mb-run", action="append", default=[])
    a = p.parse_args()
    if not (len(a.label) == len(a.import_report) == len(a.analysis) == len(a.dump)):
        sys.exit("dem-summary.py: give --label, --import-report, --analysis and --dump once per variant")
    print("| packing | Z, touching spheres (arches) | Z, LAMMPS contact/atom | without three supports "
          "(friction-held + rattlers) | p(α = 0, 1, 2, 3) | in bridges (n ≥ 2) | mean n (n ≥ 2) | mean θ (n ≥ 5) |")
    print("|---|---|---|---|---|---|---|---|")
    for label, report, analysis, dump in zip(a.label, a.import_report, a.analysis, a.dump):
        r = [json.loads(l) for l in open(report) if l.strip()][-1]
        an = json.load(open(analysis))
        an = an[-1] if isinstance(an, list) else an
        d = from_analysis(an)
        without = (r["friction_held"] + r["rattlers"]) / r["n_mobile"]
        print(f"| {label} | {r['mobile_sphere_contacts']:.3f} | {lammps_contacts(dump):.3f} | {100 * without:.1f} % "
              f"({r['friction_held']} + {r['rattlers']}) | {' / '.join(f'{x:.3f}' for x in d['p_alpha'])} | "
              f"{100 * d['in_bridges']:.1f} % | {d['mean_size']:.2f} | {d['theta']:.1f}° |")
    rows = []
    for label, analysis, dump in zip(a.label, a.analysis, a.dump):
        atoms = mobile_atoms(dump)
        an = json.load(open(analysis))
        an = an[-1] if isinstance(an, list) else an
        if len({r for r, _ in atoms}) > 1 and len(atoms) == an["n_mobile"]:
            rows += by_size(label, atoms, an)
    for run in a.mb_run:
        d = mehta_barker(a.mb_db, run)
        print(f"| Mehta–Barker {run} | — | — | 0 | {' / '.join(f'{x:.3f}' for x in d['p_alpha'])} | "
              f"{100 * d['in_bridges']:.1f} % | {d['mean_size']:.2f} | {d['theta']:.1f}° |")
    if rows:
        print()
        print("| packing | diameter | spheres | Z, LAMMPS contact/atom | without three supports | mean α | in bridges (n ≥ 2) |")
        print("|---|---|---|---|---|---|---|")
        print("\n".join(rows))


if __name__ == "__main__":
    main()
