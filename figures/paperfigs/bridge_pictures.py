"""Fig. 2: real bridges picked from the store, drawn in 3D with their base spheres and main axis."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .figures import Options, plt, save
from .store import Store

MEMBER_COLOUR = "tab:red"
BASE_COLOUR = "tab:blue"
# (size, base count) wanted for the panels: the paper's examples first, then larger fall-backs.
PANELS = [[(2, 4), (2, 3), (2, 5)], [(4, 6), (5, 7), (3, 5), (6, 8), (4, 7), (5, 8)]]
# Pictures come from the bulk: bridges resting on the base monolayer (all centres at z = σ/2)
# have an exactly vertical axis and say little about the packing.
MIN_HEIGHT = 4.0


def _minimum_image(d: np.ndarray, lx: float, ly: float) -> np.ndarray:
    d = d.copy()
    d[0] -= lx * round(d[0] / lx)
    d[1] -= ly * round(d[1] / ly)
    return d


def unwrap(members: list[np.ndarray], base: list[np.ndarray], lx: float, ly: float) -> tuple[list, list]:
    """The bridge as one piece even across the periodic edge: members grown from the first one,
    always placing next the member whose nearest image is closest to those already placed (a
    bonded neighbour, at σ, since every bond is shorter than the box), then each base sphere at
    its image nearest to the members."""
    placed = {0: members[0]}
    while len(placed) < len(members):
        best = None
        for j in range(len(members)):
            if j in placed:
                continue
            for p in placed.values():
                d = _minimum_image(members[j] - p, lx, ly)
                if best is None or np.linalg.norm(d) < best[0]:
                    best = (np.linalg.norm(d), j, p + d)
        placed[best[1]] = best[2]
    unwrapped = [placed[j] for j in range(len(members))]
    bases = []
    for q in base:
        ref = min(unwrapped, key=lambda p: np.linalg.norm(_minimum_image(q - p, lx, ly)))
        bases.append(ref + _minimum_image(q - ref, lx, ly))
    return unwrapped, bases


def _sphere(ax, centre: np.ndarray, radius: float, colour: str, alpha: float):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 14))
    ax.plot_surface(centre[0] + radius * np.cos(u) * np.sin(v), centre[1] + radius * np.sin(u) * np.sin(v),
                    centre[2] + radius * np.cos(v), color=colour, alpha=alpha, linewidth=0, shade=True)


def _find(store: Store, wanted: list[tuple[int, int]]):
    for size, base_count in wanted:
        rows = store.query("picture_candidates", size=size, base_count=base_count, min_z=MIN_HEIGHT)
        if rows:
            return rows[0]
    return None


def fig02_bridges(store: Store, out: Path, o: Options) -> dict:
    boxes = {r["run_id"]: r for r in store.query("runs")}
    fig = plt.figure(figsize=(10, 5))
    panels = []
    for k, wanted in enumerate(PANELS):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.computed_zorder = False   # draw in call order, so the axis stays visible over the spheres
        row = _find(store, wanted)
        if row is None:
            ax.set_title(f"no bridge of size/base {wanted} in the data")
            panels.append(None)
            continue
        run = boxes[row["run_id"]]
        member_ids, base_ids = json.loads(row["members"]), json.loads(row["base"])
        positions = {r["sphere_id"]: np.array([r["x"], r["y"], r["z"]])
                     for r in store.query("sphere_positions", analysis=row["analysis_id"], config=row["config_id"],
                                          ids=json.dumps(member_ids + base_ids))}
        members, bases = unwrap([positions[i] for i in member_ids], [positions[i] for i in base_ids],
                                run["box_lx"], run["box_ly"])
        radius = 0.5 * run["diameter"]
        for p in bases:
            _sphere(ax, p, radius, BASE_COLOUR, 0.35)
        for p in members:
            _sphere(ax, p, radius, MEMBER_COLOUR, 0.9)
        com = np.mean(members, axis=0)  # the stored com is wrapped into the box; recompute unwrapped
        axis = np.array([row["axis_x"], row["axis_y"], row["axis_z"]])
        span = 1.6 * run["diameter"]
        ends = np.array([com - span * axis, com + span * axis])
        ax.plot(ends[:, 0], ends[:, 1], ends[:, 2], color="black", lw=2.2, zorder=10)
        ax.plot([com[0]] * 2, [com[1]] * 2, [com[2], com[2] + span], color="0.4", lw=1, ls="--", zorder=10)
        every = np.array(members + bases)
        lo, hi = every.min(axis=0) - radius, every.max(axis=0) + radius
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(hi - lo)
        ax.set_xlabel("x (σ)")
        ax.set_ylabel("y (σ)")
        ax.set_zlabel("z (σ)")
        theta = math.degrees(row["theta"])
        ax.set_title(f"{'AB'[k]}) n = {row['size']}, {row['base_count']} base spheres, θ = {theta:.1f}°\n"
                     f"run {row['run_id']}, configuration {row['sequence']}, bridge {row['label']}", fontsize=9)
        panels.append({"run_id": row["run_id"], "config_id": row["config_id"], "analysis_id": row["analysis_id"],
                       "sequence": row["sequence"], "label": row["label"], "size": row["size"],
                       "base_count": row["base_count"], "members": member_ids, "base": base_ids,
                       "theta_deg": theta, "string_like": bool(row["string_like"]),
                       "member_positions_unwrapped": [p.tolist() for p in members],
                       "base_positions_unwrapped": [p.tolist() for p in bases]})
    fig.text(0.5, 0.02, "red: bridge members, blue: base spheres, black: main axis through the centre of mass, "
             "dashed: vertical", ha="center", fontsize=8)
    data = {"quantity": "first bridge (by run, sequence, label) of each wanted (size, base count) resting on spheres only",
            "panels": panels}
    save(fig, data, out, "fig02_bridges", o)
    return data
