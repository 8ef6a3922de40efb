#!/usr/bin/python3
"""Bridges through time, per amplitude over seeds, from the store's tracking tables
(docs/tracking.md): lifetimes, survival curves S(tau), events per step, the turning of surviving
bridges against the bed's compaction, and figures of each.

    /usr/bin/python3 scripts/tracking-summary.py --db data/track/arches.db [--out docs/figures/tracking]
                                                 [--store-binary build/store/arches-store]

Only trackings whose frames are consecutive cycles are used for the per-step quantities. Runs
are grouped by their preset (runs.parameters.preset), seeds averaged with standard errors.
Needs Debian's python3-numpy (and python3-matplotlib for --out)."""
import argparse
import collections
import json
import math
import os
import sqlite3
import subprocess
import sys

import numpy as np


def mean_se(values):
    v = np.asarray([x for x in values if x is not None and not math.isnan(x)], dtype=float)
    if len(v) == 0:
        return float("nan"), float("nan")
    if len(v) == 1:
        return float(v[0]), float("nan")
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v)))


def survival(con, tracking, last_cycle, taus):
    """S(tau) over tracks born in the window and observable for tau cycles."""
    rows = con.execute("SELECT born_cycle, COALESCE(ended_cycle, ?) FROM bridge_tracks "
                       "WHERE tracking_id = ? AND born_by <> 'start'", (last_cycle + 1, tracking)).fetchall()
    born = np.array([r[0] for r in rows], dtype=float)
    ended = np.array([r[1] for r in rows], dtype=float)
    out = []
    for tau in taus:
        observable = born + tau <= last_cycle
        out.append(float(np.mean(ended[observable] > born[observable] + tau)) if observable.any() else float("nan"))
    return np.array(out)


def steps(con, tracking, analysis, run):
    """Per consecutive pair of frames: Δφ, Δθ̄, the survivors' part R and the turnover part T."""
    frames = con.execute(
        "SELECT c.config_id, c.cycle, r.phi_bulk FROM configurations c JOIN configuration_results r "
        "ON r.config_id = c.config_id AND r.analysis_id = ? WHERE c.run_id = ? ORDER BY c.sequence",
        (analysis, run)).fetchall()
    theta = collections.defaultdict(dict)  # config_id -> track -> theta
    for config_id, track, th in con.execute(
            "SELECT f.config_id, f.track_id, b.theta FROM bridge_track_frames f JOIN bridges b "
            "ON b.analysis_id = ? AND b.config_id = f.config_id AND b.label = f.label "
            "WHERE f.tracking_id = ? AND b.axis_defined AND NOT b.wraps", (analysis, tracking)):
        theta[config_id][track] = th
    out = []
    for (c0, cy0, phi0), (c1, cy1, phi1) in zip(frames, frames[1:]):
        if cy1 != cy0 + 1 or phi0 is None or phi1 is None:
            continue
        a, b = theta[c0], theta[c1]
        if not a or not b:
            continue
        common = a.keys() & b.keys()
        mean_a, mean_b = np.mean(list(a.values())), np.mean(list(b.values()))
        r = sum(b[k] - a[k] for k in common) / len(b)
        out.append((cy1, phi1 - phi0, mean_b - mean_a, r, (mean_b - mean_a) - r, len(common) / len(a)))
    return np.array(out) if out else np.zeros((0, 6))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--db", required=True)
    ap.add_argument("--min-size", type=int, default=2)
    ap.add_argument("--threshold", type=float, default=0.5)
    ap.add_argument("--out", help="directory for the figures (PNG)")
    ap.add_argument("--taus", type=int, default=30, help="largest tau of the survival curve (cycles)")
    ap.add_argument("--store-binary", default=os.environ.get("ARCHES_STORE", os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "build", "store", "arches-store")),
                    help="with --out: arches-store, which unwraps the drawn bridge with the analyzer's code "
                         "(default: $ARCHES_STORE, else the build tree's)")
    args = ap.parse_args()
    con = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    trackings = con.execute(
        "SELECT k.tracking_id, k.analysis_id, k.run_id, k.frames, k.first_cycle, k.last_cycle, r.parameters "
        "FROM trackings k JOIN runs r ON r.run_id = k.run_id WHERE k.min_size = ? AND k.threshold = ? "
        "ORDER BY k.run_id", (args.min_size, args.threshold)).fetchall()
    if not trackings:
        sys.exit(f"no tracking with min size {args.min_size} and threshold {args.threshold} in {args.db}")
    taus = list(range(args.taus + 1))
    groups = collections.defaultdict(list)
    for tracking, analysis, run, frames, first, last, parameters in trackings:
        params = json.loads(parameters)
        preset = params.get("preset", "none")
        amplitude = float(params.get("amplitude", "nan"))
        life = [r[0] for r in con.execute(
            "SELECT ended_cycle - born_cycle FROM bridge_tracks WHERE tracking_id = ? AND born_by <> 'start' "
            "AND ended_cycle IS NOT NULL", (tracking,))]
        kinds = dict(con.execute("SELECT kind, COUNT(*) FROM bridge_events WHERE tracking_id = ? GROUP BY kind",
                                 (tracking,)).fetchall())
        per_step = {k: v / max(frames - 1, 1) for k, v in kinds.items()}
        bridges_per_frame = con.execute("SELECT COUNT(*) * 1.0 / ? FROM bridge_track_frames WHERE tracking_id = ?",
                                        (frames, tracking)).fetchone()[0]
        s = steps(con, tracking, analysis, run)
        age_theta = con.execute(
            "SELECT age, AVG(theta), COUNT(*) FROM tracked_bridges WHERE tracking_id = ? AND axis_defined "
            "AND NOT wraps AND born_by <> 'start' GROUP BY age ORDER BY age", (tracking,)).fetchall()
        # Selection or turning: θ at birth of all tracks and of those that live >= 3 cycles, and
        # how much those same tracks turn over their first two cycles.
        births = con.execute(
            "SELECT track_id, theta, age, COALESCE(ended_cycle, 1 << 60) - born_cycle FROM tracked_bridges "
            "WHERE tracking_id = ? AND axis_defined AND NOT wraps AND born_by <> 'start' AND age <= 2",
            (tracking,)).fetchall()
        by_track = collections.defaultdict(dict)
        lifetime_of = {}
        for track, th, age, life_cycles in births:
            by_track[track][age] = th
            lifetime_of[track] = life_cycles
        birth_all = [a[0] for a in by_track.values() if 0 in a]
        birth_long = [a[0] for t, a in by_track.items() if 0 in a and lifetime_of[t] >= 3]
        turn_long = [a[2] - a[0] for t, a in by_track.items() if 0 in a and 2 in a]
        groups[preset].append(dict(
            birth_all=np.degrees(np.mean(birth_all)) if birth_all else float("nan"),
            birth_long=np.degrees(np.mean(birth_long)) if birth_long else float("nan"),
            turn_long=np.degrees(np.mean(turn_long)) if turn_long else float("nan"),
            n_long=len(birth_long),
            run=run, amplitude=amplitude, lifetimes=np.array(life, dtype=float),
            survival=survival(con, tracking, last, taus), per_step=per_step, bridges=bridges_per_frame,
            steps=s, age_theta=age_theta))

    print(f"trackings with min size {args.min_size}, threshold {args.threshold}: "
          f"{sum(len(g) for g in groups.values())} runs")
    header = ("preset", "A", "seeds", "bridges/frame", "mean lifetime", "S(1)", "S(5)", "surviving/step",
              "corr(R,dphi)", "corr(T,dphi)", "var R / var dtheta", "theta age0", "theta age>=5",
              "theta birth (all)", "theta birth (lives>=3)", "turn age0->2", "tracks lives>=3")
    print(" | ".join(header))
    for preset in sorted(groups):
        g = groups[preset]
        row = [preset, f"{g[0]['amplitude']:.3f}", str(len(g))]
        cells = [
            mean_se([x["bridges"] for x in g]),
            mean_se([x["lifetimes"].mean() if len(x["lifetimes"]) else float("nan") for x in g]),
            mean_se([x["survival"][1] for x in g]),
            mean_se([x["survival"][5] if len(x["survival"]) > 5 else float("nan") for x in g]),
            mean_se([np.mean(x["steps"][:, 5]) if len(x["steps"]) else float("nan") for x in g]),
            mean_se([np.corrcoef(x["steps"][:, 3], x["steps"][:, 1])[0, 1] if len(x["steps"]) > 2 else float("nan")
                     for x in g]),
            mean_se([np.corrcoef(x["steps"][:, 4], x["steps"][:, 1])[0, 1] if len(x["steps"]) > 2 else float("nan")
                     for x in g]),
            mean_se([np.var(x["steps"][:, 3]) / np.var(x["steps"][:, 2]) if len(x["steps"]) > 2 else float("nan")
                     for x in g]),
        ]
        def theta_at(x, young):
            rows = [(a, t, n) for a, t, n in x["age_theta"] if (a == 0) == young and (young or a >= 5)]
            n = sum(r[2] for r in rows)
            return math.degrees(sum(r[1] * r[2] for r in rows) / n) if n else float("nan")
        cells.append(mean_se([theta_at(x, True) for x in g]))
        cells.append(mean_se([theta_at(x, False) for x in g]))
        for key in ("birth_all", "birth_long", "turn_long", "n_long"):
            cells.append(mean_se([x[key] for x in g]))
        row += [f"{m:.4g} ± {e:.2g}" for m, e in cells]
        print(" | ".join(row))

    if not args.out:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(args.out, exist_ok=True)
    order = sorted(groups, key=lambda p: groups[p][0]["amplitude"])

    def save(fig, ax, xlabel, ylabel, name, legend_size=8):
        for a in (ax if isinstance(ax, (list, tuple, np.ndarray)) else [ax]):
            a.set_xlabel(xlabel)
            a.set_ylabel(ylabel)
            a.legend(fontsize=legend_size)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, name), dpi=120)

    fig, ax = plt.subplots(figsize=(5, 4))
    for preset in order:
        curves = np.array([x["survival"] for x in groups[preset]])
        ax.semilogy(taus, np.nanmean(curves, axis=0), marker="o", ms=3,
                    label=f"{preset} (A = {groups[preset][0]['amplitude']:.3f})")
    save(fig, ax, "τ (cycles)", "S(τ): bridges still there τ cycles after birth", "survival.png")
    fig, ax = plt.subplots(figsize=(5, 4))
    for preset in order:
        life = np.concatenate([x["lifetimes"] for x in groups[preset]])
        if len(life) == 0:
            continue
        values, counts = np.unique(life, return_counts=True)
        ax.loglog(values, counts / counts.sum(), marker="o", ms=3, ls="-", label=preset)
    save(fig, ax, "lifetime (cycles)", "fraction of tracks", "lifetimes.png")
    fig, axes = plt.subplots(1, len(order), figsize=(4 * len(order), 3.6), squeeze=False)
    for ax, preset in zip(axes[0], order):
        s = np.concatenate([x["steps"] for x in groups[preset]])
        if len(s):
            ax.scatter(np.degrees(s[:, 3]), s[:, 1], s=6, label="survivors' turning R")
            ax.scatter(np.degrees(s[:, 4]), s[:, 1], s=6, marker="x", label="turnover T")
        ax.set_title(preset)
    save(fig, list(axes[0]), "contribution to Δθ̄ per cycle (°)", "Δφ per cycle", "reorientation-vs-compaction.png",
         legend_size=7)
    fig, ax = plt.subplots(figsize=(5, 4))
    for preset in order:
        ages = collections.defaultdict(lambda: [0.0, 0])
        for x in groups[preset]:
            for a, t, n in x["age_theta"]:
                ages[a][0] += t * n
                ages[a][1] += n
        keep = sorted(a for a in ages if ages[a][1] >= 20)
        ax.plot(keep, [math.degrees(ages[a][0] / ages[a][1]) for a in keep], marker="o", ms=3, label=preset)
    save(fig, ax, "age (cycles since birth)", "mean θ of surviving bridges (°)", "theta-vs-age.png")
    longest_bridge(con, args, os.path.join(args.out, "long-lived-bridge.png"), plt)
    print(f"figures in {args.out}: survival.png lifetimes.png reorientation-vs-compaction.png theta-vs-age.png "
          "long-lived-bridge.png")


def unwrapped_bridge(store_binary, db, run, sequence, analysis, label):
    """One stored bridge's members and base as one connected image, unwrapped by the analyzer
    (`arches-store export --format bridge`), the code behind the stored θ and M."""
    if not os.path.exists(store_binary):
        sys.exit(f"{store_binary} not found: build arches-store or give --store-binary / ARCHES_STORE")
    command = [store_binary, "export", "--db", db, "--run", run, "--sequence", str(sequence),
               "--analysis", str(analysis), "--format", "bridge", "--label", str(label)]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({done.returncode}): {done.stderr.strip()}")
    return json.loads(done.stdout)


def longest_bridge(con, args, path, plt):
    """The longest-lived track of these trackings at its birth, half-way and at its last frame:
    its member spheres (coloured) and the base spheres they rest on (grey), seen along y, as the
    analyzer unwraps them across the periodic sides."""
    row = con.execute(
        "SELECT t.tracking_id, t.track_id, k.analysis_id, k.run_id, t.born_cycle, t.last_cycle "
        "FROM bridge_tracks t JOIN trackings k ON k.tracking_id = t.tracking_id "
        "WHERE k.min_size = ? AND k.threshold = ? ORDER BY t.last_cycle - t.born_cycle DESC, t.max_size DESC LIMIT 1",
        (args.min_size, args.threshold)).fetchone()
    tracking, track, analysis, run, born, last = row
    frames = con.execute(
        "SELECT c.cycle, c.sequence, f.label FROM bridge_track_frames f JOIN configurations c "
        "ON c.config_id = f.config_id WHERE f.tracking_id = ? AND f.track_id = ? ORDER BY c.cycle",
        (tracking, track)).fetchall()
    picks = [frames[0], frames[len(frames) // 2], frames[-1]]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), sharey=True)
    for ax, (cycle, sequence, label) in zip(axes, picks):
        bridge = unwrapped_bridge(args.store_binary, args.db, run, sequence, analysis, label)
        members = bridge["member_positions"]
        base = [p for p in bridge["base_positions"] if p is not None]  # None: the floor
        xs = [p[0] for p in members + base]
        zs = [p[2] for p in members + base]
        for q in base:
            ax.add_patch(plt.Circle((q[0], q[2]), 0.5, color="0.85", ec="0.6", lw=0.4))
        for q in members:
            ax.add_patch(plt.Circle((q[0], q[2]), 0.5, color="tab:orange", ec="k", lw=0.6, alpha=0.9))
        ax.set_xlim(min(xs) - 2, max(xs) + 2)
        ax.set_ylim(min(zs) - 2, max(zs) + 2)
        ax.set_aspect("equal")
        ax.set_title(f"cycle {cycle} (age {cycle - born}), {len(members)} spheres", fontsize=9)
        ax.set_xlabel("x (σ)")
    axes[0].set_ylabel("z (σ)")
    fig.suptitle(f"the longest-lived bridge: {run}, track {track}, cycles {born}–{last} (grey: its base)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
