#!/usr/bin/env python3
"""Steady-state summary of shaking runs: mean ± standard deviation over the cycles after
--skip of the per-cycle CSV that `arches-generator shake` writes (one markdown row per file).
With --over-seeds, files whose names differ only in a trailing seed number (slabs4-1, slabs4-2, …)
make one row: each run's mean, then the mean over the runs ± its standard error (the cycles of one
run are correlated, so the runs are the independent samples).
Usage: scripts/shaking-summary.py [--skip 30] [--n 2200] [--over-seeds] run1.pb.cycles.csv [run2 ...]"""
import argparse
import csv
import math
import re
import sys


def stats(values):
    m = sum(values) / len(values)
    s = math.sqrt(sum((v - m) ** 2 for v in values) / max(1, len(values) - 1))
    return m, s


def wallPerCycle(csv_path):
    """Wall-clock seconds per cycle from the run's log (<name>.log beside <name>.pb.cycles.csv):
    from the 'shaking:' line to the 'done:' line. Depends on the machine's load."""
    log = re.sub(r"\.pb\.cycles\.csv$", ".log", csv_path)
    stamp = lambda line: sum(float(x) * k for x, k in zip(line[1:13].split(":"), (3600, 60, 1)))
    try:
        lines = open(log).read().splitlines()
    except OSError:
        return "–"
    start = [stamp(l) for l in lines if "] shaking:" in l]
    done = [l for l in lines if "] done:" in l]
    if not start or not done:
        return "–"
    cycles = int(re.search(r"done: (\d+) cycles", done[-1]).group(1))
    elapsed = stamp(done[-1]) - start[0]
    if elapsed < 0:
        elapsed += 86400
    return f"{elapsed / max(1, cycles):.2f}"


def overSeeds(args):
    groups = {}
    for path in args.files:
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["cycle"]) > args.skip]
        if not rows:
            sys.exit(f"{path}: no cycle after --skip {args.skip}")
        setting = re.sub(r"[-_]?\d+\.pb\.cycles\.csv$", "", path.split("/")[-1])
        mean = lambda k: sum(float(r[k]) for r in rows) / len(rows)
        groups.setdefault(setting, []).append(
            [mean("phi"), mean("z_mean")] + [mean(f"p_alpha{a}") for a in range(4)] + [mean("turns")])
    print("| setting | seeds | φ | ⟨Z⟩ | p(0) | p(1) | p(2) | p(3) | turns/cycle |")
    print("|---|---|---|---|---|---|---|---|---|")
    for setting, runs in groups.items():
        cols = list(zip(*runs))
        se = lambda c: stats(list(c))[1] / math.sqrt(len(c)) if len(c) > 1 else float("nan")
        m = [stats(list(c))[0] for c in cols]
        print(f"| {setting} | {len(runs)} | {m[0]:.4f} ± {se(cols[0]):.4f} | {m[1]:.3f} ± {se(cols[1]):.3f} | "
              f"{m[2]:.3f} | {m[3]:.3f} | {m[4]:.3f} | {m[5]:.3f} | {m[6]:.0f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skip", type=int, default=30, help="cycles discarded as the approach to steady state")
    ap.add_argument("--n", type=int, default=2200, help="number of mobile spheres (for the unstabilised fraction)")
    ap.add_argument("--label", default=r"(.*?)\.pb\.cycles\.csv$", help="regex whose group 1 names the row")
    ap.add_argument("--over-seeds", action="store_true", help="one row per setting: mean over seeds ± standard error")
    ap.add_argument("files", nargs="+")
    args = ap.parse_args()
    if args.over_seeds:
        overSeeds(args)
        return
    print("| run | cycles used | φ | ⟨Z⟩ | p(0) | p(1) | p(2) | p(3) | in bridges n≥2 | unstabilised/N (mean, max) | MC step | drop sweeps | turns/cycle | s/cycle |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in args.files:
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["cycle"]) > args.skip]
        if not rows:
            print(f"| {path} | 0 | – |", file=sys.stdout)
            continue
        col = lambda k: [float(r[k]) for r in rows]
        m = re.search(args.label, path.split("/")[-1])
        name = m.group(1) if m else path
        phi, z = stats(col("phi")), stats(col("z_mean"))
        p = [stats(col(f"p_alpha{a}"))[0] for a in range(4)]
        unstable = col("unstable")
        step = stats(col("mc_step"))[0]
        sweeps, turns = stats(col("drop_sweeps"))[0], stats(col("turns"))[0]
        wall = wallPerCycle(path)
        print(f"| {name} | {len(rows)} | {phi[0]:.4f} ± {phi[1]:.4f} | {z[0]:.3f} ± {z[1]:.3f} | {p[0]:.3f} | {p[1]:.3f} | {p[2]:.3f} | "
              f"{p[3]:.3f} | {1 - p[0]:.3f} | {sum(unstable) / len(unstable) / args.n:.5f}, {max(unstable) / args.n:.5f} | {step:.4f} | {sweeps:.0f} | {turns:.0f} | {wall} |")


if __name__ == "__main__":
    main()
