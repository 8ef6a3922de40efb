"""The paper's quantitative claims measured on each run (summary.json, and summary.md, a table for
docs/results.md), from the same per-run arrays and figure data as the plots."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .figures import jsonable, size_distribution_matrix
from .statistics import lag1_autocorrelation, mean_std
from .store import RunData


def _stat(values) -> dict:
    mean, std, count = mean_std(np.asarray(values, dtype=float)[:, None])
    m, s, k = float(mean[0]), float(std[0]), int(count[0])
    return {"mean": None if math.isnan(m) else m, "std": s if k else None,
            "sem": s / math.sqrt(k) if k > 1 else None, "configurations": k}


def run_summary(run: RunData) -> dict:
    n, p = size_distribution_matrix(run)
    multi = (n >= 2)
    b = run.bridges
    per_config_multi = np.bincount(b["config"], minlength=run.configurations).astype(float)
    per_config_string = np.bincount(b["config"], weights=b["string_like"].astype(float), minlength=run.configurations)
    with np.errstate(invalid="ignore", divide="ignore"):
        string_fraction = np.where(per_config_multi > 0, per_config_string / per_config_multi, np.nan)
    return {
        "run_id": run.run_id, "kind": run.kind, "amplitude": run.amplitude, "preset": run.preset,
        "n_mobile": run.n_mobile, "box": [run.box_lx, run.box_ly], "configurations": run.configurations,
        "cycles": [float(np.min(run.cycle)), float(np.max(run.cycle))],
        "phi_bulk": {**_stat(run.phi), "lag1_autocorrelation": lag1_autocorrelation(run.phi)},
        "z_eq1": {**_stat(run.z_eq1), "lag1_autocorrelation": lag1_autocorrelation(run.z_eq1)},
        "z_contacts": _stat(run.z_contacts),
        "p_alpha": [_stat(run.p_alpha[:, a]) for a in range(4)],
        "fraction_in_bridges_n_ge_2": _stat(p[:, multi].sum(axis=1)),
        "string_like_fraction_of_n_ge_2": {**_stat(string_fraction),
                                           "pooled": float(b["string_like"].mean()) if len(b["string_like"]) else None},
        "multi_bridges_per_configuration": _stat(per_config_multi),
        "unstabilised_fraction": {**_stat(run.n_unstabilised / run.n_mobile),
                                  "max_count": float(np.nanmax(run.n_unstabilised))},
    }


def _fmt(stat: dict | None, digits: int = 3) -> str:
    if not stat or stat.get("mean") is None:
        return "–"
    sem = f" (±{stat['sem']:.{digits}f})" if stat.get("sem") is not None else ""
    return f"{stat['mean']:.{digits}f} ± {stat['std']:.{digits}f}{sem}"


def _fit(fig: dict, run_id: str) -> str:
    for s in fig["series"]:
        if s["run_id"] == run_id and s.get("fit"):
            f = s["fit"]
            return f"{f['exponent']:.2f} ± {f['exponent_bootstrap_std']:.2f} (n {f['range'][0]:g}–{f['range'][1]:g})"
    return "–"


def _series(fig: dict, run_id: str) -> dict | None:
    return next((s for s in fig["series"] if s["run_id"] == run_id), None)


def _exponent(fit: dict | None) -> str:
    if not fit:
        return "–"
    return f"{fit['exponent']:.2f} ± {fit['exponent_bootstrap_std']:.2f}"


def _form_fit(fig: dict, run_id: str, form: str) -> str:
    s = _series(fig, run_id)
    fit = s["forms"][form]["fit"] if s else None
    return f"{_exponent(fit)} (n {fit['range'][0]:g}–{fit['range'][1]:g})" if fit else "–"


def _form_ranges(fig: dict, run_id: str, form: str, wraps: str) -> str:
    """Exponents over every fit range, ' / '-separated in the order of the ranges."""
    s = _series(fig, run_id)
    if not s:
        return "–"
    return " / ".join(_exponent(f[wraps]) for f in s["forms"][form]["fits"].values())


def _small_n(fig: dict, run_id: str, form: str) -> str:
    s = _series(fig, run_id)
    if not s:
        return "–"
    v = s["forms"][form]["small_n"]
    cell = lambda x, d: "–" if x is None else f"{x:.{d}f}"  # noqa: E731
    return f"{cell(v['n2'], 3)} / {cell(v['n3'], 3)} / {cell(v['ratio_n3_n2'], 2)} / {cell(v['slope'], 2)}"


def _series_value(fig: dict, run_id: str, key: str, digits: int) -> str:
    for s in fig["series"]:
        if s["run_id"] == run_id and s.get(key) is not None:
            return f"{s[key]:.{digits}f}"
    return "–"


def _ranges(fig: dict) -> list[list[float]]:
    """The fit ranges of the per-range exponents, from their keys ('5-20', ...)."""
    for s in fig["series"]:
        return [[float(v) for v in k.split("-")] for k in s["forms"]["mean"]["fits"]]
    return []


def _small_range(fig: dict) -> list[float]:
    for s in fig["series"]:
        return s["forms"]["mean"]["small_n"]["slope_range"]
    return [2, 5]


# Size bands of the wrapping-bridge row: the per-size counts are in fig05_inertia.json, and a
# table cell with one entry per size is unreadable for a data set with bridges of a few hundred.
WRAPPING_BANDS = ((2, 5), (6, 10), (11, 20), (21, 50), (51, None))


def _wrapping(w: dict | None) -> str:
    if w is None:
        return "–"
    if not w["total"]:
        return "0"
    parts = []
    for lo, hi in WRAPPING_BANDS:
        count = sum(c for n, c in zip(w["x"], w["count"]) if n >= lo and (hi is None or n <= hi))
        if count:
            parts.append(f"n {lo}–{hi}: {count}" if hi else f"n > {lo - 1}: {count}")
    return f"{w['total']} ({', '.join(parts)})"


def write_summary(runs: list[RunData], figures: dict[str, dict], out: Path) -> dict:
    summaries = [run_summary(r) for r in runs]
    for s in summaries:
        for key, name in (("size_exponent", "fig04_size_distribution"), ("inertia_exponent", "fig05_inertia"),
                          ("sharpness_exponent", "fig06_sharpness")):
            s[key] = next((x["fit"] for x in figures[name]["series"] if x["run_id"] == s["run_id"]), None)
        # Both forms of M and of the sharpness: the default fit, every fit range with and without
        # wrapping bridges, and the small-n values that tell the forms apart.
        for quantity, name in (("inertia", "fig05_inertia"), ("sharpness", "fig06_sharpness")):
            entry = _series(figures[name], s["run_id"])
            forms = entry["forms"] if entry else {}
            s[f"{quantity}_sum_exponent"] = forms["sum"]["fit"] if "sum" in forms else None
            s[f"{quantity}_forms"] = {k: {"formula": f["formula"], "fit": f["fit"], "fits": f["fits"],
                                          "small_n": f["small_n"]} for k, f in forms.items()}
            if quantity == "inertia":
                s["wrapping_bridges"] = entry["wrapping_bridges"] if entry else None
        t7 = next((x for x in figures["fig07_theta"]["series"] if x["run_id"] == s["run_id"]), None)
        s["theta_deg"] = {k: t7[k] for k in ("mean_theta_deg", "mean_theta_std_deg", "mean_theta_sem_deg", "peak_theta_deg")} if t7 else None
        t10 = next(x for x in figures["fig10_tetrahedra"]["series"] if x["run_id"] == s["run_id"])
        s["tetra_peak_volume"] = t10["peak_volume"]
        s["tetra_above_max"] = t10["above_max"]
    (out / "summary.json").write_text(json.dumps(jsonable({"runs": summaries}), indent=1, allow_nan=False))

    head = "| quantity | " + " | ".join(f"{r.label} (`{r.run_id}`)" for r in runs) + " |"
    rows = [head, "|" + " --- |" * (len(runs) + 1)]

    def row(name, cells):
        # A '|' inside a formula would end the cell.
        rows.append(f"| {name.replace('|', chr(92) + '|')} | " + " | ".join(cells) + " |")

    row("configurations (cycles)", [f"{s['configurations']} ({s['cycles'][0]:g}–{s['cycles'][1]:g})" for s in summaries])
    row("φ bulk", [_fmt(s["phi_bulk"], 4) for s in summaries])
    row("⟨Z⟩ Eq. 1", [_fmt(s["z_eq1"], 3) for s in summaries])
    row("⟨Z⟩ from contacts", [_fmt(s["z_contacts"], 3) for s in summaries])
    for a in range(4):
        row(f"p(α = {a})", [_fmt(s["p_alpha"][a], 3) for s in summaries])
    row("fraction of spheres in bridges n ≥ 2", [_fmt(s["fraction_in_bridges_n_ge_2"], 3) for s in summaries])
    row("string-like fraction of bridges n ≥ 2", [_fmt(s["string_like_fraction_of_n_ge_2"], 3) for s in summaries])
    row("bridges n ≥ 2 per configuration", [_fmt(s["multi_bridges_per_configuration"], 1) for s in summaries])
    row("unstabilised spheres / N", [_fmt(s["unstabilised_fraction"], 4) for s in summaries])
    row("p(n) exponent", [_fit(figures["fig04_size_distribution"], s["run_id"]) for s in summaries])
    # M and the sharpness in both forms: the printed mean form first (the figures' top-level fit).
    f5, f6 = figures["fig05_inertia"], figures["fig06_sharpness"]
    ranges = " / ".join(f"{lo:g}–{hi:g}" for lo, hi in _ranges(f5))
    for fig, what, forms in ((f5, "M(n)", (("mean", "M = (1/n)Σ|r×u|² as printed"), ("sum", "Σ|r×u|²"))),
                             (f6, "sharpness(n)", (("mean", "max|Δr·u|/√M as printed"), ("sum", "max|Δr·u|/√Σ|r×u|²")))):
        for form, formula in forms:
            row(f"{what} exponent, {formula}", [_form_fit(fig, s["run_id"], form) for s in summaries])
        for form, formula in forms:
            row(f"{what} exponent, {formula}, n {ranges}", [_form_ranges(fig, s["run_id"], form, "without_wraps")
                                                              for s in summaries])
            row(f"{what} exponent, {formula}, n {ranges}, wrapping bridges included",
                [_form_ranges(fig, s["run_id"], form, "with_wraps") for s in summaries])
    for form, formula in (("mean", "M = (1/n)Σ|r×u|²"), ("sum", "Σ|r×u|²")):
        lo, hi = _small_range(f5)
        row(f"{formula}: M(2) / M(3) / M(3)/M(2) / slope n {lo:g}–{hi:g}", [_small_n(f5, s["run_id"], form)
                                                                             for s in summaries])
    row("wrapping bridges n ≥ 2 (all configurations; by size, per size in fig05_inertia.json)",
        [_wrapping(s["wrapping_bridges"]) for s in summaries])
    row("θ peak (deg, KDE mode)", [_series_value(figures["fig07_theta"], s["run_id"], "peak_theta_deg", 1) for s in summaries])
    row("mean θ (deg)", [_fmt({"mean": s["theta_deg"]["mean_theta_deg"], "std": s["theta_deg"]["mean_theta_std_deg"],
                              "sem": s["theta_deg"]["mean_theta_sem_deg"]}, 2) if s["theta_deg"] else "–" for s in summaries])
    row("tetrahedron peak (σ³, KDE mode)", [f"{s['tetra_peak_volume']:.4f}" for s in summaries])
    note = ("\nValues are mean ± standard deviation over configurations (standard error of the mean in brackets, "
            "valid if the configurations are independent); exponents ± bootstrap standard deviation over configurations. "
            "M and the sharpness in both forms: the paper prints M = (1/n)Σ|r×u|² (and the sharpness with it); the "
            "sum Σ|r×u|² = n M. Rows with several fit ranges give one exponent per range, in order; wrapping bridges "
            "(closing around the periodic box) are left out unless the row says so.\n")
    (out / "summary.md").write_text("\n".join(rows) + "\n" + note)
    return {"runs": summaries}
