#!/usr/bin/python3
"""Local bond-order (Steinhardt q6, ten Wolde–Frenkel) crystallinity of stored packings, as the
analyzer computes it: per configuration the fraction of crystalline mobile spheres, the largest
crystalline cluster, Q6 and how the crystal lies in the box; and the compaction events of a run's
per-cycle φ series.

    /usr/bin/python3 scripts/crystallinity.py data/run/phi0.580.pb [--csv data/run/phi0.580.pb.cycles.csv]
    /usr/bin/python3 scripts/crystallinity.py --db data/arches.db [--run RUN] [--analysis A] [--json]
    /usr/bin/python3 scripts/crystallinity.py data/run/phi0.580.pb --cycles 7100:7100 --gr   # g(r), to place the cut-off
    /usr/bin/python3 scripts/crystallinity.py --db arches.db --sql | sqlite3 ...  # table of configurations to exclude

The numbers are the analyzer's (analyzer/src/Crystallinity.cpp, the one implementation): with --db
they are read from the store's configuration_results, and a configuration whose stored analyses
have none at these thresholds (stored before the store knew the descriptor, or other thresholds)
is analysed by arches-analyzer from its stored bytes; a .pb file goes through arches-analyzer.
docs/crystallinity.md gives the method, the thresholds and the validation.
"""
import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.path.join(HERE, "..", os.environ.get("ARCHES_BUILD_DIR", "build"))
DEFAULT_CUTOFF = 1.30      # σ; first minimum of g(r), amorphous and crystallised alike (docs/crystallinity.md)
DEFAULT_BOND = 0.7         # ten Wolde–Frenkel: normalised q6(i)·q6(j)* above this is a solid-like bond
DEFAULT_MIN_BONDS = 7      # a sphere with at least this many solid-like bonds is crystalline
# The analyzer's per-configuration fields and the store's columns of the same name.
FIELDS = ("n_mobile", "n_crystalline", "crystalline_fraction", "largest_crystal", "largest_crystal_z_min",
          "largest_crystal_z_max", "q6_global", "q6_mean", "q6_neighbours_mean", "crystal_bonds",
          "crystal_bonds_horizontal", "crystal_bonds_aligned")


class InputError(ValueError):
    """A configuration source or option that cannot be analysed; the message names it."""


# ----------------------------------------------------------------------------- the analyzer's numbers

def row_from(values, defined=True):
    """One configuration's table row from the analyzer's fields (an Analysis or a store row). The
    crystal's orientation as the documentation defines it: `flat`, the share of crystal bonds that
    are horizontal, and `axis`, the share of those within 10° of x or y (None without such bonds)."""
    if not defined:
        return {"n_mobile": int(values.get("n_mobile") or 0), "defined": False, "crystalline_fraction": None,
                "n_crystalline": None, "largest_cluster": None, "cluster_zmin": None, "cluster_zmax": None,
                "Q6": None, "q6_mean": None, "neighbours_mean": None, "crystal_bonds": None,
                "crystal_bonds_horizontal": None, "horizontal_axis_aligned": None}
    get = lambda k: values.get(k) or 0
    bonds, horizontal, aligned = int(get("crystal_bonds")), int(get("crystal_bonds_horizontal")), \
        int(get("crystal_bonds_aligned"))
    largest = int(get("largest_crystal"))
    return {
        "n_mobile": int(get("n_mobile")),
        "defined": True,
        "crystalline_fraction": float(get("crystalline_fraction")),
        "n_crystalline": int(get("n_crystalline")),
        "largest_cluster": largest,
        "cluster_zmin": float(get("largest_crystal_z_min")) if largest else None,
        "cluster_zmax": float(get("largest_crystal_z_max")) if largest else None,
        "Q6": float(get("q6_global")),
        "q6_mean": float(get("q6_mean")),
        "neighbours_mean": float(get("q6_neighbours_mean")),
        "crystal_bonds": bonds,
        "crystal_bonds_horizontal": horizontal / bonds if bonds else None,
        "horizontal_axis_aligned": aligned / horizontal if horizontal else None,
    }


def threshold_options(t):
    return ["--crystal-cutoff", repr(t["cutoff"]), "--crystal-bond", repr(t["bond"]),
            "--crystal-min-bonds", str(t["min_bonds"])]


def run_analyzer(analyzer, path, only, thresholds):
    """arches-analyzer analyze on a configuration file (binary or JSON): its analyses, a list."""
    if not os.path.exists(analyzer):
        raise InputError(f"no analyzer at {analyzer}: build it (cmake --build build --target arches-analyzer) "
                         "or give --analyzer / ARCHES_ANALYZER")
    command = [analyzer, "analyze", "--input", path, "--only", only] + threshold_options(thresholds)
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise InputError(f"{' '.join(command)} failed ({done.returncode}): {done.stderr.strip()}")
    out = json.loads(done.stdout)
    return out if isinstance(out, list) else [out]


def in_cycles(cycle, cycles):
    return cycles[0] <= cycle <= cycles[1]


def rows_from_pb(path, analyzer, thresholds, cycles):
    if not os.path.exists(path):
        raise InputError(f"no configuration file at {path}")
    rows = []
    for a in run_analyzer(analyzer, path, "crystallinity", thresholds):
        cycle = int(a.get("cycle", 0))
        if in_cycles(cycle, cycles):
            rows.append({**row_from(a, a.get("crystallinity_defined", False)), "config_id": None, "analysis_id": None,
                         "run_id": a.get("run_id", ""), "sequence": int(a.get("sequence", 0)), "cycle": cycle})
    return rows


def effective_thresholds(request_json):
    """The thresholds an analysis was made with, from its stored request (0 or absent: the defaults)."""
    r = json.loads(request_json or "{}")
    if not r.get("crystallinity"):
        return None
    return {"cutoff": float(r.get("crystal_cutoff") or DEFAULT_CUTOFF), "bond": float(r.get("crystal_bond") or DEFAULT_BOND),
            "min_bonds": int(r.get("crystal_min_bonds") or DEFAULT_MIN_BONDS)}


def same_thresholds(a, b):
    return a is not None and abs(a["cutoff"] - b["cutoff"]) < 1e-12 and abs(a["bond"] - b["bond"]) < 1e-12 \
        and a["min_bonds"] == b["min_bonds"]


def load_bindings(path):
    sys.path.insert(0, path)
    try:
        from arches.v1 import configuration_pb2
        from google.protobuf import json_format
    except ImportError as e:
        raise InputError(f"cannot import the arches.v1 bindings from {path}: {e} "
                         "(build them: cmake --build build --target arches_python_bindings)") from e
    return configuration_pb2, json_format


def analyse_stored(db, config_ids, only, thresholds, analyzer, bindings):
    """The analyzer's analyses of stored configurations, from their raw bytes, by config_id."""
    configuration_pb2, json_format = load_bindings(bindings)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "configurations.json")
        with open(path, "w") as f:
            for config_id in config_ids:
                message = configuration_pb2.Configuration()
                message.ParseFromString(db.execute("SELECT raw FROM configurations WHERE config_id = ?",
                                                   (config_id,)).fetchone()[0])
                f.write(json_format.MessageToJson(message, preserving_proto_field_name=True, indent=None) + "\n")
        analyses = run_analyzer(analyzer, path, only, thresholds)
    if len(analyses) != len(config_ids):
        raise InputError(f"the analyzer returned {len(analyses)} analyses for {len(config_ids)} configurations")
    return dict(zip(config_ids, analyses))


def open_store(path):
    if not os.path.exists(path):
        raise InputError(f"no store database at {path}")
    return sqlite3.connect(f"file:{path}?mode=ro", uri=True)


def selected_configurations(db, run, cycles):
    query = "SELECT config_id, run_id, sequence, cycle FROM configurations"
    args = ()
    if run:
        query += " WHERE run_id = ?"
        args = (run,)
    return [r for r in db.execute(query + " ORDER BY run_id, sequence", args) if in_cycles(r[3], cycles)]


def rows_from_db(path, run, analysis, analyzer, bindings, thresholds, cycles):
    """Stored crystallinity where an analysis at these thresholds holds it (--analysis, else the
    newest such analysis of each configuration); the analyzer on the stored bytes for the rest."""
    db = open_store(path)
    configs = selected_configurations(db, run, cycles)
    columns = {r[1] for r in db.execute("PRAGMA table_info(configuration_results)")}
    stored = {}
    if "crystalline_fraction" in columns:          # a store of schema version 5 or later
        query = (f"SELECT r.config_id, r.analysis_id, a.request, {', '.join('r.' + f for f in FIELDS)} "
                 "FROM configuration_results r JOIN analyses a ON a.analysis_id = r.analysis_id "
                 "WHERE r.crystalline_fraction IS NOT NULL")
        args = ()
        if analysis is not None:
            query += " AND r.analysis_id = ?"
            args = (analysis,)
        for config_id, analysis_id, request, *values in db.execute(query + " ORDER BY r.analysis_id", args):
            if same_thresholds(effective_thresholds(request), thresholds):
                stored[config_id] = (analysis_id, dict(zip(FIELDS, values)))   # the newest wins
    missing = [c[0] for c in configs if c[0] not in stored]
    computed = {}
    if missing:
        print(f"crystallinity: {len(missing)} of {len(configs)} configurations have no stored crystallinity at "
              "these thresholds; analysing their stored bytes with arches-analyzer (arches-store replay stores it)",
              file=sys.stderr)
        computed = analyse_stored(db, missing, "crystallinity", thresholds, analyzer, bindings)
    rows = []
    for config_id, run_id, sequence, cycle in configs:
        if config_id in stored:
            analysis_id, values = stored[config_id]
            row = row_from(values)
        else:
            analysis_id, a = None, computed[config_id]
            row = row_from(a, a.get("crystallinity_defined", False))
        rows.append({**row, "config_id": config_id, "analysis_id": analysis_id, "run_id": run_id,
                     "sequence": int(sequence), "cycle": int(cycle)})
    return rows


def pair_distribution(args, thresholds, cycles):
    """g(r) of the first selected configuration, from the analyzer: (analysis, [(r, g)])."""
    if args.pb:
        if not os.path.exists(args.pb):
            raise InputError(f"no configuration file at {args.pb}")
        chosen = [a for a in run_analyzer(args.analyzer, args.pb, "pair_distribution", thresholds)
                  if in_cycles(int(a.get("cycle", 0)), cycles)]
    else:
        db = open_store(args.db)
        configs = selected_configurations(db, args.run, cycles)[:1]
        chosen = list(analyse_stored(db, [c[0] for c in configs], "pair_distribution", thresholds, args.analyzer,
                                     args.bindings).values())
    if not chosen:
        raise InputError("no configuration selected")
    a = chosen[0]
    g, width = a.get("pair_distribution", []), float(a.get("pair_distribution_bin", 0))
    if not g:
        raise InputError(f"{a.get('run_id')}#{a.get('sequence')}: no g(r): no centre lies 3σ from the floor and the "
                         "top, or the box is narrower than 5σ")
    return a, [((k + 0.5) * width, v) for k, v in enumerate(g)]


# ----------------------------------------------------------------------------- the φ series

def read_cycle_phi(path):
    """cycle -> φ from a generator's per-cycle CSV (a half-written last line is ignored)."""
    phi = {}
    with open(path) as f:
        header = f.readline().strip().split(",")
        try:
            ci, pi = header.index("cycle"), header.index("phi")
        except ValueError as e:
            raise InputError(f"{path}: no cycle/phi columns in header {header}") from e
        for line in f:
            cols = line.rstrip("\n").split(",")
            if len(cols) == len(header):
                try:
                    phi[int(cols[ci])] = float(cols[pi])
                except ValueError:
                    continue
    return phi


def compaction_events(phi_by_cycle, excess, merge_gap=0):
    """Runs of consecutive cycles with φ above the steady-state mean by more than `excess`.

    The steady-state mean is the mean over cycles outside events, found by iterating (the plain mean
    of a series with a 1000-cycle event at +0.05 sits 0.01 too high and would hide half the event).
    Runs separated by at most `merge_gap` cycles below the threshold count as one event."""
    import numpy as np
    cycles = np.array(sorted(phi_by_cycle))
    phi = np.array([phi_by_cycle[c] for c in cycles])
    if len(phi) == 0:
        raise InputError("empty φ series")
    outside = np.ones(len(phi), bool)
    for _ in range(50):
        mean = float(phi[outside].mean())
        now = phi <= mean + excess
        if (now == outside).all() or not now.any():
            break
        outside = now
    above = phi > mean + excess
    runs = []
    k = 0
    while k < len(cycles):
        if above[k]:
            s = k
            while k + 1 < len(cycles) and above[k + 1] and cycles[k + 1] == cycles[k] + 1:
                k += 1
            if runs and cycles[s] - cycles[runs[-1][1]] - 1 <= merge_gap:
                runs[-1][1] = k
            else:
                runs.append([s, k])
        k += 1
    events = []
    for s, e in runs:
        peak = s + int(np.argmax(phi[s:e + 1]))
        events.append({"start": int(cycles[s]), "end": int(cycles[e]), "length": int(cycles[e] - cycles[s] + 1),
                       "peak_cycle": int(cycles[peak]), "peak_phi": float(phi[peak])})
    return {"mean_phi": mean, "plain_mean_phi": float(phi.mean()), "std_phi": float(phi[outside].std()),
            "cycles": int(len(cycles)), "threshold": mean + excess, "events": events}


# ----------------------------------------------------------------------------- main

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pb", nargs="?", help="length-delimited arches.v1.Configuration file")
    parser.add_argument("--db", help="store database instead of a .pb file")
    parser.add_argument("--run", help="with --db: only this run id")
    parser.add_argument("--analysis", type=int, help="with --db: read this analysis's stored crystallinity "
                        "(default: the newest analysis of each configuration that has it at these thresholds)")
    parser.add_argument("--csv", help="the generator's per-cycle CSV: φ per configuration and compaction events")
    parser.add_argument("--cutoff", type=float, default=DEFAULT_CUTOFF, help="neighbour cut-off in σ (%(default)s)")
    parser.add_argument("--bond", type=float, default=DEFAULT_BOND,
                        help="solid-like bond threshold on normalised q6·q6* (%(default)s)")
    parser.add_argument("--min-bonds", type=int, default=DEFAULT_MIN_BONDS,
                        help="solid-like bonds that make a sphere crystalline (%(default)s)")
    parser.add_argument("--crystallised", type=float, default=0.05,
                        help="crystalline fraction above which a configuration is called crystallised (%(default)s)")
    parser.add_argument("--event-excess", type=float, default=0.01,
                        help="with --csv: an event is φ above the series mean by more than this (%(default)s)")
    parser.add_argument("--cycles", metavar="FIRST:LAST", help="only configurations with FIRST <= cycle <= LAST")
    parser.add_argument("--merge-gap", type=int, default=20,
                        help="with --csv: runs above the threshold this many cycles apart or less are one event (%(default)s)")
    parser.add_argument("--gr", action="store_true", help="print g(r) of the first selected configuration and stop")
    parser.add_argument("--sql", action="store_true",
                        help="print SQL that records the crystallised configurations in a table `crystallised` "
                             "(run_id, cycle, config_id, fraction) for excluding them in store queries")
    parser.add_argument("--json", action="store_true", help="one JSON document on stdout instead of the table")
    parser.add_argument("--analyzer", default=os.environ.get("ARCHES_ANALYZER",
                                                             os.path.join(BUILD, "analyzer", "arches-analyzer")),
                        help="arches-analyzer (default: $ARCHES_ANALYZER, else the build tree's)")
    parser.add_argument("--bindings", default=os.path.join(BUILD, "python"),
                        help="with --db: the generated Python bindings, to hand stored bytes to the analyzer")
    args = parser.parse_args(argv)
    if bool(args.pb) == bool(args.db):
        parser.error("give exactly one input: a .pb file or --db")
    thresholds = {"cutoff": args.cutoff, "bond": args.bond, "min_bonds": args.min_bonds}
    try:
        if not (args.cutoff > 0 and -1.0 <= args.bond <= 1.0 and args.min_bonds >= 1):
            raise InputError(f"bad thresholds: cutoff {args.cutoff}, bond {args.bond}, min bonds {args.min_bonds}")
        cycles = (0, float("inf"))
        if args.cycles:
            try:
                a, b = args.cycles.split(":")
                cycles = (int(a or 0), float(b) if b else float("inf"))
            except ValueError as e:
                raise InputError(f"--cycles wants FIRST:LAST, got {args.cycles!r}") from e
        if args.gr:
            a, g = pair_distribution(args, thresholds, cycles)
            print(f"# g(r) of {a.get('run_id')}#{a.get('sequence')} (cycle {a.get('cycle')}), mobile centres 3σ "
                  "above the floor and below the top against every sphere; r in the configuration's length unit")
            for r, v in g:
                print(f"{r:.3f} {v:.4f}")
            return 0
        phi = read_cycle_phi(args.csv) if args.csv else {}
        rows = rows_from_pb(args.pb, args.analyzer, thresholds, cycles) if args.pb else \
            rows_from_db(args.db, args.run, args.analysis, args.analyzer, args.bindings, thresholds, cycles)
        for r in rows:
            r["phi"] = phi.get(r["cycle"])
    except (InputError, OSError, sqlite3.Error) as e:
        print(f"crystallinity: {e}", file=sys.stderr)
        return 2

    measured = [r for r in rows if r["defined"]]
    crystallised = [r for r in measured if r["crystalline_fraction"] > args.crystallised]
    fractions = [r["crystalline_fraction"] for r in measured]
    summary = {
        "configurations": len(rows),
        "undefined": len(rows) - len(measured),
        "crystallised": len(crystallised),
        "crystallised_cycles": [r["cycle"] for r in crystallised],
        "mean_crystalline_fraction": sum(fractions) / len(fractions) if fractions else None,
        "max_crystalline_fraction": max(fractions, default=None),
        "thresholds": {"cutoff_sigma": args.cutoff, "bond": args.bond, "min_bonds": args.min_bonds,
                       "crystallised_fraction": args.crystallised},
    }
    if phi:
        summary["phi_series"] = compaction_events(phi, args.event_excess, args.merge_gap)
    if args.sql:
        print("CREATE TEMP TABLE IF NOT EXISTS crystallised "
              "(run_id TEXT NOT NULL, cycle INTEGER NOT NULL, config_id INTEGER, fraction REAL NOT NULL);")
        for r in crystallised:
            run = r["run_id"].replace("'", "''")
            cid = "NULL" if r["config_id"] is None else int(r["config_id"])
            print(f"INSERT INTO crystallised VALUES ('{run}', {r['cycle']}, {cid}, {r['crystalline_fraction']:.4f});")
        return 0
    if args.json:
        json.dump({"configurations": rows, "summary": summary}, sys.stdout, indent=1)
        print()
        return 0

    print(f"{'id':>6} {'seq':>4} {'cycle':>6} {'phi':>7} {'xtal':>7} {'largest':>7} {'z range':>13} "
          f"{'Q6':>7} {'<q6>':>6} {'<nb>':>5} {'flat':>5} {'axis':>5}")
    opt = lambda v: f"{v:5.2f}" if v is not None else "    -"
    for r in rows:
        ph = f"{r['phi']:.4f}" if r["phi"] is not None else "-"
        cid = r["config_id"] if r["config_id"] is not None else "-"
        if not r["defined"]:
            print(f"{cid:>6} {r['sequence']:>4} {r['cycle']:>6} {ph:>7}   (undefined: box narrower than twice "
                  "the cut-off)")
            continue
        zr = f"{r['cluster_zmin']:5.1f}-{r['cluster_zmax']:<5.1f}" if r["largest_cluster"] else "-"
        print(f"{cid:>6} {r['sequence']:>4} {r['cycle']:>6} {ph:>7} {r['crystalline_fraction']:7.4f} "
              f"{r['largest_cluster']:>7} {zr:>13} {r['Q6']:7.4f} {r['q6_mean']:6.3f} {r['neighbours_mean']:5.2f} "
              f"{opt(r['crystal_bonds_horizontal'])} {opt(r['horizontal_axis_aligned'])}")
    if measured:
        print(f"# {summary['configurations']} configurations, {summary['crystallised']} crystallised "
              f"(crystalline fraction > {args.crystallised}); mean fraction "
              f"{summary['mean_crystalline_fraction']:.4f}, max {summary['max_crystalline_fraction']:.4f}")
    else:
        print("# no configurations selected" if not rows else "# no configuration with a defined crystallinity")
    if crystallised:
        print("# crystallised cycles:", " ".join(str(c) for c in summary["crystallised_cycles"]))
    if phi:
        s = summary["phi_series"]
        print(f"# φ series: {s['cycles']} cycles, steady mean {s['mean_phi']:.4f} ± {s['std_phi']:.4f} "
              f"(all cycles {s['plain_mean_phi']:.4f}); {len(s['events'])} events above {s['threshold']:.4f} "
              f"(runs <= {args.merge_gap} cycles apart merged)")
        for e in s["events"]:
            print(f"#   cycles {e['start']}-{e['end']} ({e['length']}), peak φ {e['peak_phi']:.4f} at {e['peak_cycle']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
