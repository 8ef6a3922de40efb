#!/usr/bin/python3
"""The last configuration of an arches .pb (or JSON) file as a LAMMPS data file for atom_style
sphere (id type diameter density x y z): type 1 the mobile spheres, type 2 the base, each sphere its
own diameter and unit mass, box [0, lx) × [0, ly) × [0, top + headroom), the floor at z = 0. Read with
the arches Python module, so the file's framing and validation are the C++ reader's.

    /usr/bin/python3 bench/lammps/to_lammps_data.py run.pb bed.data [--headroom 20] [--bindings build/python]
"""

import argparse
import math
import sys
from pathlib import Path


def last_configuration(arches, path: Path) -> dict:
    last = None
    for config in arches.read_configurations(str(path)):
        last = config
    if last is None:
        raise ValueError(f"{path} holds no configuration")
    return last


def sizes(config: dict, key: str, count: int) -> list:
    """Each sphere's diameter: the per-sphere list, or the one diameter."""
    d = config[key]
    return [float(x) for x in d] if d is not None and len(d) else [float(config["diameter"])] * count


def write_data(config: dict, out: Path, headroom: float) -> None:
    sigma = float(config["diameter"])
    mobile, base = config["positions"], config["base_positions"]
    diameters = sizes(config, "diameters", len(mobile)) + sizes(config, "base_diameters", len(base))
    lx, ly = (float(v) for v in config["box"])
    top = max(float(p[2]) for p in mobile)
    lines = [f"arches configuration {config['run_id']}#{config['sequence']} (cycle {config['cycle']})", "",
             f"{len(mobile) + len(base)} atoms", "2 atom types", "",
             f"0 {lx!r} xlo xhi", f"0 {ly!r} ylo yhi", f"0 {top + headroom * sigma!r} zlo zhi",
             "", "Atoms # sphere", ""]
    kinds = [1] * len(mobile) + [2] * len(base)
    points = list(mobile) + list(base)
    for k, (p, kind, d) in enumerate(zip(points, kinds, diameters), start=1):
        density = 1.0 / (math.pi / 6 * d ** 3)  # unit mass
        lines.append(f"{k} {kind} {d!r} {density!r} {float(p[0])!r} {float(p[1])!r} {float(p[2])!r}")
    out.write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    p.add_argument("--headroom", type=float, default=20.0, help="box height above the top centre (σ)")
    p.add_argument("--bindings", type=Path, default=Path(__file__).resolve().parents[2] / "build" / "python")
    args = p.parse_args(argv)
    sys.path.insert(0, str(args.bindings))
    try:
        import arches
        write_data(last_configuration(arches, args.input), args.output, args.headroom)
    except (ImportError, OSError, ValueError) as e:
        print(f"to_lammps_data: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
