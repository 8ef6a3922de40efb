"""Figures 3-11 of Pugnaloni & Barker (Physica A 2004) drawn from store data: each function draws one
figure and returns the numbers it plotted, which `save` writes beside the image as JSON."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .statistics import (bootstrap_exponent, histograms, integrated_autocorrelation_time,  # noqa: E402
                         mean_std, per_config_mean, pooled_histogram, power_law_fit, smoothed_mode)
from .store import RunData  # noqa: E402

COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]
TETRA_MAX = 1.0 / 6.0   # σ³/6: supports on a horizontal equilateral triangle of side √2


@dataclass
class Options:
    """Binning and fit ranges; the defaults are what docs/results.md uses."""
    size_fit: tuple[float, float] = (2, 20)        # p(n) fit range in n
    inertia_fit: tuple[float, float] = (5, 20)     # M(n), "large bridges"
    sharpness_fit: tuple[float, float] = (5, 20)   # sharpness(n), "large bridges"
    # Further fit ranges of M(n) and sharpness(n), each form, with and without wrapping bridges:
    # how much the exponent depends on what "large" means.
    exponent_ranges: tuple[tuple[float, float], ...] = ((5, 20), (10, 40), (20, 100))
    small_n_fit: tuple[float, float] = (2, 5)      # slope at small n, where the two forms differ most
    theta_bin_deg: float = 5.0
    slab: float = 5.0                              # height slab for Figs. 8 and 9 (σ)
    tetra_bins: int = 40
    sizes_by_theta: tuple[int, ...] = (2, 3, 4, 8, 9)
    bootstrap: int = 200
    formats: tuple[str, ...] = ("png", "pdf")


def _style(i: int) -> dict:
    return {"color": COLOURS[i % len(COLOURS)], "marker": MARKERS[i % len(MARKERS)]}


def _series_base(run: RunData) -> dict:
    return {"run_id": run.run_id, "label": run.label, "kind": run.kind, "amplitude": run.amplitude,
            "configurations": run.configurations}


def _list(a) -> list:
    return [None if (isinstance(v, float) and math.isnan(v)) else v for v in np.asarray(a, dtype=float).tolist()]


def save(fig, data: dict, out: Path, name: str, options: Options) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in options.formats:
        path = out / f"{name}.{fmt}"
        fig.savefig(path, dpi=150 if fmt == "png" else None, bbox_inches="tight")
        written.append(path)
    plt.close(fig)
    data = {"figure": name, **data}
    path = out / f"{name}.json"
    path.write_text(json.dumps(jsonable(data), indent=1, allow_nan=False))
    written.append(path)
    return written


def jsonable(v):
    """NaN and inf become null (JSON has no NaN); numpy scalars become Python numbers."""
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return jsonable(v.tolist())
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v


def _shaken(runs: list[RunData]) -> list[RunData]:
    return [r for r in runs if r.kind != "sequential"]


def _reference_line(ax, x_range, exponent: float, anchor: tuple[float, float], label: str):
    """The paper's power law drawn through an anchor point, for comparison with our fits."""
    x = np.array(x_range, dtype=float)
    ax.plot(x, anchor[1] * (x / anchor[0]) ** exponent, color="0.4", lw=1.2, ls="-", label=label, zorder=0)


# Fig. 3 ------------------------------------------------------------------------------------------
def fig03_p_alpha(runs: list[RunData], out: Path, o: Options) -> dict:
    shaken = _shaken(runs)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    width = 0.8 / max(len(shaken), 1)
    series = []
    for i, run in enumerate(shaken):
        mean, std, _ = mean_std(run.p_alpha)
        x = np.arange(4) + (i - (len(shaken) - 1) / 2) * width
        ax.bar(x, mean, width, yerr=std, capsize=3, color=COLOURS[i % len(COLOURS)], label=run.label)
        series.append({**_series_base(run), "x": [0, 1, 2, 3], "y": _list(mean), "yerr": _list(std)})
    ax.set_xticks(range(4))
    ax.set_xlabel("α (mutually stabilising supports)")
    ax.set_ylabel("p(α)")
    ax.set_title("Fig. 3: state of mutual stability")
    ax.legend(frameon=False)
    data = {"quantity": "p(alpha): mean over configurations of configuration_results.p_alpha{0..3}",
            "error": "standard deviation over configurations", "series": series}
    save(fig, data, out, "fig03_p_alpha", o)
    return data


# Fig. 4 ------------------------------------------------------------------------------------------
def size_distribution_matrix(run: RunData) -> tuple[np.ndarray, np.ndarray]:
    """Sizes n and the K x sizes matrix of p(n) = n N(n) / N_tot per configuration."""
    n = np.arange(run.size_counts.shape[1])
    p = run.size_counts * n[None, :] / run.n_mobile
    return n[1:], p[:, 1:]


def tail_bins(n: np.ndarray, p: np.ndarray, start: float, factor: float = 1.3) -> dict:
    """Beyond `start`, most sizes occur in few configurations: p(n) averaged over logarithmic bins
    of n (sum of p over the bin / number of sizes in it), per configuration, then mean and standard
    deviation over configurations. Drawn as open symbols."""
    edges = [int(start) + 1]
    while edges[-1] <= n.max():
        edges.append(max(edges[-1] + 1, int(round(edges[-1] * factor))))
    out = {"edges": edges, "x": [], "y": [], "yerr": []}
    for lo, hi in zip(edges[:-1], edges[1:]):
        cols = (n >= lo) & (n < hi)
        per_config = p[:, cols].sum(axis=1) / (hi - lo)
        mean, std, _ = mean_std(per_config[:, None])
        if mean[0] > 0:
            out["x"].append(float(np.sqrt(lo * (hi - 1))))
            out["y"].append(float(mean[0]))
            out["yerr"].append(float(std[0]))
    return out


def fig04_size_distribution(runs: list[RunData], out: Path, o: Options) -> dict:
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    series = []
    for i, run in enumerate(_shaken(runs)):
        n, p = size_distribution_matrix(run)
        mean, std, _ = mean_std(p)
        keep = mean > 0
        single = keep & (n <= o.size_fit[1])
        ax.errorbar(n[single], mean[single], yerr=std[single], ls="none", ms=4, capsize=2, label=run.label, **_style(i))
        tail = tail_bins(n, p, o.size_fit[1])
        if tail["x"]:
            ax.errorbar(tail["x"], tail["y"], yerr=tail["yerr"], ls="none", ms=5, capsize=2, mfc="none", **_style(i))
        fit = power_law_fit(n, mean, *o.size_fit)
        if fit:
            fit["exponent_bootstrap_std"], fit["bootstrap_resamples"] = bootstrap_exponent(n, p, *o.size_fit, True, o.bootstrap)
            xs = np.array(o.size_fit, dtype=float)
            ax.plot(xs, fit["prefactor"] * xs ** fit["exponent"], ls="--", color=COLOURS[i % len(COLOURS)], lw=1)
        series.append({**_series_base(run), "x": _list(n[keep]), "y": _list(mean[keep]), "yerr": _list(std[keep]), "fit": fit,
                       "tail_log_bins": tail})
    if series and series[0]["fit"]:
        f = series[0]["fit"]
        _reference_line(ax, o.size_fit, -1.0, (o.size_fit[0], f["prefactor"] * o.size_fit[0] ** f["exponent"]), "paper: n^-1.0")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("bridge size n")
    ax.set_ylabel("p(n) = n N(n) / N_tot")
    ax.set_title(f"Fig. 4: size distribution (fits, dashed: n = {o.size_fit[0]:g}–{o.size_fit[1]:g};\n"
                 f"open: log-binned beyond n = {o.size_fit[1]:g})", fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    data = {"quantity": "p(n) = n N(n) / n_mobile per configuration (stabilised bridges), mean over configurations; "
                        "x/y/yerr: every size, tail_log_bins: the drawn log-binned tail",
            "error": "standard deviation over configurations; exponent uncertainty: bootstrap over configurations",
            "series": series}
    save(fig, data, out, "fig04_size_distribution", o)
    return data


# Figs. 5 and 6 -----------------------------------------------------------------------------------
# The paper prints M = (1/n) Σ |r×u|², but the exponents it reports are those of the sum Σ |r×u|²
# (docs/analyzer.md): both forms are drawn, and the sharpness with each. Each form: (key, column of
# the bridges table, formula for the legend).
INERTIA_FORMS = (("mean", "inertia", "M = (1/n)Σ|r×u|²"), ("sum", "inertia_sum", "Σ|r×u|²"))
SHARPNESS_FORMS = (("mean", "sharpness", "max|Δr·u| / √((1/n)Σ|r×u|²)"),
                   ("sum", "sharpness_sum", "max|Δr·u| / √(Σ|r×u|²)"))


def _by_size(run: RunData, quantity: str, include_wraps: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Sizes n >= 2 present and the K x sizes matrix of the per-configuration mean of a bridge
    descriptor over the bridges of that size with a defined main axis that do not wrap (or, with
    `include_wraps`, also those that do)."""
    b = run.bridges
    use = (b["axis_defined"] if include_wraps else b["geometric"]) & ~np.isnan(b[quantity])
    sizes = np.unique(b["size"][use])
    return sizes, per_config_mean(b["config"][use], b[quantity][use], b["size"][use], sizes, run.configurations)


def _fit(sizes: np.ndarray, m: np.ndarray, mean: np.ndarray, fit_range, o: Options) -> dict | None:
    fit = power_law_fit(sizes, mean, *fit_range)
    if fit:
        fit["exponent_bootstrap_std"], fit["bootstrap_resamples"] = bootstrap_exponent(sizes, m, *fit_range, False, o.bootstrap)
    return fit


def _range_key(r) -> str:
    return f"{r[0]:g}-{r[1]:g}"


def _at(sizes: np.ndarray, mean: np.ndarray, n: int) -> float | None:
    hit = np.nonzero(sizes == n)[0]
    return float(mean[hit[0]]) if len(hit) and not math.isnan(mean[hit[0]]) else None


def _wrapping_bridges(run: RunData) -> dict:
    """Bridges (n >= 2) whose bonds close around the periodic box, per size: left out of the
    plotted points and of the default fits, included in the `with_wraps` fits."""
    b = run.bridges
    sizes, counts = np.unique(b["size"][b["wraps"]], return_counts=True)
    return {"x": _list(sizes), "count": [int(c) for c in counts], "total": int(b["wraps"].sum()),
            "with_defined_axis": int((b["wraps"] & b["axis_defined"]).sum())}


def _form(run: RunData, key: str, column: str, formula: str, fit_range, o: Options) -> dict:
    """One form of a descriptor against n: the plotted means, the default fit, the fits over every
    range of `o.exponent_ranges` with and without wrapping bridges, and the small-n values."""
    sizes, m = _by_size(run, column)
    mean, std, count = mean_std(m)
    wrapped_sizes, wrapped_m = _by_size(run, column, include_wraps=True)
    wrapped_mean = mean_std(wrapped_m)[0]
    fits = {_range_key(r): {"without_wraps": _fit(sizes, m, mean, r, o),
                            "with_wraps": _fit(wrapped_sizes, wrapped_m, wrapped_mean, r, o)}
            for r in o.exponent_ranges}
    v2, v3 = _at(sizes, mean, 2), _at(sizes, mean, 3)
    slope = power_law_fit(sizes, mean, *o.small_n_fit)
    small = {"n2": v2, "n3": v3, "ratio_n3_n2": v3 / v2 if v2 and v3 is not None else None,
             "slope": slope["exponent"] if slope else None, "slope_range": list(o.small_n_fit)}
    return {"form": key, "column": column, "formula": formula, "x": _list(sizes), "y": _list(mean), "yerr": _list(std),
            "configurations_with_size": _list(count), "fit": _fit(sizes, m, mean, fit_range, o), "fits": fits,
            "small_n": small}


def _descriptor_vs_size(runs, out, o, forms, fit_range, paper_exponent, ylabel, title, name, paper_label):
    fig, ax = plt.subplots(figsize=(6.2, 4.6))
    series = []
    for i, run in enumerate(_shaken(runs)):
        colour = COLOURS[i % len(COLOURS)]
        entry = {**_series_base(run), "forms": {}, "wrapping_bridges": _wrapping_bridges(run)}
        for key, column, formula in forms:
            f = _form(run, key, column, formula, fit_range, o)
            entry["forms"][key] = f
            # Filled markers: the printed mean form; open: the sum form.
            ax.errorbar(f["x"], f["y"], yerr=f["yerr"], ls="none", ms=4, capsize=2, label=f"{run.label}: {formula}",
                        mfc=colour if key == "mean" else "none", **_style(i))
            if f["fit"]:
                xs = np.array(fit_range, dtype=float)
                ax.plot(xs, f["fit"]["prefactor"] * xs ** f["fit"]["exponent"], ls="--" if key == "mean" else ":",
                        color=colour, lw=1)
        # The printed form at the top level, as before the sum form was added.
        mean_form = entry["forms"]["mean"]
        for k in ("x", "y", "yerr", "configurations_with_size", "fit"):
            entry[k] = mean_form[k]
        series.append(entry)
    anchor = series[0]["forms"]["sum"]["fit"] if series else None
    if anchor:
        _reference_line(ax, fit_range, paper_exponent,
                        (fit_range[0], anchor["prefactor"] * fit_range[0] ** anchor["exponent"]), paper_label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("bridge size n")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title}\n(filled: mean form, open: sum form; fits n = {fit_range[0]:g}–{fit_range[1]:g}, "
                 "dashed / dotted)", fontsize=9)
    ax.legend(frameon=False, fontsize=6)
    columns = " and ".join(f"bridges.{c} ({formula})" for _, c, formula in forms)
    data = {"quantity": f"{columns} of bridges with n >= 2, a defined axis and wraps = 0: per-configuration mean "
                        "for each n, then mean over the configurations that have such bridges; x/y/yerr/fit at the top "
                        "level are the mean form's, forms.{mean,sum} hold both",
            "fits": f"forms.*.fit: n {fit_range[0]:g}-{fit_range[1]:g} (drawn); forms.*.fits: every range, without "
                    "wrapping bridges (as drawn) and with them (their means per size include the wrapping bridges "
                    "with a defined axis); wrapping_bridges: count per size of n >= 2 bridges with wraps = 1",
            "small_n": f"forms.*.small_n: the value at n = 2 and 3, their ratio, and the log-log slope over "
                       f"n = {o.small_n_fit[0]:g}-{o.small_n_fit[1]:g}",
            "paper_line": f"{paper_label}, through the first run's sum-form fit at n = {fit_range[0]:g}",
            "error": "standard deviation over configurations; exponent uncertainty: bootstrap over configurations",
            "series": series}
    save(fig, data, out, name, o)
    return data


def fig05_inertia(runs, out, o):
    return _descriptor_vs_size(runs, out, o, INERTIA_FORMS, o.inertia_fit, 1.9, "M (σ²)",
                               "Fig. 5: moment of inertia about the main axis", "fig05_inertia", "paper: n^1.9")


def fig06_sharpness(runs, out, o):
    return _descriptor_vs_size(runs, out, o, SHARPNESS_FORMS, o.sharpness_fit, -0.5, "sharpness",
                               "Fig. 6: sharpness", "fig06_sharpness", "paper: n^-1/2")


# Fig. 7 ------------------------------------------------------------------------------------------
def _theta_deg(run: RunData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    b = run.bridges
    use = b["geometric"] & ~np.isnan(b["theta"])
    return b["config"][use], np.degrees(b["theta"][use]), b["size"][use]


def theta_edges(o: Options) -> np.ndarray:
    return np.arange(0.0, 90.0 + 1e-9, o.theta_bin_deg)


def fig07_theta(runs, out, o):
    edges = theta_edges(o)
    centres = 0.5 * (edges[1:] + edges[:-1])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    series = []
    for i, run in enumerate(_shaken(runs)):
        config, theta, _ = _theta_deg(run)
        h = histograms(config, theta, edges, run.configurations)
        mean, std, _ = mean_std(h)
        ax.errorbar(centres, mean, yerr=std, ms=4, capsize=2, lw=1, label=run.label, **_style(i))
        per_config_theta = per_config_mean(config, theta, np.zeros_like(config), np.array([0]), run.configurations)[:, 0]
        mt, st, kt = mean_std(per_config_theta)
        series.append({**_series_base(run), "x": _list(centres), "y": _list(mean), "yerr": _list(std),
                       "bridges": int(len(theta)), "mean_theta_deg": float(mt), "mean_theta_std_deg": float(st),
                       "mean_theta_sem_deg": float(st / math.sqrt(kt)) if kt > 1 else None,
                       "peak_theta_deg": smoothed_mode(theta, 3.0, 0.0, 90.0)})
    ax.set_xlabel("θ (degrees from the vertical)")
    ax.set_ylabel("probability density (1/degree)")
    ax.set_title("Fig. 7: orientation of bridges (n ≥ 2)")
    ax.set_xlim(0, 90)
    ax.legend(frameon=False)
    data = {"quantity": "density of bridges.theta (degrees) per configuration, n >= 2 with a defined axis, wraps = 0; "
                        f"bins of {o.theta_bin_deg:g} degrees; peak: maximum of a Gaussian KDE (3 degrees) of the pooled angles",
            "error": "standard deviation over configurations", "series": series}
    save(fig, data, out, "fig07_theta", o)
    return data


# Figs. 8 and 9 -----------------------------------------------------------------------------------
def slab_edges(runs: list[RunData], o: Options) -> np.ndarray:
    """Slabs from the floor up to the lowest free surface of all runs, so no slab is part empty."""
    top = min(float(np.nanmin(r.free_surface_z)) for r in _shaken(runs)) if _shaken(runs) else o.slab
    count = max(int(top // o.slab), 1)
    return np.arange(count + 1) * o.slab


def fig08_vertical(runs, out, o):
    edges = slab_edges(runs, o)
    centres = 0.5 * (edges[1:] + edges[:-1])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    series = []
    for i, run in enumerate(_shaken(runs)):
        b = run.bridges
        volume = run.box_lx * run.box_ly * o.slab
        counts = np.zeros((run.configurations, len(centres)))
        use = ~np.isnan(b["com_z"])
        for c, z in zip(b["config"][use], b["com_z"][use]):
            j = int(z // o.slab)
            if 0 <= j < len(centres):
                counts[c, j] += 1
        mean, std, _ = mean_std(counts / volume)
        ax.errorbar(centres, mean, yerr=std, ms=4, capsize=2, lw=1, label=run.label, **_style(i))
        series.append({**_series_base(run), "x": _list(centres), "y": _list(mean), "yerr": _list(std)})
    ax.set_xlabel("height of the centre of mass z (σ)")
    ax.set_ylabel("bridges (n ≥ 2) per unit volume (σ⁻³)")
    ax.set_title(f"Fig. 8: vertical distribution of bridges ({o.slab:g}σ slabs)")
    ax.legend(frameon=False)
    data = {"quantity": f"count of bridges (n >= 2) with com_z in [z0, z0 + {o.slab:g}) per configuration / (box_lx box_ly slab)",
            "slab_edges": _list(edges), "error": "standard deviation over configurations", "series": series}
    save(fig, data, out, "fig08_vertical", o)
    return data


def fig09_theta_vs_height(runs, out, o):
    edges = slab_edges(runs, o)
    centres = 0.5 * (edges[1:] + edges[:-1])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    series = []
    for i, run in enumerate(_shaken(runs)):
        b = run.bridges
        use = b["geometric"] & ~np.isnan(b["theta"]) & ~np.isnan(b["com_z"])
        slab = np.floor(b["com_z"][use] / o.slab).astype(int)
        m = per_config_mean(b["config"][use], np.degrees(b["theta"][use]), slab, np.arange(len(centres)), run.configurations)
        mean, std, _ = mean_std(m)
        ax.errorbar(centres, mean, yerr=std, ms=4, capsize=2, lw=1, label=run.label, **_style(i))
        series.append({**_series_base(run), "x": _list(centres), "y": _list(mean), "yerr": _list(std)})
    ax.set_xlabel("height of the centre of mass z (σ)")
    ax.set_ylabel("mean θ (degrees)")
    ax.set_title(f"Fig. 9: mean orientation against height ({o.slab:g}σ slabs)")
    ax.legend(frameon=False)
    data = {"quantity": "mean bridges.theta (degrees) of bridges (n >= 2, defined axis, wraps = 0) with com_z in each slab, "
                        "per configuration, then mean over configurations",
            "slab_edges": _list(edges), "error": "standard deviation over configurations", "series": series}
    save(fig, data, out, "fig09_theta_vs_height", o)
    return data


# Fig. 10 -----------------------------------------------------------------------------------------
def tetra_edges(o: Options) -> np.ndarray:
    return np.linspace(0.0, TETRA_MAX, o.tetra_bins + 1)


def fig10_tetrahedra(runs, out, o):
    edges = tetra_edges(o)
    centres = 0.5 * (edges[1:] + edges[:-1])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    series = []
    for i, run in enumerate(runs):
        h = histograms(run.tetra_config, run.tetra_volume, edges, run.configurations)
        mean, std, _ = mean_std(h)
        style = {"color": "black", "marker": None, "lw": 1.8} if run.kind == "sequential" else {**_style(i), "lw": 1, "ms": 3}
        ax.plot(centres, mean, label=run.label, **style)
        ax.fill_between(centres, mean - std, mean + std, color=style["color"], alpha=0.2, lw=0)
        series.append({**_series_base(run), "x": _list(centres), "y": _list(mean), "yerr": _list(std),
                       "tetrahedra": int(len(run.tetra_volume)),
                       "peak_volume": smoothed_mode(run.tetra_volume, 0.003, 0.0, TETRA_MAX),
                       "above_max": int(np.sum(run.tetra_volume > TETRA_MAX * (1 + 1e-9)))})
    ax.axvline(TETRA_MAX, color="0.5", ls=":", lw=1)
    ax.set_xlabel("tetrahedron volume V (σ³)")
    ax.set_ylabel("probability density (σ⁻³)")
    ax.set_title("Fig. 10: volume of the supporting tetrahedra")
    ax.legend(frameon=False)
    data = {"quantity": "density of spheres.tetra_volume (mobile spheres with three sphere supports) per configuration; "
                        "peak: maximum of a Gaussian KDE (0.003 σ³) of the pooled volumes",
            "error": "standard deviation over configurations (band)", "series": series}
    save(fig, data, out, "fig10_tetrahedra", o)
    return data


# Fig. 11 -----------------------------------------------------------------------------------------
def fig11_theta_by_size(runs, out, o):
    shaken = _shaken(runs)
    edges = theta_edges(o)
    centres = 0.5 * (edges[1:] + edges[:-1])
    fig, axes = plt.subplots(1, max(len(shaken), 1), figsize=(4.2 * max(len(shaken), 1), 3.8), sharey=True, squeeze=False)
    series = []
    for ax, run in zip(axes[0], shaken):
        _, theta, size = _theta_deg(run)
        overall, overall_err, total = pooled_histogram(theta, edges)
        ax.plot(centres, overall, color="black", lw=1.8, label="all n ≥ 2")
        entry = {**_series_base(run), "x": _list(centres), "overall": _list(overall), "overall_err": _list(overall_err),
                 "overall_bridges": total, "by_size": {}}
        for j, n in enumerate(o.sizes_by_theta):
            d, e, count = pooled_histogram(theta[size == n], edges)
            if count:
                ax.errorbar(centres, d, yerr=e, ms=3, capsize=1.5, lw=0.8, label=f"n = {n} ({count})", **_style(j))
            entry["by_size"][str(n)] = {"y": _list(d), "yerr": _list(e), "bridges": count,
                                        "mean_theta_deg": float(np.mean(theta[size == n])) if count else None}
        ax.set_title(run.label, fontsize=9)
        ax.set_xlabel("θ (degrees)")
        ax.set_xlim(0, 90)
        ax.legend(frameon=False, fontsize=7)
        series.append(entry)
    axes[0][0].set_ylabel("probability density (1/degree)")
    fig.suptitle("Fig. 11: orientation by bridge size", fontsize=10)
    data = {"quantity": "density of bridges.theta (degrees) pooled over configurations, for each size and overall "
                        "(defined axis, wraps = 0)",
            "error": "counting (Poisson) error of the pooled histogram: per-configuration histograms of one size "
                     "are mostly empty", "series": series}
    save(fig, data, out, "fig11_theta_by_size", o)
    return data


# Supplementary: approach to and stay in the steady state ------------------------------------------
def figS1_steady_state(runs, out, o, cycle_series: dict[str, Path] | None = None):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 5.5), sharex=True)
    series = []
    for i, run in enumerate(_shaken(runs)):
        colour = COLOURS[i % len(COLOURS)]
        csv = (cycle_series or {}).get(run.run_id)
        tau = {}
        if csv and Path(csv).is_file():
            table = np.genfromtxt(csv, delimiter=",", names=True)
            a1.plot(table["cycle"], table["phi"], color=colour, lw=0.4, alpha=0.5)
            a2.plot(table["cycle"], table["z_mean"], color=colour, lw=0.4, alpha=0.5)
            # Correlation in cycles over the sampled stretch: is the sampling interval long enough?
            steady = table["cycle"] >= np.min(run.cycle)
            tau = {"phi": integrated_autocorrelation_time(table["phi"][steady]),
                   "z_mean": integrated_autocorrelation_time(table["z_mean"][steady]),
                   "cycles": int(steady.sum())}
        a1.plot(run.cycle, run.phi, ls="none", label=run.label, **_style(i), ms=3)
        a2.plot(run.cycle, run.z_eq1, ls="none", **_style(i), ms=3)
        series.append({**_series_base(run), "cycle": _list(run.cycle), "phi_bulk": _list(run.phi), "z_eq1": _list(run.z_eq1),
                       "cycle_series_csv": str(csv) if csv else None, "autocorrelation_time_cycles": tau})
    a1.set_ylabel("φ (bulk)")
    a2.set_ylabel("⟨Z⟩ (Eq. 1)")
    a2.set_xlabel("shaking cycle")
    a1.set_title("Stored configurations (markers) and the generator's per-cycle series (lines)", fontsize=9)
    a1.legend(frameon=False, fontsize=8)
    data = {"quantity": "phi_bulk and z_mean_eq1 of every stored configuration against its cycle; lines: the "
                        "generator's per-cycle CSV (its own bulk slab) when given", "series": series}
    save(fig, data, out, "figS1_steady_state", o)
    return data
