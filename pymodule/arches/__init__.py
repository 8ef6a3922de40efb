"""arches from Python: the C++ bridge analyzer and importer over numpy arrays (docs/python.md).

    import arches
    r = arches.analyze(positions, box=(lx, ly), base_positions=base)   # supports inferred
    r["alpha"], r["bridge"], r["bridges"]["size"], r["p_alpha"], r["z_mean_eq1"]

    for frame in arches.read_lammps_dump("pour.dump"):
        r = arches.analyze(arches.import_frame(frame, base_types={"2"}))

The package also holds the generated protobuf bindings (arches.v1, needs python3-protobuf);
nothing here needs them. The analysis itself runs in the compiled extension arches._arches,
with the GIL released.
"""
import json
import sqlite3
from collections.abc import Mapping

try:
    from . import _arches
except ImportError as _error:  # built without pybind11: arches.v1 still works
    _arches = None
    _import_error = _error

__all__ = ["analyze", "import_frame", "read_lammps_dump", "read_xyz", "read_lammps_contacts",
           "read_configurations", "configuration_from_bytes", "read_store", "bridge_slices", "DESCRIPTORS"]

DESCRIPTORS = ("sphere_states", "bridges", "bridge_geometry", "tetrahedra", "packing_fraction")
FLOOR, UNSTABLE = -1, -2


def _ext():
    if _arches is None:
        raise ImportError("arches._arches, the compiled extension, is not built (it needs Debian's "
                          f"pybind11-dev when CMake configures): {_import_error}")
    return _arches


_CONFIG_KEYS = ("positions", "box", "periodic", "base_positions", "diameter", "diameters", "base_diameters",
                "supports", "contacts", "run_id", "sequence", "cycle")


def analyze(positions, box=None, *, base_positions=None, periodic=(True, True), diameter=1.0, diameters=None,
            base_diameters=None, supports=None, contacts=None, contact_tolerance=1e-6, overlap_tolerance=0.02,
            friction="exclude", request=None, axis="exact", axis_exact_max_base=0, axis_samples=0,
            slab_margin=0.0, run_id="python", sequence=0, cycle=0):
    """Finds the bridges of a packing and computes the analyzer's descriptors.

    positions: (N, 3) mobile sphere centres, the floor at z = 0; box: (lx, ly), periodic in x and y
    unless `periodic` says otherwise; base_positions: (B, 3) fixed base spheres (ids N..N+B-1).
    Instead of the arrays, `positions` may be a configuration dict (import_frame, read_store,
    read_configurations, configuration_from_bytes); its keys fill every argument not given.

    supports: (N, 3) message ids (FLOOR = -1, UNSTABLE = -2) used as they are. Without them the
    supports are inferred from the contacts the way arches-import does (docs/importing.md):
    contacts (K, 2) sphere pairs by id if given (floor contacts always come from the geometry),
    else every pair within (dᵢ + dⱼ)/2 · (1 + contact_tolerance); spheres overlapping by more than
    overlap_tolerance are a ValueError. friction: "exclude" or "nearest" for the spheres no
    frictionless balance holds. diameters / base_diameters: per sphere (None: every sphere of that
    kind has `diameter`); contacts, supports, φ and the invariants then use each sphere's own size
    (docs/analyzer.md, "Spheres of several sizes"). With inferred supports and per-sphere
    diameters, the length unit is the importer's, the mean mobile diameter.

    request: None (everything) or a subset of DESCRIPTORS; axis "exact" or "sampled".

    Returns a dict: per mobile sphere `alpha` (-1 unstabilised), `bridge` (label),
    `tetrahedron_volume`; `supports` (N, 3) and `contacts` (K, 2) as analysed; scalars n_mobile,
    n_base, n_stabilised, n_unstabilised, z_mean_eq1, z_mean_contacts, phi_bulk, phi_defined,
    slab_z_min/max, base_top_z, free_surface_z, n_bridges, compute_seconds; `p_alpha` (4,),
    `size_counts` (N(n) at index n); `bridges`, a dict of numpy columns by label (label, size,
    n_base, mutual_pairs, string_like, wraps, axis_defined, unstabilised, com (nb, 3),
    axis (nb, 3), theta, inertia, sharpness, inertia_sum, sharpness_sum, and the members and
    base ids as flat arrays with offsets; bridge_slices() cuts them); `inference`, the support
    counts of the inference (on_floor, balanced, friction_held, rattlers, contacts, ...) or None
    when supports were given.
    """
    if isinstance(positions, Mapping):
        given = dict(box=box, base_positions=base_positions, diameters=diameters, base_diameters=base_diameters,
                     supports=supports, contacts=contacts)
        config = positions
        positions = config["positions"]
        for key, value in given.items():
            if value is None and key in config:
                given[key] = config[key]
        box, base_positions, diameters, base_diameters, supports, contacts = (
            given[k] for k in ("box", "base_positions", "diameters", "base_diameters", "supports", "contacts"))
        periodic = config.get("periodic", periodic)
        diameter = config.get("diameter", diameter)
        run_id = config.get("run_id", run_id)
        sequence = config.get("sequence", sequence)
        cycle = config.get("cycle", cycle)
    if box is None:
        raise ValueError("box = (lx, ly) is required")
    try:
        lx, ly = (float(v) for v in box)
        px, py = (bool(v) for v in periodic)
    except (TypeError, ValueError):
        raise ValueError(f"box must be (lx, ly) and periodic (bool, bool), got {box!r} and {periodic!r}") from None
    if isinstance(request, str):
        request = [request]
    only = [] if request is None else list(request)
    if request is not None and not only:
        raise ValueError(f"request names no descriptor; choose from {DESCRIPTORS}")
    return _ext().analyze(positions, lx, ly, px, py, base_positions, float(diameter), diameters, base_diameters,
                          supports, contacts, float(contact_tolerance), float(overlap_tolerance), friction, only,
                          axis, int(axis_exact_max_base), int(axis_samples), float(slab_margin), str(run_id),
                          int(sequence), int(cycle))


def import_frame(frame, base_types=(), *, base_below=None, floor=None, diameter=None, contact_tolerance=1e-6,
                 overlap_tolerance=0.02, friction="exclude", contacts=None, run_id=None, format="python"):
    """A reader's frame made into a configuration dict, exactly as arches-import does it.

    base_types: atom types (as text, e.g. {"2"}) that are the fixed base; base_below: or atoms
    centred below this height; floor: the floor height (default the box's lower z); diameter: every
    sphere's, for a frame without radii; contacts: (K, 2) pairs of source atom ids (e.g. a
    read_lammps_contacts frame's "pairs") instead of the geometric search.

    The result has the configuration's arrays (positions, base_positions, box, periodic, diameter,
    supports, contacts, ...) ready for analyze(), `ids` (the source atom id of every sphere in the
    configuration's order: mobile, then base), `timestep`, and `report` (contacts, floor contacts,
    on_floor / balanced / friction_held / rattlers counts, max_overlap).
    """
    if isinstance(base_types, (str, int)):
        base_types = [base_types]
    frame = dict(frame)
    if "types" in frame and frame["types"] is not None:
        frame["types"] = [str(t) for t in frame["types"]]
    if run_id is None:
        run_id = "import-" + str(frame.get("source", "frame")).rsplit("/", 1)[-1]
    return _ext().import_frame(frame, [str(t) for t in base_types], base_below, floor, diameter,
                               float(contact_tolerance), float(overlap_tolerance), friction, contacts, run_id, format)


def read_lammps_dump(path, radius_column=None):
    """Frames of a LAMMPS / LIGGGHTS text dump (dump custom / atom), one at a time: dicts with
    source, index, timestep, ids (N,), types (list of str), positions (N, 3), radii (N,; NaN
    without a radius column), box_lo, box_hi (3,) and periodic (3 bools). radius_column names a
    column holding the radius when it is not `radius` (or `diameter`, halved)."""
    yield from _ext().LammpsDumpFrames(str(path), radius_column or "")


def read_xyz(path):
    """Frames of an extended XYZ file (ASE / OVITO), as read_lammps_dump gives them."""
    yield from _ext().XyzFrames(str(path))


def read_lammps_contacts(path, columns=None):
    """Frames of a LAMMPS local dump of contact pairs: dicts with source, timestep and pairs (K, 2)
    of atom ids. columns: the two id columns (default the first two)."""
    first, second = columns if columns else ("", "")
    yield from _ext().LammpsContactFrames(str(path), first, second)


def read_configurations(path):
    """Every configuration of an arches .pb (length-delimited) or JSON file, as dicts of arrays."""
    return _ext().read_configurations(str(path))


def configuration_from_bytes(raw):
    """A serialised arches.v1.Configuration (the store's configurations.raw) as a dict of arrays,
    validated; no protobuf package is needed on the Python side."""
    return _ext().configuration_from_bytes(bytes(raw))


def bridge_slices(columns, label):
    """(members, base) of bridge `label` from the bridge columns of analyze()."""
    m, b = columns["member_offsets"], columns["base_offsets"]
    return columns["members"][m[label]:m[label + 1]], columns["base"][b[label]:b[label + 1]]


def read_store(db, run=None, sequence=0, analysis=None):
    """A stored configuration and its stored analysis, read-only (safe beside a running store).

    run: run id (default the most recent); analysis: analysis id (default the configuration's
    first). Returns {"run": dict of the runs row, "configuration": configuration dict (analyze()
    takes it), "config_id", "analysis_id", "stats": the configuration_stats row as a dict,
    "bridges": the bridges table as a dict of numpy columns, members and base as lists}.
    """
    import numpy as np
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        con.row_factory = sqlite3.Row
        if run is None:
            row = con.execute("SELECT run_id FROM runs ORDER BY first_stored_at DESC LIMIT 1").fetchone()
            if row is None:
                raise ValueError(f"{db}: no run stored")
            run = row[0]
        row = con.execute("SELECT config_id, raw FROM configurations WHERE run_id = ? AND sequence = ?",
                          (run, sequence)).fetchone()
        if row is None:
            raise ValueError(f"{db}: no configuration {run}#{sequence}")
        config_id = row["config_id"]
        out = {"run": dict(con.execute("SELECT * FROM runs WHERE run_id = ?", (run,)).fetchone()),
               "config_id": config_id, "configuration": configuration_from_bytes(row["raw"])}
        if analysis is None:
            analysis = con.execute("SELECT MIN(analysis_id) FROM configuration_results WHERE config_id = ?",
                                   (config_id,)).fetchone()[0]
        out["analysis_id"] = analysis
        stats = con.execute("SELECT * FROM configuration_stats WHERE config_id = ? AND analysis_id = ?",
                            (config_id, analysis)).fetchone()
        out["stats"] = dict(stats) if stats is not None else None
        cur = con.execute("SELECT * FROM bridges WHERE config_id = ? AND analysis_id = ? ORDER BY label",
                          (config_id, analysis))
        names = [d[0] for d in cur.description]
        rows = cur.fetchall()
        bridges = {}
        for k, name in enumerate(names):
            values = [r[k] for r in rows]
            if name in ("members", "base"):
                bridges[name] = [json.loads(v) if v is not None else None for v in values]
            elif all(v is None or isinstance(v, (int, float)) for v in values):
                bridges[name] = np.array([np.nan if v is None else v for v in values],
                                         dtype=float if any(v is None or isinstance(v, float) for v in values)
                                         else np.int64)
            else:
                bridges[name] = values
        out["bridges"] = bridges
        return out
    finally:
        con.close()
