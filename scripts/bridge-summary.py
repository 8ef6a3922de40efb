#!/usr/bin/env python3
"""Bridge statistics of shaking runs straight from their configuration files, for calibration
scans and seed comparisons without a store: each run's .pb is analysed by arches-analyzer (or an
analysis JSON is read), the configurations at or after --skip cycles are kept, and one markdown row
per run gives φ, ⟨Z⟩, p(α), the fraction f of spheres in bridges of n ≥ 2, bridges B and loops L
per sphere (⟨α⟩ = 2 (f − B + L), docs/shaking-variants.md), the string-like fraction and the mean θ of
bridges of n ≥ 2 with a defined axis (± its standard error over configurations). With --group,
runs that differ only in their seed are pooled and the errors are over seeds.

Usage: scripts/bridge-summary.py [--skip 200] [--analyzer PATH] [--json out.json] [--group REGEX]
                                 run1.pb|run1.json [run2 ...]
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ANALYZER = os.path.join(HERE, "..", "build", "analyzer", "arches-analyzer")


def analyses(path, analyzer):
    """The analyses of one run: an analysis JSON as is, a configuration file through the analyzer
    (its JSON kept beside the file as <path>.analysis.json, reused while newer than the file)."""
    if path.endswith(".json"):
        with open(path) as f:
            return json.load(f)
    cached = path + ".analysis.json"
    if not (os.path.exists(cached) and os.path.getmtime(cached) >= os.path.getmtime(path)):
        with tempfile.NamedTemporaryFile(dir=os.path.dirname(os.path.abspath(path)), suffix=".json",
                                         delete=False) as tmp:
            pass
        result = subprocess.run([analyzer, "analyze", "--input", path, "--output", tmp.name],
                                capture_output=True, text=True)
        if result.returncode != 0:
            os.unlink(tmp.name)
            sys.exit(f"bridge-summary: error: analyzer failed on '{path}': {result.stderr.strip()}")
        os.replace(tmp.name, cached)
    with open(cached) as f:
        return json.load(f)


def configuration_row(a):
    """Per-configuration statistics (None when the configuration has no stabilised sphere)."""
    n = a.get("n_stabilised", 0)
    if not n:
        return None
    counts = a.get("size_counts", [])
    in_bridges = sum(k * c for k, c in enumerate(counts) if k >= 2)
    bridges = [b for b in a.get("bridges", []) if b.get("size", 0) >= 2]
    loops = sum(b.get("mutual_pairs", 0) - (b["size"] - 1) for b in bridges)
    thetas = [math.degrees(b.get("theta", 0.0)) for b in bridges
              if b.get("axis_defined") and not b.get("wraps")]
    p = a.get("p_alpha", [0, 0, 0, 0])
    return {
        "cycle": int(a.get("cycle", 0)),
        "phi": a.get("phi_bulk", float("nan")),
        "z": a.get("z_mean_eq1", float("nan")),
        "p0": p[0], "p1": p[1], "p2": p[2], "p3": p[3],
        "f": in_bridges / n,
        "B": len(bridges) / n,
        "L": loops / n,
        "string_like": (sum(1 for b in bridges if b.get("string_like")) / len(bridges)) if bridges else float("nan"),
        "theta_sum": sum(thetas), "theta_count": len(thetas),
        "wrapping": sum(1 for b in bridges if b.get("wraps")),
    }


def mean_se(values):
    values = [v for v in values if v == v]
    if not values:
        return float("nan"), float("nan")
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, float("nan")
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))
    return m, s / math.sqrt(len(values))


def run_summary(rows):
    keys = ("phi", "z", "p0", "p1", "p2", "p3", "f", "B", "L", "string_like")
    out = {k: mean_se([r[k] for r in rows])[0] for k in keys}
    # θ per configuration, then over configurations: the error reflects configuration-to-
    # configuration scatter (configurations closer than the decorrelation time understate it).
    per_config = [r["theta_sum"] / r["theta_count"] for r in rows if r["theta_count"]]
    out["theta"], out["theta_se"] = mean_se(per_config)
    out["theta_bridges"] = sum(r["theta_count"] for r in rows)
    out["phi_se"] = mean_se([r["phi"] for r in rows])[1]
    out["configurations"] = len(rows)
    out["wrapping"] = sum(r["wrapping"] for r in rows)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--skip", type=int, default=0, help="keep configurations of cycle >= this")
    parser.add_argument("--analyzer", default=os.environ.get("ARCHES_ANALYZER", DEFAULT_ANALYZER))
    parser.add_argument("--json", help="also write every run's numbers here")
    parser.add_argument("--group", help="regex whose first group names a run's group (e.g. '(.*)-seed\\d+')")
    args = parser.parse_args()

    summaries = {}
    for path in args.runs:
        rows = [r for r in (configuration_row(a) for a in analyses(path, args.analyzer))
                if r and r["cycle"] >= args.skip]
        if not rows:
            sys.exit(f"bridge-summary: error: '{path}' has no configuration at cycle >= {args.skip}")
        summaries[path] = run_summary(rows)

    header = ("| run | configs | φ | ⟨Z⟩ | p(0) | p(1) | p(2) | p(3) | f | B | L | 2(f−B+L) | string-like | "
              "θ (°) ± SE |")
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    for path, s in summaries.items():
        name = os.path.basename(path).replace(".pb", "")
        print(f"| {name} | {s['configurations']} | {s['phi']:.4f} | {s['z']:.3f} | {s['p0']:.3f} | {s['p1']:.3f} | "
              f"{s['p2']:.3f} | {s['p3']:.3f} | {s['f']:.3f} | {s['B']:.3f} | {s['L']:.4f} | "
              f"{2 * (s['f'] - s['B'] + s['L']):.3f} | {s['string_like']:.3f} | {s['theta']:.2f} ± {s['theta_se']:.2f} |")

    groups = {}
    if args.group:
        pattern = re.compile(args.group)
        for path, s in summaries.items():
            m = pattern.search(os.path.basename(path))
            if m:
                groups.setdefault(m.group(1), []).append(s)
        print()
        print("| group | seeds | φ ± SE | ⟨Z⟩ ± SE | p(0) | f | θ (°) ± SE over seeds |")
        print("|---|---|---|---|---|---|---|")
        for name, members in groups.items():
            phi = mean_se([s["phi"] for s in members])
            z = mean_se([s["z"] for s in members])
            theta = mean_se([s["theta"] for s in members])
            p0 = mean_se([s["p0"] for s in members])[0]
            f = mean_se([s["f"] for s in members])[0]
            print(f"| {name} | {len(members)} | {phi[0]:.4f} ± {phi[1]:.4f} | {z[0]:.3f} ± {z[1]:.3f} | {p0:.3f} | "
                  f"{f:.3f} | {theta[0]:.2f} ± {theta[1]:.2f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"skip": args.skip, "runs": summaries,
                       "groups": {k: v for k, v in groups.items()}}, f, indent=1)


if __name__ == "__main__":
    main()
