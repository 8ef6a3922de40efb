#!/usr/bin/env python3
"""φ(A) and ⟨Z⟩(A): the density-versus-amplitude curve of shaking runs that share every parameter
but the amplitude. Reads each run's per-cycle CSV (<name>.pb.cycles.csv) and the generator's log
beside it (<name>.log, whose 'shaking:' line gives A, the MC sweeps, T and δ), averages the cycles
after --skip, groups the runs into families by (sweeps, T, δ), and prints one table per family;
with --plot it draws φ and ⟨Z⟩ against A (log scale) per family (Debian's /usr/bin/python3 with
matplotlib). Several runs of one family and amplitude (seeds) are averaged, with the standard
error over them.

Usage: scripts/phi-of-amplitude.py [--skip 300] [--plot out.png] [--json out.json] RUN.pb.cycles.csv ...
"""
import argparse
import csv
import json
import math
import os
import re
import sys

SHAKING_LINE = re.compile(r"shaking: A=(\S+) mc_sweeps=(\d+) T=(\S+) delta=(\S+)")


def run_parameters(csv_path):
    """(A, sweeps, T, δ) from the generator log beside the CSV."""
    base = re.sub(r"\.pb\.cycles\.csv$", "", csv_path)
    for log in (base + ".log",):
        try:
            with open(log) as f:
                for line in f:
                    m = SHAKING_LINE.search(line)
                    if m:
                        return float(m.group(1)), int(m.group(2)), float(m.group(3)), m.group(4)
        except OSError:
            pass
    sys.exit(f"phi-of-amplitude: error: no 'shaking: A=...' line in {base}.log (the generator's log of {csv_path})")


def steady_state(csv_path, skip):
    phi, z = [], []
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            if int(row["cycle"]) > skip:
                phi.append(float(row["phi"]))
                z.append(float(row["z_mean"]))
    if not phi:
        sys.exit(f"phi-of-amplitude: error: {csv_path} has no cycle after {skip}")
    return sum(phi) / len(phi), sum(z) / len(z), len(phi)


def mean_se(values):
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, float("nan")
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1) / len(values))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("csv", nargs="+")
    parser.add_argument("--skip", type=int, default=300, help="cycles left out at the start of each run")
    parser.add_argument("--plot", help="draw φ(A) and ⟨Z⟩(A) into this image")
    parser.add_argument("--json", help="write the table here")
    args = parser.parse_args()

    families = {}
    for path in args.csv:
        a, sweeps, t, delta = run_parameters(path)
        phi, z, cycles = steady_state(path, args.skip)
        key = f"{sweeps} sweeps, T = {t:g}, δ = {delta}σ"
        families.setdefault(key, {}).setdefault(a, []).append({"run": path, "phi": phi, "z": z, "cycles": cycles})

    table = {}
    for key, by_a in families.items():
        print(f"\n{key} (cycles after {args.skip}):\n")
        print("| A | runs | cycles per run | φ | ⟨Z⟩ |")
        print("|---|---|---|---|---|")
        rows = []
        for a in sorted(by_a, reverse=True):
            runs = by_a[a]
            phi, phi_se = mean_se([r["phi"] for r in runs])
            z, z_se = mean_se([r["z"] for r in runs])
            err = lambda se, p: f" ± {se:.{p}f}" if se == se else ""  # noqa: E731
            print(f"| {a:g} | {len(runs)} | {min(r['cycles'] for r in runs)} | {phi:.4f}{err(phi_se, 4)} | {z:.3f}{err(z_se, 3)} |")
            rows.append({"amplitude": a, "runs": [r["run"] for r in runs], "phi": phi, "phi_se": phi_se, "z": z, "z_se": z_se})
        table[key] = rows
    if args.json:
        with open(args.json, "w") as f:
            finite = lambda v: v if not (isinstance(v, float) and math.isnan(v)) else None  # noqa: E731
            clean = {k: [{name: finite(v) for name, v in row.items()} for row in rows] for k, rows in table.items()}
            json.dump({"skip": args.skip, "families": clean}, f, indent=1)
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax_phi, ax_z) = plt.subplots(1, 2, figsize=(10, 4))
        for key, rows in table.items():
            a = [r["amplitude"] for r in rows]
            ax_phi.errorbar(a, [r["phi"] for r in rows], yerr=[0 if r["phi_se"] != r["phi_se"] else r["phi_se"] for r in rows],
                            marker="o", capsize=3, label=key)
            ax_z.errorbar(a, [r["z"] for r in rows], yerr=[0 if r["z_se"] != r["z_se"] else r["z_se"] for r in rows],
                          marker="o", capsize=3, label=key)
        for target in (0.560, 0.580, 0.595):
            ax_phi.axhspan(target - 0.005, target + 0.005, color="0.9", zorder=0)
        ax_z.axhspan(4.5, 4.7, color="0.9", zorder=0)
        for ax, label in ((ax_phi, "bulk φ"), (ax_z, "⟨Z⟩")):
            ax.set_xscale("log")
            ax.set_xlabel("shaking amplitude A")
            ax.set_ylabel(label)
        ax_phi.set_title("density against amplitude (grey: targets ± 0.005)")
        ax_z.set_title("⟨Z⟩ against amplitude (grey: 4.6 ± 0.1)")
        ax_phi.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"\nwrote {args.plot}")


if __name__ == "__main__":
    main()
