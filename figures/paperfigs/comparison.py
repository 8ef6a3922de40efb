"""How the paper's descriptors move with φ, with errors that can decide: runs of the same shaking
setting that differ only in their seed form a packing, each descriptor is measured per run, and a
packing's value is the mean over its seeds with the standard error over seeds (seeds are
independent; configurations of one run are not). The shift from the loosest to the densest packing
is then tested two ways: Welch's t on the seed means (honest, few degrees of freedom) and a
two-sample Kolmogorov–Smirnov test on the pooled θ of every bridge (sensitive, but it treats
bridges of one configuration as independent, so its p-value is a lower bound)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .statistics import power_law_fit, smoothed_mode
from .store import RunData, Store

THETA_BANDWIDTH_DEG = 2.0   # kernel width of the θ mode: wider than the 1° bins, narrower than the peak


def packing_key(run: RunData) -> str:
    """What makes runs the same packing: their preset, else their amplitude."""
    if run.preset and run.preset != "none":
        return run.preset
    return f"A={run.amplitude:g}"


def group_packings(runs: list[RunData]) -> dict[str, list[RunData]]:
    """Shaken runs grouped by packing, loosest (largest amplitude) first."""
    groups: dict[str, list[RunData]] = {}
    for run in runs:
        if run.kind == "sequential":
            continue
        groups.setdefault(packing_key(run), []).append(run)
    return dict(sorted(groups.items(), key=lambda kv: -(kv[1][0].amplitude or 0.0)))


def pool_seeds(runs: list[RunData]) -> list[RunData]:
    """One run per packing: the configurations of its seeds side by side (sequential deposits
    pooled likewise), for figures of a data set made of several seeds."""
    groups: dict[str, list[RunData]] = {}
    for run in runs:
        groups.setdefault("sequential" if run.kind == "sequential" else packing_key(run), []).append(run)
    pooled = []
    for key, members in groups.items():
        if len(members) == 1:
            pooled.append(members[0])
            continue
        offsets = np.cumsum([0] + [m.configurations for m in members[:-1]])
        width = max(m.size_counts.shape[1] for m in members)
        counts = np.vstack([np.pad(m.size_counts, ((0, 0), (0, width - m.size_counts.shape[1]))) for m in members])
        bridges = {name: np.concatenate([m.bridges[name] for m in members]) for name in members[0].bridges}
        bridges["config"] = np.concatenate([m.bridges["config"] + o for m, o in zip(members, offsets)])
        cat = lambda name: np.concatenate([getattr(m, name) for m in members])  # noqa: E731
        pooled.append(dataclasses.replace(
            members[0], run_id=f"{key} ({len(members)} seeds)",
            config_id=cat("config_id"), cycle=cat("cycle"), phi=cat("phi"), z_eq1=cat("z_eq1"),
            z_contacts=cat("z_contacts"), p_alpha=np.vstack([m.p_alpha for m in members]),
            n_unstabilised=cat("n_unstabilised"), n_stabilised=cat("n_stabilised"),
            free_surface_z=cat("free_surface_z"), size_counts=counts, bridges=bridges,
            tetra_config=np.concatenate([m.tetra_config + o for m, o in zip(members, offsets)]),
            tetra_volume=cat("tetra_volume")))
    return pooled


def _mean(values) -> float:
    values = np.asarray(values, dtype=float)
    values = values[~np.isnan(values)]
    return float(values.mean()) if len(values) else float("nan")


def run_descriptors(run: RunData, slab_edges: np.ndarray) -> dict:
    """One run's descriptors (bridges of n >= 2; θ and sharpness where the axis is defined and the
    bridge does not close on itself through the boundary)."""
    b = run.bridges
    geo = b["geometric"]
    theta = np.degrees(b["theta"][geo])
    size = b["size"][geo]
    com_z = b["com_z"][geo]
    stabilised = float(np.nansum(run.n_stabilised))
    counts = run.size_counts
    sizes = np.arange(counts.shape[1])
    in_bridges = float((counts[:, 2:] * sizes[2:]).sum()) if counts.shape[1] > 2 else 0.0
    out = {
        "run_id": run.run_id,
        "configurations": run.configurations,
        "phi": _mean(run.phi),
        "z": _mean(run.z_eq1),
        "p0": _mean(run.p_alpha[:, 0]) if run.configurations else float("nan"),
        "in_bridges": in_bridges / stabilised if stabilised else float("nan"),
        "theta_mean": _mean(theta),
        "theta_mode": smoothed_mode(theta, THETA_BANDWIDTH_DEG, 0.0, 90.0) if len(theta) else float("nan"),
        "theta_n2": _mean(theta[size == 2]),
        "theta_n5plus": _mean(theta[size >= 5]),
        "theta_bridges": int(len(theta)),
        "sharpness_n2": _mean(b["sharpness"][geo][size == 2]),
        "tetra_mean": _mean(run.tetra_volume),
        "tetra_median": float(np.nanmedian(run.tetra_volume)) if len(run.tetra_volume) else float("nan"),
    }
    # Vertical profiles over the same slabs for every packing: mean θ and bridges per unit volume.
    volume = run.box_lx * run.box_ly * np.diff(slab_edges) * max(run.configurations, 1)
    all_z = b["com_z"]
    per_slab = np.histogram(all_z, bins=slab_edges)[0]
    out["bridges_per_volume"] = (per_slab / volume).tolist()
    slab = np.digitize(com_z, slab_edges) - 1
    out["theta_by_slab"] = [_mean(theta[slab == j]) for j in range(len(slab_edges) - 1)]
    out["theta_values"] = theta   # for the pooled test; dropped from the JSON
    return out


def seed_mean(values) -> tuple[float, float, int]:
    """Mean over seeds, its standard error (NaN with one seed) and the number of seeds."""
    v = np.asarray([x for x in values if x == x], dtype=float)
    if len(v) == 0:
        return float("nan"), float("nan"), 0
    se = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")
    return float(v.mean()), se, len(v)


def welch(a, b) -> dict:
    """Difference of the means of b and a with its standard error, Welch's t and degrees of freedom."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if len(a) < 2 or len(b) < 2:
        return {"shift": float(b.mean() - a.mean()) if len(a) and len(b) else float("nan"),
                "se": float("nan"), "t": float("nan"), "dof": float("nan")}
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    se = math.sqrt(va + vb)
    shift = float(b.mean() - a.mean())
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1)) if va + vb > 0 else float("inf")
    return {"shift": shift, "se": se, "t": shift / se if se > 0 else float("inf"), "dof": dof}


def ks_two_sample(a, b) -> dict:
    """Two-sample Kolmogorov–Smirnov statistic D = max |F_a − F_b| and its asymptotic p-value."""
    a = np.sort(np.asarray(a, dtype=float))
    b = np.sort(np.asarray(b, dtype=float))
    if len(a) == 0 or len(b) == 0:
        return {"D": float("nan"), "p": float("nan"), "n_a": len(a), "n_b": len(b)}
    grid = np.concatenate([a, b])
    d = float(np.max(np.abs(np.searchsorted(a, grid, side="right") / len(a)
                            - np.searchsorted(b, grid, side="right") / len(b))))
    en = math.sqrt(len(a) * len(b) / (len(a) + len(b)))
    lam = (en + 0.12 + 0.11 / en) * d
    if lam < 1e-3:
        p = 1.0
    else:
        p = 2.0 * sum((-1) ** (j - 1) * math.exp(-2.0 * j * j * lam * lam) for j in range(1, 101))
    return {"D": d, "p": min(max(p, 0.0), 1.0), "n_a": len(a), "n_b": len(b)}


# Mehta, Barker & Luck (J. Stat. Mech. 2004) describe linear bridges with an exponential length
# distribution and complex ones with a power law. Linear here: the bonds (mutually stable pairs)
# form a path — a tree (n − 1 bonds) in which no member has more than two mutual supports (a
# member's α is its number of bonds). Everything else is complex.
LINEAR_EXPONENTIAL_FIT = (2, 12)    # sizes of the exponential fit of linear bridges
COMPLEX_POWER_FIT = (4, 40)         # sizes of the power-law fit of complex ones

BRIDGE_CLASS_SQL = """
SELECT b.config_id, b.label, b.size, b.mutual_pairs, m.max_alpha
FROM bridge_rows b
JOIN chosen ch ON ch.config_id = b.config_id AND ch.analysis_id = b.analysis_id
JOIN configurations c ON c.config_id = b.config_id
JOIN (SELECT s.analysis_id, s.config_id, s.bridge, MAX(s.alpha) AS max_alpha
      FROM spheres s JOIN chosen ch2 ON ch2.config_id = s.config_id AND ch2.analysis_id = s.analysis_id
      JOIN configurations c2 ON c2.config_id = s.config_id
      WHERE c2.run_id = :run AND s.fixed = 0
      GROUP BY s.analysis_id, s.config_id, s.bridge) m
  ON m.analysis_id = b.analysis_id AND m.config_id = b.config_id AND m.bridge = b.label
WHERE c.run_id = :run AND b.size >= 2 AND b.unstabilised = 0
"""


def exponential_fit(n: np.ndarray, y: np.ndarray, lo: float, hi: float) -> dict | None:
    """Least-squares line through (n, ln y) on lo <= n <= hi, y > 0: y ∝ exp(−n / length)."""
    use = (n >= lo) & (n <= hi) & (y > 0)
    if use.sum() < 3:
        return None
    slope, _ = np.polyfit(n[use], np.log(y[use]), 1)
    return {"decay_length": float(-1.0 / slope) if slope < 0 else float("inf"), "slope": float(slope),
            "range": [float(lo), float(hi)], "points": int(use.sum())}


def bridge_classes(store: Store, run: RunData) -> dict:
    """Linear and complex bridges of one run: their share of bridges and of spheres in bridges, and
    their size distributions p(n) = n N(n) / N (fitted per packing by _pool_classes)."""
    rows = store.db.execute(BRIDGE_CLASS_SQL, {"run": run.run_id}).fetchall()
    size = np.array([r["size"] for r in rows], dtype=int)
    pairs = np.array([-1 if r["mutual_pairs"] is None else r["mutual_pairs"] for r in rows], dtype=int)
    max_alpha = np.array([r["max_alpha"] for r in rows], dtype=int)
    if len(rows) and (pairs < 0).any():
        raise ValueError(f"run {run.run_id} has bridges without mutual_pairs: cannot classify them")
    linear = (pairs == size - 1) & (max_alpha <= 2)
    stabilised = float(np.nansum(run.n_stabilised)) or 1.0
    n_max = int(size.max()) if len(size) else 2
    sizes = np.arange(n_max + 1, dtype=float)
    # The identity ⟨α⟩ = 6 − ⟨Z⟩ = 2 (f − B + L): f spheres in bridges, B bridges and L independent
    # loops (bonds beyond a tree) per sphere, all over stabilised spheres.
    out = {"f": float(size.sum()) / stabilised, "B": len(size) / stabilised,
           "L": float((pairs - (size - 1)).sum()) / stabilised,
           "bridges": int(len(size)), "linear_share_of_bridges": float(linear.mean()) if len(size) else float("nan"),
           "linear_share_of_spheres": float(size[linear].sum() / size.sum()) if len(size) else float("nan")}
    for name, mask in (("linear", linear), ("complex", ~linear)):
        counts = np.bincount(size[mask], minlength=n_max + 1).astype(float)
        p = sizes * counts / stabilised
        out[name] = {"p_n": p.tolist(), "largest": int(size[mask].max()) if mask.any() else 0}
    return out


SCALARS = ("phi", "z", "p0", "in_bridges", "theta_mean", "theta_mode", "theta_n2", "theta_n5plus",
           "sharpness_n2", "tetra_mean", "tetra_median")


def compare(runs: list[RunData], slab: float = 10.0, store: Store | None = None) -> dict:
    """Every packing's descriptors over seeds, and the shifts from the loosest to the densest; with
    the store, the linear and complex bridge classes of each packing too."""
    groups = group_packings(runs)
    if not groups:
        return {"packings": {}, "shift": None}
    top = min(float(np.nanmin(r.free_surface_z)) for rs in groups.values() for r in rs)
    edges = np.arange(max(int(top // slab), 1) + 1) * slab
    packings = {}
    per_run = {}
    for key, members in groups.items():
        rows = [run_descriptors(r, edges) for r in members]
        per_run[key] = rows
        summary = {"amplitude": members[0].amplitude, "seeds": len(rows), "runs": [r["run_id"] for r in rows],
                   "configurations": int(sum(r["configurations"] for r in rows))}
        for name in SCALARS:
            m, se, _ = seed_mean([r[name] for r in rows])
            summary[name] = {"mean": m, "se": se}
        for name in ("bridges_per_volume", "theta_by_slab"):
            matrix = np.array([r[name] for r in rows], dtype=float)
            summary[name] = [dict(zip(("mean", "se"), seed_mean(matrix[:, j])[:2])) for j in range(matrix.shape[1])]
        if store is not None:
            classes = [bridge_classes(store, r) for r in members]
            summary["classes"] = _pool_classes(classes)
        packings[key] = summary
    keys = list(groups)
    loose, dense = keys[0], keys[-1]
    shift = {"from": loose, "to": dense}
    for name in SCALARS:
        shift[name] = welch([r[name] for r in per_run[loose]], [r[name] for r in per_run[dense]])
    shift["theta_ks"] = ks_two_sample(np.concatenate([r["theta_values"] for r in per_run[loose]]),
                                      np.concatenate([r["theta_values"] for r in per_run[dense]]))
    return {"slab_edges": edges.tolist(), "packings": packings, "shift": shift,
            "error": "standard error over seeds (runs of one packing that differ only in their seed)"}


def _pool_classes(classes: list[dict]) -> dict:
    """The class statistics of one packing: shares over seeds, and an exponential and a power-law fit
    to each class's seed-averaged p(n) (both fits to both classes, so either description can fail)."""
    pooled = {}
    for share in ("f", "B", "L", "linear_share_of_bridges", "linear_share_of_spheres"):
        pooled[share] = dict(zip(("mean", "se"), seed_mean([c[share] for c in classes])[:2]))
    for name in ("linear", "complex"):
        width = max(len(c[name]["p_n"]) for c in classes)
        p = np.zeros(width)
        for c in classes:
            p[:len(c[name]["p_n"])] += np.asarray(c[name]["p_n"]) / len(classes)
        sizes = np.arange(width, dtype=float)
        fit = power_law_fit(sizes, p, *COMPLEX_POWER_FIT)
        if fit:
            fit.pop("x_used", None)
        pooled[name] = {"p_n": p.tolist(), "exponential": exponential_fit(sizes, p, *LINEAR_EXPONENTIAL_FIT),
                        "power_law": fit, "largest": max(c[name]["largest"] for c in classes),
                        "fraction_of_spheres": float(p.sum())}
    return pooled


def json_ready(value):
    """The result with NaN and infinities as null, so that any JSON reader takes it."""
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def markdown(result: dict) -> str:
    """The comparison as the tables docs/results.md quotes."""
    packings = result["packings"]
    if not packings:
        return "no shaken runs\n"
    fmt = lambda d, p: f"{d['mean']:.{p}f} ± {d['se']:.{p}f}" if d["se"] == d["se"] else f"{d['mean']:.{p}f}"  # noqa: E731
    lines = ["| packing | A | seeds | configs | φ | ⟨Z⟩ | p(0) | θ mean (°) | θ mode (°) | θ n = 2 | θ n ≥ 5 | "
             "sharpness n = 2 | tetra mean (σ³) |", "|" + "---|" * 13]
    for key, s in packings.items():
        lines.append(f"| {key} | {s['amplitude']:g} | {s['seeds']} | {s['configurations']} | {fmt(s['phi'], 4)} | "
                     f"{fmt(s['z'], 3)} | {fmt(s['p0'], 3)} | {fmt(s['theta_mean'], 2)} | {fmt(s['theta_mode'], 1)} | "
                     f"{fmt(s['theta_n2'], 2)} | {fmt(s['theta_n5plus'], 2)} | {fmt(s['sharpness_n2'], 4)} | "
                     f"{fmt(s['tetra_mean'], 5)} |")
    sh = result["shift"]
    lines += ["", f"Shift {sh['from']} → {sh['to']} (Welch's t on the seed means):", "",
              "| descriptor | shift ± SE | t | dof |", "|---|---|---|---|"]
    for name in SCALARS:
        w = sh[name]
        if w["se"] == w["se"]:
            lines.append(f"| {name} | {w['shift']:+.4g} ± {w['se']:.2g} | {w['t']:.2f} | {w['dof']:.1f} |")
        else:
            lines.append(f"| {name} | {w['shift']:+.4g} (one seed: no error) | – | – |")
    ks = sh["theta_ks"]
    lines += ["", f"θ of every bridge, pooled over seeds: KS D = {ks['D']:.4f}, p = {ks['p']:.3g} "
              f"({ks['n_a']} and {ks['n_b']} bridges; bridges of one configuration are correlated, so p is a lower bound)."]
    edges = result["slab_edges"]
    lines += ["", "| slab (σ) | " + " | ".join(f"{k}: bridges/σ³" for k in packings) + " | "
              + " | ".join(f"{k}: θ (°)" for k in packings) + " |",
              "|" + "---|" * (1 + 2 * len(packings))]
    for j in range(len(edges) - 1):
        row = [f"{edges[j]:g}–{edges[j + 1]:g}"]
        row += [fmt(s["bridges_per_volume"][j], 4) for s in packings.values()]
        row += [fmt(s["theta_by_slab"][j], 2) for s in packings.values()]
        lines.append("| " + " | ".join(row) + " |")
    if all("classes" in s for s in packings.values()):
        lines += ["", f"Linear bridges (bonds form a path) and complex ones; p(n) = n N(n) / N averaged over seeds, "
                  f"exponential fit on n = {LINEAR_EXPONENTIAL_FIT[0]}–{LINEAR_EXPONENTIAL_FIT[1]}, "
                  f"power law on n = {COMPLEX_POWER_FIT[0]}–{COMPLEX_POWER_FIT[1]}:", "",
                  "| packing | f | B | L | 2 (f − B + L) | 6 − ⟨Z⟩ | linear / bridges | linear / spheres in bridges | linear: decay length | linear: power exponent | "
                  "complex: decay length | complex: power exponent | largest linear | largest complex |",
                  "|" + "---|" * 14]
        for key, s in packings.items():
            c = s["classes"]
            identity = 2 * (c["f"]["mean"] - c["B"]["mean"] + c["L"]["mean"])
            get = lambda cls, fit, k: (f"{c[cls][fit][k]:.2f}" if c[cls][fit] else "–")  # noqa: E731
            lines.append(f"| {key} | {fmt(c['f'], 3)} | {fmt(c['B'], 4)} | {fmt(c['L'], 4)} | {identity:.3f} | "
                         f"{6 - s['z']['mean']:.3f} | {fmt(c['linear_share_of_bridges'], 3)} | {fmt(c['linear_share_of_spheres'], 3)} | "
                         f"{get('linear', 'exponential', 'decay_length')} | {get('linear', 'power_law', 'exponent')} | "
                         f"{get('complex', 'exponential', 'decay_length')} | {get('complex', 'power_law', 'exponent')} | "
                         f"{c['linear']['largest']} | {c['complex']['largest']} |")
    return "\n".join(lines) + "\n"

