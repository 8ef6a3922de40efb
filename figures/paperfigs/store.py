"""Read-only access to an arches store database: the named queries of figures/queries.sql and the
per-run arrays every figure is computed from."""

from __future__ import annotations

import json
import math
import sqlite3
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

QUERIES_FILE = Path(__file__).resolve().parent.parent / "queries.sql"
REQUIRED_TABLES = ("runs", "configurations", "configuration_results", "spheres", "bridges")


class StoreError(RuntimeError):
    """The database is missing, unreadable, or not one the arches store wrote."""


def load_queries(path: Path = QUERIES_FILE) -> dict[str, str]:
    """Split queries.sql at its '-- name: x' lines into {x: sql}."""
    queries: dict[str, str] = {}
    name = None
    lines: list[str] = []
    for line in path.read_text().splitlines():
        if line.startswith("-- name:"):
            if name:
                queries[name] = "\n".join(lines).strip()
            name = line.split(":", 1)[1].strip()
            lines = []
        elif name:
            lines.append(line)
    if name:
        queries[name] = "\n".join(lines).strip()
    return queries


class Store:
    """One read-only connection with a chosen analysis per configuration.

    A configuration may have been analysed more than once (replays keep the old results beside the
    new). By default the first analysis of each configuration (the smallest analysis id) is used;
    `analysis` restricts everything to one analysis id instead.
    """

    def __init__(self, path: str | Path, analysis: int | None = None):
        path = Path(path)
        if not path.is_file():
            raise StoreError(f"database '{path}' does not exist")
        try:
            self.db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
            tables = {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type IN ('table','view')")}
        except sqlite3.DatabaseError as e:
            raise StoreError(f"database '{path}' cannot be read: {e}") from e
        missing = [t for t in REQUIRED_TABLES if t not in tables]
        if missing:
            raise StoreError(f"database '{path}' lacks the store tables {missing}: not written by arches-store")
        self.path = path
        self.queries = load_queries()
        if analysis is None:
            self.db.execute("CREATE TEMP TABLE chosen AS SELECT config_id, MIN(analysis_id) AS analysis_id "
                            "FROM configuration_results GROUP BY config_id")
        else:
            self.db.execute("CREATE TEMP TABLE chosen AS SELECT config_id, analysis_id "
                            "FROM configuration_results WHERE analysis_id = ?", (analysis,))
            if self.db.execute("SELECT COUNT(*) FROM chosen").fetchone()[0] == 0:
                raise StoreError(f"analysis id {analysis} has no stored results in '{path}'")
        self._bridge_rows_view()
        self.db.row_factory = sqlite3.Row

    def _bridge_rows_view(self) -> None:
        """The temporary view `bridge_rows` the queries read bridges from: the table itself when it
        has the sum-form columns (schema version 3), else the table with them computed as
        size * inertia and sharpness / sqrt(size) (exact: same members and axis), so that figures
        of a database written before the columns existed show both forms too."""
        columns = {r[1] for r in self.db.execute("PRAGMA main.table_info(bridges)")}
        self.stored_sum_forms = {"inertia_sum", "sharpness_sum"} <= columns
        if self.stored_sum_forms:
            self.db.execute("CREATE TEMP VIEW bridge_rows AS SELECT * FROM main.bridges")
            return
        try:
            self.db.execute("SELECT sqrt(4)")
        except sqlite3.OperationalError:  # an SQLite built without its math functions
            self.db.create_function("sqrt", 1, math.sqrt, deterministic=True)
        self.db.execute("CREATE TEMP VIEW bridge_rows AS SELECT *, size * inertia AS inertia_sum, "
                        "sharpness / sqrt(size) AS sharpness_sum FROM main.bridges")

    def query(self, name: str, **params) -> list[sqlite3.Row]:
        if name not in self.queries:
            raise KeyError(f"no query named '{name}' in {QUERIES_FILE}")
        return self.db.execute(self.queries[name], params).fetchall()


@dataclass
class RunData:
    """Everything the figures need about one run, as numpy arrays indexed by configuration."""

    run_id: str
    kind: str
    amplitude: float | None
    preset: str | None
    n_mobile: int
    box_lx: float
    box_ly: float
    diameter: float
    config_id: np.ndarray = field(repr=False)
    cycle: np.ndarray = field(repr=False)
    phi: np.ndarray = field(repr=False)
    z_eq1: np.ndarray = field(repr=False)
    z_contacts: np.ndarray = field(repr=False)
    p_alpha: np.ndarray = field(repr=False)         # K x 4
    n_unstabilised: np.ndarray = field(repr=False)
    n_stabilised: np.ndarray = field(repr=False)
    free_surface_z: np.ndarray = field(repr=False)
    size_counts: np.ndarray = field(repr=False)     # K x (n_max + 1): N(n), column 0 unused
    bridges: dict[str, np.ndarray] = field(repr=False)   # n >= 2; 'config' is a row index
    tetra_config: np.ndarray = field(repr=False)
    tetra_volume: np.ndarray = field(repr=False)

    @property
    def configurations(self) -> int:
        return len(self.config_id)

    @property
    def label(self) -> str:
        if self.kind == "sequential":
            return "sequential"
        phi = np.nanmean(self.phi) if self.configurations else float("nan")
        amp = f", A = {self.amplitude:g}" if self.amplitude is not None else ""
        return f"φ = {phi:.3f}{amp}"


def _float(v) -> float:
    return float("nan") if v is None else float(v)


def load_run(store: Store, run: sqlite3.Row) -> RunData:
    run_id = run["run_id"]
    rows = store.query("configurations", run=run_id)
    index = {r["config_id"]: i for i, r in enumerate(rows)}
    k = len(rows)
    col = lambda name: np.array([_float(r[name]) for r in rows], dtype=float)  # noqa: E731

    counts = store.query("bridge_size_counts", run=run_id)
    n_max = max([c["size"] for c in counts], default=1)
    size_counts = np.zeros((k, n_max + 1))
    for c in counts:
        size_counts[index[c["config_id"]], c["size"]] = c["bridges"]

    brows = store.query("multi_bridges", run=run_id)
    bridges = {
        "config": np.array([index[b["config_id"]] for b in brows], dtype=int),
        "size": np.array([b["size"] for b in brows], dtype=int),
        "base_count": np.array([b["base_count"] for b in brows], dtype=int),
        "string_like": np.array([b["string_like"] for b in brows], dtype=bool),
        "axis_defined": np.array([b["axis_defined"] for b in brows], dtype=bool),
        "wraps": np.array([b["wraps"] for b in brows], dtype=bool),
    }
    # Where θ, M and sharpness mean what the paper means: a defined axis, a bridge not closing on
    # itself through the periodic boundary.
    bridges["geometric"] = bridges["axis_defined"] & ~bridges["wraps"]
    for name in ("com_z", "theta", "inertia", "sharpness", "inertia_sum", "sharpness_sum"):
        bridges[name] = np.array([_float(b[name]) for b in brows], dtype=float)

    trows = store.query("tetrahedra", run=run_id)
    params = json.loads(run["parameters"] or "{}")
    return RunData(
        run_id=run_id, kind=run["generation_kind"],
        amplitude=None if run["generation_kind"] == "sequential" or run["amplitude"] is None else float(run["amplitude"]),
        preset=params.get("preset"), n_mobile=int(run["n_mobile"]), box_lx=float(run["box_lx"]),
        box_ly=float(run["box_ly"]), diameter=float(run["diameter"]),
        config_id=np.array([r["config_id"] for r in rows], dtype=int), cycle=col("cycle"),
        phi=col("phi_bulk"), z_eq1=col("z_mean_eq1"), z_contacts=col("z_mean_contacts"),
        p_alpha=np.column_stack([col(f"p_alpha{a}") for a in range(4)]) if k else np.zeros((0, 4)),
        n_unstabilised=col("n_unstabilised"), n_stabilised=col("n_stabilised"),
        free_surface_z=col("free_surface_z"), size_counts=size_counts, bridges=bridges,
        tetra_config=np.array([index[t["config_id"]] for t in trows], dtype=int),
        tetra_volume=np.array([t["tetra_volume"] for t in trows], dtype=float),
    )


def load_runs(store: Store, only: list[str] | None = None) -> list[RunData]:
    """All runs with at least one analysed configuration: sequential first, then by amplitude
    from large to small (loosest packing first, the paper's order)."""
    runs = store.query("runs")
    if only:
        unknown = set(only) - {r["run_id"] for r in runs}
        if unknown:
            raise StoreError(f"runs {sorted(unknown)} are not in '{store.path}'")
        runs = [r for r in runs if r["run_id"] in only]
    data = [load_run(store, r) for r in runs]
    data = [d for d in data if d.configurations > 0]
    if not data:
        raise StoreError(f"'{store.path}' holds no analysed configuration")
    data.sort(key=lambda d: (d.kind != "sequential", -(d.amplitude or 0.0), d.run_id))
    return data
